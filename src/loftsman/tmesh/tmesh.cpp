#include "loftsman/tmesh/tmesh.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>

#include "loftsman/core/errors.h"

namespace loftsman {

TMesh TMesh::from_faces(std::size_t n_vertices, std::span<const FaceLoop> faces) {
  TMesh m;
  std::vector<std::string> problems;
  auto fail = [&](const std::string& s) { problems.push_back(s); };

  m.v_halfedge_.assign(n_vertices, HalfedgeId());
  std::map<std::pair<std::uint32_t, std::uint32_t>, EdgeId> edge_of;  // (min, max) -> edge
  auto get_edge = [&](VertexId a, VertexId b) -> HalfedgeId {
    auto key = std::minmax({a.idx(), b.idx()});
    auto it = edge_of.find(key);
    if (it == edge_of.end()) {
      EdgeId e(m.n_edges());
      edge_of.emplace(std::pair(key.first, key.second), e);
      m.he_to_.push_back(b);
      m.he_to_.push_back(a);
      for (int i = 0; i < 2; ++i) {
        m.he_next_.emplace_back();
        m.he_prev_.emplace_back();
        m.he_face_.emplace_back();
        m.he_corner_.push_back(0);
        m.he_side_.push_back(0);
      }
      return halfedge(e, 0);
    }
    HalfedgeId h0 = halfedge(it->second, 0);
    return m.he_to_[h0.idx()] == b ? h0 : opposite(h0);
  };

  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const FaceLoop& fl = faces[fi];
    const std::string where = "face " + std::to_string(fi);
    const std::size_t n = fl.loop.size();
    if (n < 4) {
      fail(where + " has " + std::to_string(n) + " vertices; a T-mesh face needs at least 4");
      continue;
    }
    bool bad = false;
    for (VertexId v : fl.loop)
      if (!v.is_valid() || v.idx() >= n_vertices) {
        fail(where + " uses vertex " + std::to_string(v.idx()) + ", which does not exist (" +
             std::to_string(n_vertices) + " vertices)");
        bad = true;
      }
    std::vector<std::uint32_t> sorted;
    for (VertexId v : fl.loop) sorted.push_back(v.idx());
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      fail(where + " visits a vertex twice");
      bad = true;
    }
    std::vector<int> corners = fl.corners;
    if (corners.empty() && n == 4) corners = {0, 1, 2, 3};
    if (corners.size() != 4) {
      fail(where + " has " + std::to_string(corners.size()) +
           " corners; every T-mesh face has exactly 4 (list them when the loop has T-junctions)");
      bad = true;
    } else {
      for (std::size_t k = 0; k < 4; ++k)
        if (corners[k] < 0 || static_cast<std::size_t>(corners[k]) >= n ||
            (k > 0 && corners[k] <= corners[k - 1])) {
          fail(where + ": corner positions must be increasing indices into its loop");
          bad = true;
          break;
        }
    }
    if (bad) continue;

    FaceId f(m.n_faces());
    std::vector<HalfedgeId> hs(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Rotate the loop so that it starts at corner 0.
      std::size_t a = (corners[0] + i) % n, b = (corners[0] + i + 1) % n;
      hs[i] = get_edge(fl.loop[a], fl.loop[b]);
      if (m.he_face_[hs[i].idx()].is_valid()) {
        const FaceId other = m.he_face_[hs[i].idx()];
        fail(where + " and face " + std::to_string(other.idx()) +
             " both use the edge from vertex " + std::to_string(fl.loop[a].idx()) + " to " +
             std::to_string(fl.loop[b].idx()) +
             " in the same direction: the faces are not consistently oriented, or the edge is "
             "used by more than two faces");
        bad = true;
      }
    }
    if (bad) continue;
    m.f_halfedge_.push_back(hs[0]);
    int side = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t pos = (corners[0] + i) % n;
      const bool is_corner =
          std::find(corners.begin(), corners.end(), static_cast<int>(pos)) != corners.end();
      if (is_corner) ++side;
      const HalfedgeId h = hs[i];
      m.he_face_[h.idx()] = f;
      m.he_corner_[h.idx()] = is_corner ? 1 : 0;
      m.he_side_[h.idx()] = static_cast<unsigned char>(side);
      m.he_next_[h.idx()] = hs[(i + 1) % n];
      m.he_prev_[h.idx()] = hs[(i + n - 1) % n];
    }
  }
  if (!problems.empty()) {
    std::ostringstream os;
    os << "the faces do not form a T-mesh:";
    for (auto& p : problems) os << "\n  - " << p;
    throw TopologyError(os.str());
  }

  // Link boundary halfedges: the boundary halfedge arriving at v continues with the boundary
  // halfedge leaving v. More than one of each at v means v is non-manifold.
  std::vector<HalfedgeId> boundary_out(n_vertices), boundary_in(n_vertices);
  for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
    HalfedgeId h(i);
    if (m.he_face_[i].is_valid()) continue;
    VertexId from = m.from_vertex(h), to = m.to_vertex(h);
    if (boundary_out[from.idx()].is_valid() || boundary_in[to.idx()].is_valid()) {
      VertexId v = boundary_out[from.idx()].is_valid() ? from : to;
      problems.push_back("vertex " + std::to_string(v.idx()) +
                         " is non-manifold: its faces form more than one fan (surfaces touching at "
                         "a point); split it into separate vertices");
      continue;
    }
    boundary_out[from.idx()] = h;
    boundary_in[to.idx()] = h;
  }
  if (!problems.empty()) {
    std::sort(problems.begin(), problems.end());
    problems.erase(std::unique(problems.begin(), problems.end()), problems.end());
    std::ostringstream os;
    os << "the faces do not form a T-mesh:";
    for (auto& p : problems) os << "\n  - " << p;
    throw TopologyError(os.str());
  }
  for (std::size_t v = 0; v < n_vertices; ++v) {
    HalfedgeId in = boundary_in[v], out = boundary_out[v];
    if (in.is_valid()) {
      m.he_next_[in.idx()] = out;
      m.he_prev_[out.idx()] = in;
      m.v_halfedge_[v] = out;
    }
  }
  for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
    HalfedgeId h(i);
    VertexId from = m.from_vertex(h);
    if (!m.v_halfedge_[from.idx()].is_valid()) m.v_halfedge_[from.idx()] = h;
  }

  // A vertex whose faces form several closed fans (or a closed fan plus a boundary fan) is also
  // non-manifold: the rotation from halfedge(v) must reach every outgoing halfedge.
  std::vector<int> out_count(n_vertices, 0);
  for (std::size_t i = 0; i < m.n_halfedges(); ++i) ++out_count[m.from_vertex(HalfedgeId(i)).idx()];
  for (std::size_t v = 0; v < n_vertices; ++v) {
    if (!m.v_halfedge_[v].is_valid()) continue;
    if (static_cast<int>(m.outgoing(VertexId(v)).size()) != out_count[v])
      problems.push_back("vertex " + std::to_string(v) +
                         " is non-manifold: its faces form more than one fan; split it into "
                         "separate vertices");
  }
  if (!problems.empty()) {
    std::ostringstream os;
    os << "the faces do not form a T-mesh:";
    for (auto& p : problems) os << "\n  - " << p;
    throw TopologyError(os.str());
  }
  return m;
}

bool TMesh::is_boundary(VertexId v) const {
  HalfedgeId h = halfedge(v);
  return h.is_valid() && is_boundary(h);
}

std::vector<HalfedgeId> TMesh::outgoing(VertexId v) const {
  std::vector<HalfedgeId> out;
  HalfedgeId start = halfedge(v);
  if (!start.is_valid()) return out;
  HalfedgeId h = start;
  do {
    out.push_back(h);
    if (out.size() > n_halfedges()) break;  // defensive: never loop forever on corrupt data
    h = ccw_rotated(h);
  } while (h != start);
  return out;
}

int TMesh::valence(VertexId v) const {
  int n = 0;
  for_each_outgoing(v, [&](HalfedgeId) { ++n; });
  return n;
}

int TMesh::quarter_turns(VertexId v) const {
  int q = 0;
  for_each_outgoing(v, [&](HalfedgeId h) {
    if (!is_boundary(h)) q += starts_at_corner(h) ? 1 : 2;
  });
  return q;
}

bool TMesh::is_t_junction(VertexId v) const {
  bool t = false;
  for_each_outgoing(v, [&](HalfedgeId h) {
    t = !is_boundary(h) && !starts_at_corner(h);
    return !t;
  });
  return t;
}

bool TMesh::is_star(VertexId v) const {
  if (is_isolated(v)) return false;
  const int q = quarter_turns(v);
  return is_boundary(v) ? q > 3 : q != 4;
}

bool TMesh::has_star_points() const {
  for (std::size_t i = 0; i < n_vertices(); ++i)
    if (is_star(VertexId(i))) return true;
  return false;
}

std::vector<HalfedgeId> TMesh::face_halfedges(FaceId f) const {
  std::vector<HalfedgeId> hs;
  HalfedgeId start = halfedge(f), h = start;
  do {
    hs.push_back(h);
    h = next(h);
  } while (h != start && hs.size() <= n_halfedges());
  return hs;
}

std::array<VertexId, 4> TMesh::corners(FaceId f) const {
  std::array<VertexId, 4> c;
  int k = 0;
  for_each_face_halfedge(f, [&](HalfedgeId h) {
    if (starts_at_corner(h) && k < 4) c[k++] = from_vertex(h);
  });
  return c;
}

std::vector<HalfedgeId> TMesh::side(FaceId f, int k) const {
  std::vector<HalfedgeId> hs;
  for (HalfedgeId h : face_halfedges(f))
    if (side_of(h) == k) hs.push_back(h);
  return hs;
}

int TMesh::n_components() const {
  std::vector<int> comp(n_faces(), -1);
  std::vector<FaceId> stack;
  int n = 0;
  for (std::size_t f0 = 0; f0 < n_faces(); ++f0) {
    if (comp[f0] >= 0) continue;
    stack.assign(1, FaceId(f0));
    comp[f0] = n;
    while (!stack.empty()) {
      FaceId f = stack.back();
      stack.pop_back();
      for_each_face_halfedge(f, [&](HalfedgeId h) {
        FaceId g = face(opposite(h));
        if (g.is_valid() && comp[g.idx()] < 0) {
          comp[g.idx()] = n;
          stack.push_back(g);
        }
      });
    }
    ++n;
  }
  return n;
}

}  // namespace loftsman
