#pragma once
// Index-line meshes shared by several test suites.

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "loftsman/knots/builders.h"

namespace loftsman::testing {

/// An L: the strip t in [0, 1] across s in [0, 3], and the block s in [0, 1] x t in [1, 3]. Every
/// boundary is clamped, the inner ones too: index lines 2 and 3 share the knot 1 in both
/// directions, so the rows along the inner edges are interpolated.
inline IndexLines l_shaped_lines() {
  IndexLines L;
  L.s_knots = {0, 0, 1, 1, 2, 3, 3};
  L.t_knots = {0, 0, 1, 1, 2, 3, 3};
  for (int i : {0, 1, 2, 3}) L.s_lines.push_back({i, 0, 6});
  for (int i : {4, 5, 6}) L.s_lines.push_back({i, 0, 3});
  for (int j : {0, 1, 2, 3}) L.t_lines.push_back({j, 0, 6});
  for (int j : {4, 5, 6}) L.t_lines.push_back({j, 0, 3});
  return L;
}

/// A clamped grid with a partial s-line at s = 2.5 for t in [1, 3]: T-junctions at both ends,
/// whose stems end on full t-lines (on the rays of their neighbours there). Blending functions of
/// the vertices on and next to it carry the knot s = 2.5 beyond the line, over t in [0, 1] and
/// [3, 4]: the T-junctions' face extensions, knot lines not in the T-mesh.
inline IndexLines partial_line_mesh() {
  IndexLines l;
  l.s_knots = {0, 0, 1, 2, 2.5, 3, 4, 4};
  l.t_knots = {0, 0, 1, 2, 3, 4, 4};
  for (int i = 0; i < 8; ++i)
    if (i != 4) l.s_lines.push_back({i, 0, 6});
  l.s_lines.push_back({4, 2, 4});
  for (int j = 0; j < 7; ++j) l.t_lines.push_back({j, 0, 7});
  return l;
}

/// The T-spline an index-line mesh draws, with its points lifted onto a wavy sheet, jittered, and
/// random weights: a rational surface with nothing special about it.
inline TSpline shaped(const IndexLines& lines, unsigned seed) {
  FaceList fl = face_list_from_index_lines(lines);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.2, 0.2), w(0.6, 1.6);
  for (auto& p : fl.points)
    p = {p.x + d(rng), p.y + d(rng), std::sin(p.x) * std::cos(p.y) + d(rng)};
  for (std::size_t i = 0; i < fl.points.size(); ++i) fl.weights.push_back(w(rng));
  return tspline_from_face_list(fl);
}

/// The same surface with each face's corner 0 moved to a random one of its corners: every face's
/// frame turns by a random number of quarter turns (the chart may turn with face 0).
inline TSpline with_turned_frames(const TSpline& ts, unsigned seed) {
  const TMesh& m = ts.mesh();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, 3);
  std::vector<FaceLoop> loops;
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto hs = m.face_halfedges(FaceId(f));
    std::vector<std::size_t> corner_at;
    for (std::size_t i = 0; i < hs.size(); ++i)
      if (m.starts_at_corner(hs[i])) corner_at.push_back(i);
    const std::size_t start = corner_at[static_cast<std::size_t>(pick(rng))];
    FaceLoop loop;
    for (std::size_t i = 0; i < hs.size(); ++i) {
      const HalfedgeId h = hs[(start + i) % hs.size()];
      if (m.starts_at_corner(h)) loop.corners.push_back(static_cast<int>(i));
      loop.loop.push_back(m.from_vertex(h));
    }
    loops.push_back(loop);
  }
  TMesh turned = TMesh::from_faces(m.n_vertices(), loops);
  KnotData kd = ts.knots();
  kd.intervals.assign(turned.n_edges(), 0);
  kd.phantoms.assign(turned.n_edges(), {0, 0});
  for (std::size_t e = 0; e < turned.n_edges(); ++e) {
    const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    const EdgeId old = TMesh::edge(m.find_halfedge(turned.from_vertex(h), turned.to_vertex(h)));
    kd.intervals[e] = ts.knots().interval(old);
    kd.phantoms[e] = ts.knots().phantom(old);
  }
  return TSpline(std::move(turned), std::move(kd), ts.points(), ts.weights());
}

/// A cubic NURBS net of nu x nv points on a wavy sheet, point (i, j) at (x0 + i, j, z(x0 + i, j)):
/// two grids with x0 apart by nu - 1 share the seam column.
inline TensorGrid wavy_grid(int nu, int nv, std::vector<double> u_knots,
                            std::vector<double> v_knots, double x0 = 0) {
  TensorGrid g;
  g.nu = nu;
  g.nv = nv;
  g.u_knots = std::move(u_knots);
  g.v_knots = std::move(v_knots);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      g.points.push_back({x0 + i, 1.0 * j, 0.3 * std::sin(x0 + i + 2.0 * j)});
  return g;
}

/// The scale that absolute test tolerances are relative to: the largest control-point coordinate,
/// at least 1.
inline double max_coordinate(const TSpline& ts) {
  double m = 1.0;
  for (const Point3& p : ts.points())
    m = std::max({m, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return m;
}

/// A T-mesh with zero intervals (t = 2 twice), partial rows and partial columns:
/// s = {0, 0.5, 1, 2, 3.5, 4, 5.5, 7}, t = {0, 1, 2, 2, 3, 4.5}. The row at t-index 3 is partial
/// (s-index 3 to 6), columns 1 and 4 stop at t-index 2, column 5 starts at t-index 3.
inline IndexLines zero_interval_rows() {
  IndexLines l;
  l.s_knots = {0, 0.5, 1, 2, 3.5, 4, 5.5, 7};
  l.t_knots = {0, 1, 2, 2, 3, 4.5};
  l.s_lines = {{0, 0, 5}, {1, 0, 2}, {2, 0, 5}, {3, 0, 5},
               {4, 0, 2}, {5, 3, 5}, {6, 0, 5}, {7, 0, 5}};
  l.t_lines = {{0, 0, 7}, {1, 0, 7}, {2, 0, 7}, {3, 3, 6}, {4, 0, 7}, {5, 0, 7}};
  return l;
}

/// A non-analysis-suitable T-mesh whose blending functions are linearly dependent. Three index
/// lines share the knot 3 in each direction (s- and t-index 4, 5, 6); they exist only inside the
/// block between the full lines 3 and 7, where they form a staircase: s-line 4 runs from t-index
/// 5 up, s-line 5 across, s-line 6 up to t-index 4; t-line 4 from s-index 5 on, t-line 5 up to
/// s-index 5, t-line 6 up to s-index 4. The rays from (5, 4) skip s-line 4 and t-line 6, those
/// from (4, 5) skip s-line 6 and t-line 4, so both get s- and t-knots {1, 2, 3, 3, 4}: one
/// blending function at two control points. The extensions of the T-junctions (5, 4) and (4, 5)
/// cross; with the three lines at distinct values the same index mesh is independent. `knot3`
/// gives the values of index lines 4, 5, 6 (equal by default).
inline IndexLines coincident_anchor_lines(std::array<double, 3> knot3 = {3, 3, 3}) {
  IndexLines l;
  l.s_knots = {0, 0, 1, 2, knot3[0], knot3[1], knot3[2], 4, 5, 6, 6};
  l.t_knots = l.s_knots;
  for (int i : {0, 1, 2, 3, 7, 8, 9, 10}) {
    l.s_lines.push_back({i, 0, 10});
    l.t_lines.push_back({i, 0, 10});
  }
  l.s_lines.insert(l.s_lines.end(), {{4, 5, 7}, {5, 3, 7}, {6, 3, 4}});
  l.t_lines.insert(l.t_lines.end(), {{4, 5, 7}, {5, 3, 5}, {6, 3, 4}});
  return l;
}

}  // namespace loftsman::testing
