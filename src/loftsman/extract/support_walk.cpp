#include "loftsman/extract/support_walk.h"

#include <algorithm>

namespace loftsman {

FaceRect FrameMap::apply(const FaceRect& r) const {
  const FaceUV a = apply(FaceUV{r.u0, r.v0}), b = apply(FaceUV{r.u1, r.v1});
  return {std::min(a.u, b.u), std::max(a.u, b.u), std::min(a.v, b.v), std::max(a.v, b.v)};
}

FrameMap frame_across(const TMesh& mesh, const FaceFrames& frames, HalfedgeId h) {
  // The edge's end to_vertex(h) is at(next(h)) in face(h)'s frame and at(opposite(h)) in the
  // other's; directions turn by the edge's transition.
  const int turns = FaceFrames::transition(mesh, h);
  const FaceUV x = frames.at(mesh.next(h)), y = frames.at(TMesh::opposite(h));
  const FaceUV rx = rotate(x, turns);
  return {turns, {y.u - rx.u, y.v - rx.v}};
}

FrameKnots map_knots(const AnchorKnots& a, const FrameMap& m) {
  std::array<double, 5> su = a.s_knots(), sv = a.t_knots();
  for (double& x : su) x += a.at.u;
  for (double& x : sv) x += a.at.v;
  auto plus = [](const std::array<double, 5>& k, double o) {
    std::array<double, 5> r;
    for (int i = 0; i < 5; ++i) r[i] = k[i] + o;
    return r;
  };
  auto minus_reversed = [](double o, const std::array<double, 5>& k) {
    std::array<double, 5> r;
    for (int i = 0; i < 5; ++i) r[i] = o - k[4 - i];
    return r;
  };
  switch (turn(0, m.turns)) {
    case 0:
      return {plus(su, m.offset.u), plus(sv, m.offset.v)};
    case 1:  // (x, y) -> (-y, x)
      return {minus_reversed(m.offset.u, sv), plus(su, m.offset.v)};
    case 2:
      return {minus_reversed(m.offset.u, su), minus_reversed(m.offset.v, sv)};
    default:  // (x, y) -> (y, -x)
      return {plus(sv, m.offset.u), minus_reversed(m.offset.v, su)};
  }
}

FaceMeet face_meet(const FaceRect& s, const std::array<double, 2>& size, double tolerance) {
  // Per axis: 2 overlap of positive length, 1 a zero-width face within the closed range, 0 apart.
  auto axis = [&](double a0, double a1, double extent) {
    if (extent > 0) return std::min(a1, extent) - std::max(a0, 0.0) > tolerance ? 2 : 0;
    return a0 - tolerance <= 0 && 0 <= a1 + tolerance ? 1 : 0;
  };
  const int u = axis(s.u0, s.u1, size[0]), v = axis(s.v0, s.v1, size[1]);
  if (u == 0 || v == 0) return FaceMeet::kNone;
  return u == 2 && v == 2 ? FaceMeet::kArea : FaceMeet::kCross;
}

SupportWalker::SupportWalker(const TMesh& mesh, const FaceFrames& frames)
    : mesh_(mesh), frames_(frames), stamp_(mesh.n_faces(), 0), map_(mesh.n_faces()) {}

}  // namespace loftsman
