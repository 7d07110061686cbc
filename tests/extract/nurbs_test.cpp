#include "loftsman/extract/nurbs.h"

#include <gtest/gtest.h>

#include <random>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

// The NURBS patch, rebuilt as a tensor-grid T-spline (whose equality with OpenCASCADE's NURBS is
// tested in tests/reference), must equal the original T-spline at random parameters.
TEST(ToNurbs, EqualsTheTSplineOnRandomTMeshes) {
  std::mt19937 rng(21);
  for (int c = 0; c < 12; ++c) {
    testing::RandomTMeshOptions o;
    o.removals = 1 + c % 6;
    o.zero_intervals = c % 3 == 2;
    o.weights = c % 2 == 0;
    auto ts = testing::random_tmesh(rng, o);
    ASSERT_TRUE(ts.has_value());
    SCOPED_TRACE("case " + std::to_string(c));
    const auto patches = to_nurbs(*ts);
    ASSERT_EQ(patches.size(), 1u);  // rectangular domain: one patch
    const NurbsPatch& np = patches[0];
    // Rational exactly when weights are used or the mesh is not standard (sum of B_A != 1).
    DirectEvaluator direct(*ts);
    bool standard = true;
    for (std::size_t e = 0; e < 200; ++e) {
      const Param p{np.domain.s0 + np.domain.width() * (e % 20 + 0.5) / 20,
                    np.domain.t0 + np.domain.height() * (e / 20 + 0.5) / 10};
      standard = standard && std::abs(direct.basis_sum(p) - 1.0) < 1e-13;
    }
    EXPECT_EQ(np.is_rational(), o.weights || !standard);
    TensorGrid g{np.nu, np.nv, np.points, np.weights, np.u_knots, np.v_knots};
    const TSpline nurbs = tspline_from_tensor_grid(g);
    DirectEvaluator a(*ts), b(nurbs);
    const double size = testing::max_coordinate(*ts);
    std::uniform_real_distribution<double> us(np.domain.s0, np.domain.s1),
        ut(np.domain.t0, np.domain.t1);
    for (int k = 0; k < 400; ++k) {
      const Param p{us(rng), ut(rng)};
      EXPECT_LE(distance(a.point(p), b.point(p)), 1e-12 * size);
    }
    // A T-spline with T-junctions needs more control points as a NURBS.
    EXPECT_GT(np.n_control_points(), ts->n_control_points());
  }
}

TEST(ToNurbs, TensorGridComesBackUnchanged) {
  TensorGrid g;
  g.nu = 6;
  g.nv = 6;
  g.u_knots = {0, 0, 0, 0, 0.5, 1.5, 3, 3, 3, 3};
  g.v_knots = {1, 1, 1, 1, 2, 2, 4, 4, 4, 4};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1, 1), w(0.5, 2);
  for (int i = 0; i < g.nu * g.nv; ++i) {
    g.points.push_back({d(rng), d(rng), d(rng)});
    g.weights.push_back(w(rng));
  }
  const auto patches = to_nurbs(tspline_from_tensor_grid(g));
  ASSERT_EQ(patches.size(), 1u);
  const NurbsPatch& np = patches[0];
  EXPECT_EQ(np.u_knots, g.u_knots);
  EXPECT_EQ(np.v_knots, g.v_knots);
  ASSERT_EQ(np.points.size(), g.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    EXPECT_NEAR(distance(np.points[i], g.points[i]), 0.0, 1e-14);
    EXPECT_NEAR(np.weights[i], g.weights[i], 1e-14);
  }
}

}  // namespace
}  // namespace loftsman

namespace loftsman {
namespace {

TEST(ToNurbs, LShapedDomainNeedsTwoExactPatches) {
  FaceList fl = face_list_from_index_lines(testing::l_shaped_lines());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> d(-0.2, 0.2), w(0.7, 1.4);
  for (auto& p : fl.points) p = {p.x + d(rng), p.y + d(rng), d(rng)};
  for (std::size_t i = 0; i < fl.points.size(); ++i) fl.weights.push_back(w(rng));
  const TSpline ts = tspline_from_face_list(fl);
  ASSERT_TRUE(is_valid(validate(ts)));
  const auto patches = to_nurbs(ts);
  ASSERT_EQ(patches.size(), 2u);
  DirectEvaluator direct(ts);
  double area = 0;
  for (const NurbsPatch& np : patches) {
    area += np.domain.width() * np.domain.height();
    TensorGrid g{np.nu, np.nv, np.points, np.weights, np.u_knots, np.v_knots};
    DirectEvaluator nurbs(tspline_from_tensor_grid(g));
    std::uniform_real_distribution<double> us(np.domain.s0, np.domain.s1),
        ut(np.domain.t0, np.domain.t1);
    for (int k = 0; k < 300; ++k) {
      const Param p{us(rng), ut(rng)};
      EXPECT_LE(distance(direct.point(p), nurbs.point(p)), 1e-12 * 4);
    }
  }
  EXPECT_DOUBLE_EQ(area, 3.0 * 1.0 + 1.0 * 2.0);  // the patches tile the L exactly
}

}  // namespace
}  // namespace loftsman

#include <map>

#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/extract/bezier_mesh.h"
#include "support/star_net_test.h"

namespace loftsman {
namespace {

// A surface with a star point has no global chart: rectangles of faces, each over its first
// face's patch axes, in Bezier form, tiling the domain, star points only at their corners. Each
// patch, rebuilt as a tensor-grid T-spline and evaluated from its blending functions, equals the
// Bezier cache at 10^4 random surface locations.
class ToNurbsStar : public testing::StarNetTest {};

// The patches of a mesh without a chart, checked as a tiling of its elements' area and against
// the cache at `samples` random surface locations (blending functions of the patches rebuilt as
// tensor grids); returns the patch count.
std::size_t expect_patches_equal_cache(const TSpline& ts, const BezierMesh& bm, int samples) {
  const auto patches = to_nurbs(ts, bm);
  // Where each face went: its patch and the map into the patch's axes.
  std::map<std::size_t, std::pair<std::size_t, FrameMap>> placed;
  double area = 0;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    EXPECT_TRUE(patches[i].bezier_form);
    area += patches[i].domain.width() * patches[i].domain.height();
    for (const auto& [f, map] : patches[i].faces)
      EXPECT_TRUE(placed.emplace(f.idx(), std::pair{i, map}).second) << "face " << f.idx();
  }
  double element_area = 0;
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    EXPECT_TRUE(placed.contains(bm.element(e).frame.face.idx()));
    element_area += bm.element(e).length_u * bm.element(e).length_v;
  }
  EXPECT_NEAR(area, element_area, 1e-12 * element_area);  // a tiling: no overlaps, no gaps

  std::vector<DirectEvaluator> direct;
  for (const NurbsPatch& np : patches)
    direct.emplace_back(tspline_from_tensor_grid(
        TensorGrid{np.nu, np.nv, np.points, np.weights, np.u_knots, np.v_knots}));
  const SurfaceEvaluator ev(bm);
  const double size = testing::max_coordinate(ts);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, bm.n_elements() - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst = 0;
  for (int k = 0; k < samples; ++k) {
    const SurfaceLocation l(static_cast<std::uint32_t>(pick(rng)), unit(rng), unit(rng));
    const FaceRect& r = bm.patch_rect(l.element);
    const auto& [i, map] = placed.at(bm.element(l.element).frame.face.idx());
    const FaceUV q = map.apply(FaceUV{r.u0 + l.u * (r.u1 - r.u0), r.v0 + l.v * (r.v1 - r.v0)});
    worst = std::max(worst, distance(ev.point(l), direct[i].point({q.u, q.v})));
  }
  EXPECT_LE(worst, 1e-12 * size) << "size " << size;
  return patches.size();
}

TEST_P(ToNurbsStar, RectanglesOfFacesEqualTheSurface) {
  const auto [n, turned] = GetParam();
  const testing::StarNet net = testing::make_star_net(n, turned);
  const BezierMesh bm(net.ts);
  ASSERT_FALSE(bm.has_chart());
  // The star point is a corner of every patch it touches: one patch per sector.
  EXPECT_EQ(expect_patches_equal_cache(net.ts, bm, 10000), static_cast<std::size_t>(n));
  for (const NurbsPatch& np : to_nurbs(net.ts, bm)) EXPECT_FALSE(np.is_rational());
}

// The same growth on T-meshes with T-junctions, weights and zero intervals, built without their
// chart: the strips stop where faces do not meet edge to edge.
TEST(ToNurbsWithoutChart, RandomTMeshesAreTiledExactly) {
  std::mt19937 rng(33);
  for (int c = 0; c < 12; ++c) {
    testing::RandomTMeshOptions o;
    o.removals = 1 + c % 6;
    o.zero_intervals = c % 3 == 2;
    o.weights = c % 2 == 0;
    const auto ts = testing::random_tmesh(rng, o);
    ASSERT_TRUE(ts.has_value());
    SCOPED_TRACE("case " + std::to_string(c));
    const BezierMesh bm(*ts, {.face_axes = true});
    ASSERT_FALSE(bm.has_chart());
    // Strips grow across T-junctions: a few patches for 26 to 40 faces.
    const std::size_t np = expect_patches_equal_cache(*ts, bm, 2000);
    EXPECT_GE(np, 1u);
    EXPECT_LE(np, 4u);
  }
}

INSTANTIATE_TEST_SUITE_P(Valences, ToNurbsStar,
                         ::testing::Combine(::testing::Values(3, 5, 6), ::testing::Bool()));

}  // namespace
}  // namespace loftsman
