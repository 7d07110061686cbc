#pragma once
/// \file join.h
/// Joining several surfaces along full sides into one T-spline, with star points where three,
/// five or more of them meet at a corner (S03, Sederberg, Zheng, Bakenov, Nasri, "T-splines and
/// T-NURCCs", SIGGRAPH 2003, sections 6 and 7; algorithms.md 9 and 7).
///
/// Each part is a rectangular T-spline (or NURBS) without star points whose joined sides are
/// full, straight and clamped (ops/merge.h, step 1). A join names two sides; the seam curves must
/// meet to `gap_tolerance` of the model size, running either way (the way they meet is found).
///
/// 1. **Knot units.** The knot intervals along each seam must be one value on both sides, so
///    every part's s and t intervals are scaled (an affine change of knots leaves a surface
///    unchanged) until the joined sides have equal knot lengths: the axes that joins link share
///    one length, the longest of theirs.
/// 2. **Corners.** The parts' corners are matched through the seams. A corner all of whose sides
///    are joined lies inside the result, with as many faces round it as parts meet there: 4 is a
///    regular vertex, 3, 5, 6 ... a star point. A corner on the result's boundary may have one or
///    two parts (a straight boundary); three or more (a concave or boundary star corner) are
///    refused. Round every star corner each part is refined exactly (ops/refine.h): knot lines at
///    h, 2h and 3h from the corner both ways, running past the corner's first face into the next,
///    with h one eighth of the nearest knot line of any part at any star corner, so that the star
///    point has the grid of whole faces and equal spoke intervals the star layer needs
///    (star/star_region.h).
/// 3. **Seams.** The seam knots are matched by exact refinement on each side as in merge, the
///    seam rows identified (averaged) and each part's handle rows kept. The zero knot intervals
///    between the seam rows and the handle rows are then opened to one width e for every seam:
///    e = h where there are star points (the spoke intervals), else the smallest first knot
///    interval in from any joined side. The result is C2 across every seam, G1 at the star points
///    and C2 elsewhere; as in a C2 merge each part keeps its shape wherever the distance across
///    the seam to its handle row is three of its bays or more, and changes within that band (a
///    crease between parts becomes a rounded edge about 3e wide).
/// 4. Parts are reflected as needed so that the faces are consistently oriented; a set of joins
///    that cannot be oriented (a Moebius band) is refused.
///
/// The result must pass validate() and build a Bezier mesh (the star layer's preconditions);
/// otherwise the join is refused with the reason and nothing is returned. Every operation is a
/// check-then-do pair: check_join says why a join is refused (empty: it is possible).

#include <cstddef>
#include <string>
#include <vector>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/tspline.h"

namespace loftsman {

/// Side `side_a` of part `a` joined to side `side_b` of part `b` (a part joined to itself, a
/// tube, is refused: validate() holds surfaces without star points to one (s, t) chart, which a
/// surface that wraps round has not).
struct SideJoin {
  std::size_t a = 0;
  DomainSide side_a = DomainSide::kSMax;
  std::size_t b = 0;
  DomainSide side_b = DomainSide::kSMin;
};

struct JoinOptions {
  /// The largest distance allowed between the seam curves and between matching seam control
  /// points, relative to the model size (the diagonal of the bounding box of all control nets).
  double gap_tolerance = 1e-9;
};

struct JoinReport {
  std::size_t points_in = 0;     ///< control points of the parts
  std::size_t points_after = 0;  ///< of the result
  std::size_t refined = 0;       ///< added by the refinement round star corners and along seams
  double spacing = 0;            ///< h: the knot interval next to every star point (0: none)
  double opened = 0;             ///< e: the width every seam's strip was opened to
  double max_seam_gap = 0;       ///< largest distance between matching seam points
  double model_size = 0;
  std::vector<VertexId> star_points;  ///< of the result
  /// Per part: true if its faces were reflected to orient the result.
  std::vector<char> reflected;
  /// Per part: the factors its s and t knot intervals were scaled by.
  std::vector<std::array<double, 2>> scale;
  /// Per part, per vertex of the part as given: its vertex in the result.
  std::vector<std::vector<VertexId>> vertex_of;
  /// Per face of the result: the part it came from and its rectangle in that part's knot
  /// coordinates as given (before scaling); the faces are the parts' (refined) faces in order.
  struct PartFace {
    std::size_t part = 0;
    ParamBox box;
  };
  std::vector<PartFace> face_origin;
  /// Patches and control points of the exact NURBS conversion of the result (extract/nurbs.h).
  std::size_t nurbs_patches = 0, nurbs_points = 0;
};

/// Why the parts cannot be joined so, in words saying what to do; empty when they can. Builds
/// the result to know, so it costs as much as join().
std::string check_join(const std::vector<TSpline>& parts, const std::vector<SideJoin>& joins,
                       const JoinOptions& options = {});

/// The joined T-spline. \throw InvalidInput with check_join's reason.
TSpline join(const std::vector<TSpline>& parts, const std::vector<SideJoin>& joins,
             const JoinOptions& options = {}, JoinReport* report = nullptr);

}  // namespace loftsman
