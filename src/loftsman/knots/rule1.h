#pragma once
/// \file rule1.h
/// Local knot vectors by Rule 1 (S03 section 4; S04 section 3, same wording): "The knots s_i3 and
/// s_i4 are found by considering a ray in parameter space R(a) = (s_i2 + a, t_i2). Then s_i3 and
/// s_i4 are the s coordinates of the first two s-edges intersected by the ray (not including the
/// initial (s_i2, t_i2))", and likewise in the other three directions.
///
/// The rays walk the mesh topology in face-local frames (face_frames.h; S03 section 2, "local
/// knot coordinate system"; algorithms.md 1.3): along edges while the vertex has an edge straight
/// on, through faces (from the side the ray enters to the opposite side) where it has not, and
/// across an edge into the next face's frame by the edge's quarter-turn transition. What a ray
/// accumulates is distance, the sum of the intervals and face extents it crosses, never a global
/// coordinate. "Straight on" at a vertex is two quarter turns of its fan (each face where it is a
/// corner is one, each face where it lies on a side two), so a ray that reaches a star point
/// (a fan of other than four quarter turns) stops there. Along an edge the star point is a hit,
/// and a second knot still needed past it continues by that edge's interval: a stand-in, since
/// the star layer forms the surface on the star point's rings (star/star_region.h) and no
/// function's piece outside them depends on a knot beyond the star point. A ray that starts at a
/// star point, or meets one that is not a corner of the face it crosses, has no knots. A vertex on
/// the ray counts as a hit when it has an edge perpendicular to the ray, which includes a
/// T-junction stem ending exactly on the ray line. A ray crossing a face never leaves through one
/// of its corners (that would be travelling along the face's side); zero knot intervals therefore
/// give distinct, repeated knots. A ray that leaves the mesh continues with the phantom intervals
/// of the boundary edge it leaves through (knot_data.h).

#include <array>
#include <vector>

#include "loftsman/knots/face_frames.h"
#include "loftsman/knots/parameterization.h"

namespace loftsman {

/// The two cubic knot vectors of one blending function, B(s,t) = N[s](s) N[t](t), in the global
/// chart (absolute knot values).
struct LocalKnots {
  std::array<double, 5> s{};
  std::array<double, 5> t{};
  ParamBox support() const { return {s[0], s[4], t[0], t[4]}; }
  /// 's' or 't' when all five knots in that direction are equal, so the function is zero
  /// everywhere (rows at zero knot distance meeting); 0 otherwise.
  char zero_direction() const { return s[0] == s[4] ? 's' : t[0] == t[4] ? 't' : 0; }
  bool operator==(const LocalKnots&) const = default;
};

/// The Rule-1 knot vectors of one control point in the frame of one of its faces: the anchor's
/// position there and, per direction, the four knot intervals (s[k] = s_(k+1) - s_k along the
/// face's u axis, t along v). No global coordinate is involved, so this exists on any topology.
struct AnchorKnots {
  FaceId face;  ///< the frame: the face of the vertex's first outgoing halfedge with a face
  FaceUV at;    ///< the anchor in that frame
  std::array<double, 4> s{}, t{};
  /// The star point a ray of this vertex ran into, if any. With face valid the knots are
  /// defined, a knot past the star point being the stand-in above; with face invalid (the vertex
  /// is a star point itself, or a ray met one off a face corner) there are none.
  VertexId star;

  bool is_defined() const { return face.is_valid(); }
  /// The five knots relative to the anchor: {-(s0 + s1), -s1, 0, s2, s2 + s3}.
  std::array<double, 5> s_knots() const { return relative(s); }
  std::array<double, 5> t_knots() const { return relative(t); }
  /// Distances from the anchor to the two hits of its ray in direction d of its face's frame.
  std::array<double, 2> reach(LocalDir d) const;

 private:
  static std::array<double, 5> relative(const std::array<double, 4>& d) {
    return {-(d[0] + d[1]), -d[1], 0.0, d[2], d[2] + d[3]};
  }
};

/// The distances from v to the first two hits of its ray in direction d of the frame of
/// face(from), where from is an outgoing halfedge of v with a face; star set if it ran into a
/// star point (and blocked if it has no hits then). \throw InvalidModel if the ray cannot leave
/// a face (the face is not a rectangle).
struct RayReach {
  std::array<double, 2> reach{};
  VertexId star;         ///< valid: the ray stopped at this star point
  bool blocked = false;  ///< no hits: the ray started at the star point or met it off a corner
};
RayReach cast_local_ray(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                        HalfedgeId from, LocalDir d);

/// Rule-1 knot vectors of every vertex in face-local frames (undefined, with the star point
/// named, where a ray meets a star point). \pre frames computed from mesh and knots, ok.
BigVector<AnchorKnots> compute_anchor_knots(const TMesh& mesh, const KnotData& knots,
                                            const FaceFrames& frames);

/// The knot vectors in the global chart: the anchor's (s, t) plus its intervals turned from its
/// face's frame into the chart's directions, each knot snapped to the chart's knot line it
/// agrees with (to the knot tolerance), so that knot lines reached along different paths compare
/// equal exactly. \throw InvalidModel if a vertex's knots are undefined (star point).
BigVector<LocalKnots> chart_knots(const TMesh& mesh, const Parameterization& chart,
                                  const BigVector<AnchorKnots>& anchors);

/// Everything above in one call, for a mesh with a chart.
BigVector<LocalKnots> compute_local_knots(const TMesh& mesh, const KnotData& knots,
                                          const Parameterization& p);

/// The first two hits of the ray from v in global direction d, as chart coordinates, nearest
/// first (snapped as chart_knots). \pre the mesh has the chart p; frames are the mesh's
std::array<double, 2> cast_ray(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                               const Parameterization& p, VertexId v, Dir d);

}  // namespace loftsman
