// Rule-1 knot vectors (S03 section 4) on hand-drawn T-meshes, every expected vector worked out by
// hand in the comments. Notation: a mesh is drawn in index space (knots/builders.h IndexLines);
// (i, j) is the vertex on s-index line i and t-index line j; "col i [a, b]" is an s-line segment
// (constant s) from t-index a to b, "row j [a, b]" a t-line segment. A ray "hits" a knot line when
// it meets a vertex with an edge perpendicular to it or crosses an edge; it leaves the mesh with
// the phantom intervals of the boundary edge it crosses (knot_data.h).
//
// All knot values are dyadic rationals, so every sum is exact in binary; the comparison still
// allows 1e-12 of the domain size so that the tests do not depend on summation order.

#include "loftsman/knots/rule1.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/tspline.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"
#include "support/validation.h"

namespace loftsman {
namespace {

using testing::expect_only_open_boundary;

using K5 = std::array<double, 5>;

// Phantom (end-condition) intervals per side of the parameter rectangle; (0, 0) is clamped.

struct EndConditions {
  std::array<double, 2> left{0, 0}, right{0, 0}, bottom{0, 0}, top{0, 0};
};

struct Mesh {
  TSpline ts;
  std::map<std::pair<int, int>, VertexId> at;  // (i, j) -> vertex

  VertexId v(int i, int j) const {
    auto it = at.find({i, j});
    if (it == at.end())
      throw std::logic_error("the test mesh has no vertex at index (" + std::to_string(i) + ", " +
                             std::to_string(j) + ")");
    return it->second;
  }
  const LocalKnots& knots(int i, int j) const { return ts.local_knots()[v(i, j).idx()]; }
  double scale() const {
    const ParamBox b = ts.parameterization().bounds;
    return std::max({1.0, b.width(), b.height()});
  }
};

// Builds the mesh the index lines draw, with the knot origin at vertex 0's own knot values, and
// then sets the phantom intervals of every boundary edge from the side it lies on. The side is
// read from the parameter direction of the face halfedge along the boundary edge: a face's +s
// side is its bottom, so a boundary edge whose face halfedge runs +s is on the bottom boundary.
Mesh build(const IndexLines& lines, const EndConditions& ec = {}) {
  Mesh m;
  std::vector<std::array<int, 2>> ij;
  FaceList fl = face_list_from_index_lines(lines, &ij);
  for (std::size_t k = 0; k < ij.size(); ++k) m.at[{ij[k][0], ij[k][1]}] = VertexId(k);
  fl.origin = {VertexId(0u), {lines.s_knots[ij[0][0]], lines.t_knots[ij[0][1]]}};
  const TSpline clamped = tspline_from_face_list(fl);
  KnotData kd = clamped.knots();
  const TMesh& mesh = clamped.mesh();
  const Parameterization& p = clamped.parameterization();
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    if (!mesh.is_boundary(EdgeId(e))) continue;
    HalfedgeId inner = TMesh::halfedge(EdgeId(e), 0);
    if (mesh.is_boundary(inner)) inner = TMesh::opposite(inner);
    switch (p.dir(inner)) {
      case Dir::kPlusS:
        kd.phantoms[e] = ec.bottom;
        break;
      case Dir::kPlusT:
        kd.phantoms[e] = ec.right;
        break;
      case Dir::kMinusS:
        kd.phantoms[e] = ec.top;
        break;
      case Dir::kMinusT:
        kd.phantoms[e] = ec.left;
        break;
    }
  }
  m.ts = TSpline(mesh, kd, clamped.points(), clamped.weights());
  return m;
}

IndexLines transposed(const IndexLines& l) {
  return {l.t_knots, l.s_knots, l.t_lines, l.s_lines};
}
EndConditions transposed(const EndConditions& e) {
  return {e.bottom, e.top, e.left, e.right};
}

std::string str(const K5& k) {
  std::ostringstream os;
  os << "[" << k[0] << ", " << k[1] << ", " << k[2] << ", " << k[3] << ", " << k[4] << "]";
  return os.str();
}

::testing::AssertionResult same_knots(const K5& actual, const K5& expected, double scale) {
  for (int k = 0; k < 5; ++k)
    if (!(std::abs(actual[k] - expected[k]) <= 1e-12 * scale))
      return ::testing::AssertionFailure()
             << "actual " << str(actual) << ", expected " << str(expected);
  return ::testing::AssertionSuccess();
}

#define EXPECT_KNOTS(mesh, i, j, s_expected, t_expected)          \
  do {                                                            \
    const LocalKnots& lk_ = (mesh).knots(i, j);                   \
    EXPECT_TRUE(same_knots(lk_.s, K5 s_expected, (mesh).scale())) \
        << "s-knots of (" #i ", " #j ")";                         \
    EXPECT_TRUE(same_knots(lk_.t, K5 t_expected, (mesh).scale())) \
        << "t-knots of (" #i ", " #j ")";                         \
  } while (0)

// Properties every Rule-1 result has: nondecreasing vectors centred on the vertex's own knot
// coordinates, and compute_local_knots is exactly the four cast_ray results.
void expect_consistent(const Mesh& m) {
  const TMesh& mesh = m.ts.mesh();
  const KnotData& kd = m.ts.knots();
  const Parameterization& p = m.ts.parameterization();
  const FaceFrames& fr = m.ts.face_frames();
  const auto& all = m.ts.local_knots();
  ASSERT_EQ(all.size(), mesh.n_vertices());
  const BigVector<LocalKnots> direct = compute_local_knots(mesh, kd, p);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const VertexId v(i);
    const LocalKnots& lk = all[i];
    EXPECT_TRUE(std::is_sorted(lk.s.begin(), lk.s.end())) << "vertex " << i << " s " << str(lk.s);
    EXPECT_TRUE(std::is_sorted(lk.t.begin(), lk.t.end())) << "vertex " << i << " t " << str(lk.t);
    EXPECT_EQ(lk.s[2], p.param(v).s);
    EXPECT_EQ(lk.t[2], p.param(v).t);
    const auto ps = cast_ray(mesh, kd, fr, p, v, Dir::kPlusS),
               ms = cast_ray(mesh, kd, fr, p, v, Dir::kMinusS);
    const auto pt = cast_ray(mesh, kd, fr, p, v, Dir::kPlusT),
               mt = cast_ray(mesh, kd, fr, p, v, Dir::kMinusT);
    EXPECT_EQ(lk.s, (K5{ms[1], ms[0], lk.s[2], ps[0], ps[1]})) << "vertex " << i;
    EXPECT_EQ(lk.t, (K5{mt[1], mt[0], lk.t[2], pt[0], pt[1]})) << "vertex " << i;
    EXPECT_EQ(direct[i], lk);
  }
}

// The transposed drawing (s and t swapped, phantoms with it) has the transposed knot vectors.
void expect_transpose_symmetry(const IndexLines& lines, const EndConditions& ec) {
  const Mesh a = build(lines, ec), b = build(transposed(lines), transposed(ec));
  ASSERT_EQ(a.at.size(), b.at.size());
  for (const auto& [ij, v] : a.at) {
    const LocalKnots& ka = a.ts.local_knots()[v.idx()];
    const LocalKnots& kb = b.knots(ij.second, ij.first);
    EXPECT_TRUE(same_knots(kb.t, ka.s, a.scale()))
        << "vertex (" << ij.first << ", " << ij.second << ")";
    EXPECT_TRUE(same_knots(kb.s, ka.t, a.scale()))
        << "vertex (" << ij.first << ", " << ij.second << ")";
  }
}

// =============================================================================================
// S03 Figure 8.
//
// READ from the text of S03 section 4 (the figure itself is an image):
//  * s_{k+1} = s_k + d_k ("s4 = s3 + d3") and t_{k+1} = t_k + e_k ("t5 = t4 + e4").
//  * P1 has knot coordinates (s3, t2), P2 has (s5 - d8, t3); P3 is a boundary control point.
//  * Red edges carry boundary-condition knot intervals.
//  * Rule 1 on face F: d2 + d6 = d7 and e6 + e7 = e8 + e9.
//  * P1: s = [s1, s2, s3, s4, s5 - d8],        t = [t1 - e0, t1, t2, t3, t4 + e9]
//    P2: s = [s3, s3 + d6, s5 - d8, s5, s5 + d5], t = [t1, t2, t3, t4, t5]
//    P3: s = [s1 - d0, s1 - d0, s1, s2, s2 + d7], t = [t1, t5 - e4 + e9 - e7, t5, t5 + e5, t5 + e5]
//    ("s_{3,0} and t_{3,4} do not matter").
//
// INFERRED (the reconstruction; every step is forced by the vectors above unless marked free):
//  1. Control points span [s1, s5] x [t1, t5]; s0 = s1 - d0, s6 = s5 + d5, t0 = t1 - e0 and
//     t6 = t5 + e5 are reached only through phantom (red) intervals: P1's t1 - e0, P2's s5 + d5
//     and P3's s1 - d0 / t5 + e5 are the outermost knots, and "do not matter" beyond them. So P3
//     is the top-left corner (s1, t5), and the second phantom is 0 (P3 repeats s1 - d0, t5 + e5).
//  2. P3's +s ray along the top row meets s2 and then s2 + d7: the top row has no vertex at s3,
//     and there is a column at sA := s2 + d7 = s3 + d6 (Rule 1 on F), the column P2's -s ray meets.
//     So F spans [s2, sA] with the T-junction (s3, .) on one horizontal side, made by column s3
//     ending there; the single edge d7 is the other side.
//  3. P1's +t ray along column s3 meets t3 and then t4 + e9. With F's bottom on t3, column s3
//     ending at (s3, t3), the ray crosses F and leaves through its top, so F's top is
//     tC := t4 + e9 and F = [s2, sA] x [t3, tC]; row t4 ends on F's right side, which is therefore
//     t3 -e8- t4 -e9- tC. This forces e8 = e3 numerically (the only label that cannot be distinct).
//  4. P3's -t ray along the left boundary meets t5 - e4 + e9 - e7 = tC - e7 =: tD and then t1:
//     read as a walk t5 -> t4 -> (up e9, F's right side) tC -> (down e7, F's left side) tD. So F's
//     left side is t3 -e6- tD -e7- tC, and row tD runs from the left boundary to that T-junction;
//     no other row between t1 and t5 reaches the left boundary (rows t2, t3 end on column s2).
//  5. P1's +s ray along row t2 meets s4 and then sB := s5 - d8, and P2's -s ray along row t3 meets
//     sA and s3 only: column s4 reaches row t2 but not t3 (col s4 [t1, t2]), column sB crosses
//     rows t2..t5 (P2's t-rays meet t2, t1 and t4, t5). Column sB starts at row t2 (free: the
//     bottom row then carries exactly d1..d4), and row t3 from sB to s5 is the edge d8 that puts
//     P2 at s5 - d8.
//  6. Free choices: sA < s4 (d6 < d3), t4 < tD (e7 < e9), d9 := sB - sA on the rows right of F
//     (d9 is not used by any of the three vectors), and the face [s2, sA] x [tC, t5] above F.
//
// The reconstructed T-mesh (not to scale; * vertex, T-junction stems end on the line they touch):
//
//   t5  *-----*------------*-------------*------*      top row: d1, d7, d9, d8
//       |     |            |             |      |
//   tC  |     *------------*             |      |      F = [s2, sA] x [t3, tC]
//   tD  *-----*     F      |             |      |
//   t4  |     |            *-------------*------*
//   t3  |     *-----*------*-------------*P2----*
//   t2  |     *-----*P1----------*-------*------*
//   t1  *-----*-----*------------*--------------*
//       s1    s2    s3     sA    s4      sB     s5
//
// Index lines: s = {s1, s2, s3, sA, s4, sB, s5} (i = 0..6), t = {t1, t2, t3, t4, tD, tC, t5}
// (j = 0..6); P1 = (2, 1), P2 = (5, 2), P3 = (0, 6), F's T-junctions (2, 2), (1, 4), (3, 3).
struct Figure8 {
  // Distinct dyadic knot intervals (except e8, see 3.).
  double d0 = 0.75, d1 = 2, d2 = 1.5, d3 = 2.5, d4 = 3, d5 = 1.25, d6 = 0.875, d8 = 1.75;
  double e0 = 0.5, e1 = 1.5, e2 = 1, e3 = 2, e4 = 2.5, e5 = 0.625, e7 = 0.8125, e9 = 1.25;
  double d7 = d2 + d6;       // Rule 1 on F (read)
  double e8 = e3;            // forced by the reconstruction (3.)
  double e6 = e8 + e9 - e7;  // Rule 1 on F (read)
  double s1 = 0, s2 = s1 + d1, s3 = s2 + d2, s4 = s3 + d3, s5 = s4 + d4, s0 = s1 - d0, s6 = s5 + d5;
  double t1 = 0, t2 = t1 + e1, t3 = t2 + e2, t4 = t3 + e3, t5 = t4 + e4, t0 = t1 - e0, t6 = t5 + e5;
  double sA = s3 + d6, sB = s5 - d8, tC = t4 + e9, tD = tC - e7;
  double d9 = sB - sA;  // free (6.)

  IndexLines lines() const {
    IndexLines l;
    l.s_knots = {s1, s2, s3, sA, s4, sB, s5};
    l.t_knots = {t1, t2, t3, t4, tD, tC, t5};
    l.s_lines = {{0, 0, 6},   // s1: left boundary
                 {1, 0, 6},   // s2
                 {2, 0, 2},   // s3: ends on F's bottom
                 {3, 2, 6},   // sA: F's right side and up to the top
                 {4, 0, 1},   // s4: ends on row t2
                 {5, 1, 6},   // sB
                 {6, 0, 6}};  // s5: right boundary
    l.t_lines = {{0, 0, 6},   // t1: bottom boundary
                 {1, 1, 6},   // t2: from s2
                 {2, 1, 6},   // t3: F's bottom, on to the right boundary
                 {3, 3, 6},   // t4: from F's right side
                 {4, 0, 1},   // tD: from the left boundary to F's left side
                 {5, 1, 3},   // tC: F's top
                 {6, 0, 6}};  // t5: top boundary
    return l;
  }
  EndConditions ends() const { return {{d0, 0}, {d5, 0}, {e0, 0}, {e5, 0}}; }
};

TEST(Rule1Figure8, ReconstructionIsConsistent) {
  const Figure8 f;
  // Sanity of the chosen values: the index lines are increasing and the free orderings hold.
  const IndexLines l = f.lines();
  EXPECT_TRUE(std::is_sorted(l.s_knots.begin(), l.s_knots.end()));
  EXPECT_TRUE(std::is_sorted(l.t_knots.begin(), l.t_knots.end()));
  EXPECT_LT(f.sA, f.s4);
  EXPECT_LT(f.t4, f.tD);
  EXPECT_LT(f.tC, f.t5);
  const std::vector<double> d = {f.d0, f.d1, f.d2, f.d3, f.d4, f.d5, f.d6, f.d7, f.d8, f.d9};
  const std::vector<double> e = {f.e0, f.e1, f.e2, f.e4, f.e5, f.e6, f.e7, f.e8, f.e9};  // e3 == e8
  EXPECT_EQ(std::set<double>(d.begin(), d.end()).size(), d.size());
  EXPECT_EQ(std::set<double>(e.begin(), e.end()).size(), e.size());

  const Mesh m = build(l, f.ends());
  EXPECT_EQ(m.ts.mesh().n_vertices(), 27u);
  EXPECT_EQ(m.ts.mesh().n_faces(), 14u);
  EXPECT_TRUE(validate(m.ts).empty());  // Rule 1 and Rule 2 hold everywhere
  expect_consistent(m);

  // Face F and the paper's Rule-1 example on it: side by side, d2 + d6 = d7, e8 + e9 = e6 + e7.
  const TMesh& mesh = m.ts.mesh();
  const std::array<VertexId, 4> corners{m.v(1, 2), m.v(3, 2), m.v(3, 5), m.v(1, 5)};
  FaceId F;
  for (std::size_t fi = 0; fi < mesh.n_faces(); ++fi)
    if (mesh.corners(FaceId(fi)) == corners) F = FaceId(fi);
  ASSERT_TRUE(F.is_valid()) << "no face with corners (s2,t3) (sA,t3) (sA,tC) (s2,tC)";
  auto intervals = [&](int k) {
    std::vector<double> v;
    for (HalfedgeId h : mesh.side(F, k)) v.push_back(m.ts.knots().interval(TMesh::edge(h)));
    return v;
  };
  EXPECT_EQ(intervals(0), (std::vector<double>{f.d2, f.d6}));  // bottom, +s
  EXPECT_EQ(intervals(1), (std::vector<double>{f.e8, f.e9}));  // right, +t
  EXPECT_EQ(intervals(2), (std::vector<double>{f.d7}));        // top, -s
  EXPECT_EQ(intervals(3), (std::vector<double>{f.e7, f.e6}));  // left, -t
}

TEST(Rule1Figure8, KnotVectorsOfP1AndP2) {
  const Figure8 f;
  const Mesh m = build(f.lines(), f.ends());
  const Parameterization& p = m.ts.parameterization();
  // Knot coordinates as the text gives them.
  EXPECT_EQ(p.param(m.v(2, 1)), (Param{f.s3, f.t2}));
  EXPECT_EQ(p.param(m.v(5, 2)), (Param{f.s5 - f.d8, f.t3}));

  // P1 = (s3, t2).
  //  +s along row t2: (s4, t2) has column s4 below it -> s4; row t2 has no vertex at sA (column
  //     sA starts at t3), so next (sB, t2), the end of column sB -> s5 - d8.
  //  -s along row t2: (s2, t2) -> s2; row t2 ends there (a T-junction on the right side of face
  //     [s1, s2] x [t1, tD]); the ray crosses that face to its left side -> s1.
  //  +t along column s3: (s3, t3), where column s3 ends on F's bottom -> t3; then it crosses F and
  //     leaves through F's top edge (s2, tC)-(sA, tC) -> tC = t4 + e9.
  //  -t along column s3: (s3, t1) on the bottom boundary -> t1; it leaves the mesh through the
  //     bottom edge, first phantom e0 -> t1 - e0.
  EXPECT_KNOTS(m, 2, 1, ({f.s1, f.s2, f.s3, f.s4, f.s5 - f.d8}),
               ({f.t1 - f.e0, f.t1, f.t2, f.t3, f.t4 + f.e9}));

  // P2 = (s5 - d8, t3).
  //  -s along row t3: (sA, t3), the foot of F's right side -> s3 + d6; (s3, t3), the top of column
  //     s3 -> s3 (column s4 does not reach row t3).
  //  +s along row t3: the edge d8 to (s5, t3) -> s5; it leaves through the right boundary, first
  //     phantom d5 -> s5 + d5.
  //  +t along column sB: (sB, t4) -> t4; (sB, t5) -> t5.
  //  -t along column sB: (sB, t2), where column sB starts -> t2; it crosses face [s4, s5] x
  //     [t1, t2] and leaves through the bottom edge -> t1.
  EXPECT_KNOTS(m, 5, 2, ({f.s3, f.s3 + f.d6, f.s5 - f.d8, f.s5, f.s5 + f.d5}),
               ({f.t1, f.t2, f.t3, f.t4, f.t5}));
}

TEST(Rule1Figure8, KnotVectorsOfP3AndTheTJunctionsOfF) {
  const Figure8 f;
  const Mesh m = build(f.lines(), f.ends());

  // P3 = (s1, t5), the top-left corner.
  //  -s: leaves through the left boundary edge at once: phantoms (d0, 0) -> s1 - d0, s1 - d0. (The
  //      top boundary edge at P3 has phantoms (e5, 0); a ray in -s must not use them.)
  //  +s along the top row: (s2, t5) -> s2; (sA, t5) -> s2 + d7 (no vertex at s3).
  //  -t along the left boundary: (s1, tD) -> t5 - e4 + e9 - e7; (s1, t1) -> t1.
  //  +t: leaves through the top edge: phantoms (e5, 0) -> t5 + e5, t5 + e5.
  EXPECT_KNOTS(m, 0, 6, ({f.s1 - f.d0, f.s1 - f.d0, f.s1, f.s2, f.s2 + f.d7}),
               ({f.t1, f.t5 - f.e4 + f.e9 - f.e7, f.t5, f.t5 + f.e5, f.t5 + f.e5}));

  // (s3, t3): F's bottom T-junction (edges left, right, down).
  //  +s: (sA, t3) -> sA; (sB, t3) -> sB.   -s: (s2, t3) -> s2; then across [s1, s2] x [t1, tD] ->
  //  s1. -t: (s3, t2) -> t2; (s3, t1) -> t1.   +t: across F to its top edge -> tC; across the face
  //  above F to the top edge -> t5.
  EXPECT_KNOTS(m, 2, 2, ({f.s1, f.s2, f.s3, f.sA, f.sB}), ({f.t1, f.t2, f.t3, f.tC, f.t5}));

  // (s2, tD): F's left T-junction (edges left, up, down).
  //  -s: (s1, tD) on the left boundary -> s1; phantom -> s1 - d0.
  //  +s: across F; its right side has a vertex only at t4 != tD, so the ray crosses the edge
  //      (sA, t4)-(sA, tC) -> sA; then across [sA, sB] x [t4, t5] -> sB.
  //  -t: (s2, t3) -> t3; (s2, t2) -> t2.   +t: (s2, tC) -> tC; (s2, t5) -> t5.
  EXPECT_KNOTS(m, 1, 4, ({f.s0, f.s1, f.s2, f.sA, f.sB}), ({f.t2, f.t3, f.tD, f.tC, f.t5}));

  // (sA, t4): F's right T-junction (edges right, up, down).
  //  +s: (sB, t4) -> sB; (s5, t4) -> s5.
  //  -s: across F; its left side has a vertex only at tD != t4, so the ray crosses the edge
  //      (s2, t3)-(s2, tD) -> s2; then across [s1, s2] x [t1, tD] -> s1.
  //  +t: (sA, tC) -> tC; (sA, t5) -> t5.
  //  -t: (sA, t3) -> t3, where column sA starts; then across [s3, sB] x [t2, t3], whose bottom
  //      has a vertex only at s4 != sA, through the edge (s3, t2)-(s4, t2) -> t2.
  EXPECT_KNOTS(m, 3, 3, ({f.s1, f.s2, f.sA, f.sB, f.s5}), ({f.t2, f.t3, f.t4, f.tC, f.t5}));
}

TEST(Rule1Figure8, TransposedMeshHasTransposedKnots) {
  const Figure8 f;
  expect_transpose_symmetry(f.lines(), f.ends());
}

// =============================================================================================
// Tensor grids: Rule 1 gives back the NURBS knot vectors, vertex (i, j) gets u[i..i+4], v[j..j+4].

TensorGrid grid(const std::vector<double>& u, const std::vector<double>& v) {
  TensorGrid g;
  g.nu = static_cast<int>(u.size()) - 4;
  g.nv = static_cast<int>(v.size()) - 4;
  g.u_knots = u;
  g.v_knots = v;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) g.points.push_back({double(i), double(j), 0.1 * i * j});
  return g;
}

void expect_nurbs_knots(const TensorGrid& g) {
  const TSpline ts = tspline_from_tensor_grid(g);
  ASSERT_EQ(ts.n_control_points(), static_cast<std::size_t>(g.nu * g.nv));
  const auto& lk = ts.local_knots();
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const LocalKnots& k = lk[static_cast<std::size_t>(i + g.nu * j)];
      const K5 s{g.u_knots[i], g.u_knots[i + 1], g.u_knots[i + 2], g.u_knots[i + 3],
                 g.u_knots[i + 4]};
      const K5 t{g.v_knots[j], g.v_knots[j + 1], g.v_knots[j + 2], g.v_knots[j + 3],
                 g.v_knots[j + 4]};
      EXPECT_TRUE(same_knots(k.s, s, 10)) << "s-knots of control point (" << i << ", " << j << ")";
      EXPECT_TRUE(same_knots(k.t, t, 10)) << "t-knots of control point (" << i << ", " << j << ")";
    }
}

TEST(Rule1TensorGrid, ClampedReproducesNurbsKnotVectors) {
  // u = [0,0,0,0,1,3,4,4,4,4]: anchors (middle knots) 0, 0, 1, 3, 4, 4, so the first and last
  // edges have interval 0 and the phantoms are (0, 0). Column 0: -s leaves the mesh -> 0, 0;
  // +s meets column 1 (same value, its own index line) -> 0 and column 2 -> 1: [0,0,0,0,1].
  // Column 1: -s meets column 0 -> 0, leaves -> 0; +s -> 1, 3: [0,0,0,1,3]. And so on.
  const TensorGrid g = grid({0, 0, 0, 0, 1, 3, 4, 4, 4, 4}, {0, 0, 0, 0, 0.5, 2, 2, 2, 2});
  expect_nurbs_knots(g);
  const TSpline ts = tspline_from_tensor_grid(g);
  EXPECT_EQ(ts.local_knots()[0].s, (K5{0, 0, 0, 0, 1}));
  EXPECT_EQ(ts.local_knots()[1].s, (K5{0, 0, 0, 1, 3}));
  EXPECT_EQ(ts.local_knots()[2].s, (K5{0, 0, 1, 3, 4}));
  EXPECT_EQ(ts.local_knots()[5].s, (K5{3, 4, 4, 4, 4}));
  EXPECT_EQ(ts.local_knots()[6 * 4].t, (K5{0.5, 2, 2, 2, 2}));
  EXPECT_TRUE(validate(ts).empty());
}

TEST(Rule1TensorGrid, UnclampedEndsBecomePhantomIntervals) {
  // u = [-2.5, -1, 0, 1, 2.5, 4, 4.75, 6, 8]: anchors 0, 1, 2.5, 4, 4.75; phantoms (1, 1.5) on the
  // left (u2 - u1, u1 - u0) and (1.25, 2) on the right. Control point 0: -s leaves at once ->
  // 0 - 1, 0 - 1 - 1.5 = -1, -2.5: [-2.5, -1, 0, 1, 2.5]. Control point 1: -s meets 0, then leaves
  // -> -1: [-1, 0, 1, 2.5, 4]. Control point 4: +s leaves -> 6, 8: [2.5, 4, 4.75, 6, 8].
  // Every phantom pair is distinct, so a ray that used the wrong boundary edge would show.
  expect_nurbs_knots(
      grid({-2.5, -1, 0, 1, 2.5, 4, 4.75, 6, 8}, {-1, -0.25, 0, 2, 3, 3.5, 5, 5.125}));
}

TEST(Rule1TensorGrid, InteriorDoubleKnotAndMixedEnds) {
  // u has a double knot at 1 (a zero interval between anchors 2 and 3) and a clamped left end;
  // the right end is open: u = [0,0,0,0,1,1,2,3,3.5,3.5], right phantoms (0.5, 0).
  // Control point 3 (anchor 1, the second of the two): [0, 1, 1, 2, 3].
  expect_nurbs_knots(grid({0, 0, 0, 0, 1, 1, 2, 3, 3.5, 3.5}, {-3, -2, -1, 0, 0, 1, 1.5, 1.5, 2}));
}

TEST(Rule1TensorGrid, ClampedGridFromIndexLines) {
  // The same clamped grid drawn as index lines: s-lines at 0, 0, 1, 3, 4, 4 (two zero intervals).
  IndexLines l;
  l.s_knots = {0, 0, 1, 3, 4, 4};
  l.t_knots = {0, 0, 0.5, 2, 2};
  for (int i = 0; i < 6; ++i) l.s_lines.push_back({i, 0, 4});
  for (int j = 0; j < 5; ++j) l.t_lines.push_back({j, 0, 5});
  const Mesh m = build(l);
  const std::vector<double> u = {0, 0, 0, 0, 1, 3, 4, 4, 4, 4}, v = {0, 0, 0, 0, 0.5, 2, 2, 2, 2};
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 6; ++i) {
      const LocalKnots& k = m.knots(i, j);
      EXPECT_TRUE(same_knots(k.s, K5{u[i], u[i + 1], u[i + 2], u[i + 3], u[i + 4]}, 4))
          << i << "," << j;
      EXPECT_TRUE(same_knots(k.t, K5{v[j], v[j + 1], v[j + 2], v[j + 3], v[j + 4]}, 4))
          << i << "," << j;
    }
  expect_consistent(m);
}

// =============================================================================================
// One T-junction; the ray from a point passes through the face beyond it.
//
//   s = {0, 1, 3, 4, 6}, t = {0, 2, 3, 5}; rows 0..3 full; columns 0, 1, 3, 4 full; col 2 [0, 2]:
//
//   j=3  *---*-------*---*      (2, 2) is a T-junction on the bottom of face [1,3] x [2,3]
//   j=2  *---*---*---*---*
//   j=1  *---*---*---*---*
//   j=0  *---*---*---*---*
//       i=0  1   2   3   4
//
// Phantoms, all distinct: left (0.5, 0.25), right (0.75, 1), bottom (1.5, 0.5), top (0.25, 2).

IndexLines one_t_junction() {
  IndexLines l;
  l.s_knots = {0, 1, 3, 4, 6};
  l.t_knots = {0, 2, 3, 5};
  l.s_lines = {{0, 0, 3}, {1, 0, 3}, {2, 0, 2}, {3, 0, 3}, {4, 0, 3}};
  l.t_lines = {{0, 0, 4}, {1, 0, 4}, {2, 0, 4}, {3, 0, 4}};
  return l;
}
const EndConditions kDistinctEnds{{0.5, 0.25}, {0.75, 1}, {1.5, 0.5}, {0.25, 2}};

TEST(Rule1OneTJunction, RaysThroughTheFaceBeyond) {
  const Mesh m = build(one_t_junction(), kDistinctEnds);
  ASSERT_EQ(m.ts.mesh().n_vertices(), 19u);
  EXPECT_TRUE(m.ts.mesh().is_t_junction(m.v(2, 2)));

  // (2, 2) = (3, 3). +t: no edge up; crosses face [1,3] x [2,3] to the top edge (1,3)-(3,3) -> 5;
  // leaves the mesh there -> 5 + 0.25. -t: (2, 1) -> 2, (2, 0) -> 0. s along row 2: 1, 0 and 4, 6.
  EXPECT_KNOTS(m, 2, 2, ({0, 1, 3, 4, 6}), ({0, 2, 3, 5, 5.25}));
  // (2, 1) = (3, 2). +t: (2, 2) -> 3, then through the face beyond the T-junction -> 5.
  // -t: (2, 0) -> 0, leaves through the bottom -> 0 - 1.5.
  EXPECT_KNOTS(m, 2, 1, ({0, 1, 3, 4, 6}), ({-1.5, 0, 2, 3, 5}));
  // (2, 0) = (3, 0). +t: 2, 3. -t leaves at once: -1.5, -1.5 - 0.5.
  EXPECT_KNOTS(m, 2, 0, ({0, 1, 3, 4, 6}), ({-2, -1.5, 0, 2, 3}));
  // (1, 3) = (1, 5). +s along the top row: no vertex at s = 3 -> (3, 3) 4, (4, 3) 6.
  // -s: (0, 3) -> 0, leaves -> -0.5. -t: 3, 2. +t leaves: 5.25, 7.25.
  EXPECT_KNOTS(m, 1, 3, ({-0.5, 0, 1, 4, 6}), ({2, 3, 5, 5.25, 7.25}));
  // (3, 3) = (4, 5). -s: (1, 3) -> 1, (0, 3) -> 0. +s: (4, 3) -> 6, leaves -> 6.75.
  EXPECT_KNOTS(m, 3, 3, ({0, 1, 4, 6, 6.75}), ({2, 3, 5, 5.25, 7.25}));
  // (1, 2) = (1, 3). +s: (2, 2) (its stem goes down) -> 3, (3, 2) -> 4. +t: (1, 3) -> 5, 5.25.
  EXPECT_KNOTS(m, 1, 2, ({-0.5, 0, 1, 3, 4}), ({0, 2, 3, 5, 5.25}));
  // Corners: (4, 3) = (6, 5): -s 4, 1; +s leaves through the right edge (not the top one): 6.75,
  // 7.75. (0, 0): -s leaves through the left edge: -0.5, -0.75; -t through the bottom: -1.5, -2.
  EXPECT_KNOTS(m, 4, 3, ({1, 4, 6, 6.75, 7.75}), ({2, 3, 5, 5.25, 7.25}));
  EXPECT_KNOTS(m, 0, 0, ({-0.75, -0.5, 0, 1, 3}), ({-2, -1.5, 0, 2, 3}));
  expect_consistent(m);
  EXPECT_TRUE(validate(m.ts).empty());
}

TEST(Rule1OneTJunction, CastRayDirectly) {
  const Mesh m = build(one_t_junction(), kDistinctEnds);
  const TMesh& mesh = m.ts.mesh();
  const KnotData& kd = m.ts.knots();
  const Parameterization& p = m.ts.parameterization();
  const FaceFrames& fr = m.ts.face_frames();
  using A2 = std::array<double, 2>;
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(2, 1), Dir::kPlusT), (A2{3, 5}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(2, 1), Dir::kMinusT), (A2{0, -1.5}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(2, 2), Dir::kPlusT), (A2{5, 5.25}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(1, 3), Dir::kPlusS), (A2{4, 6}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(1, 3), Dir::kMinusS), (A2{0, -0.5}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(4, 3), Dir::kPlusS), (A2{6.75, 7.75}));
  EXPECT_EQ(cast_ray(mesh, kd, fr, p, m.v(4, 3), Dir::kPlusT), (A2{5.25, 7.25}));
}

TEST(Rule1OneTJunction, TransposedMeshHasTransposedKnots) {
  expect_transpose_symmetry(one_t_junction(), kDistinctEnds);
}

// =============================================================================================
// T-junction stems that end exactly on the ray line count as hits.
//
// Mesh D: s = {0, 1, 2.5, 3, 4.5, 6}, t = {0, 1, 2, 3.5}; rows 0..3 full; columns 0, 1, 4, 5
// full; col 2 [1, 3] (its stem ends on row 1 from above); col 3 [0, 1] (ends on row 1 from below):
//
//   j=3  *---*---*-------*---*
//   j=2  *---*---*-------*---*
//   j=1  *---*---*---*---*---*      (2, 1): stem up only; (3, 1): stem down only
//   j=0  *---*-------*---*---*
//       i=0  1   2   3   4   5

IndexLines stems_on_a_row() {
  IndexLines l;
  l.s_knots = {0, 1, 2.5, 3, 4.5, 6};
  l.t_knots = {0, 1, 2, 3.5};
  l.s_lines = {{0, 0, 3}, {1, 0, 3}, {2, 1, 3}, {3, 0, 1}, {4, 0, 3}, {5, 0, 3}};
  l.t_lines = {{0, 0, 5}, {1, 0, 5}, {2, 0, 5}, {3, 0, 5}};
  return l;
}

TEST(Rule1Stems, StemsEndingOnTheRayLineFromEitherSide) {
  const Mesh m = build(stems_on_a_row());
  // (1, 1) = (1, 1). +s along row 1: (2, 1), stem up -> 2.5; (3, 1), stem down -> 3.
  // -s: (0, 1) -> 0, clamped phantom -> 0. t along column 1: 0, 0 | 2, 3.5.
  EXPECT_KNOTS(m, 1, 1, ({0, 0, 1, 2.5, 3}), ({0, 0, 1, 2, 3.5}));
  EXPECT_KNOTS(m, 0, 1, ({0, 0, 0, 1, 2.5}), ({0, 0, 1, 2, 3.5}));
  // (4, 1) = (4.5, 1). -s: (3, 1) -> 3, (2, 1) -> 2.5. +s: (5, 1) -> 6, phantom -> 6.
  EXPECT_KNOTS(m, 4, 1, ({2.5, 3, 4.5, 6, 6}), ({0, 0, 1, 2, 3.5}));
  // (2, 1) = (2.5, 1). s: 1, 0 | 3, 4.5. -t: no edge down; crosses face [1,3] x [0,1] to the
  // bottom boundary edge -> 0, phantom -> 0. +t: (2, 2) -> 2, (2, 3) -> 3.5.
  EXPECT_KNOTS(m, 2, 1, ({0, 1, 2.5, 3, 4.5}), ({0, 0, 1, 2, 3.5}));
  // (3, 1) = (3, 1). s: 2.5, 1 | 4.5, 6. +t: no edge up; crosses [2,4] x [1,2] -> 2, then
  // [2,4] x [2,3] -> 3.5. -t: (3, 0) -> 0, phantom -> 0.
  EXPECT_KNOTS(m, 3, 1, ({1, 2.5, 3, 4.5, 6}), ({0, 0, 1, 2, 3.5}));
  // (2, 2) = (2.5, 2). Row 2 has no vertex at s = 3: s = 1, 0 | 4.5, 6. -t: (2, 1) -> 1, then
  // across [1,3] x [0,1] -> 0. +t: 3.5, 3.5.
  EXPECT_KNOTS(m, 2, 2, ({0, 1, 2.5, 4.5, 6}), ({0, 1, 2, 3.5, 3.5}));
  // (3, 0) = (3, 0). The bottom row has no vertex at s = 2.5: s = 1, 0 | 4.5, 6. +t: (3, 1) -> 1,
  // then across [2,4] x [1,2] -> 2.
  EXPECT_KNOTS(m, 3, 0, ({0, 1, 3, 4.5, 6}), ({0, 0, 0, 1, 2}));
  expect_consistent(m);
  expect_only_open_boundary(m.ts);  // Rules 1 and 2 hold; the ends are open
  expect_transpose_symmetry(stems_on_a_row(), kDistinctEnds);
}

// Mesh D': the ray crosses two faces and leaves the second one through a T-junction whose stem
// (from the far side) ends exactly on the ray line; no Rule-2 conflict, since the first face is
// entered through a T-junction and the second through the interior of an edge.
//
//   s = {0, 1, 2.5, 3, 4.5, 6}, t = {0, 1, 2, 3.5, 4}; rows 0, 1, 3, 4 full; row 2 [0, 1] and
//   [3, 5]; all columns full:
//
//   j=4  *---*---*---*---*---*
//   j=3  *---*---*---*---*---*
//   j=2  *---V   |   W---*---*      V = (1, 2), W = (3, 2); G1 = [1,2] x [1,3], G2 = [2,3] x [1,3]
//   j=1  *---*---*---*---*---*
//   j=0  *---*---*---*---*---*
//       i=0  1   2   3   4   5

IndexLines stem_on_the_far_side() {
  IndexLines l;
  l.s_knots = {0, 1, 2.5, 3, 4.5, 6};
  l.t_knots = {0, 1, 2, 3.5, 4};
  for (int i = 0; i < 6; ++i) l.s_lines.push_back({i, 0, 4});
  l.t_lines = {{0, 0, 5}, {1, 0, 5}, {2, 0, 1}, {2, 3, 5}, {3, 0, 5}, {4, 0, 5}};
  return l;
}

TEST(Rule1Stems, RayLeavesAFaceThroughAFarTJunction) {
  const Mesh m = build(stem_on_the_far_side());
  EXPECT_FALSE(m.at.count({2, 2}));
  // V = (1, 2). +s: no edge right; crosses G1 and its right edge (2,1)-(2,3) -> 2.5; crosses G2
  // and leaves it through W -> 3. -s: (0, 2) -> 0, phantom 0.
  EXPECT_KNOTS(m, 1, 2, ({0, 0, 1, 2.5, 3}), ({0, 1, 2, 3.5, 4}));
  // W = (3, 2). -s: crosses G2 -> 2.5, crosses G1 and leaves through V -> 1. +s: 4.5, 6.
  EXPECT_KNOTS(m, 3, 2, ({1, 2.5, 3, 4.5, 6}), ({0, 1, 2, 3.5, 4}));
  // (0, 2): +s: V -> 1, then across G1 -> 2.5.   (4, 2): -s: W -> 3, then across G2 -> 2.5.
  EXPECT_KNOTS(m, 0, 2, ({0, 0, 0, 1, 2.5}), ({0, 1, 2, 3.5, 4}));
  EXPECT_KNOTS(m, 4, 2, ({2.5, 3, 4.5, 6, 6}), ({0, 1, 2, 3.5, 4}));
  EXPECT_KNOTS(m, 5, 2, ({3, 4.5, 6, 6, 6}), ({0, 1, 2, 3.5, 4}));
  // (1, 1): +t along column 1: V, whose only horizontal edge (the stem of row 2) points left,
  // ends exactly on this ray line -> 2; (1, 3) -> 3.5.
  EXPECT_KNOTS(m, 1, 1, ({0, 0, 1, 2.5, 3}), ({0, 0, 1, 2, 3.5}));
  // (2, 1): column 2 has no vertex at row 2: +t -> 3.5, 4.   (2, 3): -t -> 1, 0.
  EXPECT_KNOTS(m, 2, 1, ({0, 1, 2.5, 3, 4.5}), ({0, 0, 1, 3.5, 4}));
  EXPECT_KNOTS(m, 2, 3, ({0, 1, 2.5, 3, 4.5}), ({0, 1, 3.5, 4, 4}));
  expect_consistent(m);
  expect_only_open_boundary(m.ts);  // Rules 1 and 2 hold; the ends are open
  expect_transpose_symmetry(stem_on_the_far_side(), kDistinctEnds);
}

// =============================================================================================
// Zero knot intervals inside: a partial zero-interval row beside a longer row.
//
//   s = {0, 0.5, 1, 2, 3.5, 4, 5.5, 7}, t = {0, 1, 2, 2, 3, 4.5}: rows 2 and 3 are both at t = 2.
//   Rows 0, 1, 2, 4, 5 full; row 3 [3, 6] ends in T-junctions on columns 3 and 6.
//   Columns 0, 2, 3, 6, 7 full; col 1 [0, 2] and col 4 [0, 2] end on the long row 2 from below;
//   col 5 [3, 5] ends on the short row 3 from above.
//
//   j=5  *-------*---*-------*---*---*
//   j=4  *-------*---*-------*---*---*
//   j=3  |       |   *-------*---*   |      t = 2 (row 3, partial)
//   j=2  *---*---*---*---*-------*---*      t = 2 (row 2, full); [3,6] x [2,3] has zero height
//   j=1  *---*---*---*---*-------*---*
//   j=0  *---*---*---*---*-------*---*
//       i=0  1   2   3   4   5   6   7
//
// Rays along row 3 run beside row 2 at the same knot value: they must not pick up columns 1 and 4,
// which end on row 2, and rays along row 2 must not pick up column 5, which ends on row 3. A ray
// along row 3 that crosses a face leaves it through the edge just above the face's corner on
// row 2, not through that corner (which would put it on row 2 and meet column 1's stem).

TEST(Rule1ZeroIntervals, PartialRowBesideALongerRow) {
  const Mesh m = build(testing::zero_interval_rows());
  // (3, 3) = (2, 2) on the short row. +s: (5, 3), column 5 goes up -> 4; (6, 3) -> 5.5 (never 3.5:
  // column 4 ends on row 2). -s: row 3 ends here; across [2,3] x [r2, r4] through its left edge
  // (2,2)-(2,4) just above the corner (2, 2) -> 1; across [0,2] x [r2, r4] (whose bottom holds
  // column 1's stem, at 0.5, below the ray) to its left edge -> 0. t: (3, 2) -> 2 (a zero interval:
  // double knot), (3, 1) -> 1 | (3, 4) -> 3, (3, 5) -> 4.5.
  EXPECT_KNOTS(m, 3, 3, ({0, 1, 2, 4, 5.5}), ({1, 2, 2, 3, 4.5}));
  // (3, 2) = (2, 2) on the long row. +s: (4, 2), column 4 ends here from below -> 3.5; (6, 2) ->
  // 5.5 (never 4: column 5 ends on row 3). -s: (2, 2) -> 1; (1, 2), column 1's stem -> 0.5.
  EXPECT_KNOTS(m, 3, 2, ({0.5, 1, 2, 3.5, 5.5}), ({0, 1, 2, 2, 3}));
  // (6, 3) = (5.5, 2). -s: (5, 3) -> 4, (3, 3) -> 2. +s: across [6,7] x [r2, r4] through its right
  // edge just above the corner (7, 2) -> 7, clamped phantom -> 7.
  EXPECT_KNOTS(m, 6, 3, ({2, 4, 5.5, 7, 7}), ({1, 2, 2, 3, 4.5}));
  // (6, 2) = (5.5, 2). -s: (4, 2) -> 3.5, (3, 2) -> 2. +s: 7, 7.
  EXPECT_KNOTS(m, 6, 2, ({2, 3.5, 5.5, 7, 7}), ({0, 1, 2, 2, 3}));
  // (3, 1) = (2, 1): +t meets rows 2 and 3, a double knot. Row 1: 1, 0.5 | 3.5, 5.5.
  EXPECT_KNOTS(m, 3, 1, ({0.5, 1, 2, 3.5, 5.5}), ({0, 0, 1, 2, 2}));
  // Column 2 is crossed by row 2 only: (2, 2) +t -> (2, 4) 3, (2, 5) 4.5; (2, 4) -t -> 2, 1.
  // Row 4 has vertices on columns 0, 2, 3, 5, 6, 7: (2, 4) s = 0, 0 | 2, 4.
  EXPECT_KNOTS(m, 2, 2, ({0, 0.5, 1, 2, 3.5}), ({0, 1, 2, 3, 4.5}));
  EXPECT_KNOTS(m, 2, 4, ({0, 0, 1, 2, 4}), ({1, 2, 3, 4.5, 4.5}));
  // (4, 1) = (3.5, 1): +t: (4, 2) -> 2; column 4 ends; across the zero-height face [3,6] x
  // [r2, r3] through its top edge (3,3)-(5,3) -> 2 (row 3).   (4, 2): +t: 2 (row 3), then across
  // [3,5] x [r3, r4] -> 3. Rows 1 and 2 have no vertex on column 5: s = 2, 1 | 5.5, 7.
  EXPECT_KNOTS(m, 4, 1, ({1, 2, 3.5, 5.5, 7}), ({0, 0, 1, 2, 2}));
  EXPECT_KNOTS(m, 4, 2, ({1, 2, 3.5, 5.5, 7}), ({0, 1, 2, 2, 3}));
  // (5, 3) = (4, 2): -t: no edge down; across the zero-height face to row 2 -> 2, then across
  // [4,6] x [r1, r2] -> 1. +t: 3, 4.5. s: -s (3, 3) -> 2, then across [2,3] x [r2, r4] -> 1;
  // +s (6, 3) -> 5.5, then across [6,7] x [r2, r4] -> 7.
  // (5, 4) = (4, 3): -t: (5, 3) -> 2, then across the zero-height face -> 2 (row 2).
  EXPECT_KNOTS(m, 5, 3, ({1, 2, 4, 5.5, 7}), ({1, 2, 2, 3, 4.5}));
  EXPECT_KNOTS(m, 5, 4, ({1, 2, 4, 5.5, 7}), ({2, 2, 3, 4.5, 4.5}));
  // (1, 2) = (0.5, 2), the top of column 1's stem: +t across [0,2] x [r2, r4] -> 3, then
  // [0,2] x [r4, r5] -> 4.5. Column 0: (0, 2) +t -> 3, 4.5, +s -> 0.5, 1.
  EXPECT_KNOTS(m, 1, 2, ({0, 0, 0.5, 1, 2}), ({0, 1, 2, 3, 4.5}));
  EXPECT_KNOTS(m, 0, 2, ({0, 0, 0, 0.5, 1}), ({0, 1, 2, 3, 4.5}));
  EXPECT_KNOTS(m, 0, 4, ({0, 0, 0, 1, 2}), ({1, 2, 3, 4.5, 4.5}));
  expect_consistent(m);
  expect_only_open_boundary(m.ts);  // Rules 1 and 2 hold; the ends are open
  expect_transpose_symmetry(testing::zero_interval_rows(), kDistinctEnds);
}

// =============================================================================================
// An L-shaped domain.
//
//   s = {0, 1, 3, 4, 6}, t = {0, 2, 3, 5, 6}; rows 0..2 [0, 4], rows 3, 4 [0, 2]; columns 0..2
//   [0, 4], columns 3, 4 [0, 2]. (2, 2) = (3, 3) is the concave corner.
//
//   j=4  *---*---*
//   j=3  *---*---*
//   j=2  *---*---*---*---*
//   j=1  *---*---*---*---*
//   j=0  *---*---*---*---*
//       i=0  1   2   3   4
//
// Phantoms left (0.5, 0.25), right (0.75, 0.5), bottom (1.5, 0.125), top (0.25, 1); the right
// side of the upper arm (s = 3) is a right boundary, the top of the lower arm (t = 3) a top one.

IndexLines l_shape() {
  IndexLines l;
  l.s_knots = {0, 1, 3, 4, 6};
  l.t_knots = {0, 2, 3, 5, 6};
  l.s_lines = {{0, 0, 4}, {1, 0, 4}, {2, 0, 4}, {3, 0, 2}, {4, 0, 2}};
  l.t_lines = {{0, 0, 4}, {1, 0, 4}, {2, 0, 4}, {3, 0, 2}, {4, 0, 2}};
  return l;
}
const EndConditions kLEnds{{0.5, 0.25}, {0.75, 0.5}, {1.5, 0.125}, {0.25, 1}};

TEST(Rule1LShape, RaysLeaveThroughTheArmsBoundaries) {
  const Mesh m = build(l_shape(), kLEnds);
  EXPECT_EQ(m.ts.mesh().n_faces(), 12u);
  EXPECT_EQ(m.ts.mesh().quarter_turns(m.v(2, 2)), 3);
  // (1, 3) = (1, 5). +s: (2, 3) -> 3, then leaves through the upper arm's right side -> 3.75 (a
  // global grid would wrongly give columns s = 4, 6). -s: 0, -0.5. t: 3, 2 | 6, 6.25.
  EXPECT_KNOTS(m, 1, 3, ({-0.5, 0, 1, 3, 3.75}), ({2, 3, 5, 6, 6.25}));
  // (3, 1) = (4, 2). +t: (3, 2) -> 3, leaves through the lower arm's top -> 3.25. -t: 0, -1.5.
  // s: 3, 1 | 6, 6.75.
  EXPECT_KNOTS(m, 3, 1, ({1, 3, 4, 6, 6.75}), ({-1.5, 0, 2, 3, 3.25}));
  // The concave corner (2, 2) = (3, 3) has edges in all four directions.
  EXPECT_KNOTS(m, 2, 2, ({0, 1, 3, 4, 6}), ({0, 2, 3, 5, 6}));
  // (2, 3) = (3, 5) on the upper arm's right side: +s leaves at once -> 3.75, 4.25.
  EXPECT_KNOTS(m, 2, 3, ({0, 1, 3, 3.75, 4.25}), ({2, 3, 5, 6, 6.25}));
  // (3, 2) = (4, 3) on the lower arm's top: +t leaves at once -> 3.25, 4.25.
  EXPECT_KNOTS(m, 3, 2, ({1, 3, 4, 6, 6.75}), ({0, 2, 3, 3.25, 4.25}));
  // Convex corners: (4, 2) = (6, 3), (2, 4) = (3, 6), (0, 0).
  EXPECT_KNOTS(m, 4, 2, ({3, 4, 6, 6.75, 7.25}), ({0, 2, 3, 3.25, 4.25}));
  EXPECT_KNOTS(m, 2, 4, ({0, 1, 3, 3.75, 4.25}), ({3, 5, 6, 6.25, 7.25}));
  EXPECT_KNOTS(m, 0, 0, ({-0.75, -0.5, 0, 1, 3}), ({-1.625, -1.5, 0, 2, 3}));
  expect_consistent(m);
  EXPECT_TRUE(validate(m.ts).empty());
  expect_transpose_symmetry(l_shape(), kLEnds);
}

// =============================================================================================
// No Rule-1 vectors without a global parameterization.

TEST(Rule1StarPoint, LocalKnotsRefuseAStarPoint) {
  // Five unit-interval quads around vertex 0.
  FaceList fl;
  fl.points.push_back({0, 0, 0});
  for (int k = 0; k < 10; ++k) fl.points.push_back({std::cos(k * 0.6283), std::sin(k * 0.6283), 0});
  for (int k = 0; k < 5; ++k) {
    const int a = 1 + 2 * k, b = 2 + 2 * k, c = 1 + (2 * k + 2) % 10;
    fl.faces.push_back({{VertexId(0), VertexId(a), VertexId(b), VertexId(c)}, {}});
    fl.intervals.push_back({VertexId(0), VertexId(a), 1});
    fl.intervals.push_back({VertexId(a), VertexId(b), 1});
    fl.intervals.push_back({VertexId(b), VertexId(c), 1});
  }
  const TSpline ts = tspline_from_face_list(fl);
  EXPECT_FALSE(ts.parameterization_result().ok);
  EXPECT_THROW(ts.local_knots(), InvalidModel);
}

}  // namespace
}  // namespace loftsman
