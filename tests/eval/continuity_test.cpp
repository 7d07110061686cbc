// Continuity measured on the evaluated surface (algorithms.md 2.3 and 11.7-11.8): across a knot
// line of multiplicity m a cubic T-spline is C^(3-m). One-sided limits come from EvalOptions
// (kFromBelow / kFromAbove) exactly on the line; control points are perturbed at random so that
// every derivative that may jump does.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

TSpline make_tspline(const IndexLines& lines, unsigned seed, bool rational) {
  FaceList fl = face_list_from_index_lines(lines);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), lift(-1.0, 1.0), weight(0.5, 2.0);
  for (Point3& p : fl.points)
    p = {3.0 + p.x + jitter(rng), 1.0 + 1.2 * p.y + jitter(rng),
         0.6 * std::cos(p.x + p.y) + 0.5 * lift(rng)};
  if (rational) {
    fl.weights.clear();
    for (std::size_t i = 0; i < fl.points.size(); ++i) fl.weights.push_back(weight(rng));
  }
  return tspline_from_face_list(fl);
}

// A knot line to cross: s = value (across_s) or t = value, sampled for the other parameter in
// (lo, hi); m is the multiplicity of the knot in the blending functions there.
struct CrossCase {
  std::string name;
  IndexLines lines;
  bool across_s = true;
  double value = 0, lo = 0, hi = 0;
  int m = 1;
  double delta = 0.25;  // distance to probe one-sided third derivatives (inside the next spans)
};

std::ostream& operator<<(std::ostream& os, const CrossCase& c) {
  return os << c.name;
}

std::vector<CrossCase> cases() {
  const std::vector<double> simple{0, 0, 1, 2, 3, 4, 4}, twice{0, 0, 1, 2, 2, 3, 4, 4},
      thrice{0, 0, 1, 2, 2, 2, 3, 4, 4}, other{0, 0, 1, 2, 3, 3};
  std::vector<CrossCase> v;
  v.push_back({"SimpleKnotS", full_grid_lines(simple, other), true, 2, 0, 3, 1});
  v.push_back({"DoubleKnotS", full_grid_lines(twice, other), true, 2, 0, 3, 2});
  v.push_back({"TripleKnotS", full_grid_lines(thrice, other), true, 2, 0, 3, 3});
  v.push_back({"SimpleKnotT", full_grid_lines(other, simple), false, 2, 0, 3, 1});
  v.push_back({"DoubleKnotT", full_grid_lines(other, twice), false, 2, 0, 3, 2});
  v.push_back({"TripleKnotT", full_grid_lines(other, thrice), false, 2, 0, 3, 3});
  // Interior knot lines next to a clamped boundary: one zero interval from the boundary already.
  v.push_back({"SimpleKnotNextToBoundary", full_grid_lines(simple, other), true, 1, 0, 3, 1});
  // The partial line itself and its face extensions below and above it.
  v.push_back({"PartialLine", testing::partial_line_mesh(), true, 2.5, 1, 3, 1, 0.2});
  v.push_back(
      {"FaceExtensionBelowTJunction", testing::partial_line_mesh(), true, 2.5, 0, 1, 1, 0.2});
  v.push_back(
      {"FaceExtensionAboveTJunction", testing::partial_line_mesh(), true, 2.5, 3, 4, 1, 0.2});
  // The t-line a T-junction sits on, next to the stem.
  v.push_back({"TLineThroughTJunction", testing::partial_line_mesh(), false, 3, 2, 3, 1, 0.2});
  return v;
}

// Derivatives named by direction relative to the line: n across it, a along it.
struct Across {
  Vec3 p, n, a, nn, na, aa;
};

Across across(const SurfaceDerivatives& d, bool across_s) {
  if (across_s) return {d.p.as_vec(), d.ds, d.dt, d.dss, d.dst, d.dtt};
  return {d.p.as_vec(), d.dt, d.ds, d.dtt, d.dst, d.dss};
}

class Continuity : public ::testing::TestWithParam<CrossCase> {
 protected:
  Param at(double along, double off = 0) const {
    const CrossCase& c = GetParam();
    return c.across_s ? Param{c.value + off, along} : Param{along, c.value + off};
  }
  EvalOptions side(Approach a) const {
    return GetParam().across_s ? EvalOptions{a, Approach::kAuto} : EvalOptions{Approach::kAuto, a};
  }
  std::vector<double> samples(unsigned seed) const {
    std::mt19937_64 rng(seed);
    const CrossCase& c = GetParam();
    const double w = c.hi - c.lo;
    std::uniform_real_distribution<double> u(c.lo + 0.02 * w, c.hi - 0.02 * w);
    std::vector<double> x(200);
    for (double& y : x) y = u(rng);
    return x;
  }
};

TEST_P(Continuity, OneSidedDerivativesAcrossTheKnotLine) {
  const CrossCase& c = GetParam();
  for (bool rational : {false, true}) {
    SCOPED_TRACE(rational ? "rational" : "polynomial");
    const TSpline ts = make_tspline(c.lines, 17, rational);
    const DirectEvaluator ev(ts);
    const std::vector<double> xs = samples(18);
    std::vector<Across> lo, hi;
    double s0 = 0, s1 = 0, s2 = 0;
    for (double x : xs) {
      lo.push_back(across(ev.derivatives(at(x), side(Approach::kFromBelow)), c.across_s));
      hi.push_back(across(ev.derivatives(at(x), side(Approach::kFromAbove)), c.across_s));
      for (const Across& d : {lo.back(), hi.back()}) {
        s0 = std::max(s0, norm(d.p));
        s1 = std::max({s1, norm(d.n), norm(d.a)});
        s2 = std::max({s2, norm(d.nn), norm(d.na), norm(d.aa)});
      }
    }
    ASSERT_GT(s1, 0);
    ASSERT_GT(s2, 0);
    const double tol = 1e-10, jump = 1e-6;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << "along = " << xs[i]);
      const Across &a = lo[i], &b = hi[i];
      // C0 always, and so the derivatives along the line.
      EXPECT_LE(norm(a.p - b.p), tol * s0);
      EXPECT_LE(norm(a.a - b.a), tol * s1);
      EXPECT_LE(norm(a.aa - b.aa), tol * s2);
      if (c.m <= 2) {  // C1
        EXPECT_LE(norm(a.n - b.n), tol * s1);
        EXPECT_LE(norm(a.na - b.na), tol * s2);
      } else {
        EXPECT_GT(norm(a.n - b.n), jump * s1) << "a triple knot must break C1";
      }
      if (c.m <= 1) {  // C2
        EXPECT_LE(norm(a.nn - b.nn), tol * s2);
      } else if (c.m == 2) {
        EXPECT_GT(norm(a.nn - b.nn), jump * s2) << "a double knot must break C2";
      }
    }
  }
}

class SimpleKnotLine : public Continuity {};

TEST_P(SimpleKnotLine, ThirdDerivativeJumps) {
  // The line is a real knot line (not a C-infinity one that a C2 test would pass trivially): the
  // one-sided third derivatives across it differ. With unit weights on a standard T-spline the
  // pieces are polynomial, so one-sided differences of the second derivative over a span are exact.
  const CrossCase& c = GetParam();
  const TSpline ts = make_tspline(c.lines, 19, false);
  const DirectEvaluator ev(ts);
  const double d = c.delta;
  for (double x : samples(20)) {
    const Vec3 nn_lo = across(ev.derivatives(at(x), side(Approach::kFromBelow)), c.across_s).nn;
    const Vec3 nn_hi = across(ev.derivatives(at(x), side(Approach::kFromAbove)), c.across_s).nn;
    const Vec3 nn_before = across(ev.derivatives(at(x, -d)), c.across_s).nn;
    const Vec3 nn_after = across(ev.derivatives(at(x, d)), c.across_s).nn;
    const Vec3 third_lo = (nn_lo - nn_before) / d, third_hi = (nn_after - nn_hi) / d;
    SCOPED_TRACE(::testing::Message() << "along = " << x);
    EXPECT_GT(norm(third_hi - third_lo), 1e-3 * std::max(norm(third_lo), norm(third_hi)));
    // The C2 tolerance above is far below how much the second derivative changes 1e-3 away.
    const Vec3 nn_near = across(ev.derivatives(at(x, 1e-3)), c.across_s).nn;
    EXPECT_GT(norm(nn_near - nn_hi), 1e3 * 1e-10 * std::max(norm(nn_near), norm(nn_hi)));
  }
}

INSTANTIATE_TEST_SUITE_P(Lines, Continuity, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<CrossCase>& i) { return i.param.name; });

std::vector<CrossCase> simple_cases() {
  std::vector<CrossCase> v;
  for (const CrossCase& c : cases())
    if (c.m == 1) v.push_back(c);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Lines, SimpleKnotLine, ::testing::ValuesIn(simple_cases()),
                         [](const ::testing::TestParamInfo<CrossCase>& i) { return i.param.name; });

}  // namespace
}  // namespace loftsman
