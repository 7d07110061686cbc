#pragma once
/// \file d_patch.h
/// The D-patch around one star point (extraordinary point of valence n): Reif, "A refineable
/// space of smooth spline surfaces of arbitrary topological genus", J. Approx. Theory 90 (1997),
/// section 6; the explicit algorithm of Nguyen & Peters, "Refinable C1 spline elements for
/// irregular quad layout", CAGD 43 (2016), steps "Conversion to BB form" to "Average"; Toshniwal,
/// Speleers & Hughes, CMAME 327 (2017) for its use with T-splines; algorithms.md 7.2, 7.3 (steps
/// 3 to 5) and 7.5 (the constants, checked).
///
/// Input: the bicubic Bezier points of the n faces around the star point after the averaging
/// rules (face_rules.h), which form a C1 complex that is only C0 at the star point. Each face is
/// split at (1/2, 1/2) into four pieces; on the n pieces at the star point the coefficients
/// (b11, b21, b12) are projected by the circulant projector P onto a first-Fourier-mode
/// configuration, which collapses b00 = b10 = b01 = b11 (a singular corner) and puts b20, b21,
/// b12, b02 in one plane: one tangent plane at the star point. The coefficients next to the
/// changed ones are then re-averaged so the complex is C1 again. Everything is linear in the
/// control points, so it works on extraction operators: a Bezier point is a row of coefficients
/// over the region's control points, and all rows sum to 1 if the input rows do.

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace loftsman {

/// The Bezier points of one bicubic patch as rows over some control points: row i + 4 j is the
/// point b_ij (i along u).
using BezierRows = Eigen::Matrix<double, 16, Eigen::Dynamic>;

/// The phase psi of the D-patch projector for valence n (algorithms.md 7.5):
/// psi = -phi / 2 + atan(beta sin phi), phi = 2 pi / n.
double d_patch_psi(int n, double beta);

/// The 3n x 3n projector P acting on (h11^0..h11^(n-1), h21^0.., h12^0..), from its circulant
/// entries (1 + 3 cos(...)) / (3n) (algorithms.md 7.3 step 4).
Eigen::MatrixXd d_patch_projector(int n, double beta);

/// The four pieces of a patch split at u = v = 1/2 by de Casteljau: [0] = [0, 1/2]^2 (the piece
/// at corner 0), [1] = [1/2, 1] x [0, 1/2], [2] = [0, 1/2] x [1/2, 1], [3] = [1/2, 1]^2, each
/// reparameterized to [0, 1]^2.
std::array<BezierRows, 4> split_at_half(const BezierRows& patch);

struct DPatchOptions {
  /// The shape constant of the projector: 0.4 in G+Smo (gsDPatch), 0.1 in Nguyen & Peters.
  double beta = 0.4;
};

/// The D-patch of the n faces around a star point. sectors[k] are the Bezier points of face k
/// with its corner 0 at the star point, its u axis along spoke k and its v axis along spoke
/// k + 1 (so sector k's v = 0 side is sector k - 1's u = 0 side), counter-clockwise, as the
/// averaging rules give them. Returns, per sector, its four pieces in split_at_half's order.
/// \pre n >= 3, all sectors' rows over the same control points, sharing their spoke sides
std::vector<std::array<BezierRows, 4>> d_patch(const std::vector<BezierRows>& sectors,
                                               const DPatchOptions& options = {});

}  // namespace loftsman
