#pragma once
/// \file nurbs.h
/// Exact conversion of a T-spline to NURBS (Sederberg & Sederberg 2010, "exact NURBS conversion";
/// S04: every T-spline is a refinement of a tensor B-spline; algorithms.md 5.3 and 11.10).
///
/// The domain is cut into as few rectangles as the elements allow (one for a rectangular domain).
/// Each rectangle becomes one NURBS patch whose knot vectors hold every knot line crossing it, each
/// knot with the largest multiplicity any blending function has there (4 at the patch's edges), so
/// every blending function is a combination of the patch's B-splines: N_A = sum_ij a_Ai b_Aj N_i
/// N_j by Boehm refinement of its two knot vectors, and P^w_ij = sum_A a_Ai b_Aj P^w_A. The patch
/// evaluates to the T-spline at the same (s, t), rational where the weights (or a non-standard
/// mesh) make it so.

#include <vector>

#include "loftsman/knots/tspline.h"

namespace loftsman {

struct NurbsPatch {
  int nu = 0, nv = 0;
  std::vector<double> u_knots, v_knots;  ///< nu + 4 and nv + 4 values, clamped
  std::vector<Point3> points;            ///< (i, j) at i + nu * j
  std::vector<double> weights;
  ParamBox domain;
  bool is_rational() const;
  std::size_t n_control_points() const { return points.size(); }
};

/// \throw InvalidModel for invalid surfaces and star points.
std::vector<NurbsPatch> to_nurbs(const TSpline& ts);

class BezierMesh;
/// The same from the surface's Bezier mesh, when the caller has one already.
/// \pre bm was built from ts (same topology, knots and control points).
std::vector<NurbsPatch> to_nurbs(const TSpline& ts, const BezierMesh& bm);

}  // namespace loftsman
