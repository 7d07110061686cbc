#include "loftsman/ops/merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <random>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/analysis_suitable.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"
#include "support/surfaces.h"

namespace loftsman {
namespace {

// A cubic polynomial seam curve in homogeneous form, Bezier points on [0, 8]: it lies in the spline
// space of every knot vector, so two patches with different seam knots can share it exactly.
struct Cubic {
  std::array<HPoint, 4> b;
  HPoint blossom(double x, double y, double z) const {
    std::array<HPoint, 4> p = b;
    const double u[3] = {x / 8, y / 8, z / 8};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < 3 - r; ++i) p[i] = p[i] * (1 - u[r]) + p[i + 1] * u[r];
    return p[0];
  }
};

Cubic seam_curve(bool rational) {
  const std::array<Point3, 4> p{Point3{0, 0, 0}, Point3{0.2, 2.7, 0.8}, Point3{-0.1, 5.3, -0.5},
                                Point3{0, 8, 0.3}};
  const std::array<double, 4> w =
      rational ? std::array<double, 4>{1, 1.4, 0.7, 1.1} : std::array<double, 4>{1, 1, 1, 1};
  Cubic c;
  for (int i = 0; i < 4; ++i) c.b[i] = HPoint::from(p[i], w[i]);
  return c;
}

struct PatchSpec {
  DomainSide side = DomainSide::kSMin;
  std::vector<double> along;   // clamped knots along the seam
  std::vector<double> across;  // knots across it (clamped unless a test says otherwise)
  bool reversed = false;       // the seam curve runs against the along knots
  Vec3 away{1, 0, 0.5};        // model direction away from the seam
  unsigned seed = 1;
  bool rational = false;
  double weight_scale = 1;  // all weights times this (the same surface)
};

// A cubic NURBS patch whose `side` row is the seam curve, the other rows going `away` from it with
// some wiggle (and random weights when rational).
TensorGrid make_patch(const Cubic& c, const PatchSpec& p) {
  const int n_along = static_cast<int>(p.along.size()) - 4;
  const int n_across = static_cast<int>(p.across.size()) - 4;
  const bool s_seam = p.side == DomainSide::kSMin || p.side == DomainSide::kSMax;
  TensorGrid g;
  g.nu = s_seam ? n_across : n_along;
  g.nv = s_seam ? n_along : n_across;
  g.u_knots = s_seam ? p.across : p.along;
  g.v_knots = s_seam ? p.along : p.across;
  g.points.resize(static_cast<std::size_t>(g.nu * g.nv));
  g.weights.resize(g.points.size());
  const double l0 = p.along.front(), l1 = p.along.back();
  auto phi = [&](double u) {
    const double r = (u - l0) / (l1 - l0);
    return 8 * (p.reversed ? 1 - r : r);
  };
  std::mt19937 rng(p.seed);
  std::uniform_real_distribution<double> noise(-0.05, 0.05), weight(0.7, 1.4);
  for (int ia = 0; ia < n_along; ++ia) {
    const HPoint h = c.blossom(phi(p.along[ia + 1]), phi(p.along[ia + 2]), phi(p.along[ia + 3]));
    for (int d = 0; d < n_across; ++d) {
      int i = 0, j = 0;
      switch (p.side) {
        case DomainSide::kSMin:
          i = d, j = ia;
          break;
        case DomainSide::kSMax:
          i = g.nu - 1 - d, j = ia;
          break;
        case DomainSide::kTMin:
          i = ia, j = d;
          break;
        case DomainSide::kTMax:
          i = ia, j = g.nv - 1 - d;
          break;
      }
      Point3 q = h.project();
      double w = h.w;
      if (d > 0) {
        q = q + p.away * (0.6 * d) + Vec3{noise(rng), noise(rng), 0.1 * std::sin(1.3 * d + ia)};
        w = p.rational ? weight(rng) : 1.0;
      }
      g.points[static_cast<std::size_t>(i + g.nu * j)] = q;
      g.weights[static_cast<std::size_t>(i + g.nu * j)] = w * p.weight_scale;
    }
  }
  return g;
}

const std::vector<double> kSeamA{0, 0, 0, 0, 1, 4, 6, 8, 8, 8, 8};  // S03: intervals 1,3,2,2
const std::vector<double> kSeamB{0, 0, 0, 0, 2, 3, 7, 8, 8, 8, 8};  // S03: intervals 2,1,4,1
const std::vector<double> kAcrossA{0, 0, 0, 0, 1, 2, 3, 4, 5, 6, 6, 6, 6};
const std::vector<double> kAcrossB{0, 0, 0, 0, 1, 2, 3, 4, 5, 5, 5, 5};

PatchSpec spec_a(bool rational = false) {
  return {DomainSide::kSMax, kSeamA, kAcrossA, false, Vec3{-1, 0, 0.5}, 11, rational, 1};
}
PatchSpec spec_b(bool rational = false) {
  return {DomainSide::kSMin, kSeamB, kAcrossB, false, Vec3{1, 0.1, 0.7}, 12, rational, 1};
}

double model_size(const TSpline& a, const TSpline& b) {
  return std::max(testing::max_coordinate(a), testing::max_coordinate(b));
}

// The largest distance between `original` at p and `merged` at map(p), over random p in the
// original's domain that `keep` accepts; the count of such samples goes to *samples.
double reproduction_error(
    const TSpline& merged, const ParamMap& map, const TSpline& original, unsigned seed, int n,
    int* samples, const std::function<bool(Param)>& keep = [](Param) { return true; }) {
  const DirectEvaluator em(merged), eo(original);
  const ParamBox box = eo.bounds();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> us(box.s0, box.s1), ut(box.t0, box.t1);
  double worst = 0;
  *samples = 0;
  for (int k = 0; k < n; ++k) {
    const Param p{us(rng), ut(rng)};
    if (!eo.in_domain(p) || !keep(p)) continue;
    ++*samples;
    worst = std::max(worst, distance(eo.point(p), em.point(map(p))));
  }
  return worst;
}

// The knot values along the seam of the result, distinct, in order.
std::vector<double> seam_knots(const TSpline& ts, const MergeReport& rep, bool along_t) {
  std::vector<double> out;
  for (VertexId v : rep.seam) {
    const Param p = ts.parameterization().param(v);
    const double x = along_t ? p.t : p.s;
    if (out.empty() || x > out.back() + 1e-12) out.push_back(x);
  }
  return out;
}

struct Merged {
  TSpline a, b, result;
  MergeReport report;
};

Merged merge_patches(const PatchSpec& pa, const PatchSpec& pb, const MergeOptions& opt = {}) {
  Merged m;
  m.a = tspline_from_tensor_grid(make_patch(seam_curve(pa.rational), pa));
  m.b = tspline_from_tensor_grid(make_patch(seam_curve(pb.rational), pb));
  EXPECT_EQ(check_merge(m.a, pa.side, m.b, pb.side, opt), "");
  m.result = merge(m.a, pa.side, m.b, pb.side, opt, &m.report);
  return m;
}

// C0 properties: valid, analysis-suitable, both sides exactly reproduced, the seam watertight and
// shared.
void expect_exact_c0(const Merged& m, unsigned seed) {
  EXPECT_TRUE(is_valid(validate(m.result))) << testing::describe(validate(m.result));
  EXPECT_TRUE(check_analysis_suitable(m.result).suitable);
  const double size = model_size(m.a, m.b);
  int na = 0, nb = 0;
  const double ea = reproduction_error(m.result, m.report.map_a, m.a, seed, 1300, &na);
  const double eb = reproduction_error(m.result, m.report.map_b, m.b, seed + 1, 1300, &nb);
  EXPECT_GE(na, 1000);
  EXPECT_GE(nb, 1000);
  EXPECT_LE(ea, 1e-12 * size);
  EXPECT_LE(eb, 1e-12 * size);
  std::cout << "C0 reproduction: a " << ea << " at " << na << " samples, b " << eb << " at " << nb
            << " samples (model size " << size << ")\n";
  const MergeReport& r = m.report;
  EXPECT_EQ(r.points_after,
            r.points_a + r.added_a.size() + r.points_b + r.added_b.size() - r.seam_points);
  EXPECT_EQ(r.points_after, m.result.n_control_points());
  EXPECT_LE(r.max_seam_gap, 1e-12 * size);
  // The seam row is shared: its inner points are interior vertices of the result.
  ASSERT_GE(r.seam.size(), 4u);
  for (std::size_t i = 2; i + 2 < r.seam.size(); ++i)
    EXPECT_FALSE(m.result.mesh().is_boundary(r.seam[i])) << i;
}

TEST(MergeC0, S03ExampleSeamIntervalsBecomeTheirUnion) {
  const Merged m = merge_patches(spec_a(), spec_b());
  expect_exact_c0(m, 1);
  // 1,3,2,2 and 2,1,4,1 both become 1,1,1,1,2,1,1 (S03 section 6).
  const std::vector<double> knots = seam_knots(m.result, m.report, true);
  std::vector<double> intervals;
  for (std::size_t i = 1; i < knots.size(); ++i) intervals.push_back(knots[i] - knots[i - 1]);
  ASSERT_EQ(intervals.size(), 7u);
  const std::vector<double> want{1, 1, 1, 1, 2, 1, 1};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(intervals[i], want[i], 1e-12) << i;
  EXPECT_FALSE(m.report.added_a.empty());
  EXPECT_FALSE(m.report.added_b.empty());
  // Local: a full row through each surface would add a whole column of points per knot.
  EXPECT_LT(m.report.added_a.size(), 3 * 9u);
  EXPECT_GT(m.report.nurbs_points, m.report.points_after);
  std::cout << "S03 example: a " << m.report.points_a << " + " << m.report.added_a.size() << ", b "
            << m.report.points_b << " + " << m.report.added_b.size() << ", seam "
            << m.report.seam_points << ", result " << m.report.points_after << ", NURBS "
            << m.report.nurbs_points << "\n";
}

TEST(MergeC0, TheSeamIsWatertightAndNotC1WhenTheTangentsDiffer) {
  const Merged m = merge_patches(spec_a(), spec_b());
  const DirectEvaluator em(m.result), ea(m.a), eb(m.b);
  const double seam_s = m.result.parameterization().param(m.report.seam.front()).s;
  EXPECT_EQ(seam_s, 6.0);
  const double size = model_size(m.a, m.b);
  double gap = 0, jump = 0, min_angle = INFINITY;
  for (int i = 0; i <= 200; ++i) {
    const double u = 8.0 * i / 200;                 // b's seam parameter
    const Param q = m.report.map_b(Param{0.0, u});  // on the result
    gap = std::max(gap, distance(ea.point(q), eb.point(Param{0.0, u})));
    const SurfacePoint lo = em.evaluate(q, {Approach::kFromBelow, Approach::kAuto});
    const SurfacePoint hi = em.evaluate(q, {Approach::kFromAbove, Approach::kAuto});
    jump = std::max(jump, distance(lo.p, hi.p));
    if (lo.regular && hi.regular)
      min_angle = std::min(
          min_angle, std::acos(std::clamp(dot(lo.normal.as_vec(), hi.normal.as_vec()), -1.0, 1.0)));
  }
  EXPECT_LE(gap, 1e-12 * size);   // both sides' seam curves are the same curve
  EXPECT_LE(jump, 1e-12 * size);  // C0: no jump in position
  EXPECT_GT(min_angle, 0.1);      // a crease: the normals differ all along the seam
  std::cout << "C0 seam: gap " << gap << ", position jump " << jump << ", smallest crease angle "
            << min_angle << " rad\n";
}

TEST(MergeC0, RotatedScaledReflectedAndReversedSeams) {
  struct Case {
    const char* name;
    PatchSpec b;
    bool reverse;
  };
  std::vector<Case> cases;
  // b's seam on t_min, its along axis s, with twice the parameter length (scale 1/2).
  PatchSpec rot = spec_b();
  rot.side = DomainSide::kTMin;
  rot.along = {0, 0, 0, 0, 4, 6, 14, 16, 16, 16, 16};
  cases.push_back({"t_min, scaled", rot, false});
  // b's seam on s_max: b is reflected onto a's plane (face loops reversed).
  PatchSpec refl = spec_b();
  refl.side = DomainSide::kSMax;
  cases.push_back({"s_max, reflected", refl, false});
  // b's seam on t_max, running the other way.
  PatchSpec rev = spec_b();
  rev.side = DomainSide::kTMax;
  rev.reversed = true;
  rev.along = {0, 0, 0, 0, 0.5, 2, 3.5, 4, 4, 4, 4};
  cases.push_back({"t_max, reversed", rev, true});
  unsigned seed = 20;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    MergeOptions opt;
    opt.reverse_seam = c.reverse;
    const Merged m = merge_patches(spec_a(), c.b, opt);
    expect_exact_c0(m, seed += 2);
    // Without reverse_seam the reversed seam does not meet: refused with the gap.
    if (c.reverse) {
      const std::string why = check_merge(m.a, DomainSide::kSMax, m.b, c.b.side);
      EXPECT_NE(why.find("do not meet"), std::string::npos) << why;
    }
  }
}

TEST(MergeC0, RationalSurfacesWithScaledWeights) {
  PatchSpec pb = spec_b(true);
  pb.weight_scale = 2.5;  // b's weights proportional, not equal, to a's on the seam
  const Merged m = merge_patches(spec_a(true), pb);
  expect_exact_c0(m, 40);
  // Non-proportional seam weights are refused.
  TensorGrid g = make_patch(seam_curve(true), pb);
  g.weights[static_cast<std::size_t>(3 * g.nu)] *= 1.3;  // a seam point of b (i = 0)
  const TSpline bad = tspline_from_tensor_grid(g);
  // The seam curves differ then: refused as a gap, and with a loose gap tolerance for the weights.
  std::string why = check_merge(m.a, DomainSide::kSMax, bad, DomainSide::kSMin);
  EXPECT_NE(why.find("do not meet"), std::string::npos) << why;
  MergeOptions loose;
  loose.gap_tolerance = 1;
  why = check_merge(m.a, DomainSide::kSMax, bad, DomainSide::kSMin, loose);
  EXPECT_NE(why.find("weights are not proportional"), std::string::npos) << why;
}

TEST(MergeC0, NurbsInput) {
  const TensorGrid ga = make_patch(seam_curve(false), spec_a());
  const TensorGrid gb = make_patch(seam_curve(false), spec_b());
  EXPECT_EQ(check_merge(ga, DomainSide::kSMax, gb, DomainSide::kSMin), "");
  MergeReport rep;
  const TSpline out = merge(ga, DomainSide::kSMax, gb, DomainSide::kSMin, {}, &rep);
  Merged m{tspline_from_tensor_grid(ga), tspline_from_tensor_grid(gb), out, rep};
  expect_exact_c0(m, 50);
}

TEST(MergeC2, SmoothAcrossTheSeamAndUnchangedBeyondThreeBays) {
  for (bool rational : {false, true}) {
    SCOPED_TRACE(rational ? "rational" : "polynomial");
    MergeOptions opt;
    opt.continuity = Continuity::kC2;
    const Merged m = merge_patches(spec_a(rational), spec_b(rational), opt);
    EXPECT_TRUE(is_valid(validate(m.result))) << testing::describe(validate(m.result));
    EXPECT_TRUE(check_analysis_suitable(m.result).suitable);
    const double size = model_size(m.a, m.b);
    // a's handle row stays at s = 6 (a's coordinates are kept); the seam moves out by a's first
    // bay (1), b's handle row by b's (1) more.
    const double seam_s = m.result.parameterization().param(m.report.seam.front()).s;
    EXPECT_NEAR(seam_s, 7.0, 1e-12);
    EXPECT_NEAR(m.report.map_b(Param{0, 0}).s, 8.0, 1e-12);
    // Continuity across the seam: first and second s-derivatives from both sides.
    const DirectEvaluator em(m.result);
    double d1 = 0, d2 = 0, scale1 = 0, scale2 = 0;
    for (int i = 0; i <= 100; ++i) {
      const Param q{seam_s, 8.0 * i / 100};
      const SurfacePoint lo = em.evaluate(q, {Approach::kFromBelow, Approach::kAuto});
      const SurfacePoint hi = em.evaluate(q, {Approach::kFromAbove, Approach::kAuto});
      d1 = std::max(d1, norm(lo.ds - hi.ds));
      d2 = std::max(d2, norm(lo.dss - hi.dss));
      scale1 = std::max(scale1, norm(lo.ds));
      scale2 = std::max(scale2, norm(lo.dss));
    }
    EXPECT_LE(d1, 1e-9 * scale1);
    EXPECT_LE(d2, 1e-9 * scale2);
    {
      // Control: measured the same way, the C0 merge of the same surfaces jumps.
      const Merged c0 = merge_patches(spec_a(rational), spec_b(rational));
      const DirectEvaluator e0(c0.result);
      const Param q{6.0, 2.7};
      const SurfacePoint lo = e0.evaluate(q, {Approach::kFromBelow, Approach::kAuto});
      const SurfacePoint hi = e0.evaluate(q, {Approach::kFromAbove, Approach::kAuto});
      EXPECT_GT(norm(lo.ds - hi.ds), 0.1 * norm(lo.ds));
    }
    // Locality: farther than three bays from the handle rows the shape is a's and b's exactly;
    // inside that band it changed.
    int n_far = 0, n_near = 0;
    const double far_a = reproduction_error(m.result, m.report.map_a, m.a, 60, 3000, &n_far,
                                            [](Param p) { return p.s <= 3.0; });
    const double near_a = reproduction_error(m.result, m.report.map_a, m.a, 61, 3000, &n_near,
                                             [](Param p) { return p.s > 5.0; });
    EXPECT_GE(n_far, 1000);
    EXPECT_LE(far_a, 1e-12 * size);
    EXPECT_GT(near_a, 1e-4);
    const double far_b = reproduction_error(m.result, m.report.map_b, m.b, 62, 3000, &n_far,
                                            [](Param p) { return p.s >= 3.0; });
    const double near_b = reproduction_error(m.result, m.report.map_b, m.b, 63, 3000, &n_near,
                                             [](Param p) { return p.s < 1.0; });
    EXPECT_GE(n_far, 700);
    EXPECT_LE(far_b, 1e-12 * size);
    EXPECT_GT(near_b, 1e-4);
    std::cout << (rational ? "rational" : "polynomial") << " C2: ds jump " << d1 / scale1
              << ", dss jump " << d2 / scale2 << " (relative); a beyond 3 bays " << far_a
              << ", near " << near_a << "; b beyond 3 bays " << far_b << ", near " << near_b
              << "\n";
  }
}

TEST(MergeRefuses, AnUnclampedSeam) {
  const TSpline a = tspline_from_tensor_grid(make_patch(seam_curve(false), spec_a()));
  PatchSpec pb = spec_b();
  pb.across = {-3, -2, -1, 0, 1, 2, 3, 4, 5, 5, 5, 5};  // floating at s_min
  const TSpline b = tspline_from_tensor_grid(make_patch(seam_curve(false), pb));
  const std::string why = check_merge(a, DomainSide::kSMax, b, DomainSide::kSMin);
  EXPECT_NE(why.find("not clamped"), std::string::npos) << why;
  EXPECT_THROW(merge(a, DomainSide::kSMax, b, DomainSide::kSMin), InvalidInput);
}

TEST(MergeRefuses, ANonRectangularDomainAndSidesThatDoNotMeet) {
  const TSpline a = tspline_from_tensor_grid(make_patch(seam_curve(false), spec_a()));
  const TSpline l = testing::shaped(testing::l_shaped_lines(), 3);
  std::string why = check_merge(a, DomainSide::kSMax, l, DomainSide::kSMin);
  EXPECT_NE(why.find("not a rectangle"), std::string::npos) << why;
  // a's s_min side is nowhere near b's seam.
  const TSpline b = tspline_from_tensor_grid(make_patch(seam_curve(false), spec_b()));
  why = check_merge(a, DomainSide::kSMin, b, DomainSide::kSMin);
  EXPECT_NE(why.find("do not meet"), std::string::npos) << why;
  // A larger gap tolerance closes a small gap by averaging.
  TensorGrid g = make_patch(seam_curve(false), spec_b());
  g.points[static_cast<std::size_t>(3 * g.nu)].z += 1e-6;
  const TSpline moved = tspline_from_tensor_grid(g);
  EXPECT_NE(check_merge(a, DomainSide::kSMax, moved, DomainSide::kSMin), "");
  MergeOptions loose;
  loose.gap_tolerance = 1e-5;
  MergeReport rep;
  const TSpline out = merge(a, DomainSide::kSMax, moved, DomainSide::kSMin, loose, &rep);
  EXPECT_GT(rep.max_seam_gap, 1e-7);
  EXPECT_LE(rep.max_seam_gap, 1e-6 + 1e-12);
  EXPECT_TRUE(is_valid(validate(out)));
}

// Three faces of a cube around its corner P = origin: A in y = 0, B in x = 0, C in z = 0.
TensorGrid flat_patch(const std::function<Point3(double, double)>& f) {
  TensorGrid g;
  g.nu = g.nv = 4;
  g.u_knots = g.v_knots = {0, 0, 0, 0, 1, 1, 1, 1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) g.points.push_back(f(i / 3.0, j / 3.0));
  return g;
}

TEST(MergeRefuses, PatchesAroundACornerWouldMakeAStarPoint) {
  const TSpline a = tspline_from_tensor_grid(flat_patch([](double s, double t) {
    return Point3{1 - s, 0, t};
  }));
  const TSpline b = tspline_from_tensor_grid(flat_patch([](double s, double t) {
    return Point3{0, s, t};
  }));
  MergeReport rep;
  const TSpline ab = merge(a, DomainSide::kSMax, b, DomainSide::kSMin, {}, &rep);
  EXPECT_TRUE(is_valid(validate(ab)));
  // C = z = 0 touches A along y = 0 and B along x = 0: joining it to AB's bottom (A's and B's
  // bottom edges) would wrap C's boundary around its corner P, three faces around P.
  const TSpline c = tspline_from_tensor_grid(flat_patch([](double s, double t) {
    return Point3{s, t, 0};
  }));
  for (DomainSide sc : {DomainSide::kSMin, DomainSide::kTMin}) {
    const std::string why = check_merge(ab, DomainSide::kTMin, c, sc);
    EXPECT_NE(why.find("would make a star point at ("), std::string::npos) << why;
    EXPECT_NE(why.find("(valence 3)"), std::string::npos) << why;
    EXPECT_NE(why.find("merge --join"), std::string::npos) << why;
    EXPECT_THROW(merge(ab, DomainSide::kTMin, c, sc), InvalidInput);
  }
}

TEST(MergeRefuses, DifferentSeamMultiplicities) {
  // b's seam has a double knot at t = 3 (a zero interval between two seam points), a's a simple
  // one: the rows cannot be paired point for point.
  const TSpline a = tspline_from_tensor_grid(make_patch(seam_curve(false), spec_a()));
  PatchSpec pb = spec_b();
  pb.along = {0, 0, 0, 0, 2, 3, 3, 7, 8, 8, 8, 8};
  const TSpline b = tspline_from_tensor_grid(make_patch(seam_curve(false), pb));
  const std::string why = check_merge(a, DomainSide::kSMax, b, DomainSide::kSMin);
  EXPECT_NE(why.find("t = 3"), std::string::npos) << why;
  EXPECT_NE(why.find("multiplicities"), std::string::npos) << why;
}

}  // namespace
}  // namespace loftsman
