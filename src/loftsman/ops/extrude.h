#pragma once
/// \file extrude.h
/// Face extrusion (algorithms.md 9; Sederberg et al., "T-splines and T-NURCCs", SIGGRAPH 2003,
/// section 7 for the star points it makes; the Autodesk T-Splines "extrude" command).
///
/// A set of faces is lifted off the surface and joined back to it by a ring of new faces along
/// the set's outline. The outline's corners become star points: a convex corner of the selection
/// leaves a valence-5 point below and a valence-3 point on top, a concave one the other way round.
/// The star-point construction (star/star_region.h) needs three rings of whole faces round each,
/// equal intervals on its edges and other star points four faces away, so the surface is first
/// refined exactly (ops/refine.h) round every corner: a 6 x 6 grid of faces of one spacing h,
/// inside the faces the corner already touches. The ring gets rows of interval h next to the old
/// and the new corners and rows growing towards the middle in between, so that its parameter
/// height follows the extrusion's length. The ring's control points lie on straight lines from
/// the outline to its lifted copy, at the rows' parameter fractions.
///
/// A surface with star points has no global chart to refine in. Corners that are ready as they are
/// (as on the whole top of an earlier extrusion, whose corners carry the grid they were refined
/// to) need nothing; otherwise the faces round the selection, without the star points' own, are
/// refined as a T-spline of their own, which has a chart, and put back, checked against the
/// surface.
///
/// The surface outside the selection keeps its control points; it changes only where its
/// blending functions reach the lifted ones, as in any extrusion. The result is checked by
/// validate(): an extrusion is refused, with the reason, rather than leave a surface the
/// star-point construction does not cover.

#include <optional>
#include <string>
#include <vector>

#include "loftsman/knots/tspline.h"

namespace loftsman {

struct ExtrudeOptions {
  std::vector<FaceId> faces;  ///< the faces to lift, ids of the surface given
  /// A translation of the selection. Without it, each lifted control point moves `distance`
  /// along the surface normal (ds x dt) at its own knot coordinates.
  std::optional<Vec3> by;
  double distance = 0;
  /// How far the refinement's rows round each corner run. Only tests take the short form, to show
  /// that it is refused: blending functions of the vertices past the rows' ends would reach into
  /// the star points' rings.
  enum class Grid { kIntoNextFaces, kOwnFacesOnly };
  Grid grid = Grid::kIntoNextFaces;
};

struct ExtrudeReport {
  std::size_t points_before = 0, points_after = 0;
  std::size_t refined = 0;            ///< control points the refinement round the corners added
  double spacing = 0;                 ///< h: the knot interval next to every star point
  std::vector<double> rows;           ///< the ring's row intervals, from the old outline upward
  std::size_t ring_faces = 0;         ///< faces of the new ring
  std::vector<VertexId> lifted;       ///< the selection's control points, moved (ids of the result)
  std::vector<FaceId> lifted_faces;   ///< the selection's faces in the result (after refinement)
  std::vector<VertexId> star_points;  ///< of the result
};

/// Why `ts` cannot be extruded so (no faces, an unknown or repeated face, faces touching the
/// outline or each other only at a corner, a zero or not finite displacement, a corner on a
/// crease, corners to refine among faces that have no chart of their own, or a result the
/// star-point construction does not cover),
/// or empty when it can. Builds the result to know, so it costs as much as extrude().
std::string check_extrude(const TSpline& ts, const ExtrudeOptions& options);

/// The extruded surface. Old vertex ids keep their meaning (the selection's points moved); new
/// ones are appended. \throw InvalidInput with check_extrude's reason.
TSpline extrude(const TSpline& ts, const ExtrudeOptions& options, ExtrudeReport* report = nullptr);

}  // namespace loftsman
