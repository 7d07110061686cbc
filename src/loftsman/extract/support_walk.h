#pragma once
/// \file support_walk.h
/// The faces a blending function's support covers, found without a global chart: a walk over the
/// T-mesh from the anchor's face across edges, each crossing turning and shifting the frame by
/// the edge's transition (face_frames.h; S03 section 2, "local knot coordinate system";
/// algorithms.md 1.3 and 3.1). Every face met comes with the map from the anchor's frame into its
/// own, so the function's knot vectors (rule1.h) can be read in that face's frame, which is how
/// the Bezier mesh cuts every face into elements (bezier_mesh.h).
///
/// The walk is a breadth-first search that enters a face when its rectangle meets the support:
/// with positive area, or, for a face of zero width (zero knot intervals: creases, chines), when
/// it lies within the support's closed range, so a row of such faces is crossed. Away from star
/// points the frames of one support agree whichever way they are reached (Rule 1 makes every face
/// a rectangle), so the first path found is as good as any.

#include <array>
#include <cstdint>
#include <vector>

#include "loftsman/knots/face_frames.h"
#include "loftsman/knots/rule1.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// p rotated counter-clockwise by a number of quarter turns (direction d becomes turn(d, turns)).
constexpr FaceUV rotate(const FaceUV& p, int turns) {
  switch (turn(0, turns)) {
    case 0:
      return p;
    case 1:
      return {-p.v, p.u};
    case 2:
      return {-p.u, -p.v};
    default:
      return {p.v, -p.u};
  }
}

/// A map between two face-local frames: x' = rotate(x, turns) + offset.
struct FrameMap {
  int turns = 0;
  FaceUV offset;

  FaceUV apply(const FaceUV& p) const {
    const FaceUV r = rotate(p, turns);
    return {r.u + offset.u, r.v + offset.v};
  }
  /// The map back.
  FrameMap inverse() const {
    const FaceUV r = rotate(offset, -turns);
    return {turn(0, -turns), {-r.u, -r.v}};
  }
  /// This map followed by `next`.
  FrameMap then(const FrameMap& next) const {
    const FaceUV o = next.apply(offset);
    return {turn(turns, next.turns), o};
  }
  /// The rectangle r mapped (its corners, sorted again).
  FaceRect apply(const FaceRect& r) const;
};

/// The map from the frame of face(h) into the frame of face(opposite(h)).
/// \pre neither halfedge is on the boundary
FrameMap frame_across(const TMesh& mesh, const FaceFrames& frames, HalfedgeId h);

/// A blending function's knots in some frame: five along u and five along v, ascending.
struct FrameKnots {
  std::array<double, 5> u{}, v{};
  FaceRect support() const { return {u[0], u[4], v[0], v[4]}; }
};

/// The knots of anchor a (in its face's frame) read in the frame that m maps that one into.
FrameKnots map_knots(const AnchorKnots& a, const FrameMap& m);

/// How a face's rectangle [0, width] x [0, height] meets a support rectangle in its frame.
enum class FaceMeet : std::uint8_t {
  kNone,   ///< apart, or touching along a side or at a corner
  kCross,  ///< the face has zero width or height and lies within the support's closed range
  kArea,   ///< they overlap with positive area: the function is nonzero on part of the face
};
FaceMeet face_meet(const FaceRect& support, const std::array<double, 2>& size, double tolerance);

class SupportWalker {
 public:
  SupportWalker(const TMesh& mesh, const FaceFrames& frames);

  /// Calls visit(face, anchor_to_face) for every face the support of the defined anchor a
  /// overlaps with positive area, where anchor_to_face maps the anchor's frame into the face's.
  /// The walk goes only through faces for which enter(face, anchor_to_face) holds (and the
  /// anchor's own): near a star point the frames carried round it do not close up, so a walk must
  /// not wind round it. enter is asked about every face next to one entered.
  template <class Visit, class Enter>
  void for_each_face(const AnchorKnots& a, Visit&& visit, Enter&& enter);
  template <class Visit>
  void for_each_face(const AnchorKnots& a, Visit&& visit) {
    for_each_face(a, visit, [](FaceId, const FrameMap&) { return true; });
  }

 private:
  const TMesh& mesh_;
  const FaceFrames& frames_;
  std::vector<std::uint32_t> stamp_;  // the walk that last met each face
  std::vector<FrameMap> map_;         // anchor frame to the face's, for faces of this walk
  std::vector<FaceId> queue_;
  std::uint32_t walk_ = 0;
};

template <class Visit, class Enter>
void SupportWalker::for_each_face(const AnchorKnots& a, Visit&& visit, Enter&& enter) {
  if (++walk_ == 0) {  // the stamps wrapped round: start them again
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    walk_ = 1;
  }
  const FrameKnots k = map_knots(a, FrameMap{});
  const FaceRect support = k.support();
  queue_.clear();
  queue_.push_back(a.face);
  stamp_[a.face.idx()] = walk_;
  map_[a.face.idx()] = FrameMap{};
  // The anchor's face is entered whatever it meets (it may be a zero-width face at the support's
  // edge); every other face only if it meets the support.
  for (std::size_t q = 0; q < queue_.size(); ++q) {
    const FaceId g = queue_[q];
    const FrameMap m = map_[g.idx()];
    if (face_meet(m.apply(support), frames_.size[g.idx()], frames_.tolerance) == FaceMeet::kArea)
      visit(g, m);
    mesh_.for_each_face_halfedge(g, [&](HalfedgeId h) {
      const FaceId n = mesh_.face(TMesh::opposite(h));
      if (!n.is_valid() || stamp_[n.idx()] == walk_) return;
      const FrameMap mn = m.then(frame_across(mesh_, frames_, h));
      if (!enter(n, mn)) return;
      stamp_[n.idx()] = walk_;
      if (face_meet(mn.apply(support), frames_.size[n.idx()], frames_.tolerance) == FaceMeet::kNone)
        return;
      map_[n.idx()] = mn;
      queue_.push_back(n);
    });
  }
}

}  // namespace loftsman
