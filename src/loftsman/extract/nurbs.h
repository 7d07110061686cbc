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
/// mesh) make it so. A knot line where some blending function has multiplicity 4 (a ray that
/// sees four rows at one knot value, as refinement beside a disappearing chine can leave) cannot
/// lie inside a cubic NURBS, so a rectangle the function reaches is cut along it: it is
/// discontinuous there, the surface is not (the jumps cancel), and the two patches meet along the
/// line.
///
/// A surface without a global chart (star points: star/d_patch.h) is cut into rectangles of
/// faces instead: each grown from a face, a strip of faces at a time, while the faces fit edge to
/// edge in its patch axes (BezierMesh::patch_rect) with no star point inside, so star points lie
/// on patch boundaries. A patch has knots at every line of its Bezier elements, triple inside
/// (Bezier form, Piegl & Tiller, The NURBS Book, 2nd ed., section 5.4: a piecewise Bezier surface
/// is a B-spline surface with knots of multiplicity p) and the elements' Bezier points, split by
/// blossoming where a line crosses an element only part of the way: exact, though C0 in its knots
/// only; the CAD writer lowers each triple knot where the surface is smoother
/// (io_occt/cad_export.h).

#include <utility>
#include <vector>

#include "loftsman/extract/support_walk.h"
#include "loftsman/knots/tspline.h"

namespace loftsman {

struct NurbsPatch {
  int nu = 0, nv = 0;
  std::vector<double> u_knots, v_knots;  ///< nu + 4 and nv + 4 values, clamped
  std::vector<Point3> points;            ///< (i, j) at i + nu * j
  std::vector<double> weights;
  ParamBox domain;
  /// Where the surface has no global chart: the faces the patch covers, each with the map from
  /// its patch axes into the patch's (the first face's, the identity); empty on a chart.
  std::vector<std::pair<FaceId, FrameMap>> faces;
  /// Interior knots are triple (Bezier form) whatever the surface's continuity across them.
  bool bezier_form = false;
  bool is_rational() const;
  std::size_t n_control_points() const { return points.size(); }
};

/// \throw InvalidModel for invalid surfaces.
std::vector<NurbsPatch> to_nurbs(const TSpline& ts);

class BezierMesh;
/// The same from the surface's Bezier mesh, when the caller has one already.
/// \pre bm was built from ts (same topology, knots and control points).
std::vector<NurbsPatch> to_nurbs(const TSpline& ts, const BezierMesh& bm);

}  // namespace loftsman
