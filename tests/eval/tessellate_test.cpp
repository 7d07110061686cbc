#include "loftsman/eval/tessellate.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

// Every edge of the triangle mesh is used by two triangles, except edges on the domain boundary:
// no cracks at T-junctions or element edges.
void expect_watertight(const TriangleMesh& m, const ParamBox& b) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], c = t[(k + 1) % 3];
      ++uses[{std::min(a, c), std::max(a, c)}];
    }
  auto on_boundary = [&](const Param& p) {
    return p.s == b.s0 || p.s == b.s1 || p.t == b.t0 || p.t == b.t1;
  };
  int boundary = 0;
  for (const auto& [e, n] : uses) {
    EXPECT_LE(n, 2);
    if (n == 1) {
      ++boundary;
      EXPECT_TRUE(on_boundary(m.params[e.first]) && on_boundary(m.params[e.second]))
          << "crack: edge " << e.first << "-" << e.second << " is used once inside the domain";
    }
  }
  EXPECT_GT(boundary, 0);
  // Each parameter node appears once, so positions on shared edges are identical by construction.
  std::map<std::pair<double, double>, int> seen;
  for (const Param& p : m.params) {
    const int n = ++seen[std::make_pair(p.s, p.t)];
    EXPECT_EQ(n, 1);
  }
}

TEST(Tessellate, UniformIsWatertightAndOnTheSurface) {
  std::mt19937 rng(8);
  for (int c = 0; c < 6; ++c) {
    auto ts = testing::random_tmesh(
        rng, {.removals = 3 + c, .zero_intervals = c % 2 == 1, .weights = c % 3 == 0});
    ASSERT_TRUE(ts.has_value());
    BezierMesh bm(*ts);
    const TriangleMesh m = tessellate(bm, {.segments_per_span = 3, .curvature = true});
    expect_watertight(m, bm.bounds());
    DirectEvaluator de(*ts);
    for (std::size_t v = 0; v < m.positions.size(); v += 7) {
      // Normals and curvature may jump across element sides (zero intervals): a vertex there has
      // those of the element it was evaluated in, the one-sided limit from inside it (on a chart
      // surface an element's u and v run along s and t).
      const SurfaceLocation& l = m.locations[v];
      EXPECT_EQ(bm.chart_param(l).s, m.params[v].s);
      EXPECT_EQ(bm.chart_param(l).t, m.params[v].t);
      auto inside = [](double x) {
        return x == 0 ? Approach::kFromAbove : x == 1 ? Approach::kFromBelow : Approach::kAuto;
      };
      const SurfacePoint sp = de.evaluate(m.params[v], {inside(l.u), inside(l.v)});
      EXPECT_LE(distance(sp.p, m.positions[v]), 1e-12 * 10);
      EXPECT_LE(norm(sp.normal.as_vec() - m.normals[v].as_vec()), 1e-9);
      EXPECT_NEAR(sp.k1, m.k1[v], 1e-7 * std::max(1.0, std::abs(sp.k1)));
    }
  }
}

TEST(Tessellate, TrianglesTurnCounterClockwiseAboutTheNormal) {
  std::mt19937 rng(4);
  // Displacements in z only: the control net does not fold, so neither does the surface.
  auto ts = testing::random_tmesh(
      rng, {.removals = 4, .weights = true, .jitter = 0.05, .jitter_xy = false});
  ASSERT_TRUE(ts.has_value());
  BezierMesh bm(*ts);
  const TriangleMesh m = tessellate(bm, {.segments_per_span = 4});
  int checked = 0;
  for (const auto& t : m.triangles) {
    const Vec3 n =
        cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    const Vec3 avg = m.normals[t[0]].as_vec() + m.normals[t[1]].as_vec() + m.normals[t[2]].as_vec();
    ++checked;
    EXPECT_GT(dot(n, avg) / (norm(n) * norm(avg)), 0.9);
  }
  EXPECT_GT(checked, 100);
}

TEST(Tessellate, AdaptiveMeetsTheChordalTolerance) {
  std::mt19937 rng(9);
  auto ts = testing::random_tmesh(rng, {.removals = 4, .weights = true, .jitter = 0.4});
  ASSERT_TRUE(ts.has_value());
  BezierMesh bm(*ts);
  DirectEvaluator de(*ts);
  std::size_t previous = 0;
  for (double tol : {3e-2, 3e-3}) {
    const TriangleMesh m = tessellate(bm, {.chordal_tolerance = tol});
    expect_watertight(m, bm.bounds());
    // The surface at the parameter midpoint of every triangle edge is within tol of the chord.
    double worst = 0;
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        const auto a = t[k], b = t[(k + 1) % 3];
        const Param mid{0.5 * (m.params[a].s + m.params[b].s),
                        0.5 * (m.params[a].t + m.params[b].t)};
        const Point3 chord = m.positions[a] + (m.positions[b] - m.positions[a]) * 0.5;
        worst = std::max(worst, distance(de.point(mid), chord));
      }
    EXPECT_LE(worst, tol) << "tolerance " << tol;
    EXPECT_GT(m.triangles.size(), previous);  // finer tolerance, more triangles
    previous = m.triangles.size();
  }
}

// A sliver element (a CAD NURBS's close knots: here 1 x 0.001 in a flat unit square) is cut
// along its length only down to max_edge / max_aspect, not to max_aspect times its own width:
// 16 segments here, not 250, and its neighbours share those nodes and no more.
TEST(Tessellate, ASliverIsNotCutBelowMaxEdgeOverMaxAspect) {
  TensorGrid g{4, 6, {}, {}, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 0, 0.5, 0.501, 1, 1, 1, 1}};
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      auto greville = [](const std::vector<double>& k, int a) {
        return (k[a + 1] + k[a + 2] + k[a + 3]) / 3;
      };
      g.points.push_back({greville(g.u_knots, i), greville(g.v_knots, j), 0});
    }
  const BezierMesh bm(tspline_from_tensor_grid(g));
  const TriangleMesh m =
      tessellate(bm, {.chordal_tolerance = 1e-3, .max_aspect = 4, .max_edge = 0.25});
  expect_watertight(m, bm.bounds());
  std::set<double> on_sliver_side;
  for (std::size_t v = 0; v < m.params.size(); ++v)
    if (m.params[v].t == 0.5) on_sliver_side.insert(m.params[v].s);
  EXPECT_EQ(on_sliver_side.size(), 17u);
}

TEST(Tessellate, RejectsBadOptions) {
  std::mt19937 rng(1);
  auto ts = testing::random_tmesh(rng, {});
  ASSERT_TRUE(ts.has_value());
  BezierMesh bm(*ts);
  EXPECT_THROW(tessellate(bm, {.segments_per_span = 0}), InvalidInput);
  EXPECT_THROW(tessellate(bm, {.chordal_tolerance = -1}), InvalidInput);
  EXPECT_THROW(tessellate(bm, {.chordal_tolerance = 0.1, .max_aspect = 0.5}), InvalidInput);
}

}  // namespace
}  // namespace loftsman
