#include "loftsman/eval/tessellate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "loftsman/core/errors.h"
#include "loftsman/eval/element_grids.h"

namespace loftsman {
namespace {

// Bound on |d2 P / du2| of a cubic Bezier patch along u (in the patch's unit parameter), from its
// (projected) control net: 6 times the largest second difference.
double second_difference_bound(const std::array<HPoint, 16>& q, bool along_u) {
  double m = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 1; b < 3; ++b) {
      auto at = [&](int k) { return along_u ? q[k + 4 * a].project() : q[a + 4 * k].project(); };
      m = std::max(m, norm((at(b + 1) - at(b)) - (at(b) - at(b - 1))));
    }
  return 6.0 * m;
}

using LoopNode = ElementGrids::LoopNode;

// The points of the grid nodes, evaluated once each. By value: the grids make nodes as cells are
// walked, so the store grows, and a reference from an earlier call would dangle.
class NodePoints {
 public:
  NodePoints(const SurfaceEvaluator& ev, ElementGrids& g) : ev_(ev), g_(g) {}
  Point3 operator()(int node) {
    if (done_.size() <= static_cast<std::size_t>(node)) {
      done_.resize(g_.n_nodes(), 0);
      p_.resize(g_.n_nodes());
    }
    if (!done_[static_cast<std::size_t>(node)]) {
      p_[static_cast<std::size_t>(node)] = ev_.point(g_.location(node));
      done_[static_cast<std::size_t>(node)] = 1;
    }
    return p_[static_cast<std::size_t>(node)];
  }

 private:
  const SurfaceEvaluator& ev_;
  ElementGrids& g_;
  std::vector<Point3> p_;
  std::vector<char> done_;
};

}  // namespace

TriangleMesh tessellate(const BezierMesh& mesh, const TessellateOptions& opt) {
  if (opt.segments_per_span < 1) throw InvalidInput("tessellate: segments_per_span must be >= 1");
  if (!(opt.chordal_tolerance >= 0) || opt.max_segments_per_span < 1)
    throw InvalidInput("tessellate: the chordal tolerance must be >= 0 and the segment cap >= 1");
  if (!(opt.max_aspect == 0 || opt.max_aspect >= 1))
    throw InvalidInput("tessellate: max_aspect must be 0 (no limit) or >= 1");
  const std::size_t ne = mesh.n_elements();
  std::vector<std::uint32_t> all(ne);
  std::iota(all.begin(), all.end(), 0u);
  const bool adaptive = opt.chordal_tolerance > 0;

  // Segments per element along u and v.
  std::vector<int> ku(ne, opt.segments_per_span), kv(ne, opt.segments_per_span);
  if (adaptive)
    for (std::size_t e = 0; e < ne; ++e) {
      const BezierPatch& q = mesh.element(e).patch;
      // Linear interpolation error of a C2 curve over n segments: <= M / (8 n^2).
      auto need = [&](double m) {
        return std::clamp(static_cast<int>(std::ceil(std::sqrt(m / (8.0 * opt.chordal_tolerance)))),
                          1, opt.max_segments_per_span);
      };
      ku[e] = need(second_difference_bound(q, true));
      kv[e] = need(second_difference_bound(q, false));
    }
  // Cells no longer than max_edge, and no more than max_aspect times longer than wide.
  const double max_edge = opt.max_edge == 0 ? model_size(mesh) / 64 : opt.max_edge;
  std::vector<std::array<double, 2>> len(adaptive ? ne : 0);
  for (std::size_t e = 0; e < len.size(); ++e) len[e] = polygon_lengths(mesh.element(e).patch);
  auto bound_cells = [&] {
    for (std::size_t e = 0; e < ne; ++e) {
      const auto [lu, lv] = len[e];
      auto more = [&](int& n, double want) {
        want = std::ceil(want);
        if (want > n) n = static_cast<int>(std::min<double>(want, opt.max_segments_per_span));
      };
      if (max_edge > 0) {
        more(ku[e], lu / max_edge);
        more(kv[e], lv / max_edge);
      }
      if (opt.max_aspect == 0) continue;
      // Not below max_edge / max_aspect: a sliver (an element between close knots of a CAD
      // NURBS) is thin whatever the count along it, and its nodes are its neighbours' too.
      const double shortest = max_edge > 0 ? max_edge / opt.max_aspect : 0;
      const double cu = lu / ku[e], cv = lv / kv[e];
      if (cu > opt.max_aspect * cv && cv > 0)
        more(ku[e], lu / std::max(opt.max_aspect * cv, shortest));
      if (cv > opt.max_aspect * cu && cu > 0)
        more(kv[e], lv / std::max(opt.max_aspect * cu, shortest));
    }
  };
  if (adaptive) bound_cells();
  SurfaceEvaluator ev(mesh);
  std::vector<LoopNode> loop;

  // The estimate is a bound for polynomial patches only (weights bend the bound, and diagonals
  // see the twist): measure the chord error at the midpoints of every triangle edge a cell will
  // have, and refine the elements where it is exceeded, until it holds.
  std::optional<ElementGrids> measured;  // the grid of the last round, if its counts held
  for (int iter = 0; adaptive && iter < 12; ++iter) {
    ElementGrids& grids = measured.emplace(mesh, ku, kv, all);
    NodePoints at(ev, grids);
    std::vector<double> err_u(ne, 0.0), err_v(ne, 0.0);
    for (std::uint32_t e = 0; e < ne; ++e) {
      auto chord = [&](const Point3& pa, const Point3& pb, double u, double v) {
        return distance(ev.point(SurfaceLocation(e, u, v)), pa + (pb - pa) * 0.5);
      };
      auto edge = [&](const LoopNode& a, const LoopNode& b) {
        return chord(at(a.node), at(b.node), 0.5 * (a.u + b.u), 0.5 * (a.v + b.v));
      };
      for (int b = 0; b < kv[e]; ++b)
        for (int a = 0; a < ku[e]; ++a) {
          grids.cell_loop(e, a, b, loop);
          double eu = 0, ev_ = 0, ed = 0;
          if (loop.size() == 4) {
            eu = std::max(edge(loop[0], loop[1]), edge(loop[3], loop[2]));
            ev_ = std::max(edge(loop[1], loop[2]), edge(loop[0], loop[3]));
            ed = std::max(edge(loop[0], loop[2]), edge(loop[1], loop[3]));
          } else {
            const double uc = (a + 0.5) / ku[e], vc = (b + 0.5) / kv[e];
            const Point3 c = ev.point(SurfaceLocation(e, uc, vc));
            for (std::size_t i = 0; i < loop.size(); ++i) {
              const LoopNode& p = loop[i];
              ed = std::max({ed, edge(p, loop[(i + 1) % loop.size()]),
                             chord(c, at(p.node), 0.5 * (uc + p.u), 0.5 * (vc + p.v))});
            }
          }
          err_u[e] = std::max({err_u[e], eu, ed});
          err_v[e] = std::max({err_v[e], ev_, ed});
        }
    }
    bool ok = true;
    auto grow = [&](int& n, double err) {
      if (err > opt.chordal_tolerance && n < opt.max_segments_per_span) {
        ok = false;
        // Chord error falls with the square of the segment length.
        const double f = std::sqrt(err / opt.chordal_tolerance) * 1.1;
        n = std::min(opt.max_segments_per_span,
                     std::max(n + 1, static_cast<int>(std::ceil(n * f))));
      }
    };
    for (std::size_t e = 0; e < ne; ++e) {
      grow(ku[e], err_u[e]);
      grow(kv[e], err_v[e]);
    }
    if (ok) break;
    measured.reset();
    bound_cells();
  }

  ElementGrids& grids = measured ? *measured : measured.emplace(mesh, ku, kv, all);
  TriangleMesh out;
  auto add_vertex = [&](const SurfaceLocation& l) {
    const auto id = static_cast<std::uint32_t>(out.positions.size());
    out.locations.push_back(l);
    if (mesh.has_chart()) out.params.push_back(mesh.chart_param(l));
    if (opt.curvature) {
      const SurfacePoint sp = ev.evaluate(l);
      out.positions.push_back(sp.p);
      out.normals.push_back(sp.normal);
      out.k1.push_back(sp.k1);
      out.k2.push_back(sp.k2);
    } else {
      const PointNormal pn = ev.point_normal(l);
      out.positions.push_back(pn.p);
      out.normals.push_back(pn.n);
    }
    return id;
  };
  std::vector<std::uint32_t> vertex;  // output vertex of each grid node
  auto vertex_of = [&](int node) {
    if (vertex.size() <= static_cast<std::size_t>(node)) vertex.resize(grids.n_nodes(), UINT32_MAX);
    std::uint32_t& id = vertex[static_cast<std::size_t>(node)];
    if (id == UINT32_MAX) id = add_vertex(grids.location(node));
    return id;
  };
  for (std::uint32_t e = 0; e < ne; ++e)
    for (int b = 0; b < kv[e]; ++b)
      for (int a = 0; a < ku[e]; ++a) {
        grids.cell_loop(e, a, b, loop);
        if (loop.size() == 4) {
          const std::uint32_t v00 = vertex_of(loop[0].node), v10 = vertex_of(loop[1].node),
                              v11 = vertex_of(loop[2].node), v01 = vertex_of(loop[3].node);
          // Split along the shorter diagonal in model space (better triangles on sheared patches).
          const double d0 = distance(out.positions[v00], out.positions[v11]);
          const double d1 = distance(out.positions[v10], out.positions[v01]);
          if (d0 <= d1) {
            out.triangles.push_back({v00, v10, v11});
            out.triangles.push_back({v00, v11, v01});
          } else {
            out.triangles.push_back({v00, v10, v01});
            out.triangles.push_back({v10, v11, v01});
          }
          continue;
        }
        // Vertices of neighbours' grids on its sides: a fan about the cell's centre.
        std::vector<std::uint32_t> ring(loop.size());
        for (std::size_t i = 0; i < loop.size(); ++i) ring[i] = vertex_of(loop[i].node);
        const std::uint32_t c =
            add_vertex(SurfaceLocation(e, (a + 0.5) / ku[e], (b + 0.5) / kv[e]));
        for (std::size_t i = 0; i < ring.size(); ++i)
          out.triangles.push_back({c, ring[i], ring[(i + 1) % ring.size()]});
      }
  return out;
}

}  // namespace loftsman
