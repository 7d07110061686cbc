#pragma once
/// \file seam_side.h
/// A side of a rectangular T-spline that can be a seam of a merge or join (ops/merge.h,
/// ops/join.h): a full straight boundary, clamped (its row of control points is the boundary
/// curve), on a surface without star points that has a global chart.

#include <string>
#include <vector>

#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/tspline.h"

namespace loftsman::seam {

/// The axes of a side: `across` is the axis of the seam's constant coordinate (0 = s, 1 = t),
/// `along` the other; `outward` is +1 if the seam lies at the maximum of `across`.
struct Frame {
  int across = 0, along = 1, outward = 1;
};

Frame frame_of(DomainSide side);

inline double coord(Param p, int axis) {
  return axis == 0 ? p.s : p.t;
}
inline const char* axis_name(int axis) {
  return axis == 0 ? "s" : "t";
}

/// Weights of matching seam points must be proportional to this, relative.
inline constexpr double kWeightRelative = 1e-9;

/// The weight of v (1 where the surface keeps none).
inline double weight_of(const TSpline& ts, VertexId v) {
  return ts.weights().empty() ? 1.0 : ts.weight(v);
}

/// x to 10 significant digits.
std::string num(double x);
/// "(x, y, z)" to 10 significant digits, -0 printed as 0.
std::string where(const Point3& p);

/// One surface prepared for merging along one of its sides.
struct Side {
  Frame f;
  double x = 0;                   ///< across coordinate of the seam
  double lo = 0, hi = 0;          ///< along range of the seam
  double tol = 0;                 ///< knot tolerance of the surface
  std::vector<VertexId> row;      ///< the seam row, in increasing along coordinate
  std::vector<HalfedgeId> edges;  ///< the boundary halfedges on the seam
};

/// The seam's point of knot coordinate u along it.
inline Param seam_param(const Side& S, double u) {
  return S.f.along == 0 ? Param{u, S.x} : Param{S.x, u};
}

/// The diagonal of the bounding box of the surfaces' control nets: the model size seam gaps are
/// measured against.
double net_diagonal(const std::vector<const TSpline*>& surfaces);

/// Checks that `side` of `ts` can be a seam and finds it; `name` names the surface in the
/// reason ("surface " + name). Empty when it can.
std::string find_side(const TSpline& ts, DomainSide side, const std::string& name, Side& out);

}  // namespace loftsman::seam
