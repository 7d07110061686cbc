#include "loftsman/extract/bezier_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/knots/builders.h"
#include "support/chart_cut.h"
#include "support/meshes.h"
#include "support/neighbours.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

// Cache evaluation equals direct blending-function evaluation (algorithms.md 11.5).
void expect_cache_equals_direct(const TSpline& ts, std::mt19937& rng, int n = 500) {
  DirectEvaluator de(ts);
  BezierMesh bm(ts);
  SurfaceEvaluator se(bm);
  const ParamBox b = de.bounds();
  std::uniform_real_distribution<double> us(b.s0, b.s1), ut(b.t0, b.t1);
  const double size = testing::max_coordinate(ts);
  int tested = 0;
  for (int k = 0; k < n; ++k) {
    const Param p{us(rng), ut(rng)};
    if (!de.in_domain(p)) continue;
    ++tested;
    const SurfaceDerivatives a = de.derivatives(p), c = se.derivatives(p);
    EXPECT_LE(distance(a.p, c.p), 1e-12 * size);
    const double dscale = std::max({1.0, norm(a.ds), norm(a.dt)});
    EXPECT_LE(norm(a.ds - c.ds), 1e-11 * dscale);
    EXPECT_LE(norm(a.dt - c.dt), 1e-11 * dscale);
    const double d2scale = std::max({dscale, norm(a.dss), norm(a.dst), norm(a.dtt)});
    EXPECT_LE(norm(a.dss - c.dss), 1e-10 * d2scale);
    EXPECT_LE(norm(a.dst - c.dst), 1e-10 * d2scale);
    EXPECT_LE(norm(a.dtt - c.dtt), 1e-10 * d2scale);
    const PointNormal pn = se.point_normal(p);
    const SurfacePoint sp = de.evaluate(p);
    EXPECT_LE(distance(pn.p, sp.p), 1e-12 * size);
    EXPECT_LE(norm(pn.n.as_vec() - sp.normal.as_vec()), 1e-10);
  }
  EXPECT_GT(tested, n / 2);
}

TEST(BezierMesh, CacheEqualsDirectOnRandomTMeshes) {
  std::mt19937 rng(11);
  for (int c = 0; c < 12; ++c) {
    testing::RandomTMeshOptions o;
    o.removals = 2 + c % 5;
    o.zero_intervals = c % 3 == 1;
    o.weights = c % 2 == 1;
    auto ts = testing::random_tmesh(rng, o);
    ASSERT_TRUE(ts.has_value());
    SCOPED_TRACE("case " + std::to_string(c));
    expect_cache_equals_direct(*ts, rng);
  }
}

TEST(BezierMesh, OperatorRowsSumToOneOnStandardMeshes) {
  // Every T-mesh here is standard (sum of blending functions is 1), so the columns of each
  // element's extraction operator sum to 1 (algorithms.md 11.3).
  std::mt19937 rng(5);
  int n_standard = 0;
  for (int c = 0; c < 6; ++c) {
    auto ts = testing::random_tmesh(rng, {});
    ASSERT_TRUE(ts.has_value());
    DirectEvaluator de(*ts);
    BezierMesh bm(*ts);
    bool standard = true;
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 200 && standard; ++k) {
      const ParamBox b = de.bounds();
      const Param p{b.s0 + u(rng) * b.width(), b.t0 + u(rng) * b.height()};
      if (de.in_domain(p)) standard = std::abs(de.basis_sum(p) - 1.0) < 1e-13;
    }
    if (!standard) continue;
    ++n_standard;
    for (std::size_t e = 0; e < bm.n_elements(); ++e) {
      const auto rows = bm.operator_rows(e);
      for (int b = 0; b < 16; ++b) {
        double sum = 0;
        for (const auto& r : rows) sum += r[b];
        EXPECT_NEAR(sum, 1.0, 1e-13) << "element " << e << " column " << b;
      }
    }
  }
  EXPECT_GE(n_standard, 3);
}

TSpline uniform_grid(int n) {
  TensorGrid g;
  g.nu = g.nv = n;
  for (int i = 0; i < n + 4; ++i) {
    g.u_knots.push_back(std::clamp(i - 3, 0, n - 3));
    g.v_knots.push_back(std::clamp(i - 3, 0, n - 3));
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.points.push_back({1.0 * i, 1.0 * j, std::sin(0.1 * i * j)});
  return tspline_from_tensor_grid(g);
}

TEST(BezierMesh, MovingAPointRecomputesOnlyItsSupport) {
  for (int n : {10, 40}) {
    TSpline ts = uniform_grid(n);
    BezierMesh bm(ts);
    EXPECT_EQ(bm.n_elements(), static_cast<std::size_t>((n - 3) * (n - 3)));
    const VertexId v(static_cast<std::size_t>(5 + n * 5));  // interior: support of 4 x 4 elements
    ts.set_point(v, ts.point(v) + Vec3(0.1, -0.2, 0.3));
    ts.set_weight(v, 1.5);
    EXPECT_EQ(bm.update_points(ts, std::span(&v, 1)), 16u) << n;
    EXPECT_EQ(bm.support(v).size(), 16u);
    // The updated cache is the new surface.
    DirectEvaluator de(ts);
    SurfaceEvaluator se(bm);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0, n - 3);
    for (int k = 0; k < 300; ++k) {
      const Param p{u(rng), u(rng)};
      EXPECT_LE(distance(de.point(p), se.point(p)), 1e-12 * n);
    }
  }
}

TEST(BezierMesh, TJunctionExtensionsSplitElements) {
  // 5 x 5 clamped grid (index lines 0,0,1,2,3,3 knots) with the s-line at knot 2 stopping at
  // t-index 2: a T-junction at (s, t) = (2, 1). Its face extension (two bays) and the knot lines
  // of the blending functions around it still cut the upper cells, so the Bezier mesh has the
  // full 3 x 2 grid of elements although the T-mesh has one face fewer.
  IndexLines L;
  L.s_knots = {0, 0, 1, 2, 3, 3};
  L.t_knots = {0, 0, 1, 2, 2};
  for (int i : {0, 1, 2, 4, 5}) L.s_lines.push_back({i, 0, 4});
  L.s_lines.push_back({3, 0, 2});
  for (int j = 0; j < 5; ++j) L.t_lines.push_back({j, 0, 5});
  TSpline ts = tspline_from_face_list(face_list_from_index_lines(L));
  BezierMesh bm(ts);
  EXPECT_EQ(bm.n_elements(), 6u);
  std::mt19937 rng(1);
  expect_cache_equals_direct(ts, rng);
}

TEST(BezierMesh, RefusesInvalidSurfaces) {
  IndexLines L;
  L.s_knots = {0, 0, 1, 1};
  L.t_knots = {0, 0, 1, 1};
  for (int i = 0; i < 4; ++i) L.s_lines.push_back({i, 0, 3});
  for (int j = 0; j < 4; ++j) L.t_lines.push_back({j, 0, 3});
  FaceList fl = face_list_from_index_lines(L);
  fl.weights.assign(fl.points.size(), 1.0);
  fl.weights[5] = -1.0;
  TSpline ts = tspline_from_face_list(fl);
  EXPECT_THROW(BezierMesh{ts}, InvalidModel);
}

}  // namespace
}  // namespace loftsman

namespace loftsman {
namespace {

// Index-line meshes whose vertex ids follow `reference` where the (i, j) position is shared, new
// vertices after them: the stable-id contract of edits, for testing rebuilds.
FaceList renumbered_like(const IndexLines& lines,
                         const std::vector<std::array<int, 2>>& reference) {
  std::vector<std::array<int, 2>> ij;
  FaceList fl = face_list_from_index_lines(lines, &ij);
  std::map<std::array<int, 2>, std::uint32_t> ref;
  for (std::size_t v = 0; v < reference.size(); ++v)
    ref[reference[v]] = static_cast<std::uint32_t>(v);
  std::vector<std::uint32_t> to(ij.size());
  std::uint32_t next = static_cast<std::uint32_t>(reference.size());
  for (std::size_t v = 0; v < ij.size(); ++v) to[v] = ref.count(ij[v]) ? ref[ij[v]] : next++;
  FaceList out = fl;
  out.points.assign(next, Point3());
  for (std::size_t v = 0; v < ij.size(); ++v) out.points[to[v]] = fl.points[v];
  for (auto& f : out.faces)
    for (VertexId& v : f.loop) v = VertexId(to[v.idx()]);
  for (auto& iv : out.intervals)
    iv = {VertexId(to[iv.a.idx()]), VertexId(to[iv.b.idx()]), iv.value};
  out.origin.vertex = VertexId(to[fl.origin.vertex.idx()]);
  return out;
}

IndexLines grid_lines(int n, int partial_line, int stop) {
  IndexLines L;
  for (int i = 0; i < n; ++i) {
    const double k = std::clamp(i - 1, 0, n - 3);
    L.s_knots.push_back(k);
    L.t_knots.push_back(k);
  }
  for (int i = 0; i < n; ++i) L.s_lines.push_back({i, 0, i == partial_line ? stop : n - 1});
  for (int j = 0; j < n; ++j) L.t_lines.push_back({j, 0, n - 1});
  return L;
}

TEST(BezierMeshRebuild, TopologyEditRebuildsOnlyWhatItTouched) {
  // Before: a 24 x 24 clamped grid whose s-line 20 stops at t-index 6 (T-junction there).
  // After: the same line stops at t-index 9 (three more vertices, new ids after the old ones).
  const int n = 24;
  std::vector<std::array<int, 2>> ij;
  FaceList before_list = face_list_from_index_lines(grid_lines(n, 20, 6), &ij);
  for (auto& p : before_list.points) p.z = std::sin(0.3 * p.x) * std::cos(0.2 * p.y);
  FaceList after_list = renumbered_like(grid_lines(n, 20, 9), ij);
  for (auto& p : after_list.points) p.z = std::sin(0.3 * p.x) * std::cos(0.2 * p.y);
  const TSpline before = tspline_from_face_list(before_list),
                after = tspline_from_face_list(after_list);
  const BezierMesh old_mesh(before);
  const BezierMesh rebuilt(after, old_mesh, before);
  const BezierMesh fresh(after);
  ASSERT_EQ(rebuilt.n_elements(), fresh.n_elements());
  EXPECT_GT(rebuilt.n_rebuilt(), 0u);
  EXPECT_LT(rebuilt.n_rebuilt(), fresh.n_elements() / 4)
      << "an edit near one corner rebuilt most of the mesh";
  // Same mesh as a fresh build: boxes, functions and patches.
  for (std::size_t e = 0; e < fresh.n_elements(); ++e) {
    const auto a = rebuilt.element(e), b = fresh.element(e);
    ASSERT_EQ(a.box, b.box);
    ASSERT_TRUE(std::equal(rebuilt.functions(e).begin(), rebuilt.functions(e).end(),
                           fresh.functions(e).begin(), fresh.functions(e).end()));
    for (int k = 0; k < 16; ++k)
      EXPECT_NEAR(distance(a.patch[k].project(), b.patch[k].project()), 0.0, 1e-14);
  }
  std::mt19937 rng(3);
  DirectEvaluator de(after);
  SurfaceEvaluator se(rebuilt);
  std::uniform_real_distribution<double> u(0, n - 3);
  for (int k = 0; k < 300; ++k) {
    const Param p{u(rng), u(rng)};
    EXPECT_LE(distance(de.point(p), se.point(p)), 1e-12 * n);
  }
}

TEST(BezierMeshRebuild, KnotIntervalEditNearTheEnd) {
  // Widening the last interior column (all its edges, so Rule 1 holds) moves the knot lines
  // beyond it: only the elements near that end change.
  TensorGrid g;
  g.nu = g.nv = 20;
  for (int i = 0; i < 24; ++i) {
    g.u_knots.push_back(std::clamp(i - 3, 0, 17));
    g.v_knots.push_back(std::clamp(i - 3, 0, 17));
  }
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) g.points.push_back({1.0 * i, 1.0 * j, std::cos(0.2 * i * j)});
  const TSpline before = tspline_from_tensor_grid(g);
  g.u_knots = {0, 0, 0, 0};
  for (int i = 1; i <= 16; ++i) g.u_knots.push_back(i);
  g.u_knots.push_back(17.5);
  for (int i = 0; i < 3; ++i) g.u_knots.push_back(17.5);
  const TSpline after = tspline_from_tensor_grid(g);
  const BezierMesh old_mesh(before);
  const BezierMesh rebuilt(after, old_mesh, before);
  // The knot moves from 17 to 17.5: functions 16..19 (u-knots from index 16 on) see it, and
  // their supports cover element columns 13..16, all 17 rows.
  EXPECT_EQ(rebuilt.n_rebuilt(), 4u * 17u);
  DirectEvaluator de(after);
  SurfaceEvaluator se(rebuilt);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> us(0, 17.5), ut(0, 17);
  for (int k = 0; k < 300; ++k) {
    const Param p{us(rng), ut(rng)};
    EXPECT_LE(distance(de.point(p), se.point(p)), 1e-12 * 20);
  }
}

// Every element lies in the face its frame names, at the rectangle of that face's frame its chart
// box turns into, and the elements of each face tile it: keyed by (face, local box), also when
// the faces' frames are turned against the chart.
TEST(BezierMeshFrames, ElementsTileTheirFacesInFaceLocalRectangles) {
  std::mt19937 rng(41);
  for (int k = 0; k < 12; ++k) {
    const auto base = testing::random_tmesh(rng, {.zero_intervals = k % 2 == 1});
    ASSERT_TRUE(base.has_value());
    const TSpline ts = testing::with_turned_frames(*base, 100u + k);
    const TMesh& m = ts.mesh();
    const FaceFrames& fr = ts.face_frames();
    const Parameterization& p = ts.parameterization();
    const BezierMesh bm(ts);
    std::vector<double> covered(m.n_faces(), 0.0);
    for (std::size_t e = 0; e < bm.n_elements(); ++e) {
      const BezierElement el = bm.element(e);
      const FaceId f = el.frame.face;
      ASSERT_TRUE(f.is_valid());
      const ParamBox& fb = p.face_box[f.idx()];
      EXPECT_TRUE(fb.contains({el.box.s0, el.box.t0}) && fb.contains({el.box.s1, el.box.t1}))
          << "element " << e;
      const FaceRect& r = el.frame.local;
      EXPECT_GE(r.u0, -1e-12);
      EXPECT_GE(r.v0, -1e-12);
      EXPECT_LE(r.u1, fr.size[f.idx()][0] + 1e-12);
      EXPECT_LE(r.v1, fr.size[f.idx()][1] + 1e-12);
      // The patch's u axis (chart +s) runs along the face-frame axis that has the box's width.
      const bool u_along_u = el.frame.u_dir % 2 == 0;
      EXPECT_NEAR(u_along_u ? r.u1 - r.u0 : r.v1 - r.v0, el.length_u, 1e-12);
      EXPECT_NEAR(u_along_u ? r.v1 - r.v0 : r.u1 - r.u0, el.length_v, 1e-12);
      EXPECT_EQ(turn(static_cast<int>(p.dir(m.halfedge(f))), el.frame.u_dir), 0) << "element " << e;
      covered[f.idx()] += (r.u1 - r.u0) * (r.v1 - r.v0);
    }
    for (std::size_t f = 0; f < m.n_faces(); ++f)
      if (p.face_in_domain[f]) {
        EXPECT_NEAR(covered[f], fr.size[f][0] * fr.size[f][1], 1e-12) << "face " << f;
      }
  }
}

// Each face is cut in its own frame by the knot lines of the supports that reach it (found by
// walking the faces); the result is the chart-grid cut it replaced, element for element, on the
// shared meshes and on random T-meshes, also with every face's frame turned at random.
TEST(BezierMeshFaces, PerFaceCutEqualsTheChartGridCut) {
  const std::vector<std::pair<std::string, IndexLines>> shared{
      {"L", testing::l_shaped_lines()},
      {"partial line", testing::partial_line_mesh()},
      {"zero-interval rows", testing::zero_interval_rows()},
      {"coincident anchors", testing::coincident_anchor_lines()}};
  for (const auto& [name, lines] : shared) {
    const TSpline ts = testing::shaped(lines, 3);
    testing::expect_elements_match_chart_cut(ts, name);
    testing::expect_elements_match_chart_cut(testing::with_turned_frames(ts, 9), name + " turned");
  }
  // Random meshes of two kinds: a knot line crossing a face taller than one row of the chart's
  // cells is rare (random 3 has one).
  std::mt19937 rng(8);
  for (int k = 0; k < 100; ++k) {
    const auto ts = testing::random_tmesh(rng, {.removals = k < 40 ? 3 + k % 7 : 2 + k % 11,
                                                .zero_intervals = k % 2 == 1,
                                                .weights = k % 3 == 0});
    ASSERT_TRUE(ts.has_value());
    const std::string name = "random " + std::to_string(k);
    testing::expect_elements_match_chart_cut(*ts, name);
    testing::expect_elements_match_chart_cut(testing::with_turned_frames(*ts, 200u + k),
                                             name + " turned");
  }
}

// Dense operators (the form star-point elements store) give the same patches as the 1-D rows,
// term for term, and stay current under point moves and rebuilds.
TEST(BezierMeshDense, DenseOperatorsGiveTheSamePatchesAndUpdates) {
  std::mt19937 rng(8);
  const auto ts0 = testing::random_tmesh(rng, {.weights = true});
  ASSERT_TRUE(ts0.has_value());
  TSpline ts = *ts0;
  const BezierMesh rows(ts);
  BezierMesh dense(ts, {.dense_operators = true});
  ASSERT_EQ(rows.n_elements(), dense.n_elements());
  EXPECT_EQ(rows.stats().dense_rows, 0u);
  EXPECT_EQ(dense.stats().dense_rows, dense.stats().operator_terms);
  for (std::size_t e = 0; e < rows.n_elements(); ++e) {
    EXPECT_EQ(rows.operator_kind(e), OperatorKind::kRows);
    EXPECT_EQ(dense.operator_kind(e), OperatorKind::kDense);
    EXPECT_EQ(rows.operator_rows(e), dense.operator_rows(e)) << "element " << e;
    const auto a = rows.element(e).patch, b = dense.element(e).patch;
    for (int q = 0; q < 16; ++q) {
      EXPECT_EQ(a[q].x, b[q].x);
      EXPECT_EQ(a[q].w, b[q].w);
    }
  }
  // Move two points: the dense cache recomputes their supports and equals a fresh extraction.
  const std::vector<VertexId> moved{VertexId(5u), VertexId(17u)};
  for (VertexId v : moved) ts.set_point(v, ts.point(v) + Vec3(0.3, -0.2, 0.7));
  EXPECT_EQ(dense.update_points(ts, moved), [&] {
    std::set<std::uint32_t> s;
    for (VertexId v : moved)
      for (std::uint32_t e : dense.support(v)) s.insert(e);
    return s.size();
  }());
  const BezierMesh fresh(ts, {.dense_operators = true});
  for (std::size_t e = 0; e < fresh.n_elements(); ++e)
    for (int q = 0; q < 16; ++q) {
      EXPECT_DOUBLE_EQ(dense.element(e).patch[q].y, fresh.element(e).patch[q].y) << "element " << e;
      EXPECT_DOUBLE_EQ(dense.element(e).patch[q].w, fresh.element(e).patch[q].w) << "element " << e;
    }
  // A rebuild after a geometry change keeps the dense form.
  // A rebuild keeps the dense form, with the dense rows of exactly its terms (none left over
  // from the previous mesh), and the patches of a fresh extraction.
  const BezierMesh rebuilt(ts, dense, *ts0);
  EXPECT_LT(rebuilt.n_rebuilt(), rebuilt.n_elements());
  EXPECT_EQ(rebuilt.stats().dense_rows, rebuilt.stats().operator_terms);
  for (std::size_t e = 0; e < rebuilt.n_elements(); ++e) {
    EXPECT_EQ(rebuilt.operator_kind(e), OperatorKind::kDense);
    EXPECT_EQ(rebuilt.operator_rows(e), fresh.operator_rows(e)) << "element " << e;
    for (int q = 0; q < 16; ++q)
      EXPECT_DOUBLE_EQ(rebuilt.element(e).patch[q].z, fresh.element(e).patch[q].z)
          << "element " << e;
  }
}

TEST(BezierMeshFrames, BoundarySidesAreTheDomainsOutline) {
  const TSpline ts = tspline_from_face_list(face_list_from_index_lines(testing::l_shaped_lines()));
  const BezierMesh bm(ts);
  const ParamBox d = bm.bounds();
  double length = 0;
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    const ParamBox& b = bm.element(e).box;
    for (int k = 0; k < 4; ++k) {
      if (!bm.is_boundary_side(e, k)) continue;
      length += k % 2 == 0 ? b.width() : b.height();
      // A side on the outline lies on the outer rectangle or on the L's inner corner lines s = 1,
      // t = 1.
      const double at = k == 0 ? b.t0 : k == 1 ? b.s1 : k == 2 ? b.t1 : b.s0;
      EXPECT_TRUE(at == d.s0 || at == d.s1 || at == d.t0 || at == d.t1 || at == 1.0)
          << "element " << e;
    }
  }
  EXPECT_DOUBLE_EQ(length, 12.0);  // the L of arms 3 and 1: 3 + 1 + 2 + 2 + 1 + 3
}

TEST(BezierMeshFrames, NeighboursAreMutualAndThePatchesMeetAlongThem) {
  std::mt19937 rng(77);
  for (int c = 0; c < 6; ++c) {
    const auto ts = testing::random_tmesh(
        rng, {.removals = 3 + c, .zero_intervals = c % 2 == 1, .weights = c >= 3});
    ASSERT_TRUE(ts.has_value());
    const BezierMesh bm(*ts);
    EXPECT_GT(testing::expect_neighbours_mutual_and_meeting(bm, testing::max_coordinate(*ts)),
              2 * bm.n_elements());
  }
}

// The point of face f's frame at (u, v) of an element's patch, and back (ElementFrame: the patch's
// u axis runs along face direction u_dir, its v axis a quarter turn on).
FaceUV face_point(const ElementFrame& fr, double u, double v) {
  const FaceRect& r = fr.local;
  const double w = r.u1 - r.u0, h = r.v1 - r.v0;
  switch (fr.u_dir) {
    case 0:
      return {r.u0 + u * w, r.v0 + v * h};
    case 1:
      return {r.u1 - v * w, r.v0 + u * h};
    case 2:
      return {r.u1 - u * w, r.v1 - v * h};
    default:
      return {r.u0 + v * w, r.v1 - u * h};
  }
}
std::array<double, 2> patch_uv(const ElementFrame& fr, const FaceUV& p) {
  const FaceRect& r = fr.local;
  const double x = (p.u - r.u0) / (r.u1 - r.u0), y = (p.v - r.v0) / (r.v1 - r.v0);
  switch (fr.u_dir) {
    case 0:
      return {x, y};
    case 1:
      return {y, 1 - x};
    case 2:
      return {1 - x, 1 - y};
    default:
      return {1 - y, x};
  }
}

// Built as on a surface without a chart (ExtractOptions::face_axes: the faces walked, every
// face's patches in the face's own frame, here turned at random against its neighbours, no chart
// layer), the cache is the same surface through the per-element API alone: the elements tile the
// same faces with the same points and normals, neighbours are mutual and the patches meet along
// them, walks cross element sides alike, and the tessellation is watertight with the same area.
TEST(BezierMeshFaces, WithoutAChartThePerElementApiGivesTheSameSurface) {
  std::mt19937 rng(19);
  for (int c = 0; c < 12; ++c) {
    const auto base = testing::random_tmesh(
        rng, {.removals = 2 + c, .zero_intervals = c % 2 == 1, .weights = c % 3 == 0});
    ASSERT_TRUE(base.has_value());
    const TSpline ts = testing::with_turned_frames(*base, 300u + c);
    SCOPED_TRACE("mesh " + std::to_string(c));
    const BezierMesh charted(ts), free(ts, {.face_axes = true});
    ASSERT_FALSE(free.has_chart());
    EXPECT_EQ(free.find({1.0, 1.0}), -1);
    const double size = testing::max_coordinate(ts);
    const SurfaceEvaluator ef(free), ec(charted);
    // The charted element of face f whose rectangle holds point p of that face's frame.
    std::map<std::uint32_t, std::vector<std::uint32_t>> of_face;
    for (std::size_t e = 0; e < charted.n_elements(); ++e)
      of_face[charted.element(e).frame.face.idx()].push_back(static_cast<std::uint32_t>(e));
    auto charted_at = [&](FaceId f, const FaceUV& p) -> std::optional<SurfaceLocation> {
      for (std::uint32_t e : of_face[f.idx()]) {
        const FaceRect& r = charted.element(e).frame.local;
        const double t = 1e-12 * size;
        if (p.u < r.u0 - t || p.u > r.u1 + t || p.v < r.v0 - t || p.v > r.v1 + t) continue;
        const auto uv = patch_uv(charted.element(e).frame, p);
        return SurfaceLocation(e, std::clamp(uv[0], 0.0, 1.0), std::clamp(uv[1], 0.0, 1.0));
      }
      return std::nullopt;
    };
    int turned = 0;
    double area_free = 0, area_charted = 0;
    for (std::size_t e = 0; e < charted.n_elements(); ++e) {
      const FaceRect& r = charted.element(e).frame.local;
      area_charted += (r.u1 - r.u0) * (r.v1 - r.v0);
      turned += charted.element(e).frame.u_dir != 0;
    }
    for (std::size_t e = 0; e < free.n_elements(); ++e) {
      const ElementFrame& a = free.element(e).frame;
      const FaceRect& r = a.local;
      area_free += (r.u1 - r.u0) * (r.v1 - r.v0);
      EXPECT_EQ(a.u_dir, 0);
      for (const auto& [u, v] : {std::pair{0.0, 0.0}, {0.3, 0.8}, {1.0, 0.45}, {0.6, 1.0}}) {
        const auto lb = charted_at(a.face, face_point(a, u, v));
        ASSERT_TRUE(lb.has_value()) << "element " << e;
        const SurfaceLocation la(static_cast<std::uint32_t>(e), u, v);
        EXPECT_LE(distance(ef.point(la), ec.point(*lb)), 1e-13 * size) << "element " << e;
        EXPECT_LE(norm(ef.point_normal(la).n.as_vec() - ec.point_normal(*lb).n.as_vec()), 1e-10)
            << "element " << e;
      }
    }
    // The elements tile the same faces.
    EXPECT_NEAR(area_free, area_charted, 1e-12 * area_charted);
    EXPECT_GT(turned, 0) << "no face frame was turned against the chart";
    EXPECT_GT(testing::expect_neighbours_mutual_and_meeting(free, size), 2 * free.n_elements());
    // A walk of a few elements' length lands where it does in the charted cache.
    for (std::size_t e = 0; e < free.n_elements(); e += 3) {
      const SurfaceLocation l = free.walk({static_cast<std::uint32_t>(e), 0.5, 0.5}, 1.7, -0.9);
      // The same start and step in the face's frame, in the charted element's patch coordinates.
      const ElementFrame& fa = free.element(e).frame;
      const auto start = charted_at(fa.face, face_point(fa, 0.5, 0.5));
      ASSERT_TRUE(start.has_value());
      const ElementFrame& fb = charted.element(start->element).frame;
      const auto uv = patch_uv(fb, face_point(fa, 0.5, 0.5));
      const auto to = patch_uv(fb, face_point(fa, 0.5 + 1.7, 0.5 - 0.9));
      const SurfaceLocation m = charted.walk(*start, to[0] - uv[0], to[1] - uv[1]);
      EXPECT_LE(distance(ef.point(l), ec.point(m)), 1e-12 * size) << "walk from " << e;
    }
    // Tessellations: watertight (every edge used at most twice, once only on the boundary) with
    // the same triangles' area.
    const TriangleMesh tf = tessellate(free, {.segments_per_span = 3});
    const TriangleMesh tc = tessellate(charted, {.segments_per_span = 3});
    EXPECT_TRUE(tf.params.empty());
    const std::size_t once = testing::expect_watertight(free, tf);
    std::size_t once_charted = 0;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (const auto& t : tc.triangles)
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
    for (const auto& [edge, n] : uses) once_charted += n == 1;
    EXPECT_GT(once, 0u);
    EXPECT_GT(once_charted, 0u);
    auto area = [](const TriangleMesh& t) {
      double a = 0;
      for (const auto& x : t.triangles)
        a += 0.5 * norm(cross(t.positions[x[1]] - t.positions[x[0]],
                              t.positions[x[2]] - t.positions[x[0]]));
      return a;
    };
    EXPECT_NEAR(area(tf), area(tc), 1e-12 * area(tc));
  }
}

// A walk across element sides is a straight line in the chart (knot lengths agree along shared
// sides), and slides along the boundary of a rectangular domain: it ends where the step, clamped
// to the domain, does.
TEST(BezierMesh, WalkIsAStraightLineAcrossElements) {
  std::mt19937 rng(31);
  for (int c = 0; c < 4; ++c) {
    const auto ts = testing::random_tmesh(rng, {.removals = 4 + c, .zero_intervals = c % 2 == 1});
    ASSERT_TRUE(ts.has_value());
    const BezierMesh bm(*ts);
    const ParamBox dom = bm.bounds();
    const double scale = std::max(dom.width(), dom.height());
    std::uniform_real_distribution<double> unit(0, 1), span(-0.4, 0.4);
    int crossed = 0, stopped_count = 0;
    for (std::size_t e = 0; e < bm.n_elements(); ++e) {
      const SurfaceLocation l(static_cast<std::uint32_t>(e), unit(rng), unit(rng));
      const Param p = bm.chart_param(l);
      const double ds = span(rng) * dom.width(), dt = span(rng) * dom.height();
      const BezierElement el = bm.element(e);
      bool stopped = false;
      const SurfaceLocation w = bm.walk(l, ds / el.length_u, dt / el.length_v, &stopped);
      const Param want{std::clamp(p.s + ds, dom.s0, dom.s1), std::clamp(p.t + dt, dom.t0, dom.t1)};
      const Param got = bm.chart_param(w);
      EXPECT_NEAR(got.s, want.s, 1e-12 * scale) << "element " << e;
      EXPECT_NEAR(got.t, want.t, 1e-12 * scale) << "element " << e;
      EXPECT_GE(w.u, 0.0);
      EXPECT_LE(w.u, 1.0);
      EXPECT_GE(w.v, 0.0);
      EXPECT_LE(w.v, 1.0);
      EXPECT_EQ(stopped, want.s != p.s + ds || want.t != p.t + dt) << "element " << e;
      crossed += w.element != l.element;
      stopped_count += stopped;
    }
    EXPECT_GT(crossed, static_cast<int>(bm.n_elements()) / 2);
    EXPECT_GT(stopped_count, 0);
  }
}

}  // namespace
}  // namespace loftsman
