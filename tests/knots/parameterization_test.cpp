// Global knot coordinates (knots/parameterization.h): parameter directions of halfedges from the
// face corners, (s, t) of vertices from the knot intervals and the knot origin, path
// independence, snapping, and the meshes that have no global parameterization.

#include "loftsman/knots/parameterization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/tspline.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"
#include "support/validation.h"

namespace loftsman {
namespace {

struct Drawn {
  IndexLines lines;
  FaceList list;
  std::vector<std::array<int, 2>> ij;  // per vertex
  TSpline ts;
};

Drawn draw(const IndexLines& l) {
  Drawn d;
  d.lines = l;
  d.list = face_list_from_index_lines(l, &d.ij);
  d.list.origin = {VertexId(0u), {l.s_knots[d.ij[0][0]], l.t_knots[d.ij[0][1]]}};
  d.ts = tspline_from_face_list(d.list);
  return d;
}

// An L-shaped domain with negative knot values: s = {-2, -1, 0.5, 2}, t = {-3, -1, 0, 4}.
IndexLines l_shape() {
  IndexLines l;
  l.s_knots = {-2, -1, 0.5, 2};
  l.t_knots = {-3, -1, 0, 4};
  l.s_lines = {{0, 0, 3}, {1, 0, 3}, {2, 0, 2}, {3, 0, 2}};
  l.t_lines = {{0, 0, 3}, {1, 0, 3}, {2, 0, 3}, {3, 0, 1}};
  return l;
}

using testing::expect_only_open_boundary;

FaceList grid_list(const std::vector<double>& xs, const std::vector<double>& ys,
                   std::vector<int> skip = {}) {
  FaceList fl;
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size());
  auto id = [&](int i, int j) { return VertexId(i + nx * j); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) fl.points.push_back({xs[i], ys[j], 0});
  std::map<std::pair<int, int>, bool> used;  // edges of kept faces
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      if (std::count(skip.begin(), skip.end(), i + (nx - 1) * j)) continue;
      fl.faces.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)}, {}});
      for (auto [a, b] :
           {std::pair{id(i, j), id(i + 1, j)}, std::pair{id(i, j + 1), id(i + 1, j + 1)},
            std::pair{id(i, j), id(i, j + 1)}, std::pair{id(i + 1, j), id(i + 1, j + 1)}}) {
        if (used[{static_cast<int>(a.idx()), static_cast<int>(b.idx())}]) continue;
        used[{static_cast<int>(a.idx()), static_cast<int>(b.idx())}] = true;
        const Point3 pa = fl.points[a.idx()], pb = fl.points[b.idx()];
        fl.intervals.push_back({a, b, (pb.x - pa.x) + (pb.y - pa.y)});
      }
    }
  fl.origin = {id(0, 0), {xs[0], ys[0]}};
  return fl;
}

double& interval_of(FaceList& fl, int a, int b) {
  for (auto& iv : fl.intervals)
    if ((iv.a == VertexId(a) && iv.b == VertexId(b)) ||
        (iv.a == VertexId(b) && iv.b == VertexId(a)))
      return iv.value;
  throw std::logic_error("no interval between the test vertices");
}

// ---------------------------------------------------------------------------------------------

TEST(ParamCoordinates, VerticesSitOnTheirIndexLines) {
  for (const IndexLines& l : {testing::zero_interval_rows(), l_shape()}) {
    const Drawn d = draw(l);
    const ParameterizationResult& r = d.ts.parameterization_result();
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.problems.empty());
    const Parameterization& p = r.param;
    ASSERT_EQ(p.vertex_param.size(), d.ij.size());
    for (std::size_t v = 0; v < d.ij.size(); ++v) {
      EXPECT_EQ(p.param(VertexId(v)).s, l.s_knots[d.ij[v][0]]) << "vertex " << v;
      EXPECT_EQ(p.param(VertexId(v)).t, l.t_knots[d.ij[v][1]]) << "vertex " << v;
      EXPECT_EQ(p.along(VertexId(v), Dir::kPlusS), p.param(VertexId(v)).s);
      EXPECT_EQ(p.along(VertexId(v), Dir::kMinusT), p.param(VertexId(v)).t);
      EXPECT_EQ(p.across(VertexId(v), Dir::kMinusS), p.param(VertexId(v)).t);
      EXPECT_EQ(p.across(VertexId(v), Dir::kPlusT), p.param(VertexId(v)).s);
    }
    EXPECT_EQ(p.bounds.s0, l.s_knots.front());
    EXPECT_EQ(p.bounds.s1, l.s_knots.back());
    EXPECT_EQ(p.bounds.t0, l.t_knots.front());
    EXPECT_EQ(p.bounds.t1, l.t_knots.back());
  }
}

TEST(ParamCoordinates, ALargeMeshGetsOneValuePerIndexLine) {
  // Big enough for the parallel paths (the chart beside the frames, the two axes snapped at
  // once): 130 x 130 lines, every fourth s-line stopping at mid-height (T-junctions), with every
  // third interval off by a few units in the last place, as intervals read from a file are, so
  // that the sums reaching one line along different paths differ.
  const int n = 130;
  IndexLines l;
  for (int i = 0; i < n; ++i) {
    l.s_knots.push_back(0.1 * i);
    l.t_knots.push_back(0.3 * i / 7 + 7);
  }
  for (int i = 0; i < n; ++i) {
    const bool stop = i > 2 && i < n - 3 && i % 4 == 0;
    l.s_lines.push_back({i, 0, stop ? n / 2 : n - 1});
    l.t_lines.push_back({i, 0, n - 1});
  }
  Drawn d;
  d.lines = l;
  d.list = face_list_from_index_lines(l, &d.ij);
  for (std::size_t k = 0; k < d.list.intervals.size(); k += 3)
    d.list.intervals[k].value *= 1 + 4e-16 * static_cast<double>(k % 5);
  d.list.origin = {VertexId(0u), {l.s_knots[d.ij[0][0]], l.t_knots[d.ij[0][1]]}};
  d.ts = tspline_from_face_list(d.list);
  ASSERT_GT(d.ij.size(), std::size_t{8192});
  const Parameterization& p = d.ts.parameterization();
  ASSERT_EQ(p.s_lines.size(), std::size_t{n});
  ASSERT_EQ(p.t_lines.size(), std::size_t{n});
  for (std::size_t v = 0; v < d.ij.size(); ++v) {
    const auto [i, j] = d.ij[v];
    EXPECT_EQ(p.param(VertexId(v)).s, p.s_lines[i]) << "vertex " << v;
    EXPECT_EQ(p.param(VertexId(v)).t, p.t_lines[j]) << "vertex " << v;
    EXPECT_NEAR(p.param(VertexId(v)).s, l.s_knots[i], 1e-12);
    EXPECT_NEAR(p.param(VertexId(v)).t, l.t_knots[j], 1e-12);
  }
  const TMesh& m = d.ts.mesh();
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto c = m.corners(FaceId(f));
    EXPECT_EQ(p.face_box[f],
              (ParamBox{p.param(c[0]).s, p.param(c[1]).s, p.param(c[0]).t, p.param(c[3]).t}))
        << "face " << f;
  }
  EXPECT_EQ(d.ts.local_knots().size(), d.ij.size());
}
TEST(ParamCoordinates, FaceBoxesAreTheRectanglesOfTheirCorners) {
  const Drawn d = draw(testing::zero_interval_rows());
  const TMesh& m = d.ts.mesh();
  const Parameterization& p = d.ts.parameterization();
  ASSERT_EQ(p.face_box.size(), m.n_faces());
  int zero_height = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto c = m.corners(FaceId(f));
    // corner 0 is the lower left one and the corners turn counter-clockwise
    const ParamBox b = p.face_box[f];
    EXPECT_EQ(p.param(c[0]), (Param{b.s0, b.t0})) << "face " << f;
    EXPECT_EQ(p.param(c[1]), (Param{b.s1, b.t0})) << "face " << f;
    EXPECT_EQ(p.param(c[2]), (Param{b.s1, b.t1})) << "face " << f;
    EXPECT_EQ(p.param(c[3]), (Param{b.s0, b.t1})) << "face " << f;
    EXPECT_GT(b.width(), 0);
    zero_height += b.height() == 0;
    // every vertex of the face lies on the box's boundary
    for (HalfedgeId h : m.face_halfedges(FaceId(f))) {
      const Param q = p.param(m.from_vertex(h));
      EXPECT_TRUE(b.contains(q));
      EXPECT_TRUE(q.s == b.s0 || q.s == b.s1 || q.t == b.t0 || q.t == b.t1);
    }
  }
  EXPECT_EQ(zero_height, 1);  // [3,6] x [r2, r3]
}

TEST(ParamDirections, SidesTurnCounterClockwiseFromFaceZero) {
  for (const IndexLines& l : {testing::zero_interval_rows(), l_shape()}) {
    const Drawn d = draw(l);
    const TMesh& m = d.ts.mesh();
    const Parameterization& p = d.ts.parameterization();
    ASSERT_EQ(p.halfedge_dir.size(), m.n_halfedges());
    EXPECT_EQ(p.dir(m.halfedge(FaceId(0u))), Dir::kPlusS);  // face 0's side 0 is +s
    for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
      const HalfedgeId h(i);
      EXPECT_EQ(p.dir(TMesh::opposite(h)), rotate(p.dir(h), 2)) << "halfedge " << i;
      if (m.is_boundary(h)) continue;
      EXPECT_EQ(p.dir(h), rotate(p.dir(m.halfedge(m.face(h))), m.side_of(h))) << "halfedge " << i;
      // and it is the direction the edge runs in the drawing (points are (s, t, 0)); zero-length
      // edges are checked by the rule above only
      const Point3 a = d.ts.point(m.from_vertex(h)), b = d.ts.point(m.to_vertex(h));
      const double ds = b.x - a.x, dt = b.y - a.y;
      if (ds == 0 && dt == 0) continue;
      switch (p.dir(h)) {
        case Dir::kPlusS:
          EXPECT_TRUE(ds > 0 && dt == 0);
          break;
        case Dir::kMinusS:
          EXPECT_TRUE(ds < 0 && dt == 0);
          break;
        case Dir::kPlusT:
          EXPECT_TRUE(dt > 0 && ds == 0);
          break;
        case Dir::kMinusT:
          EXPECT_TRUE(dt < 0 && ds == 0);
          break;
      }
    }
  }
}

TEST(ParamDirections, RotateAndHelpers) {
  EXPECT_EQ(rotate(Dir::kPlusS, 1), Dir::kPlusT);
  EXPECT_EQ(rotate(Dir::kPlusS, 3), Dir::kMinusT);
  EXPECT_EQ(rotate(Dir::kMinusT, 1), Dir::kPlusS);
  EXPECT_EQ(rotate(Dir::kPlusT, -1), Dir::kPlusS);
  EXPECT_EQ(rotate(Dir::kPlusT, -6), Dir::kMinusT);
  EXPECT_EQ(rotate(Dir::kMinusS, 4), Dir::kMinusS);
  EXPECT_TRUE(is_s_dir(Dir::kMinusS));
  EXPECT_FALSE(is_s_dir(Dir::kPlusT));
  EXPECT_EQ(sign_of(Dir::kMinusT), -1);
  EXPECT_EQ(sign_of(Dir::kPlusT), 1);
  EXPECT_STREQ(to_string(Dir::kMinusS), "-s");
}

TEST(ParamDirections, ComeFromTheCornersNotFromTheDrawing) {
  // Two faces side by side in the drawing; face 0 is listed from its top-left corner, so its
  // side 0 runs down the drawing and that is +s. The parameter plane is then the drawing turned
  // a quarter clockwise: (s, t) = (2 - y, x) with the origin at vertex 3 = (0, 2).
  //  3---4------5
  //  |   |      |      widths 1 and 1.5, height 2
  //  0---1------2
  FaceList fl;
  fl.points = {{0, 0, 0}, {1, 0, 0}, {2.5, 0, 0}, {0, 2, 0}, {1, 2, 0}, {2.5, 2, 0}};
  fl.faces = {{{VertexId(3), VertexId(0), VertexId(1), VertexId(4)}, {}},
              {{VertexId(1), VertexId(2), VertexId(5), VertexId(4)}, {}}};
  fl.intervals = {{VertexId(0), VertexId(1), 1}, {VertexId(1), VertexId(2), 1.5},
                  {VertexId(3), VertexId(4), 1}, {VertexId(4), VertexId(5), 1.5},
                  {VertexId(0), VertexId(3), 2}, {VertexId(1), VertexId(4), 2},
                  {VertexId(2), VertexId(5), 2}};
  fl.origin = {VertexId(3), {0, 0}};
  const TSpline ts = tspline_from_face_list(fl);
  const Parameterization& p = ts.parameterization();
  const std::vector<Param> expected = {{2, 0}, {2, 1}, {2, 2.5}, {0, 0}, {0, 1}, {0, 2.5}};
  for (std::size_t v = 0; v < expected.size(); ++v)
    EXPECT_EQ(p.param(VertexId(v)), expected[v]) << "vertex " << v;
  EXPECT_EQ(p.dir(ts.mesh().halfedge(FaceId(0u))), Dir::kPlusS);  // 3 -> 0, down the drawing
  EXPECT_EQ(p.dir(ts.mesh().halfedge(FaceId(1u))), Dir::kPlusT);  // 1 -> 2, right in the drawing
}

TEST(ParamPathIndependence, EveryEdgeAgreesWithItsEndpoints) {
  // Walking any edge changes the coordinate along its direction by its interval and leaves the
  // other one unchanged, so every path between two vertices sums to the same coordinates.
  for (const IndexLines& l : {testing::zero_interval_rows(), l_shape()}) {
    const Drawn d = draw(l);
    const TMesh& m = d.ts.mesh();
    const Parameterization& p = d.ts.parameterization();
    for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
      const HalfedgeId h(i);
      const Dir dir = p.dir(h);
      const VertexId a = m.from_vertex(h), b = m.to_vertex(h);
      const double d_knot = d.ts.knots().interval(TMesh::edge(h));
      EXPECT_NEAR(p.along(b, dir) - p.along(a, dir), sign_of(dir) * d_knot, 1e-12)
          << "halfedge " << i;
      EXPECT_EQ(p.across(b, dir), p.across(a, dir)) << "halfedge " << i;
    }
  }
}

TEST(ParamPathIndependence, SameCoordinatesFromEveryOrigin) {
  // Put the origin at each vertex in turn, with the coordinates the first run gave it: the
  // breadth-first walk then starts elsewhere and takes other paths, and must land on the same
  // values everywhere.
  const Drawn d = draw(testing::zero_interval_rows());
  const Parameterization& ref = d.ts.parameterization();
  for (std::size_t v = 0; v < d.ij.size(); ++v) {
    KnotData kd = d.ts.knots();
    kd.origin = {VertexId(v), ref.param(VertexId(v))};
    const ParameterizationResult r = compute_parameterization(d.ts.mesh(), kd);
    ASSERT_TRUE(r.ok) << "origin " << v;
    for (std::size_t w = 0; w < d.ij.size(); ++w)
      EXPECT_EQ(r.param.param(VertexId(w)), ref.param(VertexId(w)))
          << "origin " << v << ", vertex " << w;
  }
}

TEST(ParamOrigin, OriginFixesTheCoordinates) {
  const Drawn d = draw(l_shape());
  const Parameterization& ref = d.ts.parameterization();
  // The origin vertex gets exactly the origin value, everything else moves with it.
  const VertexId o(5);
  const Param at{10.25, -7.5};
  KnotData kd = d.ts.knots();
  kd.origin = {o, at};
  const ParameterizationResult r = compute_parameterization(d.ts.mesh(), kd);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.param.param(o), at);
  const double ds = at.s - ref.param(o).s, dt = at.t - ref.param(o).t;
  for (std::size_t w = 0; w < d.ij.size(); ++w) {
    EXPECT_NEAR(r.param.param(VertexId(w)).s, ref.param(VertexId(w)).s + ds, 1e-12);
    EXPECT_NEAR(r.param.param(VertexId(w)).t, ref.param(VertexId(w)).t + dt, 1e-12);
  }
  EXPECT_NEAR(r.param.bounds.s0, ref.bounds.s0 + ds, 1e-12);
  EXPECT_NEAR(r.param.bounds.t1, ref.bounds.t1 + dt, 1e-12);
  // An origin that is not a vertex of any face cannot fix anything.
  kd.origin = {VertexId(999u), at};
  const ParameterizationResult bad = compute_parameterization(d.ts.mesh(), kd);
  EXPECT_FALSE(bad.ok);
  ASSERT_FALSE(bad.problems.empty());
  EXPECT_NE(bad.problems[0].message.find("999"), std::string::npos) << bad.problems[0].message;
}

TEST(ParamSnapping, KnotValuesAlongDifferentPathsCompareEqual) {
  // Bottom row: two faces of widths 0.1 and 0.2; top row: one face of width 0.3 with a
  // T-junction at s = 0.1 on its bottom. 0.1 + 0.2 != 0.3 in binary (by 5.6e-17), but the right
  // column must be one knot line: its vertices get identical s.
  //  5-----------6
  //  |           |
  //  2---3-------4
  //  |   |       |
  //  0---1-------7
  FaceList fl;
  fl.points = {{0, 0, 0},   {0.1, 0, 0}, {0, 1, 0},   {0.1, 1, 0},
               {0.3, 1, 0}, {0, 2, 0},   {0.3, 2, 0}, {0.3, 0, 0}};
  fl.faces = {{{VertexId(0), VertexId(1), VertexId(3), VertexId(2)}, {}},
              {{VertexId(1), VertexId(7), VertexId(4), VertexId(3)}, {}},
              {{VertexId(2), VertexId(3), VertexId(4), VertexId(6), VertexId(5)}, {0, 2, 3, 4}}};
  auto iv = [](int a, int b, double v) { return FaceList::Interval{VertexId(a), VertexId(b), v}; };
  fl.intervals = {iv(0, 1, 0.1), iv(1, 7, 0.2), iv(2, 3, 0.1), iv(3, 4, 0.2), iv(5, 6, 0.3),
                  iv(0, 2, 1),   iv(1, 3, 1),   iv(7, 4, 1),   iv(2, 5, 1),   iv(4, 6, 1)};
  ASSERT_NE(0.1 + 0.2, 0.3);
  // From vertex 0 the walk reaches 7 and 4 by 0.1 + 0.2 and 6 by 0.3; from vertex 5 the other
  // way round. Either way the right column must come out as one knot line.
  for (int origin : {0, 5}) {
    fl.origin = {VertexId(origin), {fl.points[origin].x, fl.points[origin].y}};
    const TSpline ts = tspline_from_face_list(fl);
    const Parameterization& p = ts.parameterization();
    EXPECT_EQ(p.param(VertexId(6)).s, p.param(VertexId(4)).s) << "origin " << origin;
    EXPECT_EQ(p.param(VertexId(6)).s, p.param(VertexId(7)).s) << "origin " << origin;
    EXPECT_NEAR(p.param(VertexId(6)).s, 0.3, 1e-15);
    EXPECT_EQ(p.param(VertexId(1)).s, p.param(VertexId(3)).s);
    EXPECT_EQ(p.bounds.s1, p.param(VertexId(6)).s);
    expect_only_open_boundary(ts);  // zero phantoms but 0.1, 1 in from the sides
    // Rule 1 sees one line: (0.3, 2)'s -t ray meets 1 and 0, (0.3, 0)'s -s ray meets 0.1.
    const auto& lk = ts.local_knots();
    EXPECT_EQ(lk[6].t[0], 0.0);
    EXPECT_EQ(lk[6].t[1], 1.0);
    EXPECT_EQ(lk[7].s[1], p.param(VertexId(1)).s);
    EXPECT_EQ(lk[2].s[4], p.param(VertexId(4)).s);  // (0, 1) +s: 3 at 0.1, then 4
  }
}

TEST(ParamDomain, ZeroAreaFacesAreNotInTheDomain) {
  // Clamped ends (zero end intervals, zero phantoms) and one zero-height row of faces inside.
  const Drawn d = draw(testing::zero_interval_rows());
  const Parameterization& p = d.ts.parameterization();
  ASSERT_EQ(p.face_in_domain.size(), d.ts.mesh().n_faces());
  for (std::size_t f = 0; f < p.face_box.size(); ++f)
    EXPECT_EQ(p.face_in_domain[f] != 0, p.face_box[f].width() > 0 && p.face_box[f].height() > 0)
        << "face " << f;
}

TEST(ParamDomain, FloatingBoundaryFacesAreOutsideTheNurbsDomain) {
  // An unclamped cubic NURBS is defined on [u3, u_nu] x [v3, v_nv]; its T-spline's faces along the
  // floating boundary (phantoms != 0) lie outside that and are not in the domain.
  TensorGrid g;
  g.nu = 5;
  g.nv = 4;
  g.u_knots = {-2.5, -1, 0, 1, 2.5, 4, 4.75, 6, 8};  // domain [1, 4]
  g.v_knots = {-1, -0.25, 0, 2, 3, 3.5, 5, 5.125};   // domain [2, 3]
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) g.points.push_back({double(i), double(j), 0});
  const TSpline ts = tspline_from_tensor_grid(g);
  const Parameterization& p = ts.parameterization();
  int inside = 0;
  for (std::size_t f = 0; f < p.face_box.size(); ++f) {
    const ParamBox b = p.face_box[f];
    const bool in_nurbs_domain = b.s0 >= 1 && b.s1 <= 4 && b.t0 >= 2 && b.t1 <= 3;
    EXPECT_EQ(p.face_in_domain[f] != 0, in_nurbs_domain) << "face " << f;
    inside += in_nurbs_domain;
  }
  EXPECT_EQ(inside, 2);  // [1, 2.5] and [2.5, 4] in s, [2, 3] in t
}

// ---------------------------------------------------------------------------------------------
// No global parameterization.

TEST(ParamFailures, StarPointsHaveNone) {
  for (int n : {3, 5}) {
    FaceList fl;
    fl.points.push_back({0, 0, 0});
    for (int k = 0; k < 2 * n; ++k)
      fl.points.push_back({std::cos(k * 3.14159 / n), std::sin(k * 3.14159 / n), 0});
    for (int k = 0; k < n; ++k) {
      const int a = 1 + 2 * k, b = 2 + 2 * k, c = 1 + (2 * k + 2) % (2 * n);
      fl.faces.push_back({{VertexId(0), VertexId(a), VertexId(b), VertexId(c)}, {}});
      for (auto [x, y] : {std::pair{0, a}, std::pair{a, b}, std::pair{b, c}})
        fl.intervals.push_back({VertexId(x), VertexId(y), 1});
    }
    const TSpline ts = tspline_from_face_list(fl);
    const ParameterizationResult r = compute_parameterization(ts.mesh(), ts.knots());
    EXPECT_FALSE(r.ok) << "valence " << n;
    ASSERT_FALSE(r.problems.empty());
    EXPECT_EQ(r.problems[0].kind, ViolationKind::kParameterization);
    EXPECT_NE(r.problems[0].message.find("star"), std::string::npos) << r.problems[0].message;
  }
}

TEST(ParamFailures, DisconnectedPiecesHaveNone) {
  FaceList fl = grid_list({0, 1}, {0, 1});
  const FaceList other = grid_list({5, 6}, {0, 2});
  for (const Point3& q : other.points) fl.points.push_back(q);
  for (FaceLoop f : other.faces) {
    for (VertexId& v : f.loop) v = VertexId(v.idx() + 4);
    fl.faces.push_back(f);
  }
  for (FaceList::Interval iv : other.intervals)
    fl.intervals.push_back({VertexId(iv.a.idx() + 4), VertexId(iv.b.idx() + 4), iv.value});
  const TSpline ts = tspline_from_face_list(fl);
  const ParameterizationResult r = compute_parameterization(ts.mesh(), ts.knots());
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, ViolationKind::kDisconnected);
}

TEST(ParamFailures, HoleWhoseSidesDisagree) {
  // A 3 x 3 grid without its middle face. Every face satisfies Rule 1, but the hole's top side
  // (width 1.5, like the whole middle column above it) and bottom side (width 1) differ, so
  // going round the hole the s-coordinates do not close.
  FaceList fl = grid_list({0, 1, 2, 3}, {0, 1, 2, 3}, {4});
  interval_of(fl, 9, 10) = 1.5;   // hole's top side
  interval_of(fl, 13, 14) = 1.5;  // top boundary above it
  const TSpline ts = tspline_from_face_list(fl);
  const ParameterizationResult r = compute_parameterization(ts.mesh(), ts.knots());
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.problems[0].kind, ViolationKind::kParameterization);
  EXPECT_FALSE(r.problems[0].vertices.empty());
  // and validate says so, without blaming any face
  const auto violations = validate(ts);
  EXPECT_FALSE(is_valid(violations));
  for (const Violation& x : violations) EXPECT_NE(x.kind, ViolationKind::kFaceSum) << x.message;
  EXPECT_TRUE(std::any_of(violations.begin(), violations.end(), [](const Violation& x) {
    return x.kind == ViolationKind::kParameterization;
  }));
}

TEST(ParamFailures, HoleMessageNamesTheVerticesItLists) {
  // The problem lists the two ends of the edge where the walk found the contradiction; a designer
  // needs both (or the edge) in the sentence to find the loop that does not close.
  FaceList fl = grid_list({0, 1, 2, 3}, {0, 1, 2, 3}, {4});
  interval_of(fl, 9, 10) = 1.5;
  interval_of(fl, 13, 14) = 1.5;
  const TSpline ts = tspline_from_face_list(fl);
  const ParameterizationResult r = compute_parameterization(ts.mesh(), ts.knots());
  ASSERT_FALSE(r.problems.empty());
  ASSERT_FALSE(r.problems[0].vertices.empty());
  for (VertexId v : r.problems[0].vertices)
    EXPECT_NE(r.problems[0].message.find("vertex " + std::to_string(v.idx())), std::string::npos)
        << "vertex " << v << " is listed but not named in: " << r.problems[0].message;
}

TEST(ParamFailures, HoleWhoseSidesAgreeIsFine) {
  const FaceList fl = grid_list({0, 1, 2.5, 3}, {0, 2, 3, 4}, {4});
  const TSpline ts = tspline_from_face_list(fl);
  const ParameterizationResult& r = ts.parameterization_result();
  ASSERT_TRUE(r.ok);
  for (std::size_t v = 0; v < fl.points.size(); ++v)
    EXPECT_EQ(r.param.param(VertexId(v)), (Param{fl.points[v].x, fl.points[v].y}))
        << "vertex " << v;
  // Only the outer boundary is open: the hole's sides are reached by the functions around it,
  // whose knot vectors straddle them.
  expect_only_open_boundary(ts);
}

}  // namespace
}  // namespace loftsman
