#include "loftsman/knots/builders.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

void check_knots(const std::vector<double>& k, std::size_t n, const char* name) {
  if (k.size() != n)
    throw InvalidInput(std::string(name) + " has " + std::to_string(k.size()) +
                       " knots; a cubic with " + std::to_string(n - 4) + " control points needs " +
                       std::to_string(n));
  for (std::size_t i = 1; i < k.size(); ++i)
    if (!(k[i] >= k[i - 1]))
      throw InvalidInput(std::string(name) + " decreases at position " + std::to_string(i) +
                         "; knots must be nondecreasing");
}

}  // namespace

TSpline tspline_from_tensor_grid(const TensorGrid& g) {
  if (g.nu < 4 || g.nv < 4)
    throw InvalidInput("a cubic NURBS needs at least 4 x 4 control points, got " +
                       std::to_string(g.nu) + " x " + std::to_string(g.nv));
  const std::size_t n = static_cast<std::size_t>(g.nu) * static_cast<std::size_t>(g.nv);
  if (g.points.size() != n)
    throw InvalidInput("the control net has " + std::to_string(g.points.size()) + " points; " +
                       std::to_string(g.nu) + " x " + std::to_string(g.nv) + " needs " +
                       std::to_string(n));
  if (!g.weights.empty() && g.weights.size() != n)
    throw InvalidInput("the control net has " + std::to_string(g.weights.size()) + " weights for " +
                       std::to_string(n) + " points");
  check_knots(g.u_knots, g.nu + 4, "the u knot vector");
  check_knots(g.v_knots, g.nv + 4, "the v knot vector");

  FaceList fl;
  fl.points = g.points;
  fl.weights = g.weights;
  auto id = [&](int i, int j) { return VertexId(static_cast<std::size_t>(i + g.nu * j)); };
  const auto& U = g.u_knots;
  const auto& V = g.v_knots;
  for (int j = 0; j + 1 < g.nv; ++j)
    for (int i = 0; i + 1 < g.nu; ++i)
      fl.faces.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)}, {}});
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i + 1 < g.nu; ++i)
      fl.intervals.push_back({id(i, j), id(i + 1, j), U[i + 3] - U[i + 2]});
  for (int i = 0; i < g.nu; ++i)
    for (int j = 0; j + 1 < g.nv; ++j)
      fl.intervals.push_back({id(i, j), id(i, j + 1), V[j + 3] - V[j + 2]});
  // Phantom intervals carry the end knots beyond the first and last anchors (middle knots).
  const std::array<double, 2> u_lo{U[2] - U[1], U[1] - U[0]};
  const std::array<double, 2> u_hi{U[g.nu + 2] - U[g.nu + 1], U[g.nu + 3] - U[g.nu + 2]};
  const std::array<double, 2> v_lo{V[2] - V[1], V[1] - V[0]};
  const std::array<double, 2> v_hi{V[g.nv + 2] - V[g.nv + 1], V[g.nv + 3] - V[g.nv + 2]};
  for (int j = 0; j + 1 < g.nv; ++j) {
    fl.phantoms.push_back({id(0, j), id(0, j + 1), u_lo});
    fl.phantoms.push_back({id(g.nu - 1, j), id(g.nu - 1, j + 1), u_hi});
  }
  for (int i = 0; i + 1 < g.nu; ++i) {
    fl.phantoms.push_back({id(i, 0), id(i + 1, 0), v_lo});
    fl.phantoms.push_back({id(i, g.nv - 1), id(i + 1, g.nv - 1), v_hi});
  }
  fl.origin = {id(0, 0), {U[2], V[2]}};
  return tspline_from_face_list(fl);
}

TSpline tspline_from_face_list(const FaceList& list) {
  TMesh mesh = TMesh::from_faces(list.points.size(), list.faces);
  std::map<std::pair<std::uint32_t, std::uint32_t>, EdgeId> edge_of;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    auto key = std::minmax({mesh.from_vertex(h).idx(), mesh.to_vertex(h).idx()});
    edge_of[{key.first, key.second}] = EdgeId(e);
  }
  auto find = [&](VertexId a, VertexId b, const char* what, std::size_t i) {
    auto key = std::minmax({a.idx(), b.idx()});
    auto it = edge_of.find({key.first, key.second});
    if (it == edge_of.end())
      throw InvalidInput(std::string(what) + " " + std::to_string(i) + " names vertices " +
                         std::to_string(a.idx()) + " and " + std::to_string(b.idx()) +
                         ", which are not joined by an edge of any face");
    return it->second;
  };
  KnotData knots;
  knots.intervals.assign(mesh.n_edges(), 0.0);
  knots.phantoms.assign(mesh.n_edges(), {0.0, 0.0});
  std::vector<char> has(mesh.n_edges(), 0);
  for (std::size_t i = 0; i < list.intervals.size(); ++i) {
    const auto& iv = list.intervals[i];
    EdgeId e = find(iv.a, iv.b, "knot interval", i);
    if (has[e.idx()])
      throw InvalidInput("the edge between vertices " + std::to_string(iv.a.idx()) + " and " +
                         std::to_string(iv.b.idx()) +
                         " has two knot intervals; give each edge one");
    has[e.idx()] = 1;
    knots.intervals[e.idx()] = iv.value;
  }
  std::vector<std::string> missing;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e)
    if (!has[e]) {
      HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
      missing.push_back(std::to_string(mesh.from_vertex(h).idx()) + "-" +
                        std::to_string(mesh.to_vertex(h).idx()));
    }
  if (!missing.empty()) {
    std::ostringstream os;
    os << missing.size() << " edge(s) have no knot interval: ";
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i) os << (i ? ", " : "") << missing[i];
    if (missing.size() > 10) os << ", ...";
    throw InvalidInput(os.str());
  }
  for (std::size_t i = 0; i < list.phantoms.size(); ++i) {
    const auto& ph = list.phantoms[i];
    EdgeId e = find(ph.a, ph.b, "phantom interval", i);
    if (!mesh.is_boundary(e))
      throw InvalidInput("phantom interval " + std::to_string(i) +
                         " is on the interior edge between vertices " + std::to_string(ph.a.idx()) +
                         " and " + std::to_string(ph.b.idx()) +
                         "; end conditions belong to boundary edges");
    knots.phantoms[e.idx()] = ph.value;
  }
  knots.origin = list.origin;
  return TSpline(std::move(mesh), std::move(knots), list.points, list.weights);
}

IndexLines full_grid_lines(std::vector<double> s_knots, std::vector<double> t_knots) {
  IndexLines l;
  l.s_knots = std::move(s_knots);
  l.t_knots = std::move(t_knots);
  const int ni = static_cast<int>(l.s_knots.size()), nj = static_cast<int>(l.t_knots.size());
  for (int i = 0; i < ni; ++i) l.s_lines.push_back({i, 0, nj - 1});
  for (int j = 0; j < nj; ++j) l.t_lines.push_back({j, 0, ni - 1});
  return l;
}

FaceList face_list_from_index_lines(const IndexLines& lines,
                                    std::vector<std::array<int, 2>>* vertex_ij) {
  const int ni = static_cast<int>(lines.s_knots.size()),
            nj = static_cast<int>(lines.t_knots.size());
  // Merge overlapping segments on each line.
  auto merge = [](const std::vector<IndexLines::Segment>& segs, int n_lines, int n_other,
                  const char* kind) {
    std::map<int, std::vector<std::pair<int, int>>> by_line;
    for (const auto& s : segs) {
      if (s.line < 0 || s.line >= n_lines || s.from < 0 || s.to >= n_other || s.from >= s.to)
        throw InvalidInput(std::string(kind) + " segment on line " + std::to_string(s.line) +
                           " from " + std::to_string(s.from) + " to " + std::to_string(s.to) +
                           " is outside the index grid");
      by_line[s.line].push_back({s.from, s.to});
    }
    for (auto& [line, v] : by_line) {
      std::sort(v.begin(), v.end());
      std::vector<std::pair<int, int>> m;
      for (auto iv : v) {
        if (!m.empty() && iv.first <= m.back().second)
          m.back().second = std::max(m.back().second, iv.second);
        else
          m.push_back(iv);
      }
      v = m;
    }
    return by_line;
  };
  const auto sl = merge(lines.s_lines, ni, nj, "an s-line");
  const auto tl = merge(lines.t_lines, nj, ni, "a t-line");

  std::set<std::pair<int, int>> pts;  // (j, i)
  for (const auto& [i, segs] : sl)
    for (auto [a, b] : segs) {
      pts.insert({a, i});
      pts.insert({b, i});
    }
  for (const auto& [j, segs] : tl)
    for (auto [a, b] : segs) {
      pts.insert({j, a});
      pts.insert({j, b});
    }
  for (const auto& [i, ssegs] : sl)
    for (auto [a, b] : ssegs)
      for (const auto& [j, tsegs] : tl)
        if (a <= j && j <= b)
          for (auto [c, d] : tsegs)
            if (c <= i && i <= d) pts.insert({j, i});

  if (pts.empty()) throw InvalidInput("no segments: the index lines draw no mesh");
  FaceList fl;
  std::map<std::pair<int, int>, int> vid;  // (i, j) -> vertex
  for (auto [j, i] : pts) {
    vid[{i, j}] = static_cast<int>(fl.points.size());
    fl.points.push_back({lines.s_knots[i], lines.t_knots[j], 0.0});
    if (vertex_ij) vertex_ij->push_back({i, j});
  }
  // Neighbours in the four directions (+s, +t, -s, -t).
  std::map<int, std::array<int, 4>> nb;
  for (auto& [ij, v] : vid) nb[v] = {-1, -1, -1, -1};
  auto link = [&](int a, int b, int dir_ab, double interval) {
    nb[a][dir_ab] = b;
    nb[b][(dir_ab + 2) % 4] = a;
    fl.intervals.push_back({VertexId(a), VertexId(b), interval});
  };
  for (const auto& [j, segs] : tl)
    for (auto [a, b] : segs) {
      int prev = -1, prev_i = 0;
      for (int i = a; i <= b; ++i) {
        auto it = vid.find({i, j});
        if (it == vid.end()) continue;
        if (prev >= 0) link(prev, it->second, 0, lines.s_knots[i] - lines.s_knots[prev_i]);
        prev = it->second;
        prev_i = i;
      }
    }
  for (const auto& [i, segs] : sl)
    for (auto [a, b] : segs) {
      int prev = -1, prev_j = 0;
      for (int j = a; j <= b; ++j) {
        auto it = vid.find({i, j});
        if (it == vid.end()) continue;
        if (prev >= 0) link(prev, it->second, 1, lines.t_knots[j] - lines.t_knots[prev_j]);
        prev = it->second;
        prev_j = j;
      }
    }
  std::vector<std::array<int, 2>> ij_of(fl.points.size());
  for (auto& [ij, v] : vid) ij_of[v] = {ij.first, ij.second};

  // Trace faces: leave each halfedge's head by the leftmost turn; keep counter-clockwise loops.
  std::set<std::pair<int, int>> used;  // (from, dir)
  for (auto& [v0, dirs] : nb)
    for (int d0 = 0; d0 < 4; ++d0) {
      if (dirs[d0] < 0 || used.count({v0, d0})) continue;
      std::vector<int> loop, loop_dirs;
      int v = v0, d = d0;
      while (!used.count({v, d})) {
        used.insert({v, d});
        loop.push_back(v);
        loop_dirs.push_back(d);
        const int w = nb[v][d];
        int nd = -1;
        for (int turn : {1, 0, 3, 2})
          if (nb[w][(d + turn) % 4] >= 0) {
            nd = (d + turn) % 4;
            break;
          }
        v = w;
        d = nd;
      }
      long long area2 = 0;
      for (std::size_t k = 0; k < loop.size(); ++k) {
        auto a = ij_of[loop[k]], b = ij_of[loop[(k + 1) % loop.size()]];
        area2 += static_cast<long long>(a[0]) * b[1] - static_cast<long long>(b[0]) * a[1];
      }
      if (area2 <= 0) continue;  // the outer boundary (or a hole), traversed clockwise
      FaceLoop f;
      for (std::size_t k = 0; k < loop.size(); ++k) {
        f.loop.push_back(VertexId(loop[k]));
        if (loop_dirs[k] != loop_dirs[(k + loop.size() - 1) % loop.size()])
          f.corners.push_back(static_cast<int>(k));
      }
      if (f.corners.size() != 4)
        throw InvalidInput(
            "the segments enclose a region with " + std::to_string(f.corners.size()) +
            " corners (at index (" + std::to_string(ij_of[loop[0]][0]) + ", " +
            std::to_string(ij_of[loop[0]][1]) + ")); every face must be a rectangle");
      // Start at the corner whose outgoing side runs in +s, so face sides follow (+s, +t, -s, -t).
      int start = 0;
      for (int c = 0; c < 4; ++c)
        if (loop_dirs[f.corners[c]] == 0) start = c;
      std::rotate(f.corners.begin(), f.corners.begin() + start, f.corners.end());
      const int shift = f.corners[0];
      std::rotate(f.loop.begin(), f.loop.begin() + shift, f.loop.end());
      for (int& c : f.corners)
        c = (c - shift + static_cast<int>(loop.size())) % static_cast<int>(loop.size());
      fl.faces.push_back(std::move(f));
    }
  fl.origin = {VertexId(0u), {fl.points.front().x, fl.points.front().y}};
  return fl;
}

}  // namespace loftsman
