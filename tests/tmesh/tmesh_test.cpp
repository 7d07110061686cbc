// TMesh half-edge connectivity: navigation invariants, corners and sides, T-junctions, quarter
// turns and star points, and the TopologyError cases of from_faces. Every mesh here is drawn by
// hand with 2-D positions, so the counter-clockwise order of outgoing edges can be checked
// against real angles.

#include "loftsman/tmesh/tmesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

struct XY {
  double x, y;
};

struct Drawn {
  std::vector<XY> pos;
  std::vector<FaceLoop> faces;
  TMesh mesh() const { return TMesh::from_faces(pos.size(), faces); }
};

FaceLoop quad(int a, int b, int c, int d) {
  return {{VertexId(a), VertexId(b), VertexId(c), VertexId(d)}, {}};
}
FaceLoop loop(std::initializer_list<int> vs, std::vector<int> corners) {
  FaceLoop f;
  for (int v : vs) f.loop.push_back(VertexId(v));
  f.corners = std::move(corners);
  return f;
}

// 3 x 3 vertices at integer positions, id = i + 3 j, four unit faces.
Drawn grid2x2() {
  Drawn d;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) d.pos.push_back({double(i), double(j)});
  auto id = [](int i, int j) { return i + 3 * j; };
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      d.faces.push_back(quad(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)));
  return d;
}

//  5-----6-----7      face 0: [0,1] x [0,2], loop 0 1 3 6 5, vertex 3 on its side 1
//  |     |  2  |      face 1: [1,2] x [0,1]
//  |  0  3-----4      face 2: [1,2] x [1,2]
//  |     |  1  |      vertex 3 is a T-junction of face 0 and a corner of faces 1 and 2
//  0-----1-----2
Drawn t_junction() {
  Drawn d;
  d.pos = {{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}};
  d.faces = {loop({0, 1, 3, 6, 5}, {0, 1, 3, 4}), quad(1, 2, 4, 3), quad(3, 4, 7, 6)};
  return d;
}

// L-shaped: three unit faces around the concave corner 4 at (1, 1).
//  6--7
//  |  |
//  3--4--5
//  |  |  |
//  0--1--2
Drawn l_shape() {
  Drawn d;
  d.pos = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}};
  d.faces = {quad(0, 1, 4, 3), quad(1, 2, 5, 4), quad(3, 4, 7, 6)};
  return d;
}

// n quads around centre 0: spoke ends 1..n, face-corner vertices n+1..2n; interior star for n != 4.
Drawn fan(int n) {
  Drawn d;
  d.pos.push_back({0, 0});
  const double pi = std::numbers::pi;
  for (int k = 0; k < n; ++k) d.pos.push_back({std::cos(2 * pi * k / n), std::sin(2 * pi * k / n)});
  for (int k = 0; k < n; ++k)
    d.pos.push_back(
        {1.6 * std::cos(2 * pi * (k + 0.5) / n), 1.6 * std::sin(2 * pi * (k + 0.5) / n)});
  for (int k = 0; k < n; ++k) d.faces.push_back(quad(0, 1 + k, 1 + n + k, 1 + (k + 1) % n));
  return d;
}

// Four quads around the boundary vertex 0 (an open fan spanning 4 quarter turns of a half plane
// that is cut open: a boundary star point).
Drawn boundary_fan() {
  Drawn d;
  d.pos.push_back({0, 0});
  const double pi = std::numbers::pi;
  // spokes at angles 0, 45, 90, 135, 180 degrees scaled onto a half disc; corners in between
  for (int k = 0; k <= 4; ++k) d.pos.push_back({std::cos(pi * k / 4), std::sin(pi * k / 4)});
  for (int k = 0; k < 4; ++k)
    d.pos.push_back({1.5 * std::cos(pi * (k + 0.5) / 4), 1.5 * std::sin(pi * (k + 0.5) / 4)});
  for (int k = 0; k < 4; ++k) d.faces.push_back(quad(0, 1 + k, 6 + k, 2 + k));
  return d;
}

std::vector<Drawn> all_meshes() {
  return {grid2x2(), t_junction(), l_shape(), fan(3), fan(5), boundary_fan()};
}

bool mentions_number(const std::string& msg, unsigned n) {
  return std::regex_search(msg, std::regex("(^|[^0-9])" + std::to_string(n) + "([^0-9]|$)"));
}

std::string topology_error(std::size_t n_vertices, const std::vector<FaceLoop>& faces) {
  try {
    TMesh::from_faces(n_vertices, faces);
  } catch (const TopologyError& e) {
    return e.what();
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Navigation invariants, on every mesh.

TEST(TMeshNavigation, HalfedgeIdentities) {
  for (const Drawn& d : all_meshes()) {
    const TMesh m = d.mesh();
    ASSERT_EQ(m.n_halfedges(), 2 * m.n_edges());
    for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
      const HalfedgeId h(i);
      EXPECT_EQ(TMesh::opposite(TMesh::opposite(h)), h);
      EXPECT_NE(TMesh::opposite(h), h);
      EXPECT_EQ(TMesh::edge(h), TMesh::edge(TMesh::opposite(h)));
      EXPECT_EQ(TMesh::halfedge(TMesh::edge(h), static_cast<int>(i & 1u)), h);
      EXPECT_EQ(m.next(m.prev(h)), h);
      EXPECT_EQ(m.prev(m.next(h)), h);
      EXPECT_EQ(m.from_vertex(m.next(h)), m.to_vertex(h)) << "halfedge " << i;
      EXPECT_EQ(m.from_vertex(h), m.to_vertex(TMesh::opposite(h)));
      EXPECT_NE(m.from_vertex(h), m.to_vertex(h));
      // next stays in the same face (or on the boundary loop)
      EXPECT_EQ(m.face(m.next(h)), m.face(h));
      // an edge has at most one boundary halfedge in a mesh whose faces all exist
      EXPECT_FALSE(m.is_boundary(h) && m.is_boundary(TMesh::opposite(h)));
      // rotations are inverse to each other and keep the source vertex
      EXPECT_EQ(m.cw_rotated(m.ccw_rotated(h)), h);
      EXPECT_EQ(m.from_vertex(m.ccw_rotated(h)), m.from_vertex(h));
    }
  }
}

TEST(TMeshNavigation, FaceLoopsCoverAllInteriorHalfedgesOnce) {
  for (const Drawn& d : all_meshes()) {
    const TMesh m = d.mesh();
    std::vector<int> count(m.n_halfedges(), 0);
    for (std::size_t f = 0; f < m.n_faces(); ++f) {
      const auto hs = m.face_halfedges(FaceId(f));
      EXPECT_EQ(hs.size(), d.faces[f].loop.size());
      EXPECT_EQ(hs.front(), m.halfedge(FaceId(f)));
      for (HalfedgeId h : hs) {
        EXPECT_EQ(m.face(h), FaceId(f));
        ++count[h.idx()];
      }
    }
    for (std::size_t i = 0; i < m.n_halfedges(); ++i)
      EXPECT_EQ(count[i], m.is_boundary(HalfedgeId(i)) ? 0 : 1) << "halfedge " << i;
  }
}

TEST(TMeshNavigation, EulerCharacteristicOfDiscs) {
  // Every drawn mesh is a topological disc: V - E + F = 1, one component.
  for (const Drawn& d : all_meshes()) {
    const TMesh m = d.mesh();
    EXPECT_EQ(static_cast<long>(m.n_vertices()) - static_cast<long>(m.n_edges()) +
                  static_cast<long>(m.n_faces()),
              1);
    EXPECT_EQ(m.n_components(), 1);
  }
  const TMesh g = grid2x2().mesh();
  EXPECT_EQ(g.n_vertices(), 9u);
  EXPECT_EQ(g.n_edges(), 12u);
  EXPECT_EQ(g.n_faces(), 4u);
}

TEST(TMeshNavigation, OutgoingIsCounterClockwiseAndComplete) {
  const double two_pi = 2 * std::numbers::pi;
  for (const Drawn& d : all_meshes()) {
    const TMesh m = d.mesh();
    for (std::size_t vi = 0; vi < m.n_vertices(); ++vi) {
      const VertexId v(vi);
      const auto out = m.outgoing(v);
      ASSERT_FALSE(out.empty());
      EXPECT_EQ(out.front(), m.halfedge(v));
      EXPECT_EQ(static_cast<int>(out.size()), m.valence(v));
      // complete: every halfedge leaving v is listed exactly once
      std::set<std::uint32_t> listed;
      for (HalfedgeId h : out) {
        EXPECT_EQ(m.from_vertex(h), v);
        listed.insert(h.idx());
      }
      EXPECT_EQ(listed.size(), out.size());
      std::size_t leaving = 0;
      for (std::size_t i = 0; i < m.n_halfedges(); ++i)
        leaving += m.from_vertex(HalfedgeId(i)) == v;
      EXPECT_EQ(leaving, out.size());
      // counter-clockwise: the angle steps between consecutive edges are positive and add up to
      // exactly one full turn (any other order winds more than once)
      double turn = 0;
      for (std::size_t k = 0; k < out.size(); ++k) {
        auto angle = [&](HalfedgeId h) {
          const XY a = d.pos[m.from_vertex(h).idx()], b = d.pos[m.to_vertex(h).idx()];
          return std::atan2(b.y - a.y, b.x - a.x);
        };
        double step = angle(out[(k + 1) % out.size()]) - angle(out[k]);
        while (step <= 0) step += two_pi;
        turn += step;
      }
      EXPECT_NEAR(turn, two_pi, 1e-9) << "vertex " << vi;
      // the boundary halfedge comes first at boundary vertices
      EXPECT_EQ(m.is_boundary(v), m.is_boundary(out.front()));
      int n_boundary = 0;
      for (HalfedgeId h : out) n_boundary += m.is_boundary(h);
      EXPECT_EQ(n_boundary, m.is_boundary(v) ? 1 : 0);
    }
  }
}

TEST(TMeshNavigation, BoundaryLoopOfTheGrid) {
  const TMesh m = grid2x2().mesh();
  // The boundary halfedges form one closed loop through the 8 outer vertices.
  HalfedgeId start;
  int n_boundary = 0;
  for (std::size_t i = 0; i < m.n_halfedges(); ++i)
    if (m.is_boundary(HalfedgeId(i))) {
      ++n_boundary;
      start = HalfedgeId(i);
    }
  EXPECT_EQ(n_boundary, 8);
  int steps = 0;
  HalfedgeId h = start;
  do {
    EXPECT_TRUE(m.is_boundary(h));
    h = m.next(h);
    ++steps;
  } while (h != start && steps < 100);
  EXPECT_EQ(steps, 8);
  EXPECT_FALSE(m.is_boundary(VertexId(4)));
  for (int v : {0, 1, 2, 3, 5, 6, 7, 8}) EXPECT_TRUE(m.is_boundary(VertexId(v)));
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const HalfedgeId h0 = TMesh::halfedge(EdgeId(e), 0);
    const bool touches_centre = m.from_vertex(h0) == VertexId(4) || m.to_vertex(h0) == VertexId(4);
    EXPECT_EQ(m.is_boundary(EdgeId(e)), !touches_centre) << "edge " << e;
  }
}

// ---------------------------------------------------------------------------------------------
// Corners, sides, T-junctions.

TEST(TMeshFaces, CornersAndSidesOfAGrid) {
  const Drawn d = grid2x2();
  const TMesh m = d.mesh();
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto c = m.corners(FaceId(f));
    for (int k = 0; k < 4; ++k) EXPECT_EQ(c[k], d.faces[f].loop[k]);
    for (int k = 0; k < 4; ++k) {
      const auto s = m.side(FaceId(f), k);
      ASSERT_EQ(s.size(), 1u);
      EXPECT_EQ(m.from_vertex(s[0]), c[k]);
      EXPECT_EQ(m.to_vertex(s[0]), c[(k + 1) % 4]);
      EXPECT_EQ(m.side_of(s[0]), k);
      EXPECT_TRUE(m.starts_at_corner(s[0]));
    }
  }
  for (std::size_t v = 0; v < m.n_vertices(); ++v) EXPECT_FALSE(m.is_t_junction(VertexId(v)));
}

TEST(TMeshFaces, TJunctionOnASide) {
  const TMesh m = t_junction().mesh();
  const FaceId f0(0);
  EXPECT_EQ(m.face_halfedges(f0).size(), 5u);
  const auto c = m.corners(f0);
  EXPECT_EQ(c, (std::array<VertexId, 4>{VertexId(0), VertexId(1), VertexId(6), VertexId(5)}));
  // side 1 runs 1 -> 3 -> 6 and holds the T-junction
  const auto s1 = m.side(f0, 1);
  ASSERT_EQ(s1.size(), 2u);
  EXPECT_EQ(m.from_vertex(s1[0]), VertexId(1));
  EXPECT_EQ(m.to_vertex(s1[0]), VertexId(3));
  EXPECT_EQ(m.to_vertex(s1[1]), VertexId(6));
  EXPECT_TRUE(m.starts_at_corner(s1[0]));
  EXPECT_FALSE(m.starts_at_corner(s1[1]));  // leaves the T-junction
  for (int k : {0, 2, 3}) EXPECT_EQ(m.side(f0, k).size(), 1u);
  for (HalfedgeId h : s1) EXPECT_EQ(m.side_of(h), 1);

  const VertexId t(3);
  EXPECT_TRUE(m.is_t_junction(t));
  EXPECT_EQ(m.valence(t), 3);
  EXPECT_EQ(m.quarter_turns(t), 4);  // 2 (on face 0's side) + 1 + 1
  EXPECT_FALSE(m.is_star(t));
  EXPECT_FALSE(m.is_boundary(t));
  for (int v : {0, 1, 2, 4, 5, 6, 7}) EXPECT_FALSE(m.is_t_junction(VertexId(v))) << v;
  // faces 1 and 2 have their corner at the T-junction
  EXPECT_EQ(m.corners(FaceId(1))[3], t);
  EXPECT_EQ(m.corners(FaceId(2))[0], t);
}

TEST(TMeshFaces, LoopMayStartAtATJunction) {
  // Face 0 of the T-junction mesh given from its T-junction: corners[0] (loop position 1, vertex
  // 6) becomes corner 0, so the sides are renumbered: side 3 now holds the T-junction.
  Drawn d = t_junction();
  d.faces[0] = loop({3, 6, 5, 0, 1}, {1, 2, 3, 4});
  const TMesh m = d.mesh();
  const FaceId f0(0);
  EXPECT_EQ(m.corners(f0),
            (std::array<VertexId, 4>{VertexId(6), VertexId(5), VertexId(0), VertexId(1)}));
  EXPECT_EQ(m.from_vertex(m.halfedge(f0)), VertexId(6));
  const auto hs = m.face_halfedges(f0);
  ASSERT_EQ(hs.size(), 5u);
  EXPECT_EQ(m.from_vertex(hs[0]), VertexId(6));
  EXPECT_EQ(m.from_vertex(hs[4]), VertexId(3));
  const auto s3 = m.side(f0, 3);
  ASSERT_EQ(s3.size(), 2u);
  EXPECT_EQ(m.from_vertex(s3[0]), VertexId(1));
  EXPECT_EQ(m.to_vertex(s3[1]), VertexId(6));
  EXPECT_TRUE(m.is_t_junction(VertexId(3)));
}

TEST(TMeshFaces, QuarterTurnsOfGridAndLShape) {
  const TMesh g = grid2x2().mesh();
  EXPECT_EQ(g.quarter_turns(VertexId(4)), 4);                                  // interior
  for (int v : {1, 3, 5, 7}) EXPECT_EQ(g.quarter_turns(VertexId(v)), 2) << v;  // straight boundary
  for (int v : {0, 2, 6, 8}) EXPECT_EQ(g.quarter_turns(VertexId(v)), 1) << v;  // convex corner
  EXPECT_EQ(g.valence(VertexId(4)), 4);
  EXPECT_EQ(g.valence(VertexId(1)), 3);
  EXPECT_EQ(g.valence(VertexId(0)), 2);
  for (std::size_t v = 0; v < g.n_vertices(); ++v) EXPECT_FALSE(g.is_star(VertexId(v)));

  const TMesh l = l_shape().mesh();
  EXPECT_TRUE(l.is_boundary(VertexId(4)));
  EXPECT_EQ(l.quarter_turns(VertexId(4)), 3);  // concave corner: allowed, not a star
  EXPECT_FALSE(l.is_star(VertexId(4)));
  EXPECT_EQ(l.valence(VertexId(4)), 4);
  EXPECT_EQ(l.quarter_turns(VertexId(5)), 1);
  EXPECT_EQ(l.quarter_turns(VertexId(1)), 2);
}

TEST(TMeshStars, InteriorValenceFiveAndThree) {
  for (int n : {3, 5, 6}) {
    const TMesh m = fan(n).mesh();
    const VertexId c(0);
    EXPECT_FALSE(m.is_boundary(c));
    EXPECT_EQ(m.valence(c), n);
    EXPECT_EQ(m.quarter_turns(c), n);
    EXPECT_TRUE(m.is_star(c)) << "valence " << n;
    EXPECT_FALSE(m.is_t_junction(c));
    for (std::size_t v = 1; v < m.n_vertices(); ++v) EXPECT_FALSE(m.is_star(VertexId(v))) << v;
    EXPECT_TRUE(m.has_star_points());
  }
  const TMesh regular = fan(4).mesh();
  EXPECT_EQ(regular.quarter_turns(VertexId(0)), 4);
  EXPECT_FALSE(regular.is_star(VertexId(0)));
  EXPECT_FALSE(regular.has_star_points());
}

TEST(TMeshStars, BoundaryVertexWithFourQuarterTurns) {
  const TMesh m = boundary_fan().mesh();
  const VertexId c(0);
  EXPECT_TRUE(m.is_boundary(c));
  EXPECT_EQ(m.quarter_turns(c), 4);
  EXPECT_TRUE(m.is_star(c));
}

TEST(TMeshVertices, IsolatedVertexAndComponents) {
  Drawn d = grid2x2();
  d.pos.push_back({5, 5});  // vertex 9, in no face
  // a second piece: one face over four new vertices 10..13
  for (XY p : {XY{10, 0}, XY{11, 0}, XY{11, 1}, XY{10, 1}}) d.pos.push_back(p);
  d.faces.push_back(quad(10, 11, 12, 13));
  const TMesh m = d.mesh();
  const VertexId iso(9);
  EXPECT_TRUE(m.is_isolated(iso));
  EXPECT_FALSE(m.halfedge(iso).is_valid());
  EXPECT_EQ(m.valence(iso), 0);
  EXPECT_TRUE(m.outgoing(iso).empty());
  EXPECT_FALSE(m.is_star(iso));
  EXPECT_FALSE(m.is_boundary(iso));
  EXPECT_EQ(m.n_components(), 2);
  EXPECT_FALSE(m.is_isolated(VertexId(10)));
}

TEST(TMeshVertices, EmptyMesh) {
  const TMesh m;
  EXPECT_EQ(m.n_vertices(), 0u);
  EXPECT_EQ(m.n_faces(), 0u);
  EXPECT_EQ(m.n_edges(), 0u);
  const TMesh e = TMesh::from_faces(0, {});
  EXPECT_EQ(e.n_components(), 0);
}

// ---------------------------------------------------------------------------------------------
// from_faces rejects what cannot be a T-mesh, naming the elements.

TEST(TMeshTopologyErrors, EdgeUsedByThreeFaces) {
  // Faces 0 and 1 share edge 0-1 (in opposite directions, as they must); face 2 uses it a third
  // time, necessarily in the same direction as one of them.
  const std::vector<FaceLoop> faces = {quad(0, 1, 2, 3), quad(1, 0, 4, 5), quad(0, 1, 6, 7)};
  const std::string msg = topology_error(8, faces);
  ASSERT_FALSE(msg.empty()) << "no TopologyError";
  EXPECT_NE(msg.find("face 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 0"), std::string::npos) << msg;
  EXPECT_TRUE(mentions_number(msg, 0) && mentions_number(msg, 1)) << msg;
}

TEST(TMeshTopologyErrors, InconsistentOrientation) {
  // Two unit squares side by side; the second is listed clockwise, so both use edge 1 -> 4.
  //  3--4--5
  //  |  |  |
  //  0--1--2
  const std::vector<FaceLoop> faces = {quad(0, 1, 4, 3), quad(4, 5, 2, 1)};
  const std::string msg = topology_error(6, faces);
  ASSERT_FALSE(msg.empty()) << "no TopologyError";
  EXPECT_NE(msg.find("face 1"), std::string::npos) << msg;
  EXPECT_TRUE(mentions_number(msg, 1) && mentions_number(msg, 4)) << msg;
  EXPECT_NE(msg.find("orient"), std::string::npos) << msg;
}

TEST(TMeshTopologyErrors, BowTieVertex) {
  // Two squares touching only at vertex 2.
  const std::vector<FaceLoop> faces = {quad(0, 1, 2, 3), quad(2, 4, 5, 6)};
  const std::string msg = topology_error(7, faces);
  ASSERT_FALSE(msg.empty()) << "no TopologyError";
  EXPECT_NE(msg.find("vertex 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-manifold"), std::string::npos) << msg;
  for (int v : {0, 1, 3, 4, 5, 6})
    EXPECT_EQ(msg.find("vertex " + std::to_string(v) + " "), std::string::npos) << msg;
}

TEST(TMeshTopologyErrors, BowTieBetweenTwoClosedFans) {
  // Two closed valence-4 fans (2 x 2 grids) sharing only their centre vertex 0: the rotation
  // from halfedge(0) cannot reach the second fan.
  std::vector<FaceLoop> faces;
  auto grid_around_zero = [&](int base) {
    // ring vertices base..base+7 counter-clockwise starting east: E NE N NW W SW S SE
    auto r = [&](int k) { return base + (k % 8); };
    faces.push_back(quad(0, r(0), r(1), r(2)));
    faces.push_back(quad(0, r(2), r(3), r(4)));
    faces.push_back(quad(0, r(4), r(5), r(6)));
    faces.push_back(quad(0, r(6), r(7), r(0)));
  };
  grid_around_zero(1);
  grid_around_zero(9);
  const std::string msg = topology_error(17, faces);
  ASSERT_FALSE(msg.empty()) << "no TopologyError";
  EXPECT_NE(msg.find("vertex 0"), std::string::npos) << msg;
}

TEST(TMeshTopologyErrors, ListsEveryBadFace) {
  const std::vector<FaceLoop> faces = {
      quad(0, 1, 2, 3),
      loop({0, 1, 2}, {}),               // face 1: three vertices
      quad(4, 5, 4, 6),                  // face 2: repeated vertex
      loop({4, 5, 6, 7, 8}, {0, 1, 2}),  // face 3: three corners
      quad(5, 6, 7, 42),                 // face 4: vertex out of range
      loop({4, 5, 6, 7}, {2, 1, 0, 3}),  // face 5: corners not increasing
  };
  const std::string msg = topology_error(9, faces);
  ASSERT_FALSE(msg.empty()) << "no TopologyError";
  for (int f : {1, 2, 3, 4, 5})
    EXPECT_NE(msg.find("face " + std::to_string(f)), std::string::npos) << f << ": " << msg;
  EXPECT_TRUE(mentions_number(msg, 42)) << msg;
  EXPECT_EQ(msg.find("face 0"), std::string::npos) << msg;
}

}  // namespace
}  // namespace loftsman
