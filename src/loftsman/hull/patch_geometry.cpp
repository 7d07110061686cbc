#include "loftsman/hull/patch_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/errors.h"

namespace loftsman {

const GaussRule& gauss_legendre(int n) {
  if (n < 1 || n > 64)
    throw InvalidInput("gauss_legendre: the number of points must be in [1, 64]");
  static std::mutex m;
  static std::map<int, GaussRule> cache;
  std::lock_guard lock(m);
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  GaussRule r;
  r.x.resize(static_cast<std::size_t>(n));
  r.w.resize(static_cast<std::size_t>(n));
  // P_n(z) and P_n'(z) by the three-term recurrence.
  auto legendre = [n](double z) {
    double p0 = 1, p1 = z;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    return std::array<double, 2>{p1, n * (z * p1 - p0) / (z * z - 1)};
  };
  for (int i = 0; i < n; ++i) {
    // Chebyshev-like first guess, then Newton on P_n.
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    for (int it2 = 0; it2 < 100; ++it2) {
      const auto [p, d] = legendre(z);
      const double dz = p / d;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    const double dp = legendre(z)[1];  // the derivative at the converged node
    // Map [-1, 1] to [0, 1]; ascending nodes.
    r.x[static_cast<std::size_t>(n - 1 - i)] = 0.5 * (1 - z);
    r.w[static_cast<std::size_t>(n - 1 - i)] = 1.0 / ((1 - z * z) * dp * dp);
  }
  return cache.emplace(n, std::move(r)).first->second;
}

PatchJet patch_jet(const BezierPatch& q, double u, double v) {
  double bu[4], du[4], bv[4], dv[4];
  bernstein_d1(u, bu, du);
  bernstein_d1(v, bv, dv);
  HPoint a{}, au{}, av{};
  for (int j = 0; j < 4; ++j) {
    HPoint r{}, ru{};
    for (int i = 0; i < 4; ++i) {
      r += q[static_cast<std::size_t>(i + 4 * j)] * bu[i];
      ru += q[static_cast<std::size_t>(i + 4 * j)] * du[i];
    }
    a += r * bv[j];
    au += ru * bv[j];
    av += r * dv[j];
  }
  const double iw = 1.0 / a.w;
  PatchJet out;
  out.p = {a.x * iw, a.y * iw, a.z * iw};
  out.du = Vec3(au.x - au.w * out.p.x, au.y - au.w * out.p.y, au.z - au.w * out.p.z) * iw;
  out.dv = Vec3(av.x - av.w * out.p.x, av.y - av.w * out.p.y, av.z - av.w * out.p.z) * iw;
  return out;
}

ScalarNet plane_net(const BezierPatch& q, const Vec3& n, double d) {
  ScalarNet c;
  for (std::size_t k = 0; k < 16; ++k)
    c[k] = n.x * q[k].x + n.y * q[k].y + n.z * q[k].z - d * q[k].w;
  return c;
}

namespace {

// The Bernstein coefficients of a cubic on [a, b] from those on [0, 1] (two de Casteljau splits).
std::array<double, 4> sub_cubic(const std::array<double, 4>& c, double a, double b) {
  auto left = [](const std::array<double, 4>& p, double t) {  // part on [0, t]
    const double a1 = p[0] + t * (p[1] - p[0]), b1 = p[1] + t * (p[2] - p[1]),
                 c1 = p[2] + t * (p[3] - p[2]);
    const double a2 = a1 + t * (b1 - a1), b2 = b1 + t * (c1 - b1);
    return std::array<double, 4>{p[0], a1, a2, a2 + t * (b2 - a2)};
  };
  auto right = [](const std::array<double, 4>& p, double t) {  // part on [t, 1]
    const double a1 = p[0] + t * (p[1] - p[0]), b1 = p[1] + t * (p[2] - p[1]),
                 c1 = p[2] + t * (p[3] - p[2]);
    const double a2 = a1 + t * (b1 - a1), b2 = b1 + t * (c1 - b1);
    return std::array<double, 4>{a2 + t * (b2 - a2), b2, c1, p[3]};
  };
  if (a == 0 && b == 1) return c;
  const std::array<double, 4> l = b < 1 ? left(c, b) : c;
  return a > 0 ? right(l, a / b) : l;
}

double bernstein_derivative(const std::array<double, 4>& c, double x) {
  const double e0 = 3 * (c[1] - c[0]), e1 = 3 * (c[2] - c[1]), e2 = 3 * (c[3] - c[2]);
  const double y = 1 - x;
  return e0 * y * y + 2 * e1 * x * y + e2 * x * x;
}

// The root of c in [a, b] where c(a) and c(b) differ in sign: Newton kept inside the bracket,
// bisection when Newton leaves it or stalls.
double bracketed_root(const std::array<double, 4>& c, double a, double b, double fa) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 200; ++it) {
    const double f = bernstein_value(c, x);
    if (f == 0) return x;
    if ((f < 0) == (fa < 0)) {
      a = x;
      fa = f;
    } else {
      b = x;
    }
    if (b - a <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)))
      return 0.5 * (a + b);
    const double df = bernstein_derivative(c, x);
    double xn = df != 0 ? x - f / df : 0.5 * (a + b);
    if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
    if (xn == x) return x;
    x = xn;
  }
  return x;
}

}  // namespace

double bernstein_value(const std::array<double, 4>& c, double x) {
  const double y = 1 - x;
  return y * y * y * c[0] + 3 * x * y * y * c[1] + 3 * x * x * y * c[2] + x * x * x * c[3];
}

ScalarNet subdivide(const ScalarNet& c, double u0, double u1, double v0, double v1) {
  ScalarNet tmp, out;
  for (int j = 0; j < 4; ++j) {
    const std::array<double, 4> row{
        c[static_cast<std::size_t>(4 * j)], c[static_cast<std::size_t>(4 * j + 1)],
        c[static_cast<std::size_t>(4 * j + 2)], c[static_cast<std::size_t>(4 * j + 3)]};
    const auto r = sub_cubic(row, u0, u1);
    for (int i = 0; i < 4; ++i)
      tmp[static_cast<std::size_t>(i + 4 * j)] = r[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < 4; ++i) {
    const std::array<double, 4> col{
        tmp[static_cast<std::size_t>(i)], tmp[static_cast<std::size_t>(i + 4)],
        tmp[static_cast<std::size_t>(i + 8)], tmp[static_cast<std::size_t>(i + 12)]};
    const auto r = sub_cubic(col, v0, v1);
    for (int j = 0; j < 4; ++j)
      out[static_cast<std::size_t>(i + 4 * j)] = r[static_cast<std::size_t>(j)];
  }
  return out;
}

std::array<double, 4> restrict_net(const ScalarNet& c, double at, bool along_v) {
  double b[4], d[4];
  bernstein_d1(at, b, d);
  std::array<double, 4> out{};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const double x = c[static_cast<std::size_t>(i + 4 * j)];
      if (along_v)
        out[static_cast<std::size_t>(j)] += b[i] * x;
      else
        out[static_cast<std::size_t>(i)] += b[j] * x;
    }
  return out;
}

CubicRoots bernstein_roots(const std::array<double, 4>& c) {
  CubicRoots roots;
  if (c[0] == 0 && c[1] == 0 && c[2] == 0 && c[3] == 0) return roots;
  // Break [0, 1] at the roots of the derivative (a quadratic) into monotone pieces: at most
  // three, each holding at most one root (a root at a turning point ends the piece before it
  // with a zero, which brackets nothing), so three roots at most.
  const double e0 = c[1] - c[0], e1 = c[2] - c[1], e2 = c[3] - c[2];
  const double qa = e0 - 2 * e1 + e2, qb = 2 * (e1 - e0), qc = e0;
  std::array<double, 4> cuts{0.0};
  std::size_t n = 1;
  auto add_cut = [&](double x) {
    if (x > 0 && x < 1) cuts[n++] = x;
  };
  const double scale = std::max({std::abs(qa), std::abs(qb), std::abs(qc)});
  if (std::abs(qa) > 1e-14 * scale) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double s = std::sqrt(disc), qq = -0.5 * (qb + std::copysign(s, qb));
      add_cut(qq / qa);
      if (qq != 0) add_cut(qc / qq);
    }
  } else if (qb != 0) {
    add_cut(-qc / qb);
  }
  if (n == 3 && cuts[2] < cuts[1]) std::swap(cuts[1], cuts[2]);  // the derivative's two roots
  cuts[n++] = 1.0;
  auto add = [&](double r) {
    if (roots.n < roots.x.size()) roots.x[roots.n++] = r;
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    const double fa = bernstein_value(c, a), fb = bernstein_value(c, b);
    if (k > 0 && fa == 0) add(a);  // a root exactly at a turning point
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) add(bracketed_root(c, a, b, fa));
  }
  return roots;
}

}  // namespace loftsman
