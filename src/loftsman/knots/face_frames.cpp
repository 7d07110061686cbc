#include "loftsman/knots/face_frames.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"

namespace loftsman {

bool has_floating_side(const TMesh& mesh, const KnotData& knots, FaceId f) {
  bool floating = false;
  mesh.for_each_face_halfedge(f, [&](HalfedgeId h) {
    const EdgeId e = TMesh::edge(h);
    if (mesh.is_boundary(TMesh::opposite(h)) &&
        (knots.phantom(e)[0] != 0 || knots.phantom(e)[1] != 0))
      floating = true;
  });
  return floating;
}

FaceFramesResult compute_face_frames(const TMesh& mesh, const KnotData& knots) {
  FaceFramesResult r;
  FaceFrames& fr = r.frames;
  fr.origin.assign(mesh.n_halfedges(), FaceUV{});
  fr.size.assign(mesh.n_faces(), {0.0, 0.0});
  double largest_interval = 0;
  for (double d : knots.intervals)
    if (std::isfinite(d)) largest_interval = std::max(largest_interval, std::abs(d));
  for (std::size_t fi = 0; fi < mesh.n_faces(); ++fi) {
    const FaceId f(fi);
    // Walk the loop from corner 0, each halfedge moving by its interval in its side's direction.
    FaceUV p{0, 0};
    std::array<double, 4> sum{0, 0, 0, 0};
    bool finite = true;
    mesh.for_each_face_halfedge(f, [&](HalfedgeId h) {
      fr.origin[h.idx()] = p;
      const double d = knots.interval(TMesh::edge(h));
      if (!std::isfinite(d) || d < 0) finite = false;
      const LocalDir k = FaceFrames::dir(mesh, h);
      sum[static_cast<std::size_t>(k)] += d;
      if (k == 0) p.u += d;
      if (k == 1) p.v += d;
      if (k == 2) p.u -= d;
      if (k == 3) p.v -= d;
    });
    fr.size[fi] = {sum[0], sum[1]};
    bool closes = finite;
    for (int a = 0; a < 2 && closes; ++a)
      closes = std::abs(sum[a] - sum[a + 2]) <=
               tol::kFaceSumRelative * std::max({sum[a], sum[a + 2], largest_interval});
    if (!closes) {
      const auto c = mesh.corners(f);
      r.problems.push_back({ViolationKind::kFaceSum,
                            Severity::kError,
                            "face " + std::to_string(fi) +
                                " is not a rectangle in its knot intervals: its sides sum to " +
                                format_g(sum[0], 10) + ", " + format_g(sum[1], 10) + ", " +
                                format_g(sum[2], 10) + ", " + format_g(sum[3], 10) +
                                " (Rule 1: opposite sides must sum equal)",
                            {c[0], c[1], c[2], c[3]},
                            {},
                            {f}});
    }
  }
  fr.tolerance = 0.5 * tol::kKnotRelative * largest_interval;
  r.ok = r.problems.empty();
  return r;
}

}  // namespace loftsman
