#pragma once
// Checks of a Bezier mesh's element sides through the per-element API (tests of extract/).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/extract/bezier_mesh.h"

namespace loftsman::testing {

// Element sides know their neighbours through the per-element API: each shared piece is listed from
// both sides with the same ranges swapped, the pieces cover every interior side, and the two
// patches give the same point at matching positions (the cache is watertight across element sides).
// Returns the number of pieces.
inline std::size_t expect_neighbours_mutual_and_meeting(const BezierMesh& bm, double size) {
  const SurfaceEvaluator ev(bm);
  std::size_t pieces = 0;
  for (std::size_t e = 0; e < bm.n_elements(); ++e)
    for (int k = 0; k < 4; ++k) {
      double covered = 0, last = 0;
      for (const SideNeighbour& n : bm.neighbours(e, k)) {
        ++pieces;
        EXPECT_LT(n.from, n.to);
        EXPECT_GT(n.their_from, n.their_to);
        EXPECT_GE(n.from, last - 1e-15);  // in order along the side
        last = n.to;
        covered += n.to - n.from;
        // Listed the other way round from the neighbour.
        bool mutual = false;
        for (const SideNeighbour& m : bm.neighbours(n.element, n.side))
          mutual |= m.element == e && m.side == k && std::abs(m.from - n.their_to) < 1e-14 &&
                    std::abs(m.to - n.their_from) < 1e-14;
        EXPECT_TRUE(mutual) << "element " << e << " side " << k;
        for (double f : {0.0, 0.3, 0.71, 1.0}) {
          const double x = n.from + f * (n.to - n.from),
                       y = n.their_from + f * (n.their_to - n.their_from);
          const auto a = side_point(k, x), b = side_point(n.side, y);
          const Point3 pa = ev.point(SurfaceLocation(static_cast<std::uint32_t>(e), a[0], a[1]));
          const Point3 pb = ev.point(SurfaceLocation(n.element, b[0], b[1]));
          EXPECT_LE(distance(pa, pb), 1e-13 * size)
              << "element " << e << " side " << k << " at " << f;
        }
      }
      // A side is covered wholly by neighbours or lies on the boundary (rectangular domains).
      if (!bm.is_boundary_side(e, k))
        EXPECT_NEAR(covered, 1.0, 1e-13) << "element " << e << " side " << k;
      else
        EXPECT_EQ(covered, 0.0);
    }
  return pieces;
}

// A tessellation of bm is watertight: every edge of its triangles is used at most twice, and once
// only between vertices on sides of their elements that lie on the domain's boundary. Returns the
// number of edges used once.
inline std::size_t expect_watertight(const BezierMesh& bm, const TriangleMesh& t) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& x : t.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(x[k], x[(k + 1) % 3])];
  auto on_boundary = [&](std::uint32_t x) {
    const SurfaceLocation& l = t.locations[x];
    const double sides[4] = {l.v, 1 - l.u, 1 - l.v, l.u};
    for (int k = 0; k < 4; ++k)
      if (sides[k] == 0 && bm.is_boundary_side(l.element, k)) return true;
    return false;
  };
  std::size_t once = 0;
  for (const auto& [edge, n] : uses) {
    EXPECT_LE(n, 2);
    if (n != 1) continue;
    ++once;
    EXPECT_TRUE(on_boundary(edge.first) && on_boundary(edge.second))
        << "crack: edge " << edge.first << "-" << edge.second << " is used once inside";
  }
  return once;
}

}  // namespace loftsman::testing
