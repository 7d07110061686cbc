#pragma once
// The checks every surface with star points must pass: G1 across every element side (50 points
// per shared piece, 1e-10 rad), sides that meet, a watertight tessellation, and one normal at each
// star point from all the faces round it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "loftsman/core/format.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/extract/bezier_mesh.h"
#include "support/meshes.h"
#include "support/neighbours.h"

namespace loftsman::testing {

// Normals agree across every element side at 50 points of each shared piece to 1e-10 rad (the
// D-patch is G1 at the star points, the rest C2 or C1), the sides meet, the tessellation is
// watertight, and at every star point the normals of all the faces round it are one.
inline double expect_g1_and_watertight(const TSpline& out,
                                       const std::vector<VertexId>& star_points) {
  const BezierMesh bm(out);
  const SurfaceEvaluator ev(bm);
  const FaceFrames& frames = out.face_frames();
  double worst = 0;
  std::size_t pieces = 0;
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    for (int k = 0; k < 4; ++k)
      for (const SideNeighbour& n : bm.neighbours(e, k)) {
        ++pieces;
        for (int q = 0; q < 50; ++q) {
          const double x = n.from + (q + 0.5) / 50 * (n.to - n.from);
          const auto a = side_point(k, x), b = side_point(n.side, n.theirs(x));
          const auto ue = static_cast<std::uint32_t>(e);
          const Vec3 na = ev.point_normal(SurfaceLocation(ue, a[0], a[1])).n.as_vec(),
                     nb = ev.point_normal(SurfaceLocation(n.element, b[0], b[1])).n.as_vec();
          const double ang = std::atan2(norm(cross(na, nb)), dot(na, nb));
          worst = std::max(worst, ang);
        }
      }
  }
  ::testing::Test::RecordProperty("worst_normal_angle", format_g(worst, 3));
  EXPECT_GT(pieces, 2 * bm.n_elements());
  EXPECT_LT(worst, 1e-10);
  double size = 0;
  for (const Point3& p : out.points()) size = std::max(size, norm(p.as_vec()));
  EXPECT_GT(expect_neighbours_mutual_and_meeting(bm, size), 0u);
  const TriangleMesh t = tessellate(bm, {.segments_per_span = 2});
  // Edges used once lie on the surface's boundary; a closed surface has none.
  bool open = false;
  for (std::size_t e = 0; e < out.mesh().n_edges(); ++e)
    open = open || out.mesh().is_boundary(EdgeId(e));
  const std::size_t once = expect_watertight(bm, t);
  if (open) {
    EXPECT_GT(once, 0u);
  } else {
    EXPECT_EQ(once, 0u);
  }

  for (VertexId v : star_points) {
    std::vector<Vec3> normals;
    out.mesh().for_each_outgoing(v, [&](HalfedgeId h) {
      const auto l = bm.locate_in_face(out.mesh().face(h), frames.at(h));
      ASSERT_TRUE(l.has_value());
      normals.push_back(ev.point_normal(*l).n.as_vec());
    });
    for (const Vec3& n : normals) EXPECT_LT(norm(n - normals.front()), 1e-10) << v.idx();
  }
  return worst;
}

}  // namespace loftsman::testing
