// cubic_basis against references that share no code with it: explicit piecewise polynomials
// (uniform knots, Bernstein), the truncated-power / divided-difference definition (distinct
// knots) and a Cox-de Boor recursion carried out on exact Taylor polynomials (any knots, so also
// repeated ones). Derivatives come out of those references exactly, not by finite differences.

#include "loftsman/basis/bspline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace loftsman {
namespace {

using Knots = std::array<double, 5>;

// A cubic polynomial in y = x - x0: c[0] + c[1] y + c[2] y^2 + c[3] y^3, exact for one span.
struct Poly {
  std::array<double, 4> c{};
};

// (alpha + beta y) * p, truncated to degree 3 (exact here: the recursion never exceeds 3).
Poly times_linear(const Poly& p, double alpha, double beta) {
  Poly r;
  for (int i = 0; i < 4; ++i) {
    r.c[i] += alpha * p.c[i];
    if (i + 1 < 4) r.c[i + 1] += beta * p.c[i];
  }
  return r;
}

Poly add(const Poly& a, const Poly& b) {
  Poly r;
  for (int i = 0; i < 4; ++i) r.c[i] = a.c[i] + b.c[i];
  return r;
}

// Cox-de Boor, N_{i,0} = indicator of the span containing x on the requested side, evaluated as
// polynomials in y = x - x0 so that value, first and second derivative are the Taylor
// coefficients c0, c1, 2 c2. 0/0 = 0 as usual.
Jet1 cox_de_boor(const Knots& k, double x0, Side side) {
  Poly n[4][4];
  for (int i = 0; i < 4; ++i) {
    const bool in =
        side == Side::kAbove ? (k[i] <= x0 && x0 < k[i + 1]) : (k[i] < x0 && x0 <= k[i + 1]);
    n[0][i].c[0] = in ? 1.0 : 0.0;
  }
  for (int p = 1; p <= 3; ++p) {
    for (int i = 0; i + p <= 3; ++i) {
      Poly left, right;
      const double dl = k[i + p] - k[i];
      const double dr = k[i + p + 1] - k[i + 1];
      // (x - k_i) / dl = ((x0 - k_i) + y) / dl
      if (dl > 0) left = times_linear(n[p - 1][i], (x0 - k[i]) / dl, 1.0 / dl);
      // (k_{i+p+1} - x) / dr = ((k_{i+p+1} - x0) - y) / dr
      if (dr > 0) right = times_linear(n[p - 1][i + 1], (k[i + p + 1] - x0) / dr, -1.0 / dr);
      n[p][i] = add(left, right);
    }
  }
  return {n[3][0].c[0], n[3][0].c[1], 2.0 * n[3][0].c[2]};
}

// N[k0..k4](x) = (k4 - k0) [k0,...,k4] (. - x)_+^3 for distinct knots (de Boor, ch. IX).
Jet1 truncated_power(const Knots& k, double x) {
  Jet1 r;
  for (int j = 0; j < 5; ++j) {
    double den = 1.0;
    for (int m = 0; m < 5; ++m)
      if (m != j) den *= k[j] - k[m];
    const double u = std::max(k[j] - x, 0.0);
    r.f += u * u * u / den;
    r.d1 += -3.0 * u * u / den;
    r.d2 += 6.0 * u / den;
  }
  const double scale = k[4] - k[0];
  r.f *= scale;
  r.d1 *= scale;
  r.d2 *= scale;
  return r;
}

// The uniform cubic B-spline on [0,1,2,3,4], piece by piece (the textbook 1/6 x^3 ... form).
Jet1 uniform_reference(double x, Side side) {
  if (x < 0 || x > 4) return {};
  int piece = static_cast<int>(std::floor(x));
  if (side == Side::kBelow && x == std::floor(x)) piece -= 1;
  if (piece < 0 || piece > 3) return {};
  switch (piece) {
    case 0:
      return {x * x * x / 6, x * x / 2, x};
    case 1:
      return {(-3 * x * x * x + 12 * x * x - 12 * x + 4) / 6, (-9 * x * x + 24 * x - 12) / 6,
              (-18 * x + 24) / 6};
    case 2:
      return {(3 * x * x * x - 24 * x * x + 60 * x - 44) / 6, (9 * x * x - 48 * x + 60) / 6,
              (18 * x - 48) / 6};
    default: {
      const double u = 4 - x;
      return {u * u * u / 6, -u * u / 2, u};
    }
  }
}

// Checks value and derivatives; derivative tolerances are relative to the natural scale of the
// k-th derivative of a function of height ~1 on the support, (1 / span)^k, or to the value.
void expect_jet_near(const Jet1& got, const Jet1& want, double width, const char* what) {
  const double s1 = 1.0 / width, s2 = s1 * s1;
  EXPECT_NEAR(got.f, want.f, 1e-12 * std::max(1.0, std::abs(want.f))) << what;
  EXPECT_NEAR(got.d1, want.d1, 1e-12 * std::max(s1, std::abs(want.d1))) << what;
  EXPECT_NEAR(got.d2, want.d2, 1e-12 * std::max(s2, std::abs(want.d2))) << what;
}

void expect_zero(const Jet1& j, const char* what) {
  EXPECT_EQ(j.f, 0.0) << what;
  EXPECT_EQ(j.d1, 0.0) << what;
  EXPECT_EQ(j.d2, 0.0) << what;
}

TEST(CubicBasis, UniformMatchesExplicitPieces) {
  const Knots k{0, 1, 2, 3, 4};
  for (int i = 0; i <= 400; ++i) {
    const double x = 4.0 * i / 400.0;
    for (Side side : {Side::kAbove, Side::kBelow}) {
      SCOPED_TRACE(x);
      expect_jet_near(cubic_basis(k, x, side), uniform_reference(x, side), 4.0, "uniform");
    }
  }
  // Known values: 1/6, 2/3, 1/6 at the interior knots; slopes +-1/2 at 1 and 3.
  EXPECT_NEAR(cubic_basis(k, 1, Side::kAbove).f, 1.0 / 6, 1e-15);
  EXPECT_NEAR(cubic_basis(k, 2, Side::kAbove).f, 2.0 / 3, 1e-15);
  EXPECT_NEAR(cubic_basis(k, 3, Side::kBelow).f, 1.0 / 6, 1e-15);
  EXPECT_NEAR(cubic_basis(k, 1, Side::kBelow).d1, 0.5, 1e-15);
  EXPECT_NEAR(cubic_basis(k, 3, Side::kAbove).d1, -0.5, 1e-15);
}

TEST(CubicBasis, ShiftedAndScaledUniformFollowsChainRule) {
  const double a = -3.25, h = 0.37;
  const Knots k{a, a + h, a + 2 * h, a + 3 * h, a + 4 * h};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  for (int i = 0; i < 500; ++i) {
    const double xi = u(rng);
    const double x = a + h * xi;
    const Jet1 ref = uniform_reference((x - a) / h, Side::kAbove);
    const Jet1 want{ref.f, ref.d1 / h, ref.d2 / (h * h)};
    expect_jet_near(cubic_basis(k, x, Side::kAbove), want, 4 * h, "scaled uniform");
  }
}

TEST(CubicBasis, BernsteinFromClampedKnots) {
  // [a,a,a,a,b], [a,a,a,b,b], [a,a,b,b,b], [a,b,b,b,b] are the cubic Bernstein polynomials.
  const double a = 1.5, b = 4.0, h = b - a;
  const std::array<Knots, 4> ks{Knots{a, a, a, a, b}, Knots{a, a, a, b, b}, Knots{a, a, b, b, b},
                                Knots{a, b, b, b, b}};
  for (int i = 0; i <= 200; ++i) {
    const double x = a + h * i / 200.0;
    const double u = (x - a) / h, v = 1 - u;
    const std::array<Jet1, 4> want{
        Jet1{v * v * v, -3 * v * v / h, 6 * v / (h * h)},
        Jet1{3 * u * v * v, 3 * (v * v - 2 * u * v) / h, 3 * (-4 * v + 2 * u) / (h * h)},
        Jet1{3 * u * u * v, 3 * (2 * u * v - u * u) / h, 3 * (2 * v - 4 * u) / (h * h)},
        Jet1{u * u * u, 3 * u * u / h, 6 * u / (h * h)}};
    for (int f = 0; f < 4; ++f) {
      SCOPED_TRACE(testing::Message() << "bernstein " << f << " at " << x);
      // Inside [a, b] the single piece is used from either side, except that the side outside the
      // support gives zero at the ends.
      if (i < 200) expect_jet_near(cubic_basis(ks[f], x, Side::kAbove), want[f], h, "above");
      if (i > 0) expect_jet_near(cubic_basis(ks[f], x, Side::kBelow), want[f], h, "below");
    }
  }
}

TEST(CubicBasis, DistinctRandomKnotsMatchTruncatedPowers) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> gap(0.75, 1.25), start(-2.0, 2.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Knots k;
    k[0] = start(rng);
    for (int i = 1; i < 5; ++i) k[i] = k[i - 1] + gap(rng);
    for (int i = 0; i < 20; ++i) {
      const double x = k[0] + (k[4] - k[0]) * unit(rng);
      SCOPED_TRACE(testing::Message() << "trial " << trial << " x " << x);
      const Jet1 want = truncated_power(k, x);
      expect_jet_near(cubic_basis(k, x, Side::kAbove), want, k[4] - k[0], "above");
      expect_jet_near(cubic_basis(k, x, Side::kBelow), want, k[4] - k[0], "below");
      // Independent references agree with each other too (guards the references themselves).
      expect_jet_near(cox_de_boor(k, x, Side::kAbove), want, k[4] - k[0], "cox-de boor ref");
    }
    // At interior simple knots the function is C2: both sides agree with the C2 reference.
    for (int j = 1; j < 4; ++j) {
      const Jet1 want = truncated_power(k, k[j]);
      expect_jet_near(cubic_basis(k, k[j], Side::kAbove), want, k[4] - k[0], "knot above");
      expect_jet_near(cubic_basis(k, k[j], Side::kBelow), want, k[4] - k[0], "knot below");
    }
  }
}

// Random nonuniform knots with every pattern of repeated knots (multiplicity up to 4).
std::vector<Knots> repeated_knot_vectors(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> gap(0.3, 1.7), start(-1.0, 1.0);
  std::vector<Knots> out;
  // Each pattern lists which of the four gaps are zero.
  for (int mask = 1; mask < 16; ++mask) {
    if (mask == 15) continue;  // all equal: degenerate, tested separately
    for (int rep = 0; rep < 6; ++rep) {
      Knots k;
      k[0] = start(rng);
      for (int i = 1; i < 5; ++i) k[i] = k[i - 1] + ((mask >> (i - 1)) & 1 ? 0.0 : gap(rng));
      out.push_back(k);
    }
  }
  return out;
}

TEST(CubicBasis, RepeatedKnotsMatchCoxDeBoorReference) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Knots& k : repeated_knot_vectors(rng)) {
    SCOPED_TRACE(testing::Message()
                 << "knots " << k[0] << " " << k[1] << " " << k[2] << " " << k[3] << " " << k[4]);
    const double w = k[4] - k[0];
    // The smallest positive span sets the derivative scale.
    double h = w;
    for (int i = 0; i < 4; ++i)
      if (k[i + 1] > k[i]) h = std::min(h, k[i + 1] - k[i]);
    for (int i = 0; i < 40; ++i) {
      const double x = k[0] + w * unit(rng);
      for (Side side : {Side::kAbove, Side::kBelow})
        expect_jet_near(cubic_basis(k, x, side), cox_de_boor(k, x, side), h, "random x");
    }
    // Exactly at every knot, from each side.
    for (int j = 0; j < 5; ++j)
      for (Side side : {Side::kAbove, Side::kBelow})
        expect_jet_near(cubic_basis(k, k[j], side), cox_de_boor(k, k[j], side), h, "at knot");
  }
}

TEST(CubicBasis, SidesPickTheOneSidedPieceAtMultipleKnots) {
  // Double knot at 1: C1 there, the second derivative jumps.
  {
    const Knots k{0, 1, 1, 2, 3};
    const Jet1 lo = cubic_basis(k, 1, Side::kBelow), hi = cubic_basis(k, 1, Side::kAbove);
    EXPECT_NEAR(lo.f, hi.f, 1e-15);
    EXPECT_NEAR(lo.d1, hi.d1, 1e-14);
    EXPECT_GT(std::abs(lo.d2 - hi.d2), 0.1);
    expect_jet_near(lo, cox_de_boor(k, 1, Side::kBelow), 1, "double below");
    expect_jet_near(hi, cox_de_boor(k, 1, Side::kAbove), 1, "double above");
    // One-sided pieces continue the neighbouring interior values.
    const double e = 1e-7;
    EXPECT_NEAR(cubic_basis(k, 1 - e, Side::kAbove).d2, lo.d2, 1e-5);
    EXPECT_NEAR(cubic_basis(k, 1 + e, Side::kAbove).d2, hi.d2, 1e-5);
  }
  // Triple knot at 1: C0, the first derivative jumps.
  {
    const Knots k{0, 1, 1, 1, 2};
    const Jet1 lo = cubic_basis(k, 1, Side::kBelow), hi = cubic_basis(k, 1, Side::kAbove);
    EXPECT_NEAR(lo.f, 1.0, 1e-15);  // interpolates at a triple knot
    EXPECT_NEAR(hi.f, 1.0, 1e-15);
    EXPECT_NEAR(lo.d1, 3.0, 1e-14);
    EXPECT_NEAR(hi.d1, -3.0, 1e-14);
  }
  // Quadruple knot at the end of the support: the function jumps from 1 to 0.
  {
    const Knots k{0, 1, 1, 1, 1};
    const Jet1 lo = cubic_basis(k, 1, Side::kBelow);
    EXPECT_NEAR(lo.f, 1.0, 1e-15);
    EXPECT_NEAR(lo.d1, 3.0, 1e-14);
    EXPECT_NEAR(lo.d2, 6.0, 1e-13);
    expect_zero(cubic_basis(k, 1, Side::kAbove), "quadruple end, above");
    const Knots k0{0, 0, 0, 0, 1};
    const Jet1 hi = cubic_basis(k0, 0, Side::kAbove);
    EXPECT_NEAR(hi.f, 1.0, 1e-15);
    EXPECT_NEAR(hi.d1, -3.0, 1e-14);
    EXPECT_NEAR(hi.d2, 6.0, 1e-13);
    expect_zero(cubic_basis(k0, 0, Side::kBelow), "quadruple start, below");
  }
}

TEST(CubicBasis, ZeroOutsideTheSupport) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Knots> ks = repeated_knot_vectors(rng);
  ks.push_back({0, 1, 2, 3, 4});
  ks.push_back({-2, -1.5, 0, 0.25, 3});
  for (const Knots& k : ks) {
    const double w = k[4] - k[0];
    for (int i = 0; i < 20; ++i) {
      const double below = k[0] - w * (1e-9 + unit(rng));
      const double above = k[4] + w * (1e-9 + unit(rng));
      for (Side side : {Side::kAbove, Side::kBelow}) {
        expect_zero(cubic_basis(k, below, side), "left of support");
        expect_zero(cubic_basis(k, above, side), "right of support");
      }
    }
    // At the ends, the side facing away from the support is the zero piece.
    expect_zero(cubic_basis(k, k[0], Side::kBelow), "k0 from below");
    expect_zero(cubic_basis(k, k[4], Side::kAbove), "k4 from above");
  }
  // With the outermost knot simple, the inner one-sided jets at the ends vanish too (C2 to zero).
  expect_jet_near(cubic_basis({0, 1, 2, 3, 4}, 0, Side::kAbove), Jet1{}, 4, "simple k0 from above");
  expect_jet_near(cubic_basis({0, 1, 2, 3, 4}, 4, Side::kBelow), Jet1{}, 4, "simple k4 from below");
}

TEST(CubicBasis, DegenerateKnotVectorIsZero) {
  for (double x : {-1.0, 2.0, 2.5, 3.0})
    for (Side side : {Side::kAbove, Side::kBelow})
      expect_zero(cubic_basis({2, 2, 2, 2, 2}, x, side), "all knots equal");
}

TEST(CubicBasis, FunctionsOfAKnotVectorSumToOne) {
  // Partition of unity of the B-splines of one knot vector on [t_3, t_{n}], with zero derivative
  // sums; a knot vector with clamped ends, a double and a triple interior knot.
  const std::vector<double> t{0,   0,   0,   0,   0.4, 1.1, 1.1, 2.0,
                              2.3, 2.3, 2.3, 3.0, 3.7, 3.7, 3.7, 3.7};
  const int n = static_cast<int>(t.size()) - 4;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> xs;
  for (int i = 0; i < 300; ++i) xs.push_back(t[3] + (t[n] - t[3]) * unit(rng));
  for (int i = 3; i <= n; ++i) xs.push_back(t[i]);
  for (double x : xs) {
    for (Side side : {Side::kAbove, Side::kBelow}) {
      if ((side == Side::kAbove && x == t[n]) || (side == Side::kBelow && x == t[3])) continue;
      Jet1 sum;
      for (int i = 0; i < n; ++i) {
        const Jet1 j = cubic_basis({t[i], t[i + 1], t[i + 2], t[i + 3], t[i + 4]}, x, side);
        sum.f += j.f;
        sum.d1 += j.d1;
        sum.d2 += j.d2;
      }
      SCOPED_TRACE(x);
      EXPECT_NEAR(sum.f, 1.0, 1e-14);
      // Derivatives of single functions reach ~3/0.3 and ~6/0.3^2: relative 1e-12 of those.
      EXPECT_NEAR(sum.d1, 0.0, 1e-12 * 10);
      EXPECT_NEAR(sum.d2, 0.0, 1e-12 * 100);
    }
  }
}

}  // namespace
}  // namespace loftsman
