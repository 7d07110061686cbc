// Face-local frames and Rule 1 in them (knots/face_frames.h, knots/rule1.h): on every mesh with a
// global chart the knot vectors and the surface equal those of the global walk they replaced
// (support/global_rule1.h), also with every face's frame turned at random; on a T-mesh with a star
// point, every vertex whose rays stay clear of the star point's two rings gets its knot vectors,
// equal to those of the planar mesh its rays see, and those on its spokes get theirs with a
// stand-in past it.

#include "loftsman/knots/face_frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "loftsman/core/errors.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/rule1.h"
#include "loftsman/knots/tspline.h"
#include "support/frames_check.h"
#include "support/meshes.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

using testing::expect_frames_match_global;
using testing::with_turned_frames;

TSpline with_phantoms(const TSpline& ts, std::array<double, 2> ph) {
  KnotData kd = ts.knots();
  for (std::size_t e = 0; e < ts.mesh().n_edges(); ++e)
    if (ts.mesh().is_boundary(EdgeId(e))) kd.phantoms[e] = ph;
  return TSpline(ts.mesh(), std::move(kd), ts.points(), ts.weights());
}

void expect_both(const TSpline& ts, const std::string& name, unsigned seed) {
  expect_frames_match_global(ts, name);
  expect_frames_match_global(with_turned_frames(ts, seed), name + ", frames turned");
}

TEST(FaceFrames, SidesRunInTheirLocalDirectionsAndTheLoopCloses) {
  // With every face's frame turned at random, each vertex of a face's loop sits at its chart
  // offset from corner 0 turned into the face's frame (u along chart direction dir(corner 0)).
  const TSpline base =
      tspline_from_face_list(face_list_from_index_lines(testing::partial_line_mesh()));
  for (unsigned seed : {1u, 2u, 3u}) {
    const TSpline ts = with_turned_frames(base, seed);
    const TMesh& m = ts.mesh();
    const FaceFrames& fr = ts.face_frames();
    const Parameterization& p = ts.parameterization();
    std::array<int, 4> turns{0, 0, 0, 0};
    for (std::size_t f = 0; f < m.n_faces(); ++f) {
      const HalfedgeId h0 = m.halfedge(FaceId(f));
      EXPECT_EQ(fr.at(h0), (FaceUV{0, 0}));
      const int g0 = static_cast<int>(p.dir(h0));
      ++turns[static_cast<std::size_t>(g0)];
      const ParamBox& b = p.face_box[f];
      EXPECT_EQ(fr.size[f][0], g0 % 2 == 0 ? b.width() : b.height());
      EXPECT_EQ(fr.size[f][1], g0 % 2 == 0 ? b.height() : b.width());
      const Param a = p.param(m.from_vertex(h0));
      m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
        const Param x = p.param(m.from_vertex(h));
        const double ds = x.s - a.s, dt = x.t - a.t;
        // Chart offset (ds, dt) in a frame whose u runs in chart direction g0.
        const FaceUV want = g0 == 0   ? FaceUV{ds, dt}
                            : g0 == 1 ? FaceUV{dt, -ds}
                            : g0 == 2 ? FaceUV{-ds, -dt}
                                      : FaceUV{-dt, ds};
        EXPECT_DOUBLE_EQ(fr.at(h).u, want.u) << "face " << f;
        EXPECT_DOUBLE_EQ(fr.at(h).v, want.v) << "face " << f;
      });
    }
    // The frames really were turned every way.
    for (int k = 0; k < 4; ++k) EXPECT_GT(turns[static_cast<std::size_t>(k)], 0) << "seed " << seed;
  }
}

// A chart far from its origin (knots near 1e4 spanning a few units): the knot vectors are still
// the global walk's, on the chart's lines exactly.
TEST(LocalRule1, SameAsTheGlobalWalkOnAChartFarFromItsOrigin) {
  std::vector<double> u{10000, 10000, 10000, 10000}, v{-7000, -7000, -7000, -7000};
  for (double x : {0.1, 0.35, 0.7, 1.3, 1.45}) u.push_back(10000 + x);
  for (double x : {0.2, 0.3, 0.9}) v.push_back(-7000 + x);
  for (int k = 0; k < 4; ++k) {
    u.push_back(10001.5);
    v.push_back(-6999);
  }
  const TSpline ts = tspline_from_tensor_grid(
      testing::wavy_grid(static_cast<int>(u.size()) - 4, static_cast<int>(v.size()) - 4, u, v));
  expect_both(ts, "offset chart", 9);
}

TEST(FaceFrames, TransitionTurnsDirectionsIntoTheNeighboursFrame) {
  std::mt19937 rng(3);
  const auto base = testing::random_tmesh(rng);
  ASSERT_TRUE(base.has_value());
  const TSpline ts = with_turned_frames(*base, 11);
  const TMesh& m = ts.mesh();
  const Parameterization& p = ts.parameterization();
  for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
    const HalfedgeId h(i), o = TMesh::opposite(h);
    if (m.is_boundary(h) || m.is_boundary(o)) continue;
    // Local direction d of face(h) is chart direction dir(halfedge(face(h))) + d; turned into the
    // neighbour's frame it must name the same chart direction there.
    const int gf = static_cast<int>(p.dir(m.halfedge(m.face(h))));
    const int gg = static_cast<int>(p.dir(m.halfedge(m.face(o))));
    for (LocalDir d = 0; d < 4; ++d)
      EXPECT_EQ(turn(gf, d), turn(gg, turn(d, FaceFrames::transition(m, h)))) << "halfedge " << i;
  }
}

TEST(FaceFrames, AFaceThatBreaksRuleOneIsNamed) {
  FaceList fl = face_list_from_index_lines(full_grid_lines({0, 0, 1, 2, 2}, {0, 0, 1, 1}));
  fl.intervals[3].value += 0.5;
  const TSpline ts = tspline_from_face_list(fl);
  const FaceFramesResult& r = ts.face_frames_result();
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.problems[0].kind, ViolationKind::kFaceSum);
  EXPECT_NE(r.problems[0].message.find("Rule 1"), std::string::npos) << r.problems[0].message;
  EXPECT_THROW(ts.anchor_knots(), InvalidModel);
}

TEST(LocalRule1, SameAsTheGlobalWalkOnTheSharedMeshes) {
  unsigned seed = 1;
  for (const auto& [name, lines] : std::vector<std::pair<std::string, IndexLines>>{
           {"L shape", testing::l_shaped_lines()},
           {"partial line", testing::partial_line_mesh()},
           {"zero-interval rows", testing::zero_interval_rows()},
           {"coincident anchor lines", testing::coincident_anchor_lines()},
           {"spread anchor lines", testing::coincident_anchor_lines({3, 3.25, 3.5})},
           {"full grid", full_grid_lines({0, 0, 0.5, 1.5, 2, 2}, {0, 0, 1, 3, 3})}}) {
    const TSpline ts = testing::shaped(lines, seed);
    expect_both(ts, name, ++seed);
    expect_both(with_phantoms(ts, {0.75, 0.5}), name + " with phantoms", ++seed);
  }
}

TEST(LocalRule1, SameAsTheGlobalWalkOnUnclampedNurbs) {
  const TensorGrid g =
      testing::wavy_grid(5, 4, {0, 1, 2, 3, 4, 5, 6, 7, 8}, {-1, 0, 0.5, 2, 2.25, 3, 5, 6});
  expect_both(tspline_from_tensor_grid(g), "unclamped NURBS", 5);
}

TEST(LocalRule1, SameAsTheGlobalWalkOnRandomTMeshes) {
  std::mt19937 rng(2024);
  int n = 0;
  for (int k = 0; k < 40; ++k) {
    testing::RandomTMeshOptions o;
    o.ni = 7 + k % 5;
    o.nj = 6 + k % 4;
    o.removals = 2 + k % 6;
    o.zero_intervals = k % 2 == 1;
    o.weights = k % 3 == 0;
    const auto ts = testing::random_tmesh(rng, o);
    if (!ts) continue;
    ++n;
    expect_both(*ts, "random mesh " + std::to_string(k), 100 + static_cast<unsigned>(k));
  }
  EXPECT_GE(n, 30);
}

// =============================================================================================
// A valence-5 star point: five sectors of n x n unit-spaced-by-spoke quads around vertex 0.
// Spoke k carries intervals e[k][0..n-1] outward; sector k lies between spoke k (its u axis) and
// spoke k+1 (its v axis), so its u intervals are spoke k's and its v intervals spoke k+1's. The
// outer boundary has phantom intervals (0.6, 0.4).

struct StarMesh {
  static constexpr int kSectors = 5, kN = 7;
  std::array<std::array<double, kN>, kSectors> e{};
  TSpline ts;
  std::map<std::array<int, 3>, VertexId> id;  // (sector, a, b) -> vertex, every membership
  std::vector<std::array<int, 3>> home;       // vertex -> one (sector, a, b)

  StarMesh() {
    for (int k = 0; k < kSectors; ++k)
      for (int i = 0; i < kN; ++i) e[k][i] = 0.5 + 0.25 * ((3 * k + 5 * i) % 5);
    FaceList fl;
    auto vertex = [&](int k, int a, int b) {
      // Spoke vertices are shared: (k, a, 0) is (k - 1, 0, a); the centre is one vertex.
      if (a == 0 && b == 0)
        k = 0;
      else if (b == 0) {
        k = (k + kSectors - 1) % kSectors;
        b = a;
        a = 0;
      }
      auto [it, fresh] = id.try_emplace({k, a, b}, VertexId(fl.points.size()));
      if (fresh) {
        const double ang = 2 * M_PI *
                           (k + (a == 0   ? 1.0
                                 : b == 0 ? 0.0
                                          : std::atan2(b, a) / (M_PI / 2))) /
                           kSectors;
        const double r = std::hypot(a, b);
        fl.points.push_back({r * std::cos(ang), r * std::sin(ang), 0.1 * a * b});
        home.push_back({k, a, b});
      }
      return it->second;
    };
    for (int k = 0; k < kSectors; ++k)
      for (int b = 0; b < kN; ++b)
        for (int a = 0; a < kN; ++a) {
          const VertexId v00 = vertex(k, a, b), v10 = vertex(k, a + 1, b),
                         v11 = vertex(k, a + 1, b + 1), v01 = vertex(k, a, b + 1);
          fl.faces.push_back({{v00, v10, v11, v01}, {}});  // corner 0 at (a, b), side 0 along +a
          const double du = e[k][a], dv = e[(k + 1) % kSectors][b];
          if (b == 0) fl.intervals.push_back({v00, v10, du});
          fl.intervals.push_back({v01, v11, du});
          if (a == 0) fl.intervals.push_back({v00, v01, dv});
          fl.intervals.push_back({v10, v11, dv});
        }
    // The spoke edges (b == 0 of sector k) are the a == 0 edges of sector k - 1: drop repeats.
    std::vector<FaceList::Interval> unique;
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    for (const auto& iv : fl.intervals) {
      const std::pair<std::uint32_t, std::uint32_t> key{std::min(iv.a.idx(), iv.b.idx()),
                                                        std::max(iv.a.idx(), iv.b.idx())};
      if (seen.insert(key).second) unique.push_back(iv);
    }
    fl.intervals = unique;
    ts = tspline_from_face_list(fl);
    KnotData kd = ts.knots();
    for (std::size_t x = 0; x < ts.mesh().n_edges(); ++x)
      if (ts.mesh().is_boundary(EdgeId(x))) kd.phantoms[x] = {0.6, 0.4};
    ts = TSpline(ts.mesh(), kd, ts.points());
  }

  // The planar mesh sector k's vertices see: sector k as the quadrant a, b >= 0, sector k + 1 as
  // a < 0 (its v intervals, spoke k + 2's, running out along -a) and sector k - 1 as b < 0 (its u
  // intervals, spoke k - 1's, along -b): an L of three quadrants with the same phantoms outside.
  TSpline planar(int k, std::map<std::array<int, 2>, VertexId>* at) const {
    const auto& pos_a = e[k];
    const auto& pos_b = e[(k + 1) % kSectors];
    const auto& neg_a = e[(k + 2) % kSectors];
    const auto& neg_b = e[(k + kSectors - 1) % kSectors];
    IndexLines L;
    auto knots = [](const std::array<double, kN>& neg, const std::array<double, kN>& pos) {
      std::vector<double> v(2 * kN + 1, 0.0);
      for (int i = 1; i <= kN; ++i) {
        v[kN + i] = v[kN + i - 1] + pos[i - 1];
        v[kN - i] = v[kN - i + 1] - neg[i - 1];
      }
      return v;
    };
    L.s_knots = knots(neg_a, pos_a);
    L.t_knots = knots(neg_b, pos_b);
    // Index kN is the star's line. s-lines left of it span only t >= 0; t-lines below only s >= 0.
    for (int i = 0; i <= 2 * kN; ++i) L.s_lines.push_back({i, i < kN ? kN : 0, 2 * kN});
    for (int j = 0; j <= 2 * kN; ++j) L.t_lines.push_back({j, j < kN ? kN : 0, 2 * kN});
    std::vector<std::array<int, 2>> ij;
    FaceList fl = face_list_from_index_lines(L, &ij);
    fl.origin = {VertexId(0u), {L.s_knots[ij[0][0]], L.t_knots[ij[0][1]]}};
    for (std::size_t v = 0; v < ij.size(); ++v) (*at)[{ij[v][0] - kN, ij[v][1] - kN}] = VertexId(v);
    const TSpline flat = tspline_from_face_list(fl);
    KnotData kd = flat.knots();
    for (std::size_t x = 0; x < flat.mesh().n_edges(); ++x)
      if (flat.mesh().is_boundary(EdgeId(x))) kd.phantoms[x] = {0.6, 0.4};
    return TSpline(flat.mesh(), kd, flat.points());
  }
};

TEST(LocalRule1, StarPointMeshGivesKnotsToEveryVertexClearOfTheTwoRings) {
  const StarMesh star;
  const TMesh& m = star.ts.mesh();
  ASSERT_TRUE(m.is_star(VertexId(0u)));
  EXPECT_FALSE(star.ts.parameterization_result().ok);  // no global chart
  const BigVector<AnchorKnots>& ak = star.ts.anchor_knots();
  const int n_faces_per_sector = StarMesh::kN * StarMesh::kN;
  std::array<std::map<std::array<int, 2>, VertexId>, StarMesh::kSectors> planar_at;
  std::vector<TSpline> planar;
  for (int k = 0; k < StarMesh::kSectors; ++k) planar.push_back(star.planar(k, &planar_at[k]));
  int checked = 0, blocked = 0, into_star = 0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    const AnchorKnots& a = ak[v];
    if (!a.is_defined()) {
      ++blocked;
      EXPECT_EQ(a.star, VertexId(0u)) << "vertex " << v;
      continue;
    }
    if (a.star.is_valid()) {
      // On spoke k at distance j = 1, 2 from the star point: the ray inward hits the spoke's
      // vertices up to the star point, and a knot past it stands in at one more interval of the
      // spoke's first edge.
      ++into_star;
      EXPECT_EQ(a.star, VertexId(0u));
      int k = -1, j = -1;
      for (const auto& [key, id] : star.id)
        if (id == VertexId(v) && key[1] == 0) k = (key[0] + 1) % StarMesh::kSectors, j = key[2];
      ASSERT_TRUE(j == 1 || j == 2) << "vertex " << v;
      const double h0 = star.e[k][0], h1 = star.e[k][1];
      const std::array<double, 2> want =
          j == 1 ? std::array<double, 2>{h0, 2 * h0} : std::array<double, 2>{h1, h1 + h0};
      int found = 0;
      for (LocalDir d = 0; d < 4; ++d) {
        const auto r = a.reach(d);
        found += std::abs(r[0] - want[0]) < 1e-14 && std::abs(r[1] - want[1]) < 1e-14;
      }
      EXPECT_GE(found, 1) << "vertex " << v << " on spoke " << k << " at " << j;
      continue;
    }
    // The anchor's frame is a face of sector k; find the vertex's (a, b) in that sector.
    const int k = static_cast<int>(a.face.idx()) / n_faces_per_sector;
    std::array<int, 2> ab{-1, -1};
    for (const auto& [key, id] : star.id)
      if (id == VertexId(v) && key[0] == k) ab = {key[1], key[2]};
    if (ab[0] < 0)  // on spoke k, stored as sector k - 1's (0, c): sector k's (c, 0)
      for (const auto& [key, id] : star.id)
        if (id == VertexId(v) && key[1] == 0) ab = {key[2], 0};
    // Rays clear of the two rings: a ray along a at offset b stays clear when b > 2 or it does
    // not come within two lines of the star (a - 2 > 2 going -a, a > 2 going +a); likewise for b.
    const int A = ab[0], B = ab[1];
    const bool clear = (B > 2 || A - 2 > 2) && (A > 2 || B - 2 > 2);
    if (!clear) continue;
    ++checked;
    const TSpline& flat = planar[k];
    const VertexId w = planar_at[k].at(ab);
    const LocalKnots& ref = flat.local_knots()[w.idx()];
    const Param c = flat.parameterization().param(w);
    const auto ks = a.s_knots(), kt = a.t_knots();
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(ks[i], ref.s[i] - c.s, 1e-13)
          << "vertex " << v << " (sector " << k << ", " << A << ", " << B << ") s" << i;
      EXPECT_NEAR(kt[i], ref.t[i] - c.t, 1e-13)
          << "vertex " << v << " (sector " << k << ", " << A << ", " << B << ") t" << i;
    }
  }
  EXPECT_GT(checked, 150);
  // Exactly the vertices whose rays run into the centre along a spoke, those on the spokes within
  // two lines of it, have knots with a stand-in past it; the centre itself has none.
  EXPECT_EQ(into_star, StarMesh::kSectors * 2);
  EXPECT_EQ(blocked, 1);
}

TEST(LocalRule1, StarPointsGetNoChartKnots) {
  const StarMesh star;
  EXPECT_THROW(star.ts.local_knots(), InvalidModel);
}

}  // namespace
}  // namespace loftsman
