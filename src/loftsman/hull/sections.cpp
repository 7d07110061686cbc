#include "loftsman/hull/sections.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "loftsman/core/errors.h"
#include "loftsman/eval/element_grids.h"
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

class Sectioner {
 public:
  Sectioner(const BezierMesh& mesh, const Plane& plane, const SectionOptions& o)
      : mesh_(mesh), ev_(mesh), plane_(unit_plane(plane)), opt_(o) {
    size_ = model_size(mesh);
    tol_ = o.tolerance * size_;
    step_ = o.max_step > 0 ? o.max_step : size_ / 64;
  }

  std::vector<SectionBranch> run() {
    std::vector<int> ku, kv;
    classify_elements(ku, kv);
    ElementGrids grids(mesh_, std::move(ku), std::move(kv), refined_);
    grids_ = &grids;
    for (std::uint32_t e : refined_)
      if (crossing_[e]) march(e);
    for (std::uint32_t e : refined_) boundary_in_plane(e);
    grids_ = nullptr;
    return chains();
  }

 private:
  using LoopNode = ElementGrids::LoopNode;

  void classify_elements(std::vector<int>& ku, std::vector<int>& kv) {
    const std::size_t ne = mesh_.n_elements();
    crossing_.assign(ne, 0);
    ku.assign(ne, 1);
    kv.assign(ne, 1);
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
      const auto ext = polygon_lengths(q);
      ku[e] = cells(ext[0]);
      kv[e] = cells(ext[1]);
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

  // f at a node, evaluated once: every cell that has the node agrees on its sign.
  double value(int node) {
    if (values_.size() <= static_cast<std::size_t>(node))
      values_.resize(grids_->n_nodes(), std::numeric_limits<double>::quiet_NaN());
    double& f = values_[static_cast<std::size_t>(node)];
    if (std::isnan(f)) f = plane_value(plane_, ev_.point(grids_->location(node)));
    return f;
  }
  bool negative(const LoopNode& n) { return value(n.node) < 0; }

  void march(std::uint32_t e) {
    const int ku = grids_->cells_u(e), kv = grids_->cells_v(e);
    std::vector<LoopNode> loop;
    std::vector<int> cuts;
    for (int b = 0; b < kv; ++b)
      for (int a = 0; a < ku; ++a) {
        grids_->cell_loop(e, a, b, loop);
        // Edges where the sign changes (zero counts as positive), in order round the loop.
        const std::size_t nl = loop.size();
        cuts.clear();
        for (std::size_t i = 0; i < nl; ++i)
          if (negative(loop[i]) != negative(loop[(i + 1) % nl]))
            cuts.push_back(static_cast<int>(i));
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
        const SurfaceLocation mid(e, (a + 0.5) / ku, (b + 0.5) / kv);
        const bool centre = plane_value(plane_, ev_.point(mid)) < 0;
        const std::size_t nc = cuts.size();
        for (std::size_t j = 0; j < nc; ++j) {
          const LoopNode& after = loop[(static_cast<std::size_t>(cuts[j]) + 1) % nl];
          if (negative(after) != centre) link(root(cuts[j]), root(cuts[(j + 1) % nc]));
        }
      }
  }

  // The root on the cell edge from node p to node q of element e; one point per edge, whichever
  // element asks.
  int edge_root(std::uint32_t e, const LoopNode& p, const LoopNode& q) {
    const std::uint64_t key =
        (std::uint64_t{static_cast<std::uint32_t>(std::min(p.node, q.node))} << 32) |
        static_cast<std::uint32_t>(std::max(p.node, q.node));
    auto it = edge_roots_.find(key);
    if (it != edge_roots_.end()) return it->second;
    const double f0 = value(p.node), f1 = value(q.node);
    SurfaceLocation root;
    if (f0 == 0)
      root = {e, p.u, p.v};
    else if (f1 == 0)
      root = {e, q.u, q.v};
    else
      root = solve_edge(e, p, q, f0);
    const int idx = add_point(root);
    edge_roots_.emplace(key, idx);
    return idx;
  }

  int add_point(const SurfaceLocation& at) {
    points_.push_back({ev_.point(at), at});
    adjacency_.push_back({-1, -1});
    return static_cast<int>(points_.size()) - 1;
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
    auto [it, fresh] = node_points_.try_emplace(node, -1);
    if (fresh) it->second = add_point(grids_->location(node));
    return it->second;
  }

  // Sides of elements on the domain boundary that lie in the plane, as chains of their nodes.
  void boundary_in_plane(std::uint32_t e) {
    const BezierPatch& q = mesh_.element(e).patch;
    const ScalarNet c = plane_net(q, plane_.n, plane_.d);
    for (int k = 0; k < 4; ++k) {
      if (!side_in_plane(q, c, k)) continue;
      const auto& list = grids_->side_nodes(e, k);
      const auto& pieces = grids_->pieces(e, k);
      for (std::size_t i = 0; i + 1 < list.size(); ++i) {
        // A segment no neighbour covers is on the domain boundary.
        const double mid = 0.5 * (list[i].x + list[i + 1].x);
        if (!piece_at(pieces, mid)) link(node_point(list[i].node), node_point(list[i + 1].node));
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
  std::vector<std::uint32_t> refined_;  // elements that are cut or have a side in the plane
  ElementGrids* grids_ = nullptr;       // during run()
  std::vector<double> values_;          // f at each grid node, NaN until needed
  std::unordered_map<int, int> node_points_;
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
