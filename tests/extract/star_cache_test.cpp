// The Bezier cache on a surface with a star point (extract/bezier_mesh.h taking the star layer's
// elements, star/star_region.h): the 1- and 2-ring faces carry the star layer's patches as dense
// operators, the rest is extracted from Rule-1 knot vectors (a stand-in knot past the star point
// for the spoke vertices). On valences 3, 5, 6, also with the faces' frames turned: partition of
// unity on every element, the star layer's patches on the rings, normals continuous across every
// element side, C2 wherever the D-patch does not reach (across the rim and everywhere beyond, also
// across the spokes), and a control-point move that updates only its support and equals a fresh
// extraction.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/star/star_region.h"
#include "support/neighbours.h"
#include "support/star_net_test.h"
#include "support/star_surface.h"

namespace loftsman {
namespace {

using testing::Jet;

// The cache's elements as (face, rectangle, functions, dense rows).
std::vector<StarElement> elements_of(const BezierMesh& bm) {
  std::vector<StarElement> out;
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    const BezierElement el = bm.element(e);
    EXPECT_EQ(el.frame.u_dir, 0);  // no chart: the patch axes are the face's frame
    StarElement s{el.frame.face, el.frame.local, {}, bm.operator_rows(e)};
    for (std::uint32_t v : bm.functions(e)) s.vertices.push_back(VertexId(v));
    out.push_back(std::move(s));
  }
  return out;
}

class StarCache : public testing::StarNetTest {};

TEST_P(StarCache, EveryElementIsAPartitionOfUnity) {
  const testing::StarNet net = this->net();
  const BezierMesh bm(net.ts);
  EXPECT_FALSE(bm.has_chart());
  std::size_t dense = 0;
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    const auto rows = bm.operator_rows(e);
    for (int b = 0; b < 16; ++b) {
      double sum = 0;
      for (const auto& r : rows) sum += r[static_cast<std::size_t>(b)];
      EXPECT_NEAR(sum, 1.0, 1e-13) << "element " << e << " point " << b;
    }
    dense += bm.operator_kind(e) == OperatorKind::kDense;
    EXPECT_TRUE(bm.element(e).polynomial);
  }
  // 4 pieces per 1-ring face and one per 2-ring face carry the star layer's dense rows.
  EXPECT_EQ(dense, static_cast<std::size_t>(7 * net.n));
  const int inner = net.N - 1;  // the outermost ring of faces floats: outside the domain
  EXPECT_EQ(bm.n_elements(), static_cast<std::size_t>(net.n * inner * inner + 3 * net.n));
}

TEST_P(StarCache, TheRingsCarryTheStarLayersPatches) {
  const testing::StarNet net = this->net();
  const BezierMesh bm(net.ts);
  const TMesh& m = net.ts.mesh();
  const auto mine =
      star_elements(m, net.ts.knots(), net.ts.face_frames(), star_region(m, net.vertex(0, 0, 0)));
  const testing::StarSurface ref(net, mine), cache(net, elements_of(bm));
  int matched = 0;
  for (const StarElement& s : mine)
    for (const StarElement& c : cache.elements()) {
      if (c.face != s.face || !(c.local == s.local)) continue;
      const auto a = ref.points(s), b = cache.points(c);
      for (int i = 0; i < 16; ++i)
        EXPECT_LT((a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]).norm(), 1e-14);
      ++matched;
    }
  EXPECT_EQ(matched, static_cast<int>(mine.size()));
}

TEST_P(StarCache, SmoothAcrossEveryElementSide) {
  const testing::StarNet net = this->net();
  const BezierMesh bm(net.ts);
  const testing::StarSurface s(net, elements_of(bm));
  constexpr double kNudge = 1e-9;
  const int n = net.n, reach = net.N - 2;  // lines up to N - 2: inside the domain
  double normals = 0, c2 = 0;
  auto jump = [](const Jet& x, const Jet& y) {
    const double scale = 1 + x.p.norm();
    return std::max({(x.p - y.p).norm(), (x.du - y.du).norm(), (x.dv - y.dv).norm(),
                     (x.duu - y.duu).norm(), (x.dvv - y.dvv).norm()}) /
           scale;
  };
  auto angle = [](const Jet& x, const Jet& y) {
    const Eigen::Vector3d a = x.du.cross(x.dv).normalized(), b = y.du.cross(y.dv).normalized();
    return std::atan2(a.cross(b).norm(), a.dot(b));
  };
  for (int k = 0; k < n; ++k)
    for (int q = 0; q < 200; ++q) {
      const double along = reach * (q + 0.5) / 200;
      // Lines of sector k: the 1-ring's middle lines, then every face line.
      for (double line = 0.5; line < reach + 0.1; line += 0.5) {
        for (int dir = 0; dir < 2; ++dir) {
          const Jet x =
              dir == 0 ? s.at(k, line, along, -kNudge, 0) : s.at(k, along, line, 0, -kNudge);
          const Jet y =
              dir == 0 ? s.at(k, line, along, kNudge, 0) : s.at(k, along, line, 0, kNudge);
          normals = std::max(normals, angle(x, y));
          // C2 where the D-patch does not reach: outside the 1-ring faces.
          if (line >= 1 || along >= 1) c2 = std::max(c2, jump(x, y));
        }
      }
      // Spoke k, between sectors k and k - 1 (sector k's +B is sector k - 1's -A there).
      const Jet x = s.at(k, along, 0, 0, kNudge);
      Jet y = s.at((k + n - 1) % n, 0, along, kNudge, 0);
      normals = std::max(normals, angle(x, y));
      if (along >= 1) {
        y = {y.p, y.dv, -y.du, y.dvv, y.duu, -y.duv};
        c2 = std::max(c2, jump(x, y));
      }
    }
  RecordProperty("worst_normal_angle", std::to_string(normals));
  EXPECT_LT(normals, 1e-10);
  EXPECT_LT(c2, 1e-11);
}

TEST_P(StarCache, AMoveUpdatesItsSupportAndEqualsAFreshExtraction) {
  testing::StarNet net = this->net();
  BezierMesh bm(net.ts);
  const std::vector<VertexId> moves{net.vertex(0, 0, 0), net.vertex(1, 1, 0), net.vertex(1, 2, 0),
                                    net.vertex(0, 1, 1), net.vertex(2, 2, 1), net.vertex(0, 4, 3)};
  for (VertexId v : moves) {
    const Point3 p = net.ts.point(v);
    net.ts.set_point(v, {p.x + 0.1, p.y - 0.2, p.z + 0.3});
    EXPECT_EQ(bm.update_points(net.ts, std::span(&v, 1)), bm.support(v).size());
    const BezierMesh fresh(net.ts);
    ASSERT_EQ(fresh.n_elements(), bm.n_elements());
    for (std::size_t e = 0; e < bm.n_elements(); ++e)
      for (int b = 0; b < 16; ++b) {
        const Point3 x = bm.element(e).patch[static_cast<std::size_t>(b)].project();
        const Point3 y = fresh.element(e).patch[static_cast<std::size_t>(b)].project();
        EXPECT_LT(std::abs(x.x - y.x) + std::abs(x.y - y.y) + std::abs(x.z - y.z), 1e-14)
            << "after moving vertex " << v.idx() << ", element " << e;
      }
  }
}

TEST_P(StarCache, NeighboursMeetAndTheTessellationIsWatertight) {
  const testing::StarNet net = this->net();
  const BezierMesh bm(net.ts);
  EXPECT_GT(testing::expect_neighbours_mutual_and_meeting(bm, 10.0), 2 * bm.n_elements());
  const TriangleMesh t = tessellate(bm, {.segments_per_span = 3});
  EXPECT_GT(testing::expect_watertight(bm, t), 0u);
}

// At the star point itself the D-patch's first derivatives vanish; the normal is their limit,
// the same from each face around it and that of the surface near it.
TEST_P(StarCache, TheNormalAtTheStarPointIsTheTangentPlanes) {
  const testing::StarNet net = this->net();
  const BezierMesh bm(net.ts);
  const SurfaceEvaluator ev(bm);
  const FaceFrames& frames = net.ts.face_frames();
  std::vector<Vec3> normals;
  net.ts.mesh().for_each_outgoing(net.vertex(0, 0, 0), [&](HalfedgeId h) {
    const FaceId f = net.ts.mesh().face(h);
    const auto l = bm.locate_in_face(f, frames.at(h));
    ASSERT_TRUE(l.has_value());
    const SurfacePoint sp = ev.evaluate(*l);
    EXPECT_FALSE(sp.regular);
    EXPECT_EQ(ev.point_normal(*l).n.as_vec(), sp.normal.as_vec());
    normals.push_back(sp.normal.as_vec());
    // A point 1e-6 into the face, along its diagonal.
    const double d = 1e-6;
    const BezierElement el = bm.element(l->element);
    const SurfaceLocation near(l->element, std::abs(l->u - d / el.length_u),
                               std::abs(l->v - d / el.length_v));
    EXPECT_LT(std::acos(std::min(1.0, dot(ev.evaluate(near).normal.as_vec(), normals.back()))),
              1e-5);
  });
  ASSERT_EQ(normals.size(), static_cast<std::size_t>(net.n));
  for (const Vec3& n : normals) {
    EXPECT_NEAR(norm(n), 1.0, 1e-14);
    EXPECT_LT(norm(n - normals[0]), 1e-10);
  }
}

// The star layer takes spoke intervals equal to the knot tolerance as equal, as validate does.
TEST(StarCacheIntervals, EqualToTheKnotToleranceIsEqual) {
  // One interval of 3 further out: the knot tolerance is 3e-12.
  const testing::StarNet net = testing::make_star_net(5, false, 6, 7, [](int k, int i, double d) {
    return k == 2 && i == 0 ? 1 + 2e-12 : k == 0 && i == 4 ? 3.0 : d;
  });
  EXPECT_NO_THROW(BezierMesh{net.ts});
}

INSTANTIATE_TEST_SUITE_P(Valences, StarCache,
                         ::testing::Combine(::testing::Values(3, 5, 6), ::testing::Bool()));

}  // namespace
}  // namespace loftsman
