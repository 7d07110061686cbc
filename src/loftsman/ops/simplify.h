#pragma once
/// \file simplify.h
/// Simplify a surface into a T-spline with as few control points as a tolerance allows: the
/// top-down simplification of S04 (Sederberg, Cardon, Finnigan, North, Zheng, Lyche, "T-spline
/// simplification and local refinement", SIGGRAPH 2004, section 5; algorithms.md 6).
///
/// The target is taken as a tensor-product (NURBS) T-spline: a T-spline target with T-junctions
/// is first converted exactly (extract/nurbs.h). The fit starts as one bicubic Bezier patch over
/// the target's domain plus the target's repeated knots (creases, C1 lines) as full rows of the
/// same multiplicity, so those are kept; every knot line it ever gets is one of the target's, so
/// its spline space is nested in the target's: the refinement matrix M (ops/refine_onto.h) maps
/// the fit's homogeneous control points X onto the target's grid exactly. Each round
///   1. solves the least squares problem min |M X - P|^2 (+ fairness), P the target's homogeneous
///      control points;
///   2. measures the control-point residuals |(M X - P)_j|: for a polynomial target (all weights
///      1) their maximum bounds the surface deviation everywhere, since both surfaces are then
///      the same partition of unity over the target's basis (convex hull property);
///   3. gives each residual above the tolerance (and above split_fraction of the largest) to the
///   fit's face holding the residual's target
///      control point (at its Greville abscissae) and splits every such face along the target knot
///      value nearest its middle, in the direction with more target knots inside, by exact local
///      refinement (ops/refine.h, analysis-suitable by default);
/// until every residual is within the tolerance. With tolerance 0 it ends at the target itself.
///
/// The fairness term (optional) adds lambda x sum over the fit's T-mesh edges |X_a - X_b|^2 (a
/// membrane energy on the control net), scaled by the data term's size so lambda is unitless.
///
/// Boundaries (keep_boundary): each side of the target is first simplified as a curve within the
/// tolerance (ops/boundary.h simplify_curve), the fit's outer rows are refined until they hold its
/// knots, and each round fixes them to its coefficients there (exact knot insertion) while the
/// least squares solves for the other control points. A clamped side is its outer row's B-spline
/// alone, so the fit's sides are those curves exactly.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "loftsman/knots/tspline.h"

namespace loftsman {

struct SimplifyOptions {
  /// Largest control-point residual allowed, model units (>= 0). For polynomial targets this is a
  /// bound on the surface deviation.
  double tolerance = 0;
  double fairness = 0;            ///< lambda >= 0 (0: none)
  bool analysis_suitable = true;  ///< keep the fit analysis-suitable while refining
  /// Start with the target's repeated knots as full rows (keeps its creases and C1 lines). Off,
  /// the fit uses single knots only (C2 everywhere): for targets whose repeated knots are only
  /// construction (a loft's double knot at each station), not shape.
  bool keep_repeated_knots = true;
  /// Keep the boundary: each side of the target is first simplified as a curve within the
  /// tolerance (ops/boundary.h simplify_curve: on its own knots, end points exact), and the fit's
  /// outer rows then hold it exactly. A side two targets share (a seam) is thus the same curve in
  /// both fits, and a side in a plane stays in it. Off, the boundary rows are fitted with the rest.
  bool keep_boundary = true;
  int max_rounds = 200;  ///< of fit-and-refine
  /// Each round splits the faces holding residuals above max(tolerance, split_fraction x the
  /// largest): 0 splits every face above the tolerance (fewest rounds), nearer 1 only the worst
  /// (fewer points).
  double split_fraction = 0.9;
  std::size_t max_points = 0;  ///< stop before exceeding this many (0: no limit)
  /// Called after each round's least squares: the round, its control points and max residual.
  std::function<void(int, std::size_t, double)> progress = {};
};

struct SimplifyRound {
  std::size_t control_points = 0;
  double max_residual = 0;
};

struct SimplifyReport {
  std::size_t target_points = 0;   ///< control points of the (tensor-product) target
  std::size_t control_points = 0;  ///< of the fit
  double max_residual = 0;         ///< max |(M X - P)_j| over the target's control points
  double boundary_residual = 0;    ///< largest control-point residual of the held boundary curves
  bool residual_bounds_deviation = false;  ///< the target is polynomial: max_residual bounds it
  /// The surfaces compared at the same parameters on a 4 x 4 grid per target Bezier element and
  /// its edges (an upper bound of the distance between the two surfaces at those points).
  double max_deviation = 0, rms_deviation = 0;
  std::size_t samples = 0;
  int rounds = 0;
  bool converged = false;
  std::vector<SimplifyRound> history;
};

/// Why the target cannot be simplified with these options (empty: it can).
std::string check_simplify(const TSpline& target, const SimplifyOptions& options);

/// The fit. \throw InvalidInput with check_simplify's reason.
TSpline simplify(const TSpline& target, const SimplifyOptions& options,
                 SimplifyReport* report = nullptr);

}  // namespace loftsman
