#include "loftsman/knots/analysis_suitable.h"

#include <algorithm>

namespace loftsman {

std::vector<TJunctionExtension> t_junction_extensions(const TSpline& ts) {
  const TMesh& m = ts.mesh();
  const Parameterization& p = ts.parameterization();
  std::vector<TJunctionExtension> out;
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    if (m.is_isolated(v) || m.is_boundary(v) || !m.is_t_junction(v)) continue;
    unsigned present = 0;
    m.for_each_outgoing(v, [&](HalfedgeId h) { present |= 1u << static_cast<int>(p.dir(h)); });
    for (int d = 0; d < 4; ++d) {
      if (present & (1u << d)) continue;
      const Dir missing = static_cast<Dir>(d);
      const auto face = cast_ray(m, ts.knots(), ts.face_frames(), p, v, missing);
      const auto edge = cast_ray(m, ts.knots(), ts.face_frames(), p, v, rotate(missing, 2));
      const double a = p.along(v, missing);
      const double far = face[1], back = edge[0];
      out.push_back({v, is_s_dir(missing), p.across(v, missing), std::min({a, far, back}),
                     std::max({a, far, back})});
    }
  }
  return out;
}

AnalysisSuitability check_analysis_suitable(const TSpline& ts) {
  AnalysisSuitability r;
  const auto ext = t_junction_extensions(ts);
  std::vector<const TJunctionExtension*> horizontal, vertical;
  for (const auto& e : ext) (e.along_s ? horizontal : vertical).push_back(&e);
  // Vertical extensions sorted by their s: each horizontal one looks only at those in its range.
  std::sort(vertical.begin(), vertical.end(),
            [](auto* a, auto* b) { return a->across < b->across; });
  for (const TJunctionExtension* h : horizontal) {
    auto it = std::lower_bound(vertical.begin(), vertical.end(), h->from,
                               [](const TJunctionExtension* v, double x) { return v->across < x; });
    for (; it != vertical.end() && (*it)->across <= h->to; ++it)
      if ((*it)->from <= h->across && h->across <= (*it)->to)
        r.crossings.push_back({h->t_junction, (*it)->t_junction});
  }
  r.suitable = r.crossings.empty();
  return r;
}

}  // namespace loftsman
