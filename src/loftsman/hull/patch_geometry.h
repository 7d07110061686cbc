#pragma once
/// \file patch_geometry.h
/// Building blocks of the hull layer on one rational bicubic Bezier patch of the Bezier cache:
/// Gauss-Legendre rules (Golub & Welsch, Math. Comp. 23 (1969); here Newton on the Legendre
/// recurrence, Numerical Recipes 3rd ed. 4.6.1), the patch point and first derivatives in its own
/// (u, v) in [0, 1]^2 (Piegl & Tiller, "The NURBS Book", 4.5, quotient rule), and the signed
/// distance to a plane as a scalar bicubic Bernstein net with de Casteljau subdivision and real
/// roots of its cubic restrictions (Farin, "Curves and Surfaces for CAGD", 5th ed., ch. 4 and 14).
///
/// The sign trick: for a plane n.p = d and a patch A(u,v)/W(u,v) with W > 0, n.S - d has the sign
/// of the polynomial n.A - d W, whose Bernstein coefficients are n.Q_ij - d w_ij. By the
/// convex-hull property a net of one sign means a patch entirely on one side.

#include <array>
#include <vector>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/types.h"
#include "loftsman/extract/bezier_mesh.h"

namespace loftsman {

/// An n-point Gauss-Legendre rule on [0, 1]: exact for polynomials of degree 2n - 1.
struct GaussRule {
  std::vector<double> x, w;
};
/// \throw InvalidInput unless 1 <= n <= 64. Computed once per n and cached (thread-safe).
const GaussRule& gauss_legendre(int n);

/// Patch point and first derivatives in the patch's own coordinates (u, v) in [0, 1]^2.
struct PatchJet {
  Point3 p;
  Vec3 du, dv;
};
PatchJet patch_jet(const BezierPatch& q, double u, double v);

/// A scalar bicubic Bernstein net, index i + 4 j (i along u).
using ScalarNet = std::array<double, 16>;

/// The net of n.A - d W on a patch (see the file comment).
ScalarNet plane_net(const BezierPatch& q, const Vec3& n, double d);
/// The net of the same polynomial on [u0, u1] x [v0, v1] (sub-box of [0, 1]^2).
ScalarNet subdivide(const ScalarNet& c, double u0, double u1, double v0, double v1);
/// Cubic Bernstein polynomial with coefficients c at x.
double bernstein_value(const std::array<double, 4>& c, double x);
/// Row (j fixed) or column (i fixed) of the net restricted at u (along_v = true: the cubic in v at
/// u; false: the cubic in u at v).
std::array<double, 4> restrict_net(const ScalarNet& c, double at, bool along_v);
/// The at most three roots of a cubic, held without allocating: the wetted integrator finds them
/// at every Gauss abscissa.
struct CubicRoots {
  std::array<double, 3> x{};
  std::size_t n = 0;
  std::size_t size() const { return n; }
  double operator[](std::size_t i) const { return x[i]; }
  const double* begin() const { return x.data(); }
  const double* end() const { return x.data() + n; }
};

/// The real roots in (0, 1) of a cubic given by Bernstein coefficients, ascending, each to full
/// precision (monotone pieces between the derivative's roots, safeguarded Newton). A polynomial
/// that is identically zero has no roots reported.
CubicRoots bernstein_roots(const std::array<double, 4>& c);

}  // namespace loftsman
