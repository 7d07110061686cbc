#include "loftsman/hull/hydrostatics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "loftsman/core/errors.h"
#include "loftsman/extract/bezier_mesh.h"
#include "support/hull_shapes.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

using testing::Wigley;

void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

// Closed forms of the parabolic Wigley hull at a draft d from the keel (z up from the keel,
// design waterline z = T), derived from the half breadth y = (B/2) f(x) g(z) with
// f = 1 - (2x/L)^2, g = 1 - ((z - T)/T)^2 = 2z/T - z^2/T^2:
//   int f dx = 2L/3, int f^3 dx = (L/2)(32/35), int x^2 f dx = (L/2)^3 (2/3 - 2/5) = L^3/30,
//   G(d) = int_0^d g = d^2/T - d^3/(3T^2), H(d) = int_0^d z g = 2d^3/(3T) - d^4/(4T^2).
//   V = 2 int int y dx dz = (2L/3) B G(d), VCB = H/G, LCB = 0 (f even),
//   Awp = (2L/3) B g(d), It = 2 int y^3/3 dx = (4/105) L B^3 g^3, Il = 2 int x^2 y dx = B g L^3/30,
//   Am = B G(d), Lwl = L, Bwl = B g(d).
// At d = T: G = 2T/3, g = 1, H = 5T^2/12: V = (4/9) L B T, KB = 5T/8, Awp = (2/3) L B,
// BMt = (4/105) L B^3 / V = 3B^2/(35T), BMl = (L^3 B/30) / V = 3L^2/(40T), Cb = 4/9, Cm = Cp = Cwp
// = 2/3.
struct WigleyForms {
  double V, vcb, awp, it, il, am, bwl, cb, cm, cp, cwp, cvp;
};
WigleyForms wigley_forms(const Wigley& w, double d) {
  const double T = w.T, L = w.L, B = w.B;
  const double g = 2 * d / T - d * d / (T * T), G = d * d / T - d * d * d / (3 * T * T);
  const double H = 2 * d * d * d / (3 * T) - d * d * d * d / (4 * T * T);
  WigleyForms f;
  f.V = 2 * L / 3 * B * G;
  f.vcb = H / G;
  f.awp = 2 * L / 3 * B * g;
  f.it = 4.0 / 105 * L * B * B * B * g * g * g;
  f.il = B * g * L * L * L / 30;
  f.am = B * G;
  f.bwl = B * g;
  f.cb = f.V / (L * f.bwl * d);
  f.cm = f.am / (f.bwl * d);
  f.cp = f.V / (f.am * L);
  f.cwp = f.awp / (L * f.bwl);
  f.cvp = f.V / (f.awp * d);
  return f;
}

void expect_wigley(const HullModel& hull, const Wigley& w, double d) {
  const Hydrostatics h = hydrostatics(hull, {d, 0, 0});
  const WigleyForms f = wigley_forms(w, d);
  const double rel = 1e-9;
  expect_rel(h.volume, f.V, rel, "volume");
  expect_rel(h.displacement, kSeaWaterDensity * f.V, rel, "displacement");
  expect_rel(h.vcb, f.vcb, rel, "vcb");
  EXPECT_NEAR(h.lcb, 0, rel * w.L);
  EXPECT_NEAR(h.tcb, 0, rel * w.L);
  expect_rel(h.awp, f.awp, rel, "awp");
  EXPECT_NEAR(h.lcf, 0, rel * w.L);
  EXPECT_NEAR(h.tcf, 0, rel * w.L);
  expect_rel(h.it, f.it, rel, "it");
  expect_rel(h.il, f.il, rel, "il");
  expect_rel(h.bmt, f.it / f.V, rel, "bmt");
  expect_rel(h.bml, f.il / f.V, rel, "bml");
  expect_rel(h.kmt, f.vcb + f.it / f.V, rel, "kmt");
  expect_rel(h.kml, f.vcb + f.il / f.V, rel, "kml");
  expect_rel(h.tpc, kSeaWaterDensity * f.awp / 100, rel, "tpc");
  expect_rel(h.lpp, w.L, rel, "lpp");
  expect_rel(h.mct, kSeaWaterDensity * f.V * (f.il / f.V) / (100 * w.L), rel, "mct");
  expect_rel(h.am, f.am, rel, "am");
  expect_rel(h.lwl, w.L, rel, "lwl");
  expect_rel(h.bwl, f.bwl, rel, "bwl");
  expect_rel(h.cb, f.cb, rel, "cb");
  expect_rel(h.cm, f.cm, rel, "cm");
  expect_rel(h.cp, f.cp, rel, "cp");
  expect_rel(h.cwp, f.cwp, rel, "cwp");
  expect_rel(h.cvp, f.cvp, rel, "cvp");
  EXPECT_LE(h.closure_error, 1e-12);
}

// The Wigley half hull as one bicubic patch and as 29 x 29 patches (the same surface, 1024
// control points), symmetric: every closed form at the design draft, below and above it.
// The hull layer uses only the per-element API: with every surface built as one without a chart
// (ExtractOptions::face_axes: each face's patches in the face's own frame, the frames turned at
// random, no chart layer), the ship's hydrostatics are those of the charted build, upright,
// trimmed and heeled.
TEST(Hydrostatics, SurfacesWithoutAChartGiveTheSameHydrostatics) {
  const testing::Ship sh;
  const std::vector<TSpline> surfaces = testing::ship_surfaces(sh);
  std::vector<BezierMesh> chart_free;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    chart_free.emplace_back(
        testing::with_turned_frames(surfaces[i], 40u + static_cast<unsigned>(i)),
        ExtractOptions{.face_axes = true});
    ASSERT_FALSE(chart_free.back().has_chart());
  }
  const HullModel free(std::move(chart_free), true);
  const HullModel charted = HullModel::from_tsplines(surfaces, true);
  for (const FloatingCondition c : {FloatingCondition{sh.T, 0, 0}, FloatingCondition{sh.T, 1, 0},
                                    FloatingCondition{0.8 * sh.T, -0.5, 5}}) {
    const auto a = hydrostatics_rows(hydrostatics(free, c)),
               b = hydrostatics_rows(hydrostatics(charted, c));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].key == "closure_error") continue;
      EXPECT_NEAR(a[k].value, b[k].value, 1e-10 * std::max(std::abs(b[k].value), 1.0))
          << a[k].key << " at trim " << c.trim_deg << ", heel " << c.heel_deg;
    }
  }
}

TEST(Hydrostatics, WigleyMatchesClosedForms) {
  const Wigley w{20, 2, 1.25, 1.75};
  for (int n : {1, 29}) {
    const HullModel hull =
        HullModel::from_tsplines({testing::wigley_surface(w, n, n, 2.0, 3.0)}, true);
    for (double d : {w.T, 0.4 * w.T, 1.3 * w.T}) expect_wigley(hull, w, d);
  }
  // The design-draft values of hull-analysis.md, literally.
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w)}, true);
  const Hydrostatics h = hydrostatics(hull, {w.T, 0, 0});
  expect_rel(h.volume, 4.0 / 9 * w.L * w.B * w.T, 1e-12, "V = 4/9 LBT");
  expect_rel(h.vcb, 5 * w.T / 8, 1e-12, "KB = 5T/8");
  expect_rel(h.awp, 2.0 / 3 * w.L * w.B, 1e-12, "Awp = 2/3 LB");
  expect_rel(h.bmt, 3 * w.B * w.B / (35 * w.T), 1e-12, "BMt = 3B^2/(35T)");
  expect_rel(h.bml, 3 * w.L * w.L / (40 * w.T), 1e-12, "BMl = 3L^2/(40T)");
  expect_rel(h.am, 2.0 / 3 * w.B * w.T, 1e-12, "Am = 2/3 BT");
  expect_rel(h.cb, 4.0 / 9, 1e-12, "Cb");
  expect_rel(h.cm, 2.0 / 3, 1e-12, "Cm");
  expect_rel(h.cp, 2.0 / 3, 1e-12, "Cp");
  expect_rel(h.cwp, 2.0 / 3, 1e-12, "Cwp");
}

// The full hull as two surfaces (the starboard half built mirrored) equals the symmetric half,
// upright and heeled and trimmed (the half then mirrored explicitly).
TEST(Hydrostatics, SymmetricHalfEqualsFullHull) {
  const Wigley w{20, 2, 1.25, 1.75};
  const TSpline port = testing::wigley_surface(w, 3, 2);
  TSpline stbd = port;
  for (std::size_t v = 0; v < stbd.n_control_points(); ++v) {
    Point3 p = stbd.point(VertexId(v));
    p.y = -p.y;
    stbd.set_point(VertexId(v), p);
  }
  const HullModel half = HullModel::from_tsplines({port}, true);
  const HullModel full = HullModel::from_tsplines({port, stbd}, false);
  for (const FloatingCondition c : {FloatingCondition{1.0, 0, 0}, FloatingCondition{1.1, 0, 7},
                                    FloatingCondition{0.9, 1.5, -4}}) {
    const Hydrostatics a = hydrostatics(half, c), b = hydrostatics(full, c);
    const auto ra = hydrostatics_rows(a), rb = hydrostatics_rows(b);
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t k = 0; k < ra.size(); ++k)
      EXPECT_NEAR(ra[k].value, rb[k].value, 1e-11 * std::max(1.0, std::abs(rb[k].value)))
          << ra[k].key << " heel " << c.heel_deg;
  }
}

struct BoxCase {
  bool half;
  double heel, trim;
};

// Box barge L x B x D at draft T: the wall-sided closed forms, upright, heeled and trimmed, to
// 1e-12. Heeled by phi (starboard down) the immersed section is a trapezoid of area B T with
// centroid y = -B^2 tan(phi) / (12 T), z = T/2 + B^2 tan^2(phi) / (24 T); the waterplane a
// rectangle L x B / cos(phi). Trimmed by theta (stern down) likewise along x.
TEST(Hydrostatics, BoxBargeWallSided) {
  const testing::Box box{40, 10, 6};
  const double L = box.L, B = box.B, T = 3.0, rel = 1e-12;
  for (const BoxCase bc :
       {BoxCase{false, 0, 0}, BoxCase{true, 0, 0}, BoxCase{false, 10, 0}, BoxCase{true, 10, 0},
        BoxCase{true, -15, 0}, BoxCase{false, 0, 2}, BoxCase{true, 0, -3}}) {
    const HullModel hull =
        HullModel::from_tsplines(testing::box_surfaces(box, bc.half, bc.half ? 2 : 1), bc.half);
    const Hydrostatics h = hydrostatics(hull, {T, bc.trim, bc.heel});
    const double tp = std::tan(bc.heel * M_PI / 180), cp = std::cos(bc.heel * M_PI / 180);
    const double tt = std::tan(bc.trim * M_PI / 180), ct = std::cos(bc.trim * M_PI / 180);
    SCOPED_TRACE(::testing::Message()
                 << "half " << bc.half << " heel " << bc.heel << " trim " << bc.trim);
    expect_rel(h.volume, L * B * T, rel, "V = LBT");
    expect_rel(h.vcb, T / 2 + B * B * tp * tp / (24 * T) + L * L * tt * tt / (24 * T), rel, "KB");
    EXPECT_NEAR(h.tcb, -B * B * tp / (12 * T), rel * L);
    EXPECT_NEAR(h.lcb, L / 2 - L * L * tt / (12 * T), rel * L);
    expect_rel(h.awp, L * B / (cp * ct), rel, "Awp");
    EXPECT_NEAR(h.lcf, L / 2, rel * L);
    EXPECT_NEAR(h.tcf, 0, rel * L);
    expect_rel(h.it, (L / ct) * std::pow(B / cp, 3) / 12, rel, "It");
    expect_rel(h.il, (B / cp) * std::pow(L / ct, 3) / 12, rel, "Il");
    expect_rel(h.bmt, (L / ct) * std::pow(B / cp, 3) / (12 * L * B * T), rel, "BMt");
    expect_rel(h.bml, (B / cp) * std::pow(L / ct, 3) / (12 * L * B * T), rel, "BMl");
    expect_rel(h.wetted_surface, L * B + 2 * T * (L + B), rel, "S = LB + 2T(L+B)");
    expect_rel(h.lwl, L / ct, rel, "Lwl");
    expect_rel(h.bwl, B / cp, rel, "Bwl");
    expect_rel(h.lpp, L, rel, "Lpp");
    expect_rel(h.x_ref, L / 2, rel, "x_ref");
    if (bc.trim == 0) expect_rel(h.am, B * T, rel, "Am = BT");
    EXPECT_LE(h.closure_error, 1e-13);
    if (bc.heel == 0 && bc.trim == 0) {
      expect_rel(h.bmt, B * B / (12 * T), rel, "BMt = B^2/(12T)");
      expect_rel(h.bml, L * L / (12 * T), rel, "BMl = L^2/(12T)");
      expect_rel(h.cb, 1, rel, "Cb");
      expect_rel(h.cm, 1, rel, "Cm");
      expect_rel(h.cp, 1, rel, "Cp");
      expect_rel(h.cwp, 1, rel, "Cwp");
    }
  }
}

// A hard-chine prism: a V bottom z = k |y| with its crease (C0 keel) at a triple interior knot,
// closed at the ends by triangles (bilinear patches with one collapsed edge). At draft T the
// section is a triangle of half width T/k: V = L T^2/k, KB = 2T/3, Awp = 2 L T/k,
// It = L (2T/k)^3/12, Il = (2T/k) L^3/12, S = 2 L T sqrt(1 + 1/k^2) + 2 T^2/k.
TEST(Hydrostatics, HardChineCreaseHull) {
  const double L = 12, k = 0.8, D = 2, b = D / k, T = 1.3;
  TensorGrid g;
  g.nu = 4;
  g.nv = 7;
  g.u_knots = {0, 0, 0, 0, 1, 1, 1, 1};
  g.v_knots = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 4; ++i) {
      const double y = b * (j / 3.0 - 1);
      g.points.push_back({L * i / 3.0, y, k * std::abs(y)});
    }
  const std::vector<TSpline> s{
      tspline_from_tensor_grid(g),
      testing::bilinear_surface({0, -b, D}, {0, b, D}, {0, 0, 0}, {0, 0, 0}),
      testing::bilinear_surface({L, -b, D}, {L, b, D}, {L, 0, 0}, {L, 0, 0})};
  const HullModel hull = HullModel::from_tsplines(s, false);
  const Hydrostatics h = hydrostatics(hull, {T, 0, 0});
  const double rel = 1e-12;
  expect_rel(h.volume, L * T * T / k, rel, "V");
  expect_rel(h.vcb, 2 * T / 3, rel, "KB");
  expect_rel(h.awp, 2 * L * T / k, rel, "Awp");
  expect_rel(h.it, L * std::pow(2 * T / k, 3) / 12, rel, "It");
  expect_rel(h.il, 2 * T / k * L * L * L / 12, rel, "Il");
  expect_rel(h.wetted_surface, 2 * L * T * std::sqrt(1 + 1 / (k * k)) + 2 * T * T / k, rel, "S");
  expect_rel(h.am, T * T / k, rel, "Am");
  expect_rel(h.bwl, 2 * T / k, rel, "Bwl");
  EXPECT_NEAR(h.tcb, 0, rel * L);
  EXPECT_LE(h.closure_error, 1e-12);
}

// A hull open below the water (the box without its aft end) is refused, not integrated.
TEST(Hydrostatics, OpenHullIsRefused) {
  std::vector<TSpline> s = testing::box_surfaces({}, false);
  s.erase(s.begin() + 2);
  const HullModel hull = HullModel::from_tsplines(s, false);
  EXPECT_THROW(hydrostatics(hull, {3.0, 0, 0}), InvalidModel);
  HydrostaticsOptions o;
  o.closure_tolerance = -1;
  EXPECT_GT(hydrostatics(hull, {3.0, 0, 0}, o).closure_error, 0.01);
  EXPECT_THROW(hydrostatics(hull, {-1.0, 0, 0}), InvalidInput);
  EXPECT_THROW(hydrostatics(hull, {1.0, 90, 0}), InvalidInput);
}

// The waterplane from the shadow of the wetted surface equals Green's theorem along the exact
// waterline, heeled and trimmed, on a doubly curved hull.
TEST(Hydrostatics, WaterplaneShadowEqualsGreenAlongTheWaterline) {
  const Wigley w{20, 2, 1.25, 1.75};
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w, 4, 3)}, true);
  for (const FloatingCondition c : {FloatingCondition{1.0, 0, 0}, FloatingCondition{1.1, 0, 9},
                                    FloatingCondition{0.9, 1.0, -5}}) {
    const Waterplane wp = waterplane(c, 0);
    const WettedIntegrals a = wetted_integrals(hull, wp);
    const WaterlineMoments g = waterline_moments(hull, wp);
    const double rel = 1e-10;
    expect_rel(g.awp, a.awp, rel, "awp");
    EXPECT_NEAR(g.w_xi, a.w_xi, rel * a.awp * w.L);
    EXPECT_NEAR(g.w_eta, a.w_eta, rel * a.awp * w.L);
    expect_rel(g.w_xixi, a.w_xixi, rel, "xixi");
    expect_rel(g.w_etaeta, a.w_etaeta, rel, "etaeta");
  }
}

// Heeled, the waterline crosses the Wigley patches along curves that are no isoparametric lines:
// the clipped quadrature (Gauss between exact roots) converges spectrally to the same values.
TEST(Hydrostatics, HeeledClippingConvergesSpectrally) {
  const Wigley w{20, 2, 1.25, 1.75};
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w, 4, 3)}, true);
  const Waterplane wp = waterplane({1.1, 0, 20}, 0);
  HydrostaticsOptions ref;
  ref.gauss_points = 30;
  ref.subdivisions = 4;
  const WettedIntegrals r = wetted_integrals(hull, wp, ref);
  double prev = 1;
  for (int n : {4, 6, 8}) {
    HydrostaticsOptions o;
    o.gauss_points = n;
    const WettedIntegrals a = wetted_integrals(hull, wp, o);
    const double e =
        std::max({std::abs(a.volume - r.volume) / r.volume, std::abs(a.awp - r.awp) / r.awp,
                  std::abs(a.area - r.area) / r.area});
    std::printf("heel 20 deg, %d Gauss points: max relative error of V, Awp, S %.2e\n", n, e);
    EXPECT_LT(e, prev);
    prev = e;
  }
  EXPECT_LE(prev, 1e-11);
}

// Sectional areas of the Wigley hull below the waterline: A(x) = B G(d) f(x).
TEST(Hydrostatics, WigleySectionalAreaCurve) {
  const Wigley w{20, 2, 1.25, 1.75};
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w, 5, 4)}, true);
  const double d = 1.1;
  const std::vector<double> xs{-9.5, -6, -2.5, 0, 3, 7.25, 9.9};
  const auto sac = sectional_area_curve(hull, {d, 0, 0}, xs);
  ASSERT_EQ(sac.size(), xs.size());
  const WigleyForms f = wigley_forms(w, d);
  for (const StationArea& s : sac) {
    const double xi = 2 * s.x / w.L;
    EXPECT_NEAR(s.area, f.am * (1 - xi * xi), 1e-11 * f.am) << s.x;
  }
}

// Curves of form: volume and KB over drafts follow the closed-form polynomials in the draft.
TEST(Hydrostatics, WigleyCurvesOfForm) {
  const Wigley w{20, 2, 1.25, 1.75};
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w, 3, 3)}, true);
  const std::vector<double> drafts{0.2, 0.5, 0.8, 1.25, 1.6};
  const auto cof = curves_of_form(hull, drafts);
  ASSERT_EQ(cof.size(), drafts.size());
  for (std::size_t k = 0; k < drafts.size(); ++k) {
    const WigleyForms f = wigley_forms(w, drafts[k]);
    expect_rel(cof[k].volume, f.V, 1e-11, "V(d)");
    expect_rel(cof[k].vcb, f.vcb, 1e-11, "KB(d)");
    expect_rel(cof[k].awp, f.awp, 1e-11, "Awp(d)");
  }
}

// Units: a model in millimetres gives the same tonnes as one in metres.
TEST(Hydrostatics, UnitScaleAndDensity) {
  const testing::Box m{40, 10, 6}, mm{40000, 10000, 6000};
  const HullModel a = HullModel::from_tsplines(testing::box_surfaces(m, true), true);
  const HullModel b = HullModel::from_tsplines(testing::box_surfaces(mm, true), true);
  const HydrostaticsOptions o{.metres_per_unit = 1e-3, .length_unit = std::string("mm")};
  const Hydrostatics hm = hydrostatics(a, {3, 0, 0}), hmm = hydrostatics(b, {3000, 0, 0}, o);
  expect_rel(hmm.displacement, hm.displacement, 1e-12, "displacement");
  expect_rel(hmm.tpc, hm.tpc, 1e-12, "tpc");
  expect_rel(hmm.mct, hm.mct, 1e-12, "mct");
  expect_rel(hm.displacement, 1.025 * 40 * 10 * 3, 1e-12, "rho V");
  HydrostaticsOptions fresh;
  fresh.density = kFreshWaterDensity;
  fresh.kg = 4.0;
  const Hydrostatics hf = hydrostatics(a, {3, 0, 0}, fresh);
  expect_rel(hf.displacement, 1200, 1e-12, "fresh");
  expect_rel(hf.mct, 1200 * (hf.kml - 4.0) / (100 * 40), 1e-12, "MCT with KG");
  bool found = false;
  for (const QuantityRow& r : hydrostatics_rows(hmm, o))
    found |= r.key == "awp" && r.unit == "mm^2";
  EXPECT_TRUE(found);
}

// Wetted surface of the doubly curved Wigley hull as the quadrature is refined: with n Gauss
// points on k x k boxes per patch the error falls as k^-2n (Gauss-Legendre's order), and with n
// on whole patches exponentially.
TEST(Hydrostatics, WettedSurfaceConvergenceOrder) {
  const Wigley w{20, 2, 1.25, 1.75};
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(w, 2, 2)}, true);
  const Waterplane wp = waterplane({w.T, 0, 0}, 0);
  HydrostaticsOptions ref;
  ref.gauss_points = 24;
  ref.subdivisions = 8;
  const double s_ref = wetted_integrals(hull, wp, ref).area;
  for (int n : {2, 3}) {
    std::vector<double> err;
    for (int k : {1, 2, 4, 8, 16}) {
      HydrostaticsOptions o;
      o.gauss_points = n;
      o.subdivisions = k;
      err.push_back(std::abs(wetted_integrals(hull, wp, o).area - s_ref) / s_ref);
    }
    for (std::size_t k = 1; k < err.size(); ++k) {
      const double order = std::log2(err[k - 1] / err[k]);
      std::printf(
          "wetted surface, %d Gauss points, %d -> %d boxes per side: error %.3e -> %.3e, order "
          "%.2f\n",
          n, 1 << (k - 1), 1 << k, err[k - 1], err[k], order);
      if (k >= 3) {  // the asymptotic range
        EXPECT_GE(order, 2 * n - 0.5);
      }
    }
  }
  for (int n : {4, 6, 8, 12}) {
    HydrostaticsOptions o;
    o.gauss_points = n;
    const double e = std::abs(wetted_integrals(hull, wp, o).area - s_ref) / s_ref;
    std::printf("wetted surface, %d Gauss points per patch: relative error %.3e\n", n, e);
    if (n == 12) {
      EXPECT_LE(e, 1e-12);
    }
  }
}

}  // namespace
}  // namespace loftsman
