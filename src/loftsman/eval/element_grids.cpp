#include "loftsman/eval/element_grids.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;
constexpr double kSameNode = 1e-10;  // positions along a side closer than this are one node

std::uint32_t slot(std::uint32_t e, int corner) {
  return 4 * e + static_cast<std::uint32_t>(corner);
}

}  // namespace

std::array<double, 2> polygon_lengths(const BezierPatch& q) {
  std::array<double, 2> ext{0, 0};
  for (std::size_t a = 0; a < 4; ++a) {
    double lu = 0, lv = 0;
    for (std::size_t b = 0; b < 3; ++b) {
      lu += distance(q[b + 4 * a].project(), q[b + 1 + 4 * a].project());
      lv += distance(q[a + 4 * b].project(), q[a + 4 * b + 4].project());
    }
    ext[0] = std::max(ext[0], lu);
    ext[1] = std::max(ext[1], lv);
  }
  return ext;
}

double model_size(const BezierMesh& mesh) {
  Point3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t e = 0; e < mesh.n_elements(); ++e)
    for (const HPoint& h : mesh.element(e).patch) {
      const Point3 p = h.project();
      for (std::size_t k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
  return std::max(distance(lo, hi), std::numeric_limits<double>::min());
}

ElementGrids::ElementGrids(const BezierMesh& mesh, std::vector<int> ku, std::vector<int> kv,
                           std::span<const std::uint32_t> used)
    : mesh_(mesh), ku_(std::move(ku)), kv_(std::move(kv)) {
  const std::size_t ne = mesh.n_elements();
  if (ku_.size() != ne || kv_.size() != ne)
    throw InvalidInput("ElementGrids: one cell count per element is needed");
  if (ne > kNone / 4) throw InvalidInput("ElementGrids: too many elements");
  sides_of_.assign(ne, -1);
  dense_ = used.size() * 8 >= ne;
  if (dense_) {
    parent_dense_.resize(4 * ne);
    for (std::size_t i = 0; i < parent_dense_.size(); ++i)
      parent_dense_[i] = static_cast<std::uint32_t>(i);
    corner_dense_.assign(4 * ne, -1);
  }
  for (std::uint32_t e : used) join_corners(e);
}

ElementGrids::Sides& ElementGrids::sides(std::uint32_t e) {
  int& i = sides_of_[e];
  if (i < 0) {
    i = static_cast<int>(sides_.size());
    Sides& sd = sides_.emplace_back();
    for (int k = 0; k < 4; ++k) {
      sd.pieces[static_cast<std::size_t>(k)] = mesh_.neighbours(e, k);
      sd.piece_range[static_cast<std::size_t>(k)].assign(
          sd.pieces[static_cast<std::size_t>(k)].size(), {-1, 0});
    }
  }
  return sides_[static_cast<std::size_t>(i)];
}

// -- corners --------------------------------------------------------------------------------------

std::uint32_t ElementGrids::find(std::uint32_t s) {
  if (dense_) {
    std::uint32_t r = s;
    while (parent_dense_[r] != r) r = parent_dense_[r];
    while (parent_dense_[s] != r) s = std::exchange(parent_dense_[s], r);
    return r;
  }
  auto it = parent_sparse_.find(s);
  if (it == parent_sparse_.end() || it->second == s) return s;
  const std::uint32_t r = find(it->second);
  parent_sparse_[s] = r;
  return r;
}

void ElementGrids::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (dense_)
    parent_dense_[std::max(a, b)] = std::min(a, b);
  else
    parent_sparse_[std::max(a, b)] = std::min(a, b);
}

// The corner slots at the two ends of piece n of side k of e: e's own corner where the piece
// reaches the end of e's side, the neighbour's where it reaches the end of the neighbour's side;
// kNone for neither (not possible for sides of rectangles).
std::array<std::uint32_t, 2> ElementGrids::end_slots(std::uint32_t e, int k, const SideNeighbour& n,
                                                     bool theirs) const {
  std::array<std::uint32_t, 2> s{kNone, kNone};
  if (!theirs) {
    if (n.from == 0) s[0] = slot(e, k);
    if (n.to == 1) s[1] = slot(e, (k + 1) % 4);
  } else {
    if (n.their_from == 1) s[0] = slot(n.element, (n.side + 1) % 4);
    if (n.their_to == 0) s[1] = slot(n.element, n.side);
  }
  return s;
}

void ElementGrids::join_corners(std::uint32_t e) {
  Sides& sd = sides(e);
  for (int k = 0; k < 4; ++k) {
    const auto& ps = sd.pieces[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto mine = end_slots(e, k, ps[i], false), theirs = end_slots(e, k, ps[i], true);
      for (std::size_t end = 0; end < 2; ++end)
        if (mine[end] != kNone && theirs[end] != kNone) unite(mine[end], theirs[end]);
      // Two neighbours meeting on this side (a T-junction) share the point between them.
      if (i + 1 < ps.size() && ps[i].to == ps[i + 1].from) {
        const auto next = end_slots(e, k, ps[i + 1], true);
        if (theirs[1] != kNone && next[0] != kNone) unite(theirs[1], next[0]);
      }
    }
  }
}

int ElementGrids::new_node(std::uint32_t e, int k, double x) {
  const auto uv = side_point(k, x);
  nodes_.emplace_back(e, uv[0], uv[1]);
  return static_cast<int>(nodes_.size()) - 1;
}

int ElementGrids::corner_node(std::uint32_t s) {
  const std::uint32_t r = find(s);
  int* id = nullptr;
  if (dense_) {
    id = &corner_dense_[r];
  } else {
    id = &corner_sparse_.try_emplace(r, -1).first->second;
  }
  if (*id < 0) *id = new_node(s / 4, static_cast<int>(s % 4), 0);
  return *id;
}

// -- side nodes -----------------------------------------------------------------------------------

void ElementGrids::append_piece(std::uint32_t e, int k, const SideNeighbour& n,
                                std::vector<SideNode>& out) {
  const bool owner = e < n.element;
  const std::uint32_t a = owner ? e : n.element;
  const int ka = owner ? k : n.side;
  // The owner's view of the piece.
  Sides& so = sides(a);
  const auto& ps = so.pieces[static_cast<std::size_t>(ka)];
  std::size_t pi = 0;
  if (owner) {
    pi = static_cast<std::size_t>(&n - ps.data());
  } else {
    while (pi < ps.size() && !(ps[pi].element == e && ps[pi].side == k)) ++pi;
    if (pi == ps.size()) return;  // not mutual: no shared nodes inside (cannot happen)
  }
  std::array<int, 2>& range = so.piece_range[static_cast<std::size_t>(ka)][pi];
  if (range[0] < 0) {
    const SideNeighbour& p = ps[pi];
    const std::uint32_t b = p.element;
    const int kb = p.side;
    const double fa = p.from, ta = p.to;
    const double eps = kSameNode * (ta - fa);
    std::vector<PieceNode> v;  // node: whose grid the position comes from (0 a, 1 b) until made
    const int na = ka % 2 == 0 ? ku_[a] : kv_[a], nb = kb % 2 == 0 ? ku_[b] : kv_[b];
    for (int m = 1; m < na; ++m) {
      const double x = static_cast<double>(m) / na;
      if (x > fa + eps && x < ta - eps) v.push_back({x, p.theirs(x), 0});
    }
    for (int m = 1; m < nb; ++m) {
      const double y = static_cast<double>(m) / nb;
      const double x = p.ours(y);
      if (x > fa + eps && x < ta - eps) v.push_back({x, y, 1});
    }
    std::sort(v.begin(), v.end(),
              [](const PieceNode& l, const PieceNode& r) { return l.x_owner < r.x_owner; });
    range[0] = static_cast<int>(piece_nodes_.size());
    for (const PieceNode& q : v) {
      if (range[1] > 0 && q.x_owner - piece_nodes_.back().x_owner <= eps) {
        // One node: each element keeps its own exact grid position.
        if (q.node == 0) piece_nodes_.back().x_owner = q.x_owner;
        if (q.node == 1) piece_nodes_.back().x_other = q.x_other;
        continue;
      }
      piece_nodes_.push_back(q);
      ++range[1];
    }
    for (int i = range[0]; i < range[0] + range[1]; ++i) {
      PieceNode& q = piece_nodes_[static_cast<std::size_t>(i)];
      q.node = new_node(a, ka, q.x_owner);
    }
  }
  if (owner)
    for (int i = range[0]; i < range[0] + range[1]; ++i) {
      const PieceNode& q = piece_nodes_[static_cast<std::size_t>(i)];
      out.push_back({q.x_owner, q.node});
    }
  else
    for (int i = range[0] + range[1] - 1; i >= range[0]; --i) {
      const PieceNode& q = piece_nodes_[static_cast<std::size_t>(i)];
      out.push_back({q.x_other, q.node});
    }
}

void ElementGrids::list_sides(std::uint32_t e, Sides& sd) {
  if (sd.listed) return;
  sd.listed = true;
  for (int k = 0; k < 4; ++k) {
    const int n = k % 2 == 0 ? ku_[e] : kv_[e];
    std::vector<SideNode>& list = sd.nodes[static_cast<std::size_t>(k)];
    auto gap = [&](double from, double to) {  // own grid nodes strictly between, no neighbour
      for (int m = 1; m < n; ++m) {
        const double x = static_cast<double>(m) / n;
        if (x > from + kSameNode && x < to - kSameNode) list.push_back({x, new_node(e, k, x)});
      }
    };
    auto push = [&](double x, int node) {
      if (list.empty() || list.back().node != node) list.push_back({x, node});
    };
    push(0, corner_node(slot(e, k)));
    double cursor = 0;
    for (const SideNeighbour& p : sd.pieces[static_cast<std::size_t>(k)]) {
      gap(cursor, p.from);
      const auto mine = end_slots(e, k, p, false), theirs = end_slots(e, k, p, true);
      auto end_node = [&](std::size_t end, double x) {
        const std::uint32_t s = mine[end] != kNone ? mine[end] : theirs[end];
        return s != kNone ? corner_node(s) : new_node(e, k, x);
      };
      push(p.from, end_node(0, p.from));
      append_piece(e, k, p, list);
      push(p.to, end_node(1, p.to));
      cursor = p.to;
    }
    gap(cursor, 1);
    push(1, corner_node(slot(e, (k + 1) % 4)));
    // Where the element's own grid nodes are in the list: the nearest entries.
    std::vector<int>& grid = sd.grid[static_cast<std::size_t>(k)];
    grid.assign(static_cast<std::size_t>(n) + 1, 0);
    std::size_t i = 0;
    for (int m = 0; m <= n; ++m) {
      const double x = static_cast<double>(m) / n;
      while (i + 1 < list.size() && std::abs(list[i + 1].x - x) <= std::abs(list[i].x - x)) ++i;
      grid[static_cast<std::size_t>(m)] = static_cast<int>(i);
    }
  }
  sd.inner.assign(static_cast<std::size_t>((ku_[e] + 1) * (kv_[e] + 1)), -1);
}

const std::vector<ElementGrids::SideNode>& ElementGrids::side_nodes(std::uint32_t e, int k) {
  Sides& sd = sides(e);
  list_sides(e, sd);
  return sd.nodes[static_cast<std::size_t>(k)];
}

int ElementGrids::grid_node(std::uint32_t e, int a, int b) {
  Sides& sd = sides(e);
  list_sides(e, sd);
  const int ku = ku_[e], kv = kv_[e];
  auto on_side = [&](int k, int m) {
    const auto& grid = sd.grid[static_cast<std::size_t>(k)];
    return sd
        .nodes[static_cast<std::size_t>(k)]
              [static_cast<std::size_t>(grid[static_cast<std::size_t>(m)])]
        .node;
  };
  if (b == 0) return on_side(0, a);
  if (a == ku) return on_side(1, b);
  if (b == kv) return on_side(2, ku - a);
  if (a == 0) return on_side(3, kv - b);
  int& id = sd.inner[static_cast<std::size_t>(a + (ku + 1) * b)];
  if (id < 0) {
    nodes_.emplace_back(e, static_cast<double>(a) / ku, static_cast<double>(b) / kv);
    id = static_cast<int>(nodes_.size()) - 1;
  }
  return id;
}

void ElementGrids::cell_loop(std::uint32_t e, int a, int b, std::vector<LoopNode>& loop) {
  Sides& sd = sides(e);
  list_sides(e, sd);
  const int ku = ku_[e], kv = kv_[e];
  const double u0 = static_cast<double>(a) / ku, u1 = static_cast<double>(a + 1) / ku;
  const double v0 = static_cast<double>(b) / kv, v1 = static_cast<double>(b + 1) / kv;
  // Side k's nodes from own grid index m0 up to m1 (exclusive).
  auto side = [&](int k, int m0, int m1) {
    const auto& list = sd.nodes[static_cast<std::size_t>(k)];
    const auto& grid = sd.grid[static_cast<std::size_t>(k)];
    for (int i = grid[static_cast<std::size_t>(m0)]; i < grid[static_cast<std::size_t>(m1)]; ++i) {
      const SideNode& s = list[static_cast<std::size_t>(i)];
      const auto uv = side_point(k, s.x);
      loop.push_back({s.node, uv[0], uv[1]});
    }
  };
  loop.clear();
  if (b == 0)
    side(0, a, a + 1);
  else
    loop.push_back({grid_node(e, a, b), u0, v0});
  if (a + 1 == ku)
    side(1, b, b + 1);
  else
    loop.push_back({grid_node(e, a + 1, b), u1, v0});
  if (b + 1 == kv)
    side(2, ku - a - 1, ku - a);
  else
    loop.push_back({grid_node(e, a + 1, b + 1), u1, v1});
  if (a == 0)
    side(3, kv - b - 1, kv - b);
  else
    loop.push_back({grid_node(e, a, b + 1), u0, v1});
}

}  // namespace loftsman
