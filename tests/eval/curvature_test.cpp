// Normal and curvatures against closed forms (do Carmo 3-3, the Monge patch z = f(x, y)) on a
// single bicubic Bezier patch that represents z = a x^2 + b y^2 + c x y exactly: its control
// points come from blossoming the polynomial parameterisation, so the surface is the quadric
// itself, not an approximation. Also points where ds x dt = 0.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

// A polynomial of bidegree <= (3, 3): sum c[a][b] s^a t^b.
struct Poly2 {
  double c[4][4] = {};
  double operator()(double s, double t) const {
    double r = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) r += c[a][b] * std::pow(s, a) * std::pow(t, b);
    return r;
  }
};

// Elementary symmetric polynomial e_k of three values.
double elementary(const std::array<double, 3>& u, int k) {
  switch (k) {
    case 0:
      return 1;
    case 1:
      return u[0] + u[1] + u[2];
    case 2:
      return u[0] * u[1] + u[0] * u[2] + u[1] * u[2];
    default:
      return u[0] * u[1] * u[2];
  }
}

// The blossom (polar form) of p at (u1, u2, u3; v1, v2, v3): symmetric, multi-affine, and equal
// to p on the diagonal. For s^a t^b it is e_a(u) / C(3, a) * e_b(v) / C(3, b).
double blossom(const Poly2& p, const std::array<double, 3>& u, const std::array<double, 3>& v) {
  const double binom[4] = {1, 3, 3, 1};
  double r = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      r += p.c[a][b] * elementary(u, a) / binom[a] * elementary(v, b) / binom[b];
  return r;
}

// The Bezier patch of (x, y, z)(s, t) on [s0, s1] x [t0, t1]: b_ij = F(s0^(3-i) s1^i; t0^(3-j)
// t1^j).
TensorGrid bezier_patch(const Poly2& x, const Poly2& y, const Poly2& z, double s0, double s1,
                        double t0, double t1, double weight = 0) {
  TensorGrid g;
  g.nu = g.nv = 4;
  g.u_knots = {s0, s0, s0, s0, s1, s1, s1, s1};
  g.v_knots = {t0, t0, t0, t0, t1, t1, t1, t1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      std::array<double, 3> u{}, v{};
      for (int k = 0; k < 3; ++k) {
        u[k] = k < 3 - i ? s0 : s1;
        v[k] = k < 3 - j ? t0 : t1;
      }
      g.points.push_back({blossom(x, u, v), blossom(y, u, v), blossom(z, u, v)});
      if (weight > 0) g.weights.push_back(weight);
    }
  return g;
}

// x = x0 + kx s, y = y0 + ky t, z = a x^2 + b y^2 + c x y.
struct Quadric {
  std::string name;
  double a, b, c;
  double x0, kx, y0, ky;
  double weight = 0;  // > 0: the same surface written as a rational patch with equal weights
};

std::ostream& operator<<(std::ostream& os, const Quadric& q) {
  return os << q.name;
}

struct Monge {
  Vec3 p, ds, dt, dss, dst, dtt;
  Vec3 normal;
  double k1, k2, gaussian, mean;
};

// Closed forms. With p = f_x, q = f_y and r, m, n the second derivatives of f:
// K = (r n - m^2) / (1 + p^2 + q^2)^2,
// H = ((1 + q^2) r - 2 p q m + (1 + p^2) n) / (2 (1 + p^2 + q^2)^(3/2))  for the normal (-p, -q,
// 1); a parameterisation with kx ky < 0 has the opposite normal, H changes sign, K does not.
Monge closed_form(const Quadric& f, double s, double t) {
  const double x = f.x0 + f.kx * s, y = f.y0 + f.ky * t;
  const double p = 2 * f.a * x + f.c * y, q = 2 * f.b * y + f.c * x;
  const double r = 2 * f.a, m = f.c, n = 2 * f.b;
  const double g = 1 + p * p + q * q;
  const double sign = f.kx * f.ky > 0 ? 1.0 : -1.0;
  Monge out;
  out.p = {x, y, f.a * x * x + f.b * y * y + f.c * x * y};
  out.ds = f.kx * Vec3(1, 0, p);
  out.dt = f.ky * Vec3(0, 1, q);
  out.dss = f.kx * f.kx * Vec3(0, 0, r);
  out.dst = f.kx * f.ky * Vec3(0, 0, m);
  out.dtt = f.ky * f.ky * Vec3(0, 0, n);
  out.normal = sign * Vec3(-p, -q, 1) / std::sqrt(g);
  out.gaussian = (r * n - m * m) / (g * g);
  out.mean = sign * ((1 + q * q) * r - 2 * p * q * m + (1 + p * p) * n) / (2 * g * std::sqrt(g));
  // The principal curvatures are the eigenvalues of the shape operator; computed here from its
  // matrix in the (x, y) chart (II I^-1), not from H and K, to stay accurate near umbilics.
  const double E = 1 + p * p, F = p * q, G = 1 + q * q;
  const double L = sign * r / std::sqrt(g), M = sign * m / std::sqrt(g),
               N = sign * n / std::sqrt(g);
  const double det = E * G - F * F;
  // W = I^-1 II
  const double w11 = (G * L - F * M) / det, w12 = (G * M - F * N) / det;
  const double w21 = (E * M - F * L) / det, w22 = (E * N - F * M) / det;
  const double half = 0.5 * (w11 - w22);
  const double disc = std::sqrt(half * half + w12 * w21);
  out.k1 = 0.5 * (w11 + w22) + disc;
  out.k2 = 0.5 * (w11 + w22) - disc;
  return out;
}

Poly2 linear(double c0, double cs, double ct) {
  Poly2 p;
  p.c[0][0] = c0;
  p.c[1][0] = cs;
  p.c[0][1] = ct;
  return p;
}

TensorGrid patch_of(const Quadric& f, double s0, double s1, double t0, double t1) {
  const Poly2 x = linear(f.x0, f.kx, 0), y = linear(f.y0, 0, f.ky);
  // a x^2 + b y^2 + c x y, expanded in s and t.
  Poly2 z;
  z.c[0][0] = f.a * f.x0 * f.x0 + f.b * f.y0 * f.y0 + f.c * f.x0 * f.y0;
  z.c[1][0] = 2 * f.a * f.x0 * f.kx + f.c * f.kx * f.y0;
  z.c[2][0] = f.a * f.kx * f.kx;
  z.c[0][1] = 2 * f.b * f.y0 * f.ky + f.c * f.x0 * f.ky;
  z.c[0][2] = f.b * f.ky * f.ky;
  z.c[1][1] = f.c * f.kx * f.ky;
  return bezier_patch(x, y, z, s0, s1, t0, t1, f.weight);
}

class QuadricPatch : public testing::TestWithParam<Quadric> {};

// The patch domain; the chart maps (0, 0) into the patch when x0 = y0 = 0.
constexpr double kS0 = -1.0, kS1 = 2.0, kT0 = -0.5, kT1 = 1.5;

TEST_P(QuadricPatch, MatchesClosedForms) {
  const Quadric& f = GetParam();
  const TSpline ts = tspline_from_tensor_grid(patch_of(f, kS0, kS1, kT0, kT1));
  const DirectEvaluator ev(ts);
  std::vector<Param> params;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      params.push_back({kS0 + (kS1 - kS0) * i / 10, kT0 + (kT1 - kT0) * j / 10});
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> us(kS0, kS1), ut(kT0, kT1);
  for (int i = 0; i < 300; ++i) params.push_back({us(rng), ut(rng)});
  // The chart origin x = y = 0 (an umbilic when a = b and c = 0).
  params.push_back({-f.x0 / f.kx, -f.y0 / f.ky});

  double size = 0, s1 = 0, s2 = 0;
  for (const Param& q : params) {
    const Monge m = closed_form(f, q.s, q.t);
    size = std::max(size, norm(m.p));
    s1 = std::max({s1, norm(m.ds), norm(m.dt)});
    s2 = std::max({s2, norm(m.dss), norm(m.dst), norm(m.dtt)});
  }
  for (const Param& q : params) {
    SCOPED_TRACE(testing::Message() << "(s, t) = (" << q.s << ", " << q.t << ")");
    const Monge m = closed_form(f, q.s, q.t);
    const SurfacePoint sp = ev.evaluate(q);
    ASSERT_TRUE(sp.regular);
    EXPECT_LE(norm(sp.p.as_vec() - m.p), 1e-12 * size);
    EXPECT_LE(norm(sp.ds - m.ds), 1e-12 * s1);
    EXPECT_LE(norm(sp.dt - m.dt), 1e-12 * s1);
    EXPECT_LE(norm(sp.dss - m.dss), 1e-12 * s2);
    EXPECT_LE(norm(sp.dst - m.dst), 1e-12 * s2);
    EXPECT_LE(norm(sp.dtt - m.dtt), 1e-12 * s2);
    EXPECT_LE(norm(sp.normal.as_vec() - m.normal), 1e-10);
    const double k = std::max(std::abs(m.k1), std::abs(m.k2));
    EXPECT_NEAR(sp.k1, m.k1, 1e-10 * k);
    EXPECT_NEAR(sp.k2, m.k2, 1e-10 * k);
    EXPECT_NEAR(sp.mean, m.mean, 1e-10 * k);
    EXPECT_NEAR(sp.gaussian, m.gaussian, 1e-10 * k * k);
    // Consistency of the closed forms themselves: H = (k1 + k2) / 2, K = k1 k2.
    ASSERT_NEAR(m.mean, 0.5 * (m.k1 + m.k2), 1e-13 * k);
    ASSERT_NEAR(m.gaussian, m.k1 * m.k2, 1e-13 * k * k);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Quadrics, QuadricPatch,
    testing::Values(Quadric{"Elliptic", 0.5, 0.8, 0.1, 0, 1.0, 0, 1.0},
                    Quadric{"Hyperbolic", 0.7, -0.4, 0.3, 0.2, 1.3, -0.1, 0.8},
                    Quadric{"Cylinder", 0.6, 0.0, 0.0, 0, 1.0, 0, 1.0},  // K = 0 exactly
                    Quadric{"Umbilic", 0.5, 0.5, 0.0, 0, 1.0, 0, 1.0},  // sphere-like at the origin
                    Quadric{"FlippedNormal", 0.5, 0.8, 0.1, 0.3, -1.1, 0, 0.9},
                    Quadric{"RationalEqualWeights", 0.7, -0.4, 0.3, 0.2, 1.3, -0.1, 0.8, 2.5}),
    [](const testing::TestParamInfo<Quadric>& i) { return i.param.name; });

bool all_finite(const SurfacePoint& sp) {
  const double v[] = {sp.p.x,      sp.p.y,   sp.p.z,   sp.ds.x,     sp.ds.y,
                      sp.ds.z,     sp.dt.x,  sp.dt.y,  sp.dt.z,     sp.dss.x,
                      sp.dss.y,    sp.dss.z, sp.dst.x, sp.dst.y,    sp.dst.z,
                      sp.dtt.x,    sp.dtt.y, sp.dtt.z, sp.normal.x, sp.normal.y,
                      sp.normal.z, sp.k1,    sp.k2,    sp.mean,     sp.gaussian};
  return std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

void expect_singular(const SurfacePoint& sp) {
  EXPECT_FALSE(sp.regular);
  EXPECT_TRUE(all_finite(sp));
  EXPECT_EQ(sp.normal.as_vec(), Vec3(0, 0, 0));  // documented: zero where the tangents are parallel
}

TEST(SingularPoints, CollapsedEdgeHasNoNormal) {
  // The quadric patch with its whole t = t0 row of control points moved to one point: ds = 0 there.
  TensorGrid g = patch_of({"", 0.5, 0.8, 0.1, 0, 1.0, 0, 1.0}, 0, 1, 0, 1);
  for (int i = 0; i < 4; ++i) g.points[static_cast<std::size_t>(i)] = {0.2, -0.3, 0.1};
  const TSpline ts = tspline_from_tensor_grid(g);
  const DirectEvaluator ev(ts);
  for (double s : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    SCOPED_TRACE(s);
    const SurfacePoint sp = ev.evaluate({s, 0.0});
    expect_singular(sp);
    EXPECT_LE(distance(sp.p, {0.2, -0.3, 0.1}), 1e-15);
    EXPECT_LE(norm(sp.ds), 1e-14);  // zero up to rounding: the tangent along the collapsed edge
    // Off the collapsed edge the patch is regular again.
    EXPECT_TRUE(ev.evaluate({s, 0.25}).regular);
  }
}

TEST(SingularPoints, InteriorPointsWithVanishingOrParallelTangents) {
  // (s, (t - 1/2)^3, s^2): dt = 0 along t = 1/2, inside the patch.
  {
    Poly2 x = linear(0, 1, 0), y, z;
    y.c[0][0] = -0.125;
    y.c[0][1] = 0.75;
    y.c[0][2] = -1.5;
    y.c[0][3] = 1.0;
    z.c[2][0] = 1.0;
    const TSpline ts = tspline_from_tensor_grid(bezier_patch(x, y, z, 0, 1, 0, 1));
    const DirectEvaluator ev(ts);
    for (double s : {0.1, 0.4, 0.9}) {
      SCOPED_TRACE(s);
      const SurfacePoint sp = ev.evaluate({s, 0.5});
      expect_singular(sp);
      EXPECT_LE(norm(sp.dt), 1e-14);
      EXPECT_LE(distance(sp.p, {s, 0, s * s}), 1e-15);
      EXPECT_TRUE(ev.evaluate({s, 0.6}).regular);
    }
  }
  // (s + t, (s - t)^3, (s + t)^2): ds = dt, both nonzero, along s = t.
  {
    Poly2 x = linear(0, 1, 1), y, z;
    y.c[3][0] = 1;
    y.c[2][1] = -3;
    y.c[1][2] = 3;
    y.c[0][3] = -1;
    z.c[2][0] = 1;
    z.c[1][1] = 2;
    z.c[0][2] = 1;
    const TSpline ts = tspline_from_tensor_grid(bezier_patch(x, y, z, 0, 1, 0, 1));
    const DirectEvaluator ev(ts);
    for (double s : {0.2, 0.5, 0.8}) {
      SCOPED_TRACE(s);
      const SurfacePoint sp = ev.evaluate({s, s});
      expect_singular(sp);
      EXPECT_GT(norm(sp.ds), 0.5);
      EXPECT_LE(norm(sp.ds - sp.dt), 1e-13);
      EXPECT_TRUE(ev.evaluate({s, s + 0.1}).regular);
    }
  }
}

TEST(SingularPoints, BlossomReproducesThePolynomial) {
  // Guards the reference construction: the Bezier net of a polynomial evaluates to it.
  Poly2 z;
  z.c[0][0] = 0.3;
  z.c[1][2] = -1.2;
  z.c[3][1] = 0.7;
  z.c[2][3] = 0.25;
  const TSpline ts =
      tspline_from_tensor_grid(bezier_patch(linear(0, 1, 0), linear(0, 0, 1), z, -1, 2, 0.5, 1.5));
  const DirectEvaluator ev(ts);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> us(-1, 2), ut(0.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Param q{us(rng), ut(rng)};
    const Point3 p = ev.point(q);
    EXPECT_NEAR(p.x, q.s, 1e-14);
    EXPECT_NEAR(p.y, q.t, 1e-14);
    EXPECT_NEAR(p.z, z(q.s, q.t), 1e-13);
  }
}

}  // namespace
}  // namespace loftsman
