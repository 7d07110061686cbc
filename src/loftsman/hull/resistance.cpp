#include "loftsman/hull/resistance.h"

#include <cmath>
#include <cstdio>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/eval/surface_evaluator.h"

namespace loftsman {
namespace {

std::string fmt(double v) {
  return format_g(v, 4);
}

}  // namespace

ResistancePoint holtrop_mennen(const HoltropParticulars& p, double V, const ResistanceOptions& o) {
  const double L = p.L, B = p.B, TF = p.T_F, T = 0.5 * (p.T_F + p.T_A), vol = p.volume;
  if (!(L > 0) || !(B > 0) || !(TF > 0) || !(p.T_A > 0) || !(vol > 0) || !(p.cm > 0) ||
      !(p.cwp > 0))
    throw InvalidInput("holtrop: L, B, T_F, T_A, volume, CM and CWP must be positive");
  if (!(V > 0)) throw InvalidInput("holtrop: the speed must be positive");
  const double rho = o.density, g = o.gravity, nu = o.viscosity;
  ResistancePoint r;
  r.speed = V;
  r.speed_kn = V / kKnot;
  const double CB = vol / (L * B * T);
  const double CP = p.cp ? *p.cp : vol / (p.cm * L * B * T);
  const double CM = p.cm, CWP = p.cwp, lcb = p.lcb;
  if (!(CP > 0.25 && CP < 0.95))
    throw InvalidInput("holtrop: CP = " + fmt(CP) +
                       " is outside (0.25, 0.95), where the formulae "
                       "are undefined");
  if (!(1 - CP - 0.0225 * lcb > 0) || !(1 - CP + 0.0225 * lcb > 0))
    throw InvalidInput("holtrop: 1 - CP -+ 0.0225 lcb must be positive (lcb = " + fmt(lcb) + ")");
  r.cp = CP;
  // Length of run (1982, 1984).
  r.lr = L * (1 - CP + 0.06 * CP * lcb / (4 * CP - 1));
  // Wetted surface (1982).
  r.s = p.s ? *p.s
            : L * (2 * T + B) * std::sqrt(CM) *
                      (0.453 + 0.4425 * CB - 0.2862 * CM - 0.003467 * B / T + 0.3696 * CWP) +
                  2.38 * p.a_bt / CB;
  // Friction, ITTC-1957.
  r.rn = V * L / nu;
  r.cf = 0.075 / std::pow(std::log10(r.rn) - 2, 2);
  const double q = 0.5 * rho * V * V;  // N/m^2
  const double RF = q * r.s * r.cf;
  // Form factor.
  const double TL = T / L;
  if (o.version == HoltropVersion::k1982) {
    r.c12 = TL > 0.05 ? std::pow(TL, 0.2228446)
                      : (TL > 0.02 ? 48.20 * std::pow(TL - 0.02, 2.078) + 0.479948 : 0.479948);
    r.c13 = 1 + 0.003 * p.c_stern;
    r.one_plus_k1 =
        r.c13 * (0.93 + r.c12 * std::pow(B / r.lr, 0.92497) * std::pow(0.95 - CP, -0.521448) *
                            std::pow(1 - CP + 0.0225 * lcb, 0.6906));
  } else {
    r.c14 = 1 + 0.011 * p.c_stern;
    r.one_plus_k1 = 0.93 + 0.487118 * r.c14 * std::pow(B / L, 1.06806) * std::pow(TL, 0.46106) *
                               std::pow(L / r.lr, 0.121563) * std::pow(L * L * L / vol, 0.36486) *
                               std::pow(1 - CP, -0.604247);
  }
  // Appendages; the bow-thruster opening is a term of the 1984 re-analysis.
  const bool thruster = o.version == HoltropVersion::k1984;
  const double RAPP = q * p.s_app * p.k2_app * r.cf +
                      (thruster ? rho * V * V * M_PI * p.d_thruster * p.d_thruster * p.c_bto : 0.0);
  if (!thruster && p.d_thruster > 0)
    r.warnings.push_back("the bow-thruster term is part of the 1984 version; ignored");
  // Half angle of entrance.
  r.i_e = p.i_e ? *p.i_e
                : 1 + 89 * std::exp(-std::pow(L / B, 0.80856) * std::pow(1 - CWP, 0.30484) *
                                    std::pow(1 - CP - 0.0225 * lcb, 0.6367) *
                                    std::pow(r.lr / B, 0.34574) *
                                    std::pow(100 * vol / (L * L * L), 0.16302));
  // Wave resistance.
  const double BL = B / L;
  r.c7 = BL < 0.11 ? 0.229577 * std::pow(BL, 0.33333) : (BL <= 0.25 ? BL : 0.5 - 0.0625 / BL);
  r.c1 =
      2223105 * std::pow(r.c7, 3.78613) * std::pow(T / B, 1.07961) * std::pow(90 - r.i_e, -1.37565);
  if (p.a_bt > 0) {
    const double den = B * T * (0.31 * std::sqrt(p.a_bt) + TF - p.h_b);
    if (!(den > 0)) throw InvalidInput("holtrop: the bulb's centre is too high for c3");
    r.c3 = 0.56 * std::pow(p.a_bt, 1.5) / den;
  }
  r.c2 = std::exp(-1.89 * std::sqrt(r.c3));
  r.c5 = 1 - 0.8 * p.a_t / (B * T * CM);
  if (!(r.c5 > 0)) throw InvalidInput("holtrop: the transom area makes c5 <= 0");
  r.lambda = L / B < 12 ? 1.446 * CP - 0.03 * L / B : 1.446 * CP - 0.36;
  r.c16 =
      CP < 0.8 ? 8.07981 * CP - 13.8673 * CP * CP + 6.984388 * CP * CP * CP : 1.73014 - 0.7067 * CP;
  r.m1 = 0.0140407 * L / T - 1.75254 * std::cbrt(vol) / L - 4.79323 * BL - r.c16;
  const double l3v = L * L * L / vol;
  r.c15 =
      l3v < 512 ? -1.69385 : (l3v <= 1726.91 ? -1.69385 + (L / std::cbrt(vol) - 8.0) / 2.36 : 0.0);
  r.d = -0.9;
  r.fn = V / std::sqrt(g * L);
  const double W = r.c2 * r.c5 * vol * rho * g;
  double RW = 0;
  if (o.version == HoltropVersion::k1982) {
    r.m2 = r.c15 * CP * CP * std::exp(-0.1 / (r.fn * r.fn));
    RW =
        r.c1 * W * std::exp(r.m1 * std::pow(r.fn, r.d) + r.m2 * std::cos(r.lambda / (r.fn * r.fn)));
  } else {
    auto m4 = [&](double fn) { return r.c15 * 0.4 * std::exp(-0.034 * std::pow(fn, -3.29)); };
    r.c17 = 6919.3 * std::pow(CM, -1.3346) * std::pow(vol / (L * L * L), 2.00977) *
            std::pow(L / B - 2, 1.40692);
    r.m3 = -7.2035 * std::pow(BL, 0.326869) * std::pow(T / B, 0.605375);
    auto rwa = [&](double fn) {
      return r.c1 * W *
             std::exp(r.m1 * std::pow(fn, r.d) + m4(fn) * std::cos(r.lambda / (fn * fn)));
    };
    auto rwb = [&](double fn) {
      return r.c17 * W *
             std::exp(r.m3 * std::pow(fn, r.d) + m4(fn) * std::cos(r.lambda / (fn * fn)));
    };
    r.m4 = m4(r.fn);
    if (r.fn <= 0.40)
      RW = rwa(r.fn);
    else if (r.fn >= 0.55)
      RW = rwb(r.fn);
    else
      RW = rwa(0.40) + (10 * r.fn - 4) * (rwb(0.55) - rwa(0.40)) / 1.5;
  }
  // Bulb near the surface.
  double RB = 0;
  if (p.a_bt > 0) {
    const double sa = std::sqrt(p.a_bt);
    if (!(TF - 1.5 * p.h_b > 0) || !(TF - p.h_b - 0.25 * sa > 0))
      throw InvalidInput("holtrop: the bulb's centre h_B is too high for the forward draught");
    r.pb = 0.56 * sa / (TF - 1.5 * p.h_b);
    r.fni = V / std::sqrt(g * (TF - p.h_b - 0.25 * sa) + 0.15 * V * V);
    RB = 0.11 * std::exp(-3 / (r.pb * r.pb)) * std::pow(r.fni, 3) * std::pow(p.a_bt, 1.5) * rho *
         g / (1 + r.fni * r.fni);
  }
  // Immersed transom.
  double RTR = 0;
  if (p.a_t > 0) {
    r.fnt = V / std::sqrt(2 * g * p.a_t / (B + B * CWP));
    r.c6 = r.fnt < 5 ? 0.2 * (1 - 0.2 * r.fnt) : 0.0;
    RTR = q * p.a_t * r.c6;
  }
  // Model-ship correlation.
  r.c4 = TF / L <= 0.04 ? TF / L : 0.04;
  r.ca = 0.006 * std::pow(L + 100, -0.16) - 0.00205 +
         0.003 * std::sqrt(L / 7.5) * std::pow(CB, 4) * r.c2 * (0.04 - r.c4);
  const double RA = q * (r.s + (o.correlation_on_total_surface ? p.s_app : 0.0)) * r.ca;
  r.rf = RF / 1000;
  r.rapp = RAPP / 1000;
  r.rw = RW / 1000;
  r.rb = RB / 1000;
  r.rtr = RTR / 1000;
  r.ra = RA / 1000;
  r.rt = r.rf * r.one_plus_k1 + r.rapp + r.rw + r.rb + r.rtr + r.ra;
  r.pe = r.rt * V;
  // The regression's range (1982, Table 1, all ship types together).
  if (CP < 0.55 || CP > 0.85) r.warnings.push_back("CP " + fmt(CP) + " outside 0.55-0.85");
  if (L / B < 3.9 || L / B > 14.9) r.warnings.push_back("L/B " + fmt(L / B) + " outside 3.9-14.9");
  if (B / T < 2.1 || B / T > 4.0) r.warnings.push_back("B/T " + fmt(B / T) + " outside 2.1-4.0");
  const double fn_max = o.version == HoltropVersion::k1982 ? 0.5 : 1.0;
  if (r.fn > fn_max) r.warnings.push_back("Fn " + fmt(r.fn) + " above " + fmt(fn_max));
  return r;
}

std::vector<ResistancePoint> holtrop_mennen(const HoltropParticulars& p,
                                            std::span<const double> speeds,
                                            const ResistanceOptions& o) {
  std::vector<ResistancePoint> out;
  out.reserve(speeds.size());
  for (double v : speeds) out.push_back(holtrop_mennen(p, v, o));
  return out;
}

HoltropParticulars measure_holtrop_particulars(const HullModel& hull, double draft,
                                               const HydrostaticsOptions& options) {
  HydrostaticsOptions o = options;
  o.perpendiculars.reset();  // the ends of the waterline: x_ref is the middle of Lwl
  const Hydrostatics h = hydrostatics(hull, {draft, 0, 0}, o);
  const double m = o.metres_per_unit;
  const Waterplane w = waterplane({draft, 0, 0}, h.x_ref);
  const double x_aft = h.x_ref - h.lwl / 2, x_fwd = h.x_ref + h.lwl / 2, delta = 1e-7 * h.lwl;
  HoltropParticulars p;
  p.L = h.lwl * m;
  p.B = h.bwl * m;
  p.T_F = p.T_A = draft * m;
  p.volume = h.volume * m * m * m;
  p.lcb = 100 * (h.lcb - h.x_ref) / h.lwl;
  p.cm = h.cm;
  p.cwp = h.cwp;
  p.cp = h.cp;
  const double at = station_area(hull, w, x_aft + delta, o);
  p.a_t = at > 1e-4 * h.bwl * draft ? at * m * m : 0.0;
  p.s = (h.wetted_surface - (p.a_t > 0 ? at : 0.0)) * m * m;
  const double abt = station_area(hull, w, x_fwd - delta, o);
  if (abt > 1e-4 * h.bwl * draft) {
    p.a_bt = abt * m * m;
    p.h_b = 0.6 * p.T_F;
  }
  // Half angle of entrance: the chord of the design waterline over its last 0.5 % of Lwl, the
  // half breadth there from the station x_fwd - dx meeting z = draft (exact, two planes).
  const double dx = 0.005 * h.lwl, x1 = x_fwd - dx;
  double y1 = 0;
  for (const HullBranch& hb : hull_section(hull, plane_x(x1), o.sections)) {
    if (hb.mirrored) continue;
    const auto& pts = hb.branch.points;
    const SurfaceEvaluator ev(hull.mesh(hb.surface));
    const std::size_t n = hb.branch.closed ? pts.size() : pts.size() - (pts.empty() ? 0 : 1);
    for (std::size_t k = 0; k < n; ++k) {
      const SectionPoint& a = pts[k];
      const SectionPoint& b = pts[(k + 1) % pts.size()];
      if ((a.p.z < draft) == (b.p.z < draft)) continue;
      const double f = (draft - a.p.z) / (b.p.z - a.p.z);
      SectionPoint sp;
      if (!intersect_two_planes(ev, plane_x(x1), plane_z(draft), between(a, b, f), sp,
                                1e-13 * hull.size()))
        sp.p = a.p + (b.p - a.p) * f;
      y1 = std::max(y1, std::abs(sp.p.y));
    }
  }
  p.i_e = std::atan2(y1, dx) * 180 / M_PI;
  return p;
}

}  // namespace loftsman
