#pragma once
/// \file face_frames.h
/// Face-local parameter frames (S03 section 2: knot intervals define a "local knot coordinate
/// system"; algorithms.md 1.3). Every face of a T-mesh is a rectangle in its own frame: origin at
/// its corner 0, u along side 0, v along side 1, so side k runs in local direction k (0 +u, 1 +v,
/// 2 -u, 3 -v). The position of every vertex on a face's loop is the sum of the intervals from
/// corner 0. Two faces sharing an edge are related by a quarter-turn rotation and a shift, known
/// from the edge alone, so knot coordinates can be carried across any topology, star points
/// included, without a global chart. A global (s, t) chart (parameterization.h) exists on top
/// only where all the face frames agree.

#include <array>
#include <vector>

#include "loftsman/core/huge_page_allocator.h"
#include "loftsman/core/types.h"
#include "loftsman/knots/knot_data.h"
#include "loftsman/knots/violation.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// A direction in a face's frame, in quarter turns: 0 +u, 1 +v, 2 -u, 3 -v.
using LocalDir = int;
constexpr LocalDir turn(LocalDir d, int quarter_turns) {
  return ((d + quarter_turns) % 4 + 4) % 4;
}

struct FaceFrames {
  /// Per halfedge with a face: from_vertex(h) in the frame of face(h). Unused on boundary ones.
  BigVector<FaceUV> origin;
  /// Per face: its extent along u (the sum of side 0) and along v (the sum of side 1).
  BigVector<std::array<double, 2>> size;
  /// Two coordinates in one frame closer than this are one knot line: half the knot tolerance
  /// (tolerances.h) of the largest interval, far above the rounding of sums of intervals and
  /// below the smallest positive interval validate() accepts.
  double tolerance = 0;

  FaceUV at(HalfedgeId h) const { return origin[h.idx()]; }
  /// The extent of face f along the axis of direction d.
  double extent(FaceId f, LocalDir d) const { return size[f.idx()][d % 2]; }

  /// The direction of halfedge h in the frame of face(h). \pre !mesh.is_boundary(h)
  static LocalDir dir(const TMesh& mesh, HalfedgeId h) { return mesh.side_of(h); }
  /// Quarter turns from the frame of face(h) to the frame of face(opposite(h)): a direction d of
  /// the first is turn(d, transition(h)) in the second. \pre neither halfedge is on the boundary
  static int transition(const TMesh& mesh, HalfedgeId h) {
    return turn(mesh.side_of(TMesh::opposite(h)), -mesh.side_of(h) - 2);
  }
};

struct FaceFramesResult {
  bool ok = false;
  FaceFrames frames;
  std::vector<Violation> problems;  ///< Rule 1 (face sums) broken, with the faces named
};

/// The frame of every face from the knot intervals of its sides. Fails where a face's opposite
/// sides do not sum equal (Rule 1, S03 section 4) or an interval is not a finite number >= 0.
FaceFramesResult compute_face_frames(const TMesh& mesh, const KnotData& knots);

/// True if a side of face f lies on a boundary edge with nonzero phantom intervals (a floating
/// boundary): fewer than a full set of blending functions overlap there, as outside [u_3, u_n] of
/// an unclamped NURBS, so the face is not part of the surface's domain.
bool has_floating_side(const TMesh& mesh, const KnotData& knots, FaceId f);

/// The coordinate of a frame position along the axis of direction d (u for 0 and 2, v for 1 and 3).
constexpr double along_axis(const FaceUV& p, LocalDir d) {
  return d % 2 == 0 ? p.u : p.v;
}

}  // namespace loftsman
