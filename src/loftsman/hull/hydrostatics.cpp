#include "loftsman/hull/hydrostatics.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Evaluators of the hull's surfaces, and helpers that work on hull branches in hull coordinates.
struct HullEval {
  explicit HullEval(const HullModel& h) : hull(h) {
    for (std::size_t i = 0; i < h.n_surfaces(); ++i) ev.emplace_back(h.mesh(i));
  }
  const HullModel& hull;
  std::vector<SurfaceEvaluator> ev;
};

Vec3 flip(const Vec3& v) {
  return {v.x, -v.y, v.z};
}
Point3 flip(const Point3& p) {
  return {p.x, -p.y, p.z};
}
Plane flip(const Plane& p) {
  return {flip(p.n), p.d};
}

// The branch in its own surface's coordinates (undo the mirror).
SectionBranch own_coordinates(const HullBranch& hb) {
  SectionBranch b = hb.branch;
  if (hb.mirrored)
    for (SectionPoint& sp : b.points) sp.p.y = -sp.p.y;
  return b;
}

// Integral of f(p, dp/dl) along a branch in hull coordinates, signed so that the branch runs
// counter-clockwise about the unit normal m of its plane: the hull's outward normal points out of
// the section region to the right of the tangent, (T x m) . n > 0.
double oriented_integral(const HullEval& he, const Plane& plane, const Vec3& m,
                         const HullBranch& hb,
                         const std::function<double(const Point3&, const Vec3&)>& f, int n) {
  const SectionBranch& b = hb.branch;
  if (b.points.size() < 2) return 0;
  const SurfaceEvaluator& ev = he.ev[hb.surface];
  const double sigma = he.hull.orientation(hb.surface);
  // Orientation from the longest segment's midpoint.
  std::size_t best = 0;
  double blen = -1;
  const std::size_t nseg = b.closed ? b.points.size() : b.points.size() - 1;
  for (std::size_t k = 0; k < nseg; ++k) {
    const double l = distance(b.points[k].p, b.points[(k + 1) % b.points.size()].p);
    if (l > blen) {
      blen = l;
      best = k;
    }
  }
  if (!(blen > 0)) return 0;
  const SectionPoint& pa = b.points[best];
  const SectionPoint& pb = b.points[(best + 1) % b.points.size()];
  const SurfaceDerivatives d = ev.derivatives(between(pa, pb, 0.5));
  Vec3 nout = cross(d.ds, d.dt) * sigma;
  if (hb.mirrored) nout = flip(nout);
  const double sign = dot(cross(pb.p - pa.p, m), nout) >= 0 ? 1.0 : -1.0;
  const SectionBranch own = own_coordinates(hb);
  const Plane own_plane = hb.mirrored ? flip(plane) : plane;
  const double v = integrate_along(
      ev, own_plane, own,
      [&](const Point3& p, const Vec3& dp) {
        return hb.mirrored ? f(flip(p), flip(dp)) : f(p, dp);
      },
      n);
  return sign * v;
}

double extreme_along(const HullEval& he, const Plane& plane, const HullBranch& hb,
                     const Vec3& dir) {
  const SectionBranch own = own_coordinates(hb);
  if (own.points.empty()) return -1e300;
  const SectionPoint sp = extreme_point(he.ev[hb.surface], hb.mirrored ? flip(plane) : plane, own,
                                        hb.mirrored ? flip(dir) : dir);
  return dot(hb.mirrored ? flip(dir) : dir, sp.p.as_vec());
}

// [min, max] of dot(dir, p) over the branches of the hull's section by the plane.
std::array<double, 2> extent(const HullEval& he, const Plane& plane,
                             const std::vector<HullBranch>& branches, const Vec3& dir) {
  double lo = 1e300, hi = -1e300;
  for (const HullBranch& hb : branches) {
    if (hb.branch.points.empty()) continue;
    hi = std::max(hi, extreme_along(he, plane, hb, dir));
    lo = std::min(lo, -extreme_along(he, plane, hb, -dir));
  }
  return {lo, hi};
}

void check_condition(const FloatingCondition& c) {
  if (!(c.draft >= 0)) throw InvalidInput("hydrostatics: the draft must be >= 0");
  if (!(std::abs(c.trim_deg) < 90) || !(std::abs(c.heel_deg) < 90))
    throw InvalidInput("hydrostatics: trim and heel must be within (-90, 90) degrees");
}

// even_keel: the section by z = draft when already computed.
Perpendiculars perpendiculars(const HullEval& he, const FloatingCondition& c,
                              const HydrostaticsOptions& o,
                              const std::vector<HullBranch>* even_keel = nullptr) {
  if (o.perpendiculars) return *o.perpendiculars;
  const Plane z = plane_z(c.draft);
  const auto ext =
      extent(he, z, even_keel ? *even_keel : hull_section(he.hull, z, o.sections), {1, 0, 0});
  if (!(ext[1] >= ext[0]))
    throw InvalidModel("hydrostatics: the hull does not meet the even-keel waterplane z = " +
                       std::to_string(c.draft) + "; give the perpendiculars");
  return {ext[0], ext[1]};
}

}  // namespace

Waterplane waterplane(const FloatingCondition& c, double x_ref) {
  const double th = c.trim_deg * kDeg, ph = c.heel_deg * kDeg;
  Waterplane w;
  w.ref = {x_ref, 0, c.draft};
  w.e = {std::sin(th), std::cos(th) * std::sin(ph), std::cos(th) * std::cos(ph)};
  // Exact zeros for the upright case keep the symmetric shortcut exact.
  if (c.heel_deg == 0) w.e.y = 0;
  if (c.trim_deg == 0) w.e.x = 0;
  const Vec3 x = Vec3(1, 0, 0) - w.e * w.e.x;
  w.xi = x / norm(x);
  w.eta = cross(w.e, w.xi);
  return w;
}

double station_area(const HullModel& hull, const Waterplane& w, double x,
                    const HydrostaticsOptions& o) {
  HullEval he(hull);
  const Plane station = plane_x(x);
  const Plane water = w.plane();
  const Vec3 m{1, 0, 0};
  Vec3 a = cross(m, w.e);
  if (!(norm(a) > 0)) throw InvalidInput("station_area: the waterplane is parallel to the station");
  a = a / norm(a);
  const double eb = dot(w.e, cross(m, a));
  auto zeta = [&](const Point3& p) { return dot(w.e, p - w.ref); };
  const double tol = o.sections.tolerance * hull.size();
  double area = 0;
  for (const HullBranch& hb : hull_section(hull, station, o.sections)) {
    const SectionBranch& b = hb.branch;
    const std::size_t np = b.points.size();
    if (np < 2) continue;
    // Pieces of the branch below the waterplane, cut at the exact crossings.
    const SurfaceEvaluator& ev = he.ev[hb.surface];
    auto crossing = [&](const SectionPoint& p, const SectionPoint& q) {
      const double zp = zeta(p.p), zq = zeta(q.p), f = zp / (zp - zq);
      const SurfaceLocation guess = between(p, q, f);
      SectionPoint r;
      const Plane st = hb.mirrored ? flip(station) : station,
                  wa = hb.mirrored ? flip(water) : water;
      if (!intersect_two_planes(ev, st, wa, guess, r, tol))
        r = {p.p + (q.p - p.p) * f, guess};
      else if (hb.mirrored)
        r.p.y = -r.p.y;
      return r;
    };
    std::size_t start = 0;
    if (b.closed) {
      while (start < np && zeta(b.points[start].p) < 0) ++start;
      if (start == np) {  // all below water: the whole loop
        area -= oriented_integral(
                    he, station, m, hb,
                    [&](const Point3& p, const Vec3& dp) { return zeta(p) * dot(a, dp); },
                    o.gauss_points) /
                eb;
        continue;
      }
    }
    const std::size_t count = b.closed ? np + 1 : np;
    HullBranch piece{hb.surface, hb.mirrored, {}};
    auto flush = [&]() {
      if (piece.branch.points.size() >= 2)
        area -= oriented_integral(
                    he, station, m, piece,
                    [&](const Point3& p, const Vec3& dp) { return zeta(p) * dot(a, dp); },
                    o.gauss_points) /
                eb;
      piece.branch.points.clear();
    };
    for (std::size_t k = 0; k < count; ++k) {
      const SectionPoint& cur = b.points[(start + k) % np];
      const bool wet = zeta(cur.p) < 0;
      if (k > 0) {
        const SectionPoint& prev = b.points[(start + k - 1) % np];
        const bool pwet = zeta(prev.p) < 0;
        if (wet != pwet) {
          piece.branch.points.push_back(crossing(prev, cur));
          if (!wet) flush();
        }
      }
      if (wet) piece.branch.points.push_back(cur);
    }
    flush();
  }
  return area;
}

WaterlineMoments waterline_moments(const HullModel& hull, const Waterplane& w,
                                   const HydrostaticsOptions& o) {
  HullEval he(hull);
  const Plane water = w.plane();
  WaterlineMoments r;
  auto xi = [&](const Point3& p) { return dot(w.xi, p - w.ref); };
  auto eta = [&](const Point3& p) { return dot(w.eta, p - w.ref); };
  for (const HullBranch& hb : hull_section(hull, water, o.sections)) {
    auto form = [&](auto g) {
      return -oriented_integral(
          he, water, w.e, hb, [&](const Point3& p, const Vec3& dp) { return g(p) * dot(w.xi, dp); },
          o.gauss_points);
    };
    r.awp += form([&](const Point3& p) { return eta(p); });
    r.w_xi += form([&](const Point3& p) { return xi(p) * eta(p); });
    r.w_eta += form([&](const Point3& p) { return 0.5 * eta(p) * eta(p); });
    r.w_xixi += form([&](const Point3& p) { return xi(p) * xi(p) * eta(p); });
    r.w_etaeta += form([&](const Point3& p) { return eta(p) * eta(p) * eta(p) / 3; });
  }
  return r;
}

Hydrostatics hydrostatics(const HullModel& hull, const FloatingCondition& c,
                          const HydrostaticsOptions& o) {
  check_condition(c);
  HullEval he(hull);
  // Upright, the waterline is the even-keel section that gives the default perpendiculars.
  const bool upright = c.trim_deg == 0 && c.heel_deg == 0;
  std::vector<HullBranch> waterline;
  if (upright) waterline = hull_section(hull, plane_z(c.draft), o.sections);
  const Perpendiculars pp = perpendiculars(he, c, o, upright ? &waterline : nullptr);
  Hydrostatics h;
  h.draft = c.draft;
  h.trim = c.trim_deg;
  h.heel = c.heel_deg;
  h.x_ref = 0.5 * (pp.x_ap + pp.x_fp);
  h.lpp = pp.x_fp - pp.x_ap;
  const Waterplane w = waterplane(c, h.x_ref);
  const WettedIntegrals I = wetted_integrals(hull, w, o);
  if (!(I.volume > 0) || !(I.awp > 0))
    throw InvalidModel("hydrostatics: nothing of the hull is below the waterplane at draft " +
                       std::to_string(c.draft));
  h.closure_error = norm(I.normal_sum - w.e * dot(w.e, I.normal_sum)) / I.awp;
  if (o.closure_tolerance >= 0 && h.closure_error > o.closure_tolerance)
    throw InvalidModel(
        "hydrostatics: the surfaces do not close the hull below the waterplane (closure error " +
        std::to_string(h.closure_error) + "); add the missing transom, bottom or side");
  const double s = o.metres_per_unit;
  h.volume = I.volume;
  h.displacement = o.density * I.volume * s * s * s;
  const Point3 b = w.ref + I.moment / I.volume;
  h.lcb = b.x;
  h.tcb = b.y;
  h.vcb = b.z;
  h.awp = I.awp;
  const double xc = I.w_xi / I.awp, yc = I.w_eta / I.awp;
  const Point3 f = w.ref + w.xi * xc + w.eta * yc;
  h.lcf = f.x;
  h.tcf = f.y;
  h.it = I.w_etaeta - I.awp * yc * yc;
  h.il = I.w_xixi - I.awp * xc * xc;
  h.bmt = h.it / h.volume;
  h.bml = h.il / h.volume;
  h.kmt = h.vcb + h.bmt;
  h.kml = h.vcb + h.bml;
  h.tpc = o.density * h.awp * s * s / 100;
  const double gml = o.kg ? h.kml - *o.kg : h.bml;
  h.mct = h.displacement * gml / (100 * h.lpp);
  h.wetted_surface = I.area;
  h.am = station_area(hull, w, h.x_ref, o);
  const Plane water = w.plane();
  if (!upright) waterline = hull_section(hull, water, o.sections);
  const auto lx = extent(he, water, waterline, w.xi), ly = extent(he, water, waterline, w.eta);
  h.lwl = lx[1] - lx[0];
  h.bwl = ly[1] - ly[0];
  h.cb = h.volume / (h.lwl * h.bwl * h.draft);
  h.cm = h.am / (h.bwl * h.draft);
  h.cp = h.volume / (h.am * h.lwl);
  h.cwp = h.awp / (h.lwl * h.bwl);
  h.cvp = h.volume / (h.awp * h.draft);
  return h;
}

std::vector<Hydrostatics> curves_of_form(const HullModel& hull, std::span<const double> drafts,
                                         double trim_deg, double heel_deg,
                                         const HydrostaticsOptions& o) {
  std::vector<Hydrostatics> out;
  out.reserve(drafts.size());
  for (double t : drafts) out.push_back(hydrostatics(hull, {t, trim_deg, heel_deg}, o));
  return out;
}

std::vector<StationArea> sectional_area_curve(const HullModel& hull, const FloatingCondition& c,
                                              std::span<const double> stations,
                                              const HydrostaticsOptions& o) {
  check_condition(c);
  HullEval he(hull);
  const Perpendiculars pp = perpendiculars(he, c, o);
  const Waterplane w = waterplane(c, 0.5 * (pp.x_ap + pp.x_fp));
  std::vector<StationArea> out;
  for (double x : stations) out.push_back({x, station_area(hull, w, x, o)});
  return out;
}

}  // namespace loftsman
