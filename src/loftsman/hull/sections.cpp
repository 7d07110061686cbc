#include "loftsman/hull/sections.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>

#include "loftsman/core/errors.h"
#include "loftsman/hull/patch_geometry.h"

namespace loftsman {
namespace {

Plane unit_plane(const Plane& p) {
  const double l = norm(p.n);
  if (!(l > 0)) throw InvalidInput("plane_section: the plane normal is zero");
  return {p.n / l, p.d / l};
}

double plane_value(const Plane& pl, const Point3& p) {
  return dot(pl.n, p.as_vec()) - pl.d;
}

// Bounding-box diagonal of the patches' (Cartesian) control points: the model size.
double mesh_size(const BezierMesh& mesh) {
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

// The longest control-polygon row (along u) and column (along v) of a patch: bounds on the length
// of every isoparametric curve, so a cell of extent / k is at most max_step long when k is
// extent / max_step.
std::array<double, 2> polygon_extent(const BezierPatch& q) {
  std::array<double, 2> ext{0, 0};
  for (int a = 0; a < 4; ++a) {
    double lu = 0, lv = 0;
    for (int b = 0; b < 3; ++b) {
      lu += distance(q[static_cast<std::size_t>(b + 4 * a)].project(),
                     q[static_cast<std::size_t>(b + 1 + 4 * a)].project());
      lv += distance(q[static_cast<std::size_t>(a + 4 * b)].project(),
                     q[static_cast<std::size_t>(a + 4 * b + 4)].project());
    }
    ext[0] = std::max(ext[0], lu);
    ext[1] = std::max(ext[1], lv);
  }
  return ext;
}

// A node of the cell grids: a point where f is evaluated once, so every cell that has it agrees
// on its sign.
struct Node {
  SurfaceLocation at;
  double f = 0;
  int point = -1;  // its SectionPoint, once one is asked for
};

// A node on an element side, in that element's coordinates.
struct SideEntry {
  double x;  // position along the side, in [0, 1]
  int node;
};

// The interior nodes of a piece of side shared by two elements, at positions along the owner's
// side (the element with the lower id) and along the other's.
struct PieceNode {
  double x_owner, x_other;
  int node;
};

constexpr double kSameNode = 1e-10;  // positions along a side closer than this are one node

class Sectioner {
 public:
  Sectioner(const BezierMesh& mesh, const Plane& plane, const SectionOptions& o)
      : mesh_(mesh), ev_(mesh), plane_(unit_plane(plane)), opt_(o) {
    size_ = mesh_size(mesh);
    tol_ = o.tolerance * size_;
    step_ = o.max_step > 0 ? o.max_step : size_ / 64;
  }

  std::vector<SectionBranch> run() {
    classify_elements();
    for (std::uint32_t e : refined_) join_corners(e);
    for (std::uint32_t e : refined_)
      if (crossing_[e]) march(e);
    for (std::uint32_t e : refined_) boundary_in_plane(e);
    return chains();
  }

 private:
  struct Sides {
    std::array<std::vector<SideNeighbour>, 4> pieces;  // neighbours along each side
    std::array<std::vector<SideEntry>, 4> nodes;       // every node on each side, in order
    std::array<std::vector<int>, 4> grid;  // index into nodes of the element's own grid nodes
    bool listed = false;
  };

  void classify_elements() {
    const std::size_t ne = mesh_.n_elements();
    crossing_.assign(ne, 0);
    ku_.assign(ne, 1);
    kv_.assign(ne, 1);
    for (std::size_t e = 0; e < ne; ++e) {
      const BezierPatch& q = mesh_.element(e).patch;
      const ScalarNet c = plane_net(q, plane_.n, plane_.d);
      const auto [mn, mx] = std::minmax_element(c.begin(), c.end());
      // Within the tolerance of touching counts: rounding makes the nodes on a knot line that
      // lies in the plane fall on either side, and the cells on both sides must join them.
      double wmax = 0;
      for (const HPoint& h : q) wmax = std::max(wmax, std::abs(h.w));
      crossing_[e] = *mn < tol_ * wmax && *mx >= -tol_ * wmax;
      bool in_plane_side = false;
      for (int side = 0; side < 4; ++side) in_plane_side |= side_in_plane(q, c, side);
      if (!crossing_[e] && !in_plane_side) continue;
      const auto ext = polygon_extent(q);
      ku_[e] = cells(ext[0]);
      kv_[e] = cells(ext[1]);
      refined_.push_back(static_cast<std::uint32_t>(e));
    }
  }

  int cells(double extent) const {
    const double k = std::ceil(extent / step_);
    return static_cast<int>(
        std::clamp(k, 1.0, static_cast<double>(std::max(1, opt_.max_cells_per_patch))));
  }

  // Side 0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0 of the patch, all four net values within the
  // tolerance (scaled by the weights): that whole side lies in the plane.
  bool side_in_plane(const BezierPatch& q, const ScalarNet& c, int side) const {
    for (int k = 0; k < 4; ++k) {
      const int idx = side == 0 ? k : side == 1 ? 3 + 4 * k : side == 2 ? 15 - k : 12 - 4 * k;
      if (std::abs(c[static_cast<std::size_t>(idx)]) >
          tol_ * std::abs(q[static_cast<std::size_t>(idx)].w))
        return false;
    }
    return true;
  }

  // Cells of element e along side k (sides 0 and 2 run along u); 1 for an element not refined,
  // which has no grid nodes inside its sides.
  int side_cells(std::uint32_t e, int k) const { return k % 2 == 0 ? ku_[e] : kv_[e]; }

  Sides& sides(std::uint32_t e) {
    auto [it, fresh] = sides_.try_emplace(e);
    if (fresh)
      for (int k = 0; k < 4; ++k) it->second.pieces[static_cast<std::size_t>(k)] = mesh_.neighbours(e, k);
    return it->second;
  }

  // -- corners: the points where element sides end are one node for every element there ----------

  static std::uint64_t slot(std::uint32_t e, int corner) { return 4 * std::uint64_t{e} + static_cast<std::uint64_t>(corner); }

  std::uint64_t find(std::uint64_t s) {
    auto it = parent_.find(s);
    if (it == parent_.end() || it->second == s) return s;
    const std::uint64_t r = find(it->second);
    parent_[s] = r;
    return r;
  }
  void unite(std::uint64_t a, std::uint64_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

  // The corner slots at the two ends of a piece of side k of e: e's own corner where the piece
  // starts or ends at the side's end, the neighbour's where its side ends there; UINT64_MAX for
  // neither (not possible for sides of rectangles).
  static std::array<std::uint64_t, 2> end_slots(std::uint32_t e, int k, const SideNeighbour& n,
                                                bool theirs) {
    constexpr std::uint64_t kNone = UINT64_MAX;
    std::array<std::uint64_t, 2> s{kNone, kNone};
    if (!theirs) {
      if (n.from == 0) s[0] = slot(e, k);
      if (n.to == 1) s[1] = slot(e, (k + 1) % 4);
    } else {
      if (n.their_from == 1) s[0] = slot(n.element, (n.side + 1) % 4);
      if (n.their_to == 0) s[1] = slot(n.element, n.side);
    }
    return s;
  }

  void join_corners(std::uint32_t e) {
    Sides& sd = sides(e);
    for (int k = 0; k < 4; ++k) {
      const auto& ps = sd.pieces[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const auto mine = end_slots(e, k, ps[i], false), theirs = end_slots(e, k, ps[i], true);
        for (int end = 0; end < 2; ++end)
          if (mine[end] != UINT64_MAX && theirs[end] != UINT64_MAX) unite(mine[end], theirs[end]);
        // Two neighbours meeting on this side (a T-junction) share the point between them.
        if (i + 1 < ps.size() && ps[i].to == ps[i + 1].from) {
          const auto next = end_slots(e, k, ps[i + 1], true);
          if (theirs[1] != UINT64_MAX && next[0] != UINT64_MAX) unite(theirs[1], next[0]);
        }
      }
    }
  }

  int new_node(const SurfaceLocation& at) {
    nodes_.push_back({at, plane_value(plane_, ev_.point(at)), -1});
    return static_cast<int>(nodes_.size()) - 1;
  }

  int corner_node(std::uint64_t s) {
    const std::uint64_t r = find(s);
    auto it = corner_nodes_.find(r);
    if (it != corner_nodes_.end()) return it->second;
    const auto uv = side_point(static_cast<int>(s % 4), 0);
    const int id = new_node({static_cast<std::uint32_t>(s / 4), uv[0], uv[1]});
    corner_nodes_.emplace(r, id);
    return id;
  }

  // -- the nodes along each side ------------------------------------------------------------------

  // Interior nodes of the piece n of side k of e, shared with the element beyond; in e's order.
  std::vector<SideEntry> piece_nodes(std::uint32_t e, int k, const SideNeighbour& n) {
    const bool owner = e < n.element;
    const auto key = owner ? std::make_tuple(e, k, n.element, n.side)
                           : std::make_tuple(n.element, n.side, e, k);
    auto it = pieces_.find(key);
    if (it == pieces_.end()) {
      // Built by the owner's view of the piece: its grid positions and the other's, mapped.
      const std::uint32_t a = owner ? e : n.element, b = owner ? n.element : e;
      const int ka = owner ? k : n.side, kb = owner ? n.side : k;
      const double fa = owner ? n.from : n.their_to, ta = owner ? n.to : n.their_from;
      const double fb = owner ? n.their_from : n.to, tb = owner ? n.their_to : n.from;
      auto to_b = [&](double x) { return fb + (x - fa) * (tb - fb) / (ta - fa); };
      auto to_a = [&](double y) { return fa + (y - fb) * (ta - fa) / (tb - fb); };
      std::vector<PieceNode> v;
      const double eps = kSameNode * std::max(ta - fa, 1e-300);
      const int na = side_cells(a, ka), nb = side_cells(b, kb);
      for (int m = 1; m < na; ++m) {
        const double x = static_cast<double>(m) / na;
        if (x > fa + eps && x < ta - eps) v.push_back({x, to_b(x), -1});
      }
      for (int m = 1; m < nb; ++m) {
        const double y = static_cast<double>(m) / nb;
        const double x = to_a(y);
        if (x > fa + eps && x < ta - eps) v.push_back({x, y, -2});
      }
      std::sort(v.begin(), v.end(),
                [](const PieceNode& p, const PieceNode& q) { return p.x_owner < q.x_owner; });
      std::vector<PieceNode> merged;
      for (const PieceNode& p : v) {
        if (!merged.empty() && p.x_owner - merged.back().x_owner <= eps) {
          // One node: each side keeps its own exact grid position.
          if (p.node == -1) merged.back().x_owner = p.x_owner;
          if (p.node == -2) merged.back().x_other = p.x_other;
          continue;
        }
        merged.push_back(p);
      }
      for (PieceNode& p : merged) {
        const auto uv = side_point(ka, p.x_owner);
        p.node = new_node({a, uv[0], uv[1]});
      }
      it = pieces_.emplace(key, std::move(merged)).first;
    }
    std::vector<SideEntry> out;
    out.reserve(it->second.size());
    for (const PieceNode& p : it->second) out.push_back({owner ? p.x_owner : p.x_other, p.node});
    if (!owner) std::reverse(out.begin(), out.end());
    return out;
  }

  void list_sides(std::uint32_t e) {
    Sides& sd = sides(e);
    if (sd.listed) return;
    sd.listed = true;
    for (int k = 0; k < 4; ++k) {
      const int n = side_cells(e, k);
      std::vector<SideEntry>& list = sd.nodes[static_cast<std::size_t>(k)];
      auto gap = [&](double from, double to) {  // own grid nodes strictly between, no neighbour
        for (int m = 1; m < n; ++m) {
          const double x = static_cast<double>(m) / n;
          if (x > from + kSameNode && x < to - kSameNode) {
            const auto uv = side_point(k, x);
            list.push_back({x, new_node({e, uv[0], uv[1]})});
          }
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
        auto end_node = [&](int end, double x) {
          const std::uint64_t s = mine[end] != UINT64_MAX ? mine[end] : theirs[end];
          if (s != UINT64_MAX) return corner_node(s);
          const auto uv = side_point(k, x);
          return new_node({e, uv[0], uv[1]});
        };
        push(p.from, end_node(0, p.from));
        for (const SideEntry& s : piece_nodes(e, k, p)) list.push_back(s);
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
  }

  // -- marching -------------------------------------------------------------------------------------

  struct LoopNode {
    int node;
    double u, v;
  };

  // Side k's entries from own grid index m0 to m1 (exclusive), in e's (u, v).
  void append_side(std::vector<LoopNode>& loop, const Sides& sd, int k, int m0, int m1) const {
    const auto& list = sd.nodes[static_cast<std::size_t>(k)];
    const auto& grid = sd.grid[static_cast<std::size_t>(k)];
    for (int i = grid[static_cast<std::size_t>(m0)]; i < grid[static_cast<std::size_t>(m1)]; ++i) {
      const auto uv = side_point(k, list[static_cast<std::size_t>(i)].x);
      loop.push_back({list[static_cast<std::size_t>(i)].node, uv[0], uv[1]});
    }
  }

  void march(std::uint32_t e) {
    list_sides(e);
    const Sides& sd = sides_.at(e);
    const int ku = ku_[e], kv = kv_[e];
    // The element's interior grid nodes.
    std::vector<int> inner(static_cast<std::size_t>((ku + 1) * (kv + 1)), -1);
    auto grid_node = [&](int a, int b) {
      auto side_node = [&](int k, int m) {
        return sd.nodes[static_cast<std::size_t>(k)][static_cast<std::size_t>(
                                                         sd.grid[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)])]
            .node;
      };
      if (b == 0) return side_node(0, a);
      if (a == ku) return side_node(1, b);
      if (b == kv) return side_node(2, ku - a);
      if (a == 0) return side_node(3, kv - b);
      int& id = inner[static_cast<std::size_t>(a + (ku + 1) * b)];
      if (id < 0) id = new_node({e, static_cast<double>(a) / ku, static_cast<double>(b) / kv});
      return id;
    };
    std::vector<LoopNode> loop;
    std::vector<int> cuts;
    for (int b = 0; b < kv; ++b)
      for (int a = 0; a < ku; ++a) {
        const double u0 = static_cast<double>(a) / ku, u1 = static_cast<double>(a + 1) / ku;
        const double v0 = static_cast<double>(b) / kv, v1 = static_cast<double>(b + 1) / kv;
        // The cell's boundary counter-clockwise, with every side node on element sides.
        loop.clear();
        if (b == 0)
          append_side(loop, sd, 0, a, a + 1);
        else
          loop.push_back({grid_node(a, b), u0, v0});
        if (a + 1 == ku)
          append_side(loop, sd, 1, b, b + 1);
        else
          loop.push_back({grid_node(a + 1, b), u1, v0});
        if (b + 1 == kv)
          append_side(loop, sd, 2, ku - a - 1, ku - a);
        else
          loop.push_back({grid_node(a + 1, b + 1), u1, v1});
        if (a == 0)
          append_side(loop, sd, 3, kv - b - 1, kv - b);
        else
          loop.push_back({grid_node(a, b + 1), u0, v1});
        // Edges where the sign changes (zero counts as positive), in order round the loop.
        const std::size_t nl = loop.size();
        cuts.clear();
        for (std::size_t i = 0; i < nl; ++i)
          if (negative(loop[i]) != negative(loop[(i + 1) % nl])) cuts.push_back(static_cast<int>(i));
        if (cuts.empty()) continue;
        auto root = [&](int i) {
          return edge_root(e, loop[static_cast<std::size_t>(i)],
                           loop[(static_cast<std::size_t>(i) + 1) % nl]);
        };
        if (cuts.size() == 2) {
          link(root(cuts[0]), root(cuts[1]));
          continue;
        }
        // Several crossings: the region of the centre's sign runs through the cell, so each arc
        // of the other sign is cut off by the two crossings at its ends.
        const bool centre =
            plane_value(plane_, ev_.point({e, 0.5 * (u0 + u1), 0.5 * (v0 + v1)})) < 0;
        const std::size_t nc = cuts.size();
        for (std::size_t j = 0; j < nc; ++j) {
          const LoopNode& after = loop[(static_cast<std::size_t>(cuts[j]) + 1) % nl];
          if (negative(after) != centre) link(root(cuts[j]), root(cuts[(j + 1) % nc]));
        }
      }
  }

  bool negative(const LoopNode& n) const { return nodes_[static_cast<std::size_t>(n.node)].f < 0; }

  // The root on the cell edge from node p to node q of element e; one point per edge, whichever
  // element asks.
  int edge_root(std::uint32_t e, const LoopNode& p, const LoopNode& q) {
    const std::uint64_t key = (std::uint64_t{static_cast<std::uint32_t>(std::min(p.node, q.node))} << 32) |
                              static_cast<std::uint32_t>(std::max(p.node, q.node));
    auto it = edge_roots_.find(key);
    if (it != edge_roots_.end()) return it->second;
    const double f0 = nodes_[static_cast<std::size_t>(p.node)].f,
                 f1 = nodes_[static_cast<std::size_t>(q.node)].f;
    SurfaceLocation root;
    if (f0 == 0)
      root = {e, p.u, p.v};
    else if (f1 == 0)
      root = {e, q.u, q.v};
    else
      root = solve_edge(e, p, q, f0);
    points_.push_back({ev_.point(root), root});
    adjacency_.push_back({-1, -1});
    const int idx = static_cast<int>(points_.size()) - 1;
    edge_roots_.emplace(key, idx);
    return idx;
  }

  // Safeguarded Newton on f(l) = n.S(p + l (q - p)) - d, l in [0, 1], f(0) = f0 and f(1) of the
  // other sign.
  SurfaceLocation solve_edge(std::uint32_t e, const LoopNode& p, const LoopNode& q, double f0) {
    const BezierElement el = mesh_.element(e);
    double lo = 0, hi = 1, flo = f0, x = 0.5;
    const double du = q.u - p.u, dv = q.v - p.v;
    auto at = [&](double l) { return SurfaceLocation{e, p.u + l * du, p.v + l * dv}; };
    for (int it = 0; it < 100; ++it) {
      const SurfaceDerivatives sd = ev_.derivatives(at(x));
      const double f = plane_value(plane_, sd.p);
      if (f == 0 || std::abs(f) <= 1e-3 * tol_) return at(x);
      if ((f < 0) == (flo < 0)) {
        lo = x;
        flo = f;
      } else {
        hi = x;
      }
      if (hi - lo <= 4 * std::numeric_limits<double>::epsilon()) return at(0.5 * (lo + hi));
      // ds, dt are per knot length: d/dl = ds du length_u + dt dv length_v.
      const double df = dot(plane_.n, sd.ds * (du * el.length_u) + sd.dt * (dv * el.length_v));
      double xn = df != 0 ? x - f / df : 0.5 * (lo + hi);
      if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
      x = xn;
    }
    return at(x);
  }

  void link(int a, int b) {
    if (a == b) return;
    for (int k = 0; k < 2; ++k)
      if (adjacency_[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] == -1) {
        adjacency_[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = b;
        break;
      }
    for (int k = 0; k < 2; ++k)
      if (adjacency_[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] == -1) {
        adjacency_[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] = a;
        break;
      }
  }

  int node_point(int node) {
    Node& n = nodes_[static_cast<std::size_t>(node)];
    if (n.point < 0) {
      points_.push_back({ev_.point(n.at), n.at});
      adjacency_.push_back({-1, -1});
      n.point = static_cast<int>(points_.size()) - 1;
    }
    return n.point;
  }

  // Sides of elements on the domain boundary that lie in the plane, as chains of their nodes.
  void boundary_in_plane(std::uint32_t e) {
    const BezierPatch& q = mesh_.element(e).patch;
    const ScalarNet c = plane_net(q, plane_.n, plane_.d);
    for (int k = 0; k < 4; ++k) {
      if (!side_in_plane(q, c, k)) continue;
      list_sides(e);
      const Sides& sd = sides_.at(e);
      const auto& list = sd.nodes[static_cast<std::size_t>(k)];
      const auto& pieces = sd.pieces[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i + 1 < list.size(); ++i) {
        // A segment no neighbour covers is on the domain boundary.
        const double mid = 0.5 * (list[i].x + list[i + 1].x);
        bool covered = false;
        for (const SideNeighbour& p : pieces) covered |= p.from <= mid && mid <= p.to;
        if (!covered) link(node_point(list[i].node), node_point(list[i + 1].node));
      }
    }
  }

  std::vector<SectionBranch> chains() {
    std::vector<SectionBranch> out;
    std::vector<char> seen(points_.size(), 0);
    auto degree = [&](std::size_t v) { return (adjacency_[v][0] >= 0) + (adjacency_[v][1] >= 0); };
    auto walk = [&](std::size_t start, bool closed) {
      SectionBranch br;
      br.closed = closed;
      int prev = -1, cur = static_cast<int>(start);
      while (cur >= 0 && !seen[static_cast<std::size_t>(cur)]) {
        seen[static_cast<std::size_t>(cur)] = 1;
        const SectionPoint& sp = points_[static_cast<std::size_t>(cur)];
        if (br.points.empty() || distance(br.points.back().p, sp.p) > 1e-14 * size_)
          br.points.push_back(sp);
        const auto& adj = adjacency_[static_cast<std::size_t>(cur)];
        const int next = adj[0] != prev && adj[0] >= 0 ? adj[0] : (adj[1] != prev ? adj[1] : -1);
        prev = cur;
        cur = next;
      }
      if (br.closed && br.points.size() > 1 &&
          distance(br.points.back().p, br.points.front().p) <= 1e-14 * size_)
        br.points.pop_back();
      if (br.points.size() < 3) br.closed = false;
      out.push_back(std::move(br));
    };
    for (std::size_t v = 0; v < points_.size(); ++v)
      if (!seen[v] && degree(v) <= 1) walk(v, false);
    for (std::size_t v = 0; v < points_.size(); ++v)
      if (!seen[v]) walk(v, true);
    return out;
  }

  const BezierMesh& mesh_;
  SurfaceEvaluator ev_;
  Plane plane_;
  SectionOptions opt_;
  double size_ = 1, tol_ = 0, step_ = 1;
  std::vector<char> crossing_;
  std::vector<int> ku_, kv_;
  std::vector<std::uint32_t> refined_;  // elements that are cut or have a side in the plane
  std::unordered_map<std::uint32_t, Sides> sides_;
  std::unordered_map<std::uint64_t, std::uint64_t> parent_;  // corner slots, union-find
  std::unordered_map<std::uint64_t, int> corner_nodes_;
  std::map<std::tuple<std::uint32_t, int, std::uint32_t, int>, std::vector<PieceNode>> pieces_;
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, int> edge_roots_;
  std::vector<SectionPoint> points_;
  std::vector<std::array<int, 2>> adjacency_;
};

}  // namespace

std::vector<SectionBranch> plane_section(const BezierMesh& mesh, const Plane& plane,
                                         const SectionOptions& options) {
  return Sectioner(mesh, plane, options).run();
}

SurfaceLocation between(const SectionPoint& a, const SectionPoint& b, double f) {
  if (a.at.element == b.at.element)
    return {a.at.element, a.at.u + f * (b.at.u - a.at.u), a.at.v + f * (b.at.v - a.at.v)};
  return f < 0.5 ? a.at : b.at;
}

bool intersect_two_planes(const SurfaceEvaluator& ev, const Plane& a, const Plane& b,
                          SurfaceLocation guess, SectionPoint& out, double tolerance) {
  const Plane pa = unit_plane(a), pb = unit_plane(b);
  const BezierMesh& mesh = ev.mesh();
  SurfaceLocation x = guess;
  for (int it = 0; it < 40; ++it) {
    SurfaceDerivatives d;
    try {
      d = ev.derivatives(x);
    } catch (const InvalidInput&) {
      return false;
    }
    const double fa = plane_value(pa, d.p), fb = plane_value(pb, d.p);
    const double j00 = dot(pa.n, d.ds), j01 = dot(pa.n, d.dt), j10 = dot(pb.n, d.ds),
                 j11 = dot(pb.n, d.dt);
    const double det = j00 * j11 - j01 * j10;
    if (std::abs(fa) <= tolerance && std::abs(fb) <= tolerance) {
      out = {d.p, x};
      return true;
    }
    if (!(std::abs(det) > 0)) return false;
    // The Newton step in knot lengths, then in the element's (u, v).
    const BezierElement el = mesh.element(x.element);
    const double ds = -(j11 * fa - j01 * fb) / det, dt = -(-j10 * fa + j00 * fb) / det;
    x = mesh.walk(x, ds / el.length_u, dt / el.length_v);
  }
  return false;
}

double integrate_along(const SurfaceEvaluator& ev, const Plane& plane, const SectionBranch& branch,
                       const std::function<double(const Point3&, const Vec3&)>& f, int n) {
  const Plane pl = unit_plane(plane);
  const GaussRule& g = gauss_legendre(n);
  const std::size_t np = branch.points.size();
  if (np < 2) return 0;
  double scale = 0;
  for (const SectionPoint& sp : branch.points)
    scale = std::max({scale, std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  const double tol = 1e-14 * std::max(scale, 1e-300);
  double sum = 0;
  const std::size_t nseg = branch.closed ? np : np - 1;
  for (std::size_t k = 0; k < nseg; ++k) {
    const SectionPoint& a = branch.points[k];
    const SectionPoint& b = branch.points[(k + 1) % np];
    const Vec3 chord = b.p - a.p;
    const double len = norm(chord);
    if (len <= tol) continue;
    const Vec3 c = chord / len;
    for (std::size_t q = 0; q < g.x.size(); ++q) {
      const double lambda = len * g.x[q];
      const Plane across{c, dot(c, a.p.as_vec()) + lambda};
      SectionPoint sp;
      Point3 p = a.p + c * lambda;
      Vec3 dpdl = c;
      if (intersect_two_planes(ev, pl, across, between(a, b, g.x[q]), sp, tol)) {
        const SurfaceDerivatives d = ev.derivatives(sp.at);
        const Vec3 t = cross(cross(d.ds, d.dt), pl.n);
        const double tc = dot(t, c);
        if (std::abs(tc) > 0) {
          p = sp.p;
          dpdl = t / tc;
        }
      }
      sum += g.w[q] * len * f(p, dpdl);
    }
  }
  return sum;
}

SectionPoint extreme_point(const SurfaceEvaluator& ev, const Plane& plane,
                           const SectionBranch& branch, const Vec3& dir) {
  if (branch.points.empty()) throw InvalidInput("extreme_point: empty branch");
  const Plane pl = unit_plane(plane);
  std::size_t best = 0;
  for (std::size_t k = 1; k < branch.points.size(); ++k)
    if (dot(dir, branch.points[k].p.as_vec()) > dot(dir, branch.points[best].p.as_vec())) best = k;
  const SectionPoint sample = branch.points[best];
  const std::size_t np = branch.points.size();
  if (np < 3 || (!branch.closed && (best == 0 || best + 1 == np))) return sample;
  // The neighbouring samples bound where the stationary point may be: Newton that goes further
  // than twice their distance has left this piece of the curve.
  const double reach = 2 * std::max(distance(branch.points[(best + np - 1) % np].p, sample.p),
                                    distance(branch.points[(best + 1) % np].p, sample.p));
  const BezierMesh& mesh = ev.mesh();
  SurfaceLocation x = sample.at;
  for (int it = 0; it < 30; ++it) {
    SurfacePoint d;
    try {
      d = ev.evaluate(x);
    } catch (const InvalidInput&) {
      return sample;
    }
    if (distance(d.p, sample.p) > reach) return sample;
    const double as = dot(dir, d.ds), at = dot(dir, d.dt), ns = dot(pl.n, d.ds),
                 nt = dot(pl.n, d.dt);
    const double ass = dot(dir, d.dss), ast = dot(dir, d.dst), att = dot(dir, d.dtt);
    const double nss = dot(pl.n, d.dss), nst = dot(pl.n, d.dst), ntt = dot(pl.n, d.dtt);
    const double f1 = plane_value(pl, d.p), f2 = as * nt - at * ns;
    const double j00 = ns, j01 = nt;
    const double j10 = ass * nt + as * nst - ast * ns - at * nss;
    const double j11 = ast * nt + as * ntt - att * ns - at * nst;
    const double det = j00 * j11 - j01 * j10;
    if (!(std::abs(det) > 0)) return sample;
    // The Newton step in knot lengths, then in the element's (u, v).
    const BezierElement el = mesh.element(x.element);
    const double du = -(j11 * f1 - j01 * f2) / det / el.length_u,
                 dv = -(-j10 * f1 + j00 * f2) / det / el.length_v;
    x = mesh.walk(x, du, dv);
    if (std::abs(du) <= 1e-15 && std::abs(dv) <= 1e-15) break;
  }
  SectionPoint r{ev.point(x), x};
  if (distance(r.p, sample.p) > reach || dot(dir, r.p.as_vec()) < dot(dir, sample.p.as_vec()))
    return sample;
  return r;
}

}  // namespace loftsman
