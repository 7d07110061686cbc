#include "loftsman/eval/differential.h"

#include <algorithm>
#include <cmath>

#include "loftsman/core/tolerances.h"

namespace loftsman {
namespace {
Vec3 xyz(const HPoint& h) {
  return {h.x, h.y, h.z};
}
}  // namespace

SurfaceDerivatives rational_derivatives(const HomogeneousJet& h) {
  // S = A / W with A the xyz part and W the weight part; quotient rule up to second order.
  const double W = h.d[0].w, Ws = h.d[1].w, Wt = h.d[2].w, Wss = h.d[3].w, Wst = h.d[4].w,
               Wtt = h.d[5].w;
  const Vec3 S = xyz(h.d[0]) / W;
  const Vec3 Ss = (xyz(h.d[1]) - Ws * S) / W;
  const Vec3 St = (xyz(h.d[2]) - Wt * S) / W;
  const Vec3 Sss = (xyz(h.d[3]) - 2.0 * Ws * Ss - Wss * S) / W;
  const Vec3 Sst = (xyz(h.d[4]) - Ws * St - Wt * Ss - Wst * S) / W;
  const Vec3 Stt = (xyz(h.d[5]) - 2.0 * Wt * St - Wtt * S) / W;
  return {Point3(S.x, S.y, S.z), Ss, St, Sss, Sst, Stt};
}

SurfacePoint differential_geometry(const SurfaceDerivatives& d, std::array<double, 2> into) {
  SurfacePoint sp;
  sp.p = d.p;
  sp.ds = d.ds;
  sp.dt = d.dt;
  sp.dss = d.dss;
  sp.dst = d.dst;
  sp.dtt = d.dtt;
  const Vec3 n = cross(d.ds, d.dt);
  const double len = norm(n);
  const double scale = std::max(dot(d.ds, d.ds), dot(d.dt, d.dt));
  if (!(len > tol::kSingularRelative * scale)) {
    sp.regular = false;
    const double a = into[0], b = into[1];
    const Vec3 m =
        a * a * cross(d.dss, d.dst) + a * b * cross(d.dss, d.dtt) + b * b * cross(d.dst, d.dtt);
    const double second = std::max({dot(d.dss, d.dss), dot(d.dst, d.dst), dot(d.dtt, d.dtt)});
    if (norm(m) > tol::kSingularRelative * second) sp.normal = Normal3(m / norm(m));
    return sp;
  }
  const Vec3 u = n / len;
  sp.normal = Normal3(u);
  // First (E, F, G) and second (L, M, N) fundamental forms; the shape operator W = I^-1 II.
  const double E = dot(d.ds, d.ds), F = dot(d.ds, d.dt), G = dot(d.dt, d.dt);
  const double L = dot(d.dss, u), M = dot(d.dst, u), N = dot(d.dtt, u);
  const double det = E * G - F * F;
  const double w11 = (G * L - F * M) / det, w12 = (G * M - F * N) / det;
  const double w21 = (E * M - F * L) / det, w22 = (E * N - F * M) / det;
  sp.gaussian = w11 * w22 - w12 * w21;
  sp.mean = 0.5 * (w11 + w22);
  // Eigenvalues of W from its own entries: the discriminant is exactly 0 at an umbilic, where
  // H +- sqrt(H^2 - K) would cancel catastrophically.
  const double half = 0.5 * (w11 - w22);
  const double disc = std::sqrt(std::max(0.0, half * half + w12 * w21));
  sp.k1 = sp.mean + disc;
  sp.k2 = sp.mean - disc;
  return sp;
}

}  // namespace loftsman
