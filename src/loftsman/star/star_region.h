#pragma once
/// \file star_region.h
/// Where the star-point layer makes the surface, and the dense extraction operators it makes
/// there (algorithms.md 7.3; Toshniwal, Speleers & Hughes, CMAME 327 (2017) for the layout).
///
/// Rule-1 rays of the vertices next to a star point run into it, so their blending functions are
/// not tensor products of knot vectors there. The faces around the star point (its 1-ring) and
/// the faces sharing a vertex with them (its 2-ring) therefore take their Bezier points from the
/// averaging rules (face_rules.h); the 1-ring faces are then split into 2 x 2 pieces and made
/// tangent-plane continuous at the star point by the D-patch (d_patch.h). Outside the 2-ring the
/// functions' pieces depend only on knots their rays reach, so ordinary extraction applies and
/// the surface is C2 across the rim (the rules are the B-spline's own there).
///
/// Each element is a face (2-ring) or a quarter of one (1-ring), with its patch in the face's
/// frame, and an operator of 16 coefficients per control point: a dense operator for the Bezier
/// cache (extract/bezier_mesh.h).

#include <array>
#include <vector>

#include "loftsman/core/types.h"
#include "loftsman/knots/face_frames.h"
#include "loftsman/knots/knot_data.h"
#include "loftsman/star/d_patch.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// The faces a star point's rules cover.
struct StarRegion {
  VertexId star;
  /// Its outgoing halfedges counter-clockwise (spoke k), and the face of each (sector k, between
  /// spokes k and k + 1).
  std::vector<HalfedgeId> spokes;
  std::vector<FaceId> ring1;
  /// The faces that share a vertex with the 1-ring but not the star point, in no special order.
  std::vector<FaceId> ring2;
};

/// The star points of the mesh (TMesh::is_star) that are interior vertices.
std::vector<VertexId> interior_star_points(const TMesh& mesh);

/// The region of interior star point v. \throw InvalidModel if a face around v does not have v
/// as a corner (v lies on the side of a face).
StarRegion star_region(const TMesh& mesh, VertexId v);

/// A Bezier element the star layer forms, with its dense operator.
struct StarElement {
  FaceId face;
  FaceRect local;  ///< its rectangle in the face's frame (knot lengths from corner 0)
  /// The control points it depends on and, per point, its 16 Bernstein coefficients (index
  /// i + 4 j, i along the face frame's u axis: the patch's axes are the face's).
  std::vector<VertexId> vertices;
  std::vector<std::array<double, 16>> rows;
};

/// The elements of one star point's region: four per 1-ring face, one per 2-ring face.
/// \throw InvalidModel where a rule does not apply (face_rules.h says which)
std::vector<StarElement> star_elements(const TMesh& mesh, const KnotData& knots,
                                       const FaceFrames& frames, const StarRegion& region,
                                       const DPatchOptions& options = {});

}  // namespace loftsman
