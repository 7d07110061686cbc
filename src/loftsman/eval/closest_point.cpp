#include "loftsman/eval/closest_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

double squared(const Vec3& v) {
  return dot(v, v);
}

}  // namespace

FootPoint closest_point_from(const SurfaceEvaluator& ev, const Point3& q, Param start,
                             int iterations) {
  const ParamBox b = ev.bounds();
  Param p = b.clamp(start);
  SurfaceDerivatives d = ev.derivatives(p);
  double dist2 = squared(d.p - q);
  for (int it = 0; it < iterations; ++it) {
    const Vec3 r = d.p - q;
    // Gradient and Hessian of |S - q|^2 / 2.
    const double gs = dot(r, d.ds), gt = dot(r, d.dt);
    const double hss = dot(d.ds, d.ds) + dot(r, d.dss), hst = dot(d.ds, d.dt) + dot(r, d.dst),
                 htt = dot(d.dt, d.dt) + dot(r, d.dtt);
    double det = hss * htt - hst * hst, ds, dt;
    if (det > 0 && hss > 0) {
      ds = -(htt * gs - hst * gt) / det;
      dt = -(hss * gt - hst * gs) / det;
    } else {  // not convex here: the Gauss-Newton step (first derivatives only)
      const double a = dot(d.ds, d.ds), c = dot(d.dt, d.dt), m = dot(d.ds, d.dt);
      det = a * c - m * m;
      if (!(det > 0)) break;
      ds = -(c * gs - m * gt) / det;
      dt = -(a * gt - m * gs) / det;
    }
    // Damped: halve the step until the distance does not grow.
    bool improved = false;
    for (int h = 0; h < 30; ++h) {
      const Param n = b.clamp({p.s + ds, p.t + dt});
      const SurfaceDerivatives dn = ev.derivatives(n);
      const double n2 = squared(dn.p - q);
      if (n2 <= dist2) {
        const bool moved = n.s != p.s || n.t != p.t;
        p = n;
        d = dn;
        dist2 = n2;
        improved = moved;
        break;
      }
      ds *= 0.5;
      dt *= 0.5;
    }
    if (!improved) break;
    const double span = std::max(b.width(), b.height());
    if (std::abs(ds) + std::abs(dt) < 1e-15 * span) break;
  }
  return {p, d.p, std::sqrt(dist2)};
}

FootPoint closest_point(const BezierMesh& mesh, const SurfaceEvaluator& ev, const Point3& q,
                        int samples) {
  if (!mesh.has_chart())
    throw InvalidInput(
        "closest_point: the surface has no global (s, t) chart (it has star points)");
  double best = std::numeric_limits<double>::infinity();
  Param start = {mesh.bounds().s0, mesh.bounds().t0};
  for (std::size_t e = 0; e < mesh.n_elements(); ++e) {
    const ParamBox& b = mesh.boxes()[e];
    for (int i = 0; i < samples; ++i)
      for (int j = 0; j < samples; ++j) {
        const Param p{b.s0 + b.width() * (i + 0.5) / samples,
                      b.t0 + b.height() * (j + 0.5) / samples};
        const double d = squared(ev.point(p) - q);
        if (d < best) {
          best = d;
          start = p;
        }
      }
  }
  return closest_point_from(ev, q, start);
}

}  // namespace loftsman
