#pragma once
/// \file merge.h
/// Joining two T-spline (or NURBS) surfaces along a boundary into one T-spline (S03, Sederberg,
/// Zheng, Bakenov, Nasri, "T-splines and T-NURCCs", SIGGRAPH 2003, section 6; algorithms.md 9).
///
/// **C0 merge** (S03 section 6: "n + 1 columns of control points on one patch will correspond to
/// n + 1 columns on the other", n = 0):
/// 1. Both surfaces have a rectangular domain, no star points, and the chosen side is a full
///    straight boundary that is clamped: the first knot interval in from it is 0 and its phantom
///    intervals are 0, so its row of control points is the boundary curve (algorithms.md 1.4).
/// 2. b's knot coordinates are mapped affinely onto a's plane, on the far side of a's seam: the
///    along-seam axis scaled by L_a / L_b so that both seams span the same range, the across axis
///    rotated or reflected as needed (an affine knot map leaves a surface unchanged; a reflection
///    reverses b's face loops to keep them counter-clockwise).
/// 3. The seam knots are matched: every knot value of one seam missing on the other is inserted on
///    that side by exact local refinement (ops/refine.h) of a degenerate knot line across the
///    zero-width strip between the seam row and its handle row; the violation loop adds the offset
///    points the rules force, a short T-line 2-3 bays deep (S03's example: seam intervals
///    1,3,2,2 and 2,1,4,1 both become 1,1,1,1,2,1,1). Each side stays exactly the same surface.
/// 4. One face list is assembled from both: b's seam row is identified with a's (the points
///    averaged, S03 step 4), a's and b's handle rows stay at zero distance on each side, so the
///    seam line carries a triple knot: the result is C0 there and reproduces each side exactly.
///    Every T-junction the refinement made runs perpendicular to the seam, so an analysis-suitable
///    input stays analysis-suitable (algorithms.md 9).
///
/// **C2 merge.** We do not use S03's "four knot intervals must correspond, three columns merged"
/// variant, which needs the two patches to agree on three columns and refits the seam. Instead,
/// after the C0 merge the two zero knot intervals beside the seam (seam row to handle row, on both
/// sides) are opened to the first nonzero knot interval in from the seam on that side. The seam
/// knot becomes simple, so the surface is C2 across it, and only blending functions whose knot
/// vectors contain the opened intervals change: those of the seam row, the handle rows and the
/// rows next to them. With a's coordinates kept, a's shape is unchanged wherever the across-seam
/// distance to a's handle row is at least three of a's bays, and b's likewise (measured in the
/// tests, to 1e-12); within that band the shape changes. b's map in the report includes the shift.
///
/// **Gap.** The two seam curves (compared at 129 points along the seam before refinement) and the
/// seam rows of control points (after the knots are matched) must agree to `gap_tolerance` times
/// the model size (the diagonal of the bounding box of both control nets), and their weights must
/// be proportional (b's weights are scaled by the ratio, which leaves b unchanged). Within
/// tolerance the two rows are averaged, so each side moves by at most half the gap. A larger gap is
/// refused: to close a gap on purpose, pass a larger `gap_tolerance` (the shapes then change near
/// the seam by up to half the gap).
///
/// **Star points.** Two surfaces joined along one full side each make no star point; joining
/// three or more round a corner does, and is ops/join.h's work (`loftsman merge --join`). merge
/// refuses a pair whose seams meet only in part, a corner of one seam falling on an interior
/// point of the other (the join would wrap one boundary round a corner), and, as a guard, an
/// assembled mesh with a vertex with TMesh::is_star.
///
/// Every operation is a check-then-do pair: check_merge says why a merge is refused (empty: it is
/// possible) and merge throws InvalidInput with that reason.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/tspline.h"

namespace loftsman {

enum class Continuity { kC0, kC2 };

struct MergeOptions {
  Continuity continuity = Continuity::kC0;
  /// The largest distance allowed between matching seam control points, relative to the model
  /// size (the diagonal of the bounding box of both control nets).
  double gap_tolerance = 1e-9;
  /// false: b's seam runs the same way as a's (the end of b's seam with the smaller knot value
  /// meets the end of a's seam with the smaller knot value); true: the other way.
  bool reverse_seam = false;
};

/// An affine map of knot coordinates, p' = offset + m p (m a scaled signed permutation).
struct ParamMap {
  std::array<std::array<double, 2>, 2> m{{{1.0, 0.0}, {0.0, 1.0}}};
  Param offset{0.0, 0.0};
  Param operator()(Param p) const {
    return {offset.s + m[0][0] * p.s + m[0][1] * p.t, offset.t + m[1][0] * p.s + m[1][1] * p.t};
  }
};

struct MergeReport {
  std::size_t points_a = 0, points_b = 0;  ///< control points of the inputs
  std::size_t points_after = 0;            ///< of the result
  std::size_t seam_points = 0;             ///< the shared seam row
  double max_seam_gap = 0;  ///< largest distance between matching seam points, before averaging
  double model_size = 0;    ///< diagonal of the bounding box of both control nets
  double seam_scale = 1;    ///< L_a / L_b: how b's along-seam knot intervals were scaled
  /// Ids in the result of the points the seam-knot refinement added to a and to b (a seam point
  /// added to b is identified with a's seam point and listed under that id).
  std::vector<VertexId> added_a, added_b;
  std::vector<VertexId> seam;  ///< the result's seam row, in increasing knot value along it
  /// Knot coordinates of a and of b in the result: the result at map_a(p) is a at p (C0: also b at
  /// map_b(p); C2: away from the seam). a's vertices keep their ids, b's come after a's.
  ParamMap map_a, map_b;
  /// Control points the exact NURBS conversion of the result needs (extract/nurbs.h to_nurbs).
  std::size_t nurbs_points = 0;
};

/// Why a and b cannot be merged along sides sa and sb, in words saying what to do; empty when they
/// can.
std::string check_merge(const TSpline& a, DomainSide sa, const TSpline& b, DomainSide sb,
                        const MergeOptions& options = {});

/// The merged T-spline. \throw InvalidInput with check_merge's reason.
TSpline merge(const TSpline& a, DomainSide sa, const TSpline& b, DomainSide sb,
              const MergeOptions& options = {}, MergeReport* report = nullptr);

/// NURBS input: each grid goes through tspline_from_tensor_grid first.
std::string check_merge(const TensorGrid& a, DomainSide sa, const TensorGrid& b, DomainSide sb,
                        const MergeOptions& options = {});
TSpline merge(const TensorGrid& a, DomainSide sa, const TensorGrid& b, DomainSide sb,
              const MergeOptions& options = {}, MergeReport* report = nullptr);

}  // namespace loftsman
