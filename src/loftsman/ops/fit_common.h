#pragma once
/// \file fit_common.h
/// Internal to ops: the pieces simplify (ops/simplify.h) and fit_points (ops/fit_points.h) share.
/// Both are rounds of least squares on a T-spline that starts as one Bezier patch (plus kept knot
/// rows), with a membrane fairness term, sides held at given curves, and exact local refinement
/// of the faces holding the worst errors (S04, Sederberg et al. 2004, section 5).

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "loftsman/core/types.h"
#include "loftsman/knots/tspline.h"
#include "loftsman/ops/boundary.h"

namespace loftsman::fit_detail {

/// Membrane energy on the control net: sum over T-mesh edges |X_a - X_b|^2 as a matrix.
Eigen::SparseMatrix<double> membrane(const TSpline& ts);

/// N + lambda (trace N / trace L) L: the fairness weight without units.
void add_fairness(Eigen::SparseMatrix<double>& N, const Eigen::SparseMatrix<double>& L,
                  double lambda);

/// The faces of positive area of a T-spline, by their parameter rectangles.
std::vector<ParamBox> face_boxes(const TSpline& ts);

/// Which boxes hold a parameter whose error is above `above`: half-open boxes, closed at the
/// domain's far sides, so each parameter has one box.
std::vector<bool> boxes_holding(const std::vector<ParamBox>& boxes, const ParamBox& dom,
                                const std::vector<Param>& at, const std::vector<double>& error,
                                double above);

/// Boundary curves held exactly, by side (kSides order); none where the side is free.
using HeldSides = std::array<std::optional<BSplineCurve>, 4>;

/// Refines `fit` (exactly) until its outer rows hold every knot of the held curves.
/// \throw InvalidModel for a repeated knot the rows cannot take.
TSpline with_boundary_knots(TSpline fit, const HeldSides& held, const ParamBox& dom,
                            bool analysis_suitable);

/// The held control points of `fit`, homogeneous, by vertex: each outer row's control points of
/// its side's curve (exact knot insertion onto the row's knots, ops/boundary.h).
std::vector<std::optional<HPoint>> held_points(const TSpline& fit, const HeldSides& held);

/// min over X of X^T N X - 2 X^T B with the rows in `fixed` held at their values (the first
/// B.cols() coordinates of each). \throw InvalidModel, prefixed by `what`, for a singular system.
Eigen::MatrixXd solve_held(const Eigen::SparseMatrix<double>& N, const Eigen::MatrixXd& B,
                           const std::vector<std::optional<HPoint>>& fixed, const char* what);

/// The start of a fit: one Bezier patch over the domain with the knots of `ts` repeated at least
/// `min_mult` times (2: its C1 lines and creases; 3: its creases; 0: none) as full rows of the
/// same multiplicity (at most 3), so they are kept, and local refinement never has to work
/// beside zero intervals it made itself. A value's multiplicity is the most times it appears in
/// one local knot vector (on a tensor grid exactly its multiplicity); values closer than the knot
/// tolerance are one line.
TSpline start_patch(const TSpline& ts, const ParamBox& dom, std::size_t min_mult);

}  // namespace loftsman::fit_detail
