#include "loftsman/hull/stability.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/hull/patch_geometry.h"

namespace loftsman {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string fmt(double v) {
  return format_g(v, 6);
}

// The integrals of one waterplane (h along e from (x_ref, 0, 0), trim, heel), as a state.
class Floater {
 public:
  Floater(const HullModel& hull, const StabilityOptions& o) : hull_(hull), o_(o) {
    x_ref_ = o.x_ref ? *o.x_ref : 0.5 * (hull.box_min().x + hull.box_max().x);
  }

  FloatingState evaluate(double h, double trim_deg, double heel_deg) {
    const double th = trim_deg * kDeg, ph = heel_deg * kDeg;
    const double st = trim_deg == 0 ? 0.0 : std::sin(th), ct = std::cos(th);
    const double sp = heel_deg == 0 ? 0.0 : std::sin(ph), cp = std::cos(ph);
    Waterplane w;
    w.e = {st, ct * sp, ct * cp};
    w.xi = {ct, -st * sp, -st * cp};
    w.eta = {0, cp, -sp};
    w.ref = Point3{x_ref_, 0, 0} + w.e * h;
    const WettedIntegrals I = wetted_integrals(hull_, w, o_.hydrostatics);
    ++count_;
    FloatingState s;
    s.heel_deg = heel_deg;
    s.trim_deg = trim_deg;
    s.h = h;
    s.draft = std::abs(w.e.z) > 1e-12 ? h / w.e.z : std::numeric_limits<double>::quiet_NaN();
    s.volume = I.volume;
    s.waterplane = w;
    s.awp = I.awp;
    s.b = I.volume > 0 ? w.ref + I.moment / I.volume : w.ref;
    // Wholly under or wholly dry, Awp is rounding only: no waterplane to check or divide by.
    if (I.awp > 1e-10 * hull_.size() * hull_.size() && I.volume > 0) {
      const double yc = I.w_eta / I.awp;
      s.bmt = (I.w_etaeta - I.awp * yc * yc) / I.volume;
      s.closure_error = norm(I.normal_sum - w.e * dot(w.e, I.normal_sum)) / I.awp;
      const double tol = o_.hydrostatics.closure_tolerance;
      if (tol >= 0 && s.closure_error > tol)
        throw InvalidModel(
            "stability: the surfaces do not close the hull below the waterplane at "
            "heel " +
            fmt(heel_deg) + " deg, trim " + fmt(trim_deg) + " deg (closure error " +
            fmt(s.closure_error) +
            "); large angles need a closed hull: add the deck (and transom)");
    }
    s.iterations = count_;
    return s;
  }

  // [h_lo, h_hi]: the plane offsets at which the hull's box is just dry / just under.
  std::array<double, 2> h_range(double trim_deg, double heel_deg) const {
    const double th = trim_deg * kDeg, ph = heel_deg * kDeg;
    const Vec3 e{std::sin(th), std::cos(th) * std::sin(ph), std::cos(th) * std::cos(ph)};
    const Point3 lo = hull_.box_min(), hi = hull_.box_max();
    double a = 1e300, b = -1e300;
    for (int k = 0; k < 8; ++k) {
      const Point3 p{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
      const double d = dot(e, p - Point3{x_ref_, 0, 0});
      a = std::min(a, d);
      b = std::max(b, d);
    }
    return {a, b};
  }

  // Newton on h (dV/dh = Awp), safeguarded by the bracket, at fixed trim and heel.
  // guess: a start for h, NaN for none.
  FloatingState sink(double volume, double trim_deg, double heel_deg,
                     double guess = std::numeric_limits<double>::quiet_NaN()) {
    auto [lo, hi] = h_range(trim_deg, heel_deg);
    const double pad = 1e-9 * (hi - lo);
    lo -= pad;
    hi += pad;
    double h = guess > lo && guess < hi ? guess : 0.5 * (lo + hi);
    const double tol = o_.volume_tolerance * volume;
    for (int it = 0; it < o_.max_iterations; ++it) {
      FloatingState s = evaluate(h, trim_deg, heel_deg);
      const double f = s.volume - volume;
      if (std::abs(f) <= tol) return s;
      if (f < 0)
        lo = h;
      else
        hi = h;
      double next = s.awp > 0 ? h - f / s.awp : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      // Converged to rounding (the volume cannot get closer than its quadrature's last bits).
      if (std::abs(next - h) <= 1e-15 * hull_.size() || hi - lo <= 1e-15 * hull_.size()) return s;
      h = next;
    }
    throw Error("stability: the draft did not converge at heel " + fmt(heel_deg) + " deg");
  }

  double total_volume() {
    const auto r = h_range(0, 0);
    return evaluate(r[1] + 1e-6 * (r[1] - r[0]), 0, 0).volume;
  }

  const HullModel& hull() const { return hull_; }
  const StabilityOptions& options() const { return o_; }
  double x_ref() const { return x_ref_; }

 private:
  const HullModel& hull_;
  const StabilityOptions& o_;
  double x_ref_ = 0;
  int count_ = 0;
};

void check_volume(Floater& f, double volume) {
  if (!(volume > 0)) throw InvalidInput("stability: the displacement must be positive");
  // The whole hull's volume bounds what it can displace; a hull open above the water (no deck)
  // has no whole volume, and the draft search then says when a volume is out of its reach.
  double total = 0;
  try {
    total = f.total_volume();
  } catch (const InvalidModel&) {
    return;
  }
  if (!(volume < total))
    throw InvalidInput("stability: the displaced volume " + fmt(volume) +
                       " is not less than the volume of the whole hull " + fmt(total));
}

void check_heel(double heel_deg) {
  if (!(heel_deg > -180 && heel_deg <= 180))
    throw InvalidInput("stability: heel must be in (-180, 180] degrees");
}

// Free trim: secant on the trim for (G - B) . xi = 0, the draft solved at each trim.
FloatingState float_free_trim(Floater& f, double volume, double heel_deg, const Point3& g) {
  const StabilityOptions& o = f.options();
  const double size = f.hull().size();
  auto residual = [&](const FloatingState& s) { return dot(g - s.b, s.waterplane.xi) / size; };
  double t0 = o.trim_deg, t1 = o.trim_deg + 0.5;
  FloatingState s0 = f.sink(volume, t0, heel_deg);
  double r0 = residual(s0);
  if (std::abs(r0) <= o.trim_tolerance) return s0;
  FloatingState s1 = f.sink(volume, t1, heel_deg, s0.h);
  double r1 = residual(s1);
  for (int it = 0; it < o.max_iterations; ++it) {
    if (std::abs(r1) <= o.trim_tolerance) return s1;
    if (r1 == r0) break;
    double t2 = t1 - r1 * (t1 - t0) / (r1 - r0);
    t2 = std::clamp(t2, t1 - 20.0, t1 + 20.0);
    if (!(std::abs(t2) < 89)) t2 = 0.5 * t1;
    t0 = t1;
    r0 = r1;
    t1 = t2;
    s1 = f.sink(volume, t1, heel_deg, s1.h);
    r1 = residual(s1);
  }
  throw Error("stability: the free trim did not converge at heel " + fmt(heel_deg) + " deg");
}

FloatingState float_state(Floater& f, double volume, double heel_deg,
                          const std::optional<Point3>& g,
                          double guess = std::numeric_limits<double>::quiet_NaN()) {
  if (f.options().free_trim) {
    if (!g) throw InvalidInput("stability: free trim needs the centre of gravity");
    return float_free_trim(f, volume, heel_deg, *g);
  }
  return f.sink(volume, f.options().trim_deg, heel_deg, guess);
}

// GZ at each heel, the draft (and trim) solved from the previous heel's when close.
std::vector<GzPoint> gz_points(Floater& f, double volume, const StabilityCondition& c,
                               std::span<const double> heels_deg) {
  const StabilityOptions& o = f.options();
  std::vector<GzPoint> out;
  double guess = std::numeric_limits<double>::quiet_NaN();
  double last_heel = 0;
  for (double heel : heels_deg) {
    check_heel(heel);
    const double start =
        std::abs(heel - last_heel) <= 10 ? guess : std::numeric_limits<double>::quiet_NaN();
    const FloatingState s = float_state(f, volume, heel, c.g, start);
    GzPoint p;
    p.heel_deg = heel;
    p.state = s;
    const Vec3& eta = s.waterplane.eta;
    p.gz = dot(c.g - s.b, eta) - o.free_surface_correction * std::sin(heel * kDeg);
    p.kn = dot(Point3{s.b.x, 0, 0} - s.b, eta);
    out.push_back(p);
    guess = s.h;
    last_heel = heel;
  }
  return out;
}

double lever(const GzPoint& p, bool port) {
  return port ? -p.gz : p.gz;
}

}  // namespace

double volume_of(double displacement, const HydrostaticsOptions& o) {
  const double s = o.metres_per_unit;
  return displacement / (o.density * s * s * s);
}

FloatingState float_at_heel(const HullModel& hull, double volume, double heel_deg,
                            const std::optional<Point3>& g, const StabilityOptions& options) {
  check_heel(heel_deg);
  Floater f(hull, options);
  check_volume(f, volume);
  return float_state(f, volume, heel_deg, g);
}

FloatingState free_equilibrium(const HullModel& hull, double volume, const Point3& g,
                               const StabilityOptions& options, double start_heel_deg,
                               double start_trim_deg) {
  Floater f(hull, options);
  check_volume(f, volume);
  const double size = hull.size();
  auto residual = [&](const FloatingState& s) {
    const Vec3 d = g - s.b;
    return std::array<double, 2>{dot(d, s.waterplane.xi) / size, dot(d, s.waterplane.eta) / size};
  };
  double th = start_trim_deg, ph = start_heel_deg;
  FloatingState s = f.sink(volume, th, ph);
  std::array<double, 2> r = residual(s);
  const double step = 1e-4;  // degrees, for the finite-difference Jacobian
  for (int it = 0; it < options.max_iterations; ++it) {
    if (std::abs(r[0]) <= options.trim_tolerance && std::abs(r[1]) <= options.trim_tolerance)
      return s;
    const FloatingState st = f.sink(volume, th + step, ph, s.h);
    const FloatingState sp = f.sink(volume, th, ph + step, s.h);
    const std::array<double, 2> rt = residual(st), rp = residual(sp);
    const double a = (rt[0] - r[0]) / step, c = (rt[1] - r[1]) / step;
    const double b = (rp[0] - r[0]) / step, d = (rp[1] - r[1]) / step;
    const double det = a * d - b * c;
    if (!(std::abs(det) > 0)) break;
    double dth = -(d * r[0] - b * r[1]) / det, dph = -(-c * r[0] + a * r[1]) / det;
    const double big = std::max(std::abs(dth), std::abs(dph));
    if (big > 10) {
      dth *= 10 / big;
      dph *= 10 / big;
    }
    // Backtrack while the residual grows.
    double lam = 1;
    for (int k = 0; k < 20; ++k) {
      const FloatingState n = f.sink(volume, th + lam * dth, ph + lam * dph, s.h);
      const std::array<double, 2> rn = residual(n);
      if (std::hypot(rn[0], rn[1]) < std::hypot(r[0], r[1]) || k == 19) {
        th += lam * dth;
        ph += lam * dph;
        s = n;
        r = rn;
        break;
      }
      lam *= 0.5;
    }
    if (!(std::abs(th) < 89) || !(std::abs(ph) < 179)) break;
  }
  throw Error("stability: no equilibrium found (trim " + fmt(th) + " deg, heel " + fmt(ph) +
              " deg)");
}

std::vector<GzPoint> gz_curve(const HullModel& hull, const StabilityCondition& c,
                              std::span<const double> heels_deg, const StabilityOptions& o) {
  Floater f(hull, o);
  const double volume = volume_of(c.displacement, o.hydrostatics);
  check_volume(f, volume);
  return gz_points(f, volume, c, heels_deg);
}

CrossCurves cross_curves(const HullModel& hull, std::span<const double> displacements,
                         std::span<const double> heels_deg, const StabilityOptions& o, double lcg) {
  CrossCurves cc;
  cc.displacements.assign(displacements.begin(), displacements.end());
  cc.heels_deg.assign(heels_deg.begin(), heels_deg.end());
  for (double d : displacements) {
    const std::vector<GzPoint> gz = gz_curve(hull, {d, {lcg, 0, 0}}, heels_deg, o);
    std::vector<double> row;
    for (const GzPoint& p : gz) row.push_back(p.kn);
    cc.kn.push_back(row);
  }
  return cc;
}

StabilityAssessment assess_intact_stability(const HullModel& hull, const StabilityCondition& c,
                                            const StabilityOptions& o, const CriteriaOptions& co) {
  if (!(co.step_deg > 0) || !(co.max_heel_deg > 40) || !(co.max_heel_deg <= 180))
    throw InvalidInput("stability criteria: need step_deg > 0 and max_heel_deg in (40, 180]");
  const bool port = co.to_port;
  const double sgn = port ? -1.0 : 1.0, m = o.hydrostatics.metres_per_unit;
  Floater f(hull, o);
  const double volume = volume_of(c.displacement, o.hydrostatics);
  check_volume(f, volume);
  auto gz_at = [&](double deg) {
    const double h[1] = {sgn * deg};
    return lever(gz_points(f, volume, c, h)[0], port) * m;
  };
  StabilityAssessment a;
  // The sampled curve.
  std::vector<double> heels;
  const int n = static_cast<int>(std::ceil(co.max_heel_deg / co.step_deg - 1e-9));
  for (int k = 0; k <= n; ++k) heels.push_back(sgn * std::min(co.max_heel_deg, k * co.step_deg));
  a.curve = gz_points(f, volume, c, heels);
  // GM0 at the upright equilibrium (B - G) . e + BMt - GG'.
  const FloatingState& up = a.curve.front().state;
  a.gm0 = (dot(up.b - c.g, up.waterplane.e) + up.bmt - o.free_surface_correction) * m;
  // Areas by adaptive Gauss-Legendre: 5-degree pieces, each halved while the halves' sum differs
  // from the whole by more than the tolerance (GZ has kinks in curvature where the deck edge goes
  // under or the bilge comes out; elsewhere it is smooth and one level suffices).
  const double limit = std::min(40.0, co.downflooding_deg.value_or(40.0));
  const GaussRule& gr = gauss_legendre(co.gauss_points);
  auto rule = [&](double from, double to) {
    std::vector<double> hs;
    for (double x : gr.x) hs.push_back(sgn * (from + (to - from) * x));
    const std::vector<GzPoint> pts = gz_points(f, volume, c, hs);
    double s = 0;
    for (std::size_t k = 0; k < pts.size(); ++k)
      s += (to - from) * gr.w[k] * kDeg * lever(pts[k], port) * m;
    return s;
  };
  std::function<double(double, double, double, int)> adapt = [&](double from, double to,
                                                                 double whole, int depth) {
    const double mid = 0.5 * (from + to);
    const double left = rule(from, mid), right = rule(mid, to);
    // The tolerance is absolute, but never below the rounding of GZ itself (about 1e-12 of it): on
    // a large hull (GZ ~10 m) 1e-11 m rad cannot be met, and every piece would be halved to the
    // depth limit (a 90 m catamaran took 10,000 equilibrium solves).
    const double tol = std::max(co.area_tolerance, 1e-10 * std::abs(left + right));
    if (std::abs(left + right - whole) <= tol || depth >= 12) return left + right;
    return adapt(from, mid, left, depth + 1) + adapt(mid, to, right, depth + 1);
  };
  auto area = [&](double from, double to) {
    std::vector<double> cuts{from};
    for (double x = 5 * std::floor(from / 5) + 5; x < to - 1e-12; x += 5)
      if (x > from + 1e-12) cuts.push_back(x);
    cuts.push_back(to);
    double s = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
      s += adapt(cuts[k], cuts[k + 1], rule(cuts[k], cuts[k + 1]), 0);
    return s;
  };
  const double a30 = area(0, 30), a40 = area(0, limit);
  const double a3040 = limit > 30 ? a40 - a30 : 0.0;
  // Maximum: the best sample refined by golden section between its neighbours.
  std::size_t best = 0;
  for (std::size_t k = 1; k < a.curve.size(); ++k)
    if (lever(a.curve[k], port) > lever(a.curve[best], port)) best = k;
  auto golden = [&](double lo, double hi) {
    const double r = 0.5 * (std::sqrt(5.0) - 1);
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = gz_at(x1), f2 = gz_at(x2);
    while (hi - lo > 1e-6) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + r * (hi - lo);
        f2 = gz_at(x2);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - r * (hi - lo);
        f1 = gz_at(x1);
      }
    }
    const double x = 0.5 * (lo + hi);
    return std::array<double, 2>{x, gz_at(x)};
  };
  auto abs_heel = [&](std::size_t k) { return std::abs(a.curve[k].heel_deg); };
  if (best > 0 && best + 1 < a.curve.size()) {
    const auto mx = golden(abs_heel(best - 1), abs_heel(best + 1));
    a.max_gz_deg = mx[0];
    a.max_gz = mx[1];
  } else {
    a.max_gz_deg = abs_heel(best);
    a.max_gz = lever(a.curve[best], port) * m;
  }
  // Largest GZ at or beyond 30 deg.
  double gz30 = gz_at(30), gz30_deg = 30;
  if (a.max_gz_deg >= 30) {
    gz30 = a.max_gz;
    gz30_deg = a.max_gz_deg;
  } else {
    std::size_t b30 = a.curve.size();
    for (std::size_t k = 0; k < a.curve.size(); ++k)
      if (abs_heel(k) > 30 &&
          (b30 == a.curve.size() || lever(a.curve[k], port) > lever(a.curve[b30], port)))
        b30 = k;
    if (b30 < a.curve.size() && lever(a.curve[b30], port) * m > gz30) {
      if (b30 + 1 < a.curve.size()) {
        const auto mx = golden(abs_heel(b30 - 1), abs_heel(b30 + 1));
        if (mx[1] > gz30) {
          gz30 = mx[1];
          gz30_deg = mx[0];
        }
      } else {
        gz30 = lever(a.curve[b30], port) * m;
        gz30_deg = abs_heel(b30);
      }
    }
  }
  (void)gz30_deg;
  // Vanishing angle: the first sign change after the maximum, by bisection.
  for (std::size_t k = best; k + 1 < a.curve.size(); ++k) {
    const double f0 = lever(a.curve[k], port), f1 = lever(a.curve[k + 1], port);
    if (f0 > 0 && f1 <= 0) {
      double lo = abs_heel(k), hi = abs_heel(k + 1);
      while (hi - lo > 1e-8) {
        const double mid = 0.5 * (lo + hi);
        (gz_at(mid) > 0 ? lo : hi) = mid;
      }
      a.vanishing_deg = 0.5 * (lo + hi);
      break;
    }
  }
  const std::string lim = limit < 40 ? "theta_f " + fmt(limit) + " deg" : "40 deg";
  auto add = [&](std::string name, std::string unit, double v, double req) {
    a.criteria.push_back({std::move(name), std::move(unit), v, req, v >= req});
  };
  add("2.2.1 area under GZ 0-30 deg", "m rad", a30, 0.055);
  add("2.2.1 area under GZ 0-" + lim, "m rad", a40, 0.09);
  add("2.2.1 area under GZ 30-" + lim, "m rad", a3040, 0.03);
  add("2.2.2 GZ at an angle >= 30 deg", "m", gz30, 0.20);
  add("2.2.3 angle of maximum GZ", "deg", a.max_gz_deg, 25);
  add("2.2.4 initial GM0", "m", a.gm0, 0.15);
  a.pass =
      std::all_of(a.criteria.begin(), a.criteria.end(), [](const Criterion& k) { return k.pass; });
  return a;
}

}  // namespace loftsman
