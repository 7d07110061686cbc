#pragma once
/// \file differential.h
/// Rational derivatives and differential geometry of a surface point (do Carmo, "Differential
/// Geometry of Curves and Surfaces", 3-3: first and second fundamental forms; Piegl & Tiller,
/// "The NURBS Book", 4.5: derivatives of rational surfaces by the quotient rule).

#include <array>

#include "loftsman/core/types.h"

namespace loftsman {

/// A homogeneous point sum_A w_A P_A B_A and its derivatives (index order: value, s, t, ss, st,
/// tt).
struct HomogeneousJet {
  HPoint d[6];
};

struct SurfaceDerivatives {
  Point3 p;
  Vec3 ds, dt, dss, dst, dtt;
};

struct SurfacePoint {
  Point3 p;
  Vec3 ds, dt, dss, dst, dtt;
  Normal3 normal;         ///< (ds x dt) / |ds x dt|; zero where the tangents are parallel
  double k1 = 0, k2 = 0;  ///< principal curvatures, k1 >= k2, signed against `normal`
  double gaussian = 0, mean = 0;
  bool regular = true;  ///< false where ds x dt vanishes (no normal, no curvature)
};

/// Cartesian derivatives from homogeneous ones. \pre the denominator d[0].w != 0
SurfaceDerivatives rational_derivatives(const HomogeneousJet& h);

/// Normal and curvatures from the derivatives. Where ds x dt vanishes (regular false: no
/// curvature), the normal is zero, or, given a direction `into` = (a, b) of the parameters, its
/// limit along it,
/// which the leading term of the Taylor series gives: ds x dt ~ e^2 (a^2 dss x dst + a b dss x dtt
/// + b^2 dst x dtt) at (s + e a, t + e b); at a star point, where the first derivatives vanish and
/// the second ones span the one tangent plane (star/d_patch.h), it is that plane's normal. It is
/// zero only where the second derivatives do not fix it either.
SurfacePoint differential_geometry(const SurfaceDerivatives& d,
                                   std::array<double, 2> into = {0, 0});

}  // namespace loftsman
