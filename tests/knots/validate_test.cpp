// validate(): one test per ViolationKind that a TSpline can carry, each checking the elements
// named (in the violation's lists and in its message), plus valid meshes that yield nothing, and
// the builder errors for what cannot become a TSpline at all (missing intervals, non-manifold
// faces).

#include "loftsman/knots/validate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/tspline.h"
#include "support/meshes.h"
#include "support/star_net.h"
#include "support/validation.h"

namespace loftsman {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Drawn {
  TSpline ts;
  std::map<std::pair<int, int>, VertexId> at;  // (i, j) -> vertex
  VertexId v(int i, int j) const {
    auto it = at.find({i, j});
    if (it == at.end()) throw std::logic_error("no vertex at that index in the test mesh");
    return it->second;
  }
  EdgeId edge(VertexId a, VertexId b) const {
    const TMesh& m = ts.mesh();
    for (HalfedgeId h : m.outgoing(a))
      if (m.to_vertex(h) == b) return TMesh::edge(h);
    throw std::logic_error("no edge between those test vertices");
  }
};

Drawn draw(const IndexLines& l) {
  Drawn d;
  std::vector<std::array<int, 2>> ij;
  FaceList fl = face_list_from_index_lines(l, &ij);
  for (std::size_t k = 0; k < ij.size(); ++k) d.at[{ij[k][0], ij[k][1]}] = VertexId(k);
  d.ts = tspline_from_face_list(fl);
  return d;
}

// A full grid of index lines.

// The same mesh with other knot intervals, points or weights.
TSpline with(const TSpline& ts, const KnotData& kd) {
  return TSpline(ts.mesh(), kd, ts.points(), ts.weights());
}

std::vector<Violation> of_kind(const std::vector<Violation>& all, ViolationKind k) {
  std::vector<Violation> out;
  std::copy_if(all.begin(), all.end(), std::back_inserter(out),
               [&](const Violation& v) { return v.kind == k; });
  return out;
}

bool mentions_number(const std::string& msg, std::uint32_t n) {
  return std::regex_search(msg, std::regex("(^|[^0-9.])" + std::to_string(n) + "([^0-9.]|$)"));
}

// A violation names what it is about: every listed vertex, edge and face appears in the message,
// edges and faces with their kind ("edge 7", "face 2").
void expect_names_its_elements(const Violation& v) {
  EXPECT_FALSE(v.message.empty());
  for (VertexId x : v.vertices)
    EXPECT_TRUE(mentions_number(v.message, x.idx())) << "vertex " << x << ": " << v.message;
  for (EdgeId x : v.edges)
    EXPECT_NE(v.message.find("edge " + std::to_string(x.idx())), std::string::npos) << v.message;
  for (FaceId x : v.faces)
    EXPECT_NE(v.message.find("face " + std::to_string(x.idx())), std::string::npos) << v.message;
}

using testing::outer_edges;

// The warning of an open boundary: zero phantom intervals but a positive first interval in, so no
// blending function reaches the boundary and W = 0 there. One warning, listing exactly `edges`.
void expect_open_boundary(const Violation& v, const std::set<std::uint32_t>& edges) {
  EXPECT_EQ(v.kind, ViolationKind::kOpenBoundary) << v.message;
  EXPECT_EQ(v.severity, Severity::kWarning);
  std::set<std::uint32_t> listed;
  for (EdgeId e : v.edges) listed.insert(e.idx());
  EXPECT_EQ(listed, edges);
  EXPECT_NE(v.message.find("knot interval of 0"), std::string::npos) << v.message;
  expect_names_its_elements(v);
}

// Exactly the open-boundary warning of the outer rectangle, and nothing else: a valid model.
void expect_only_open_boundary(const TSpline& ts) {
  const auto v = validate(ts);
  ASSERT_EQ(v.size(), 1u) << v.front().message;
  expect_open_boundary(v[0], outer_edges(ts));
  EXPECT_TRUE(is_valid(v));
}

std::set<VertexId> ts_corners_set(const TSpline& ts, FaceId f) {
  const auto c = ts.mesh().corners(f);
  return {c.begin(), c.end()};
}

template <class Id>
std::set<std::uint32_t> ids(const std::vector<Violation>& vs, std::vector<Id> Violation::*member) {
  std::set<std::uint32_t> out;
  for (const Violation& v : vs)
    for (Id x : v.*member) out.insert(x.idx());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Valid meshes.

TEST(ValidateValid, CleanMeshesHaveNoViolations) {
  // A clamped grid with zero end intervals, and a clamped T-junction mesh.
  EXPECT_TRUE(validate(draw(full_grid_lines({0, 0, 1, 2.5, 3, 3}, {0, 0, 2, 2})).ts).empty());
  IndexLines l = full_grid_lines({0, 0, 1, 3, 4, 4}, {0, 0, 2, 3, 5, 5});
  l.s_lines[2] = {2, 0, 3};  // column 2 ends on row 3: a T-junction at (2, 3)
  const Drawn d = draw(l);
  ASSERT_TRUE(d.ts.mesh().is_t_junction(d.v(2, 3)));
  const auto v = validate(d.ts);
  EXPECT_TRUE(v.empty()) << (v.empty() ? "" : v.front().message);
  EXPECT_TRUE(is_valid(v));
  EXPECT_NO_THROW(require_valid(d.ts));
}

TEST(ValidateValid, OpenBoundaryIsOneWarning) {
  // The T-junction mesh with a positive first interval in from every side (s = {0, 1, 3, 4},
  // t = {0, 2, 3, 5}) and the default zero phantoms: every boundary knot is only 3-fold, so no
  // blending function reaches the boundary (a boundary vertex has t = [0, 0, 0, 2, 3]) and
  // W = 0 all round. Valid, with one warning naming every boundary edge.
  IndexLines l = full_grid_lines({0, 1, 3, 4}, {0, 2, 3, 5});
  l.s_lines[1] = {1, 0, 2};  // column 1 ends on row 2: a T-junction at (1, 2)
  const Drawn d = draw(l);
  ASSERT_TRUE(d.ts.mesh().is_t_junction(d.v(1, 2)));
  expect_only_open_boundary(d.ts);
  EXPECT_EQ(outer_edges(d.ts).size(),
            11u);  // 3 + 3 + 3 on three sides, 2 on top (no vertex (1, 3))
  EXPECT_NO_THROW(require_valid(d.ts));
}

TEST(ValidateValid, OpenBoundaryOnOneSideOnly) {
  // s clamped at 0 (s = {0, 0, 1, 2}), open at 2; t clamped at both ends. Only the right side
  // (s = 2) is open: its three edges are the warning's, and the top and bottom rows, clamped
  // across, are not listed even where they run into the open corner.
  const Drawn d = draw(full_grid_lines({0, 0, 1, 2}, {0, 0, 1, 2, 2}));
  std::set<std::uint32_t> right;
  for (int j = 0; j + 1 < 5; ++j)
    if (j != 0 && j != 3) right.insert(d.edge(d.v(3, j), d.v(3, j + 1)).idx());
  const auto v = validate(d.ts);
  ASSERT_EQ(v.size(), 1u);
  expect_open_boundary(v[0], right);
  EXPECT_EQ(right.size(), 2u);
  // Floating instead (nonzero phantoms on the right side): the domain stops at column 2, which
  // the right column's functions straddle, so nothing is reported.
  KnotData kd = d.ts.knots();
  for (int j = 0; j + 1 < 5; ++j) kd.phantoms[d.edge(d.v(3, j), d.v(3, j + 1)).idx()] = {1.0, 1.0};
  EXPECT_TRUE(validate(with(d.ts, kd)).empty());
  // Clamped: a zero first interval in from the right (s = {0, 0, 1, 1}).
  EXPECT_TRUE(validate(draw(full_grid_lines({0, 0, 1, 1}, {0, 0, 1, 2, 2})).ts).empty());
}

// ---------------------------------------------------------------------------------------------
// Knot intervals.

TEST(ValidateIntervals, NegativeIntervals) {
  // Grid s = {0, 1, 2, 3, 4}, t = {0, 1, 2}. The three edges between columns 1 and 2 get -0.5:
  // every face still has equal opposite sums, so Rule 1 holds and only the three negative
  // intervals are reported as interval errors.
  const Drawn d = draw(full_grid_lines({0, 1, 2, 3, 4}, {0, 1, 2}));
  KnotData kd = d.ts.knots();
  std::set<std::uint32_t> bad;
  for (int j = 0; j < 3; ++j) {
    const EdgeId e = d.edge(d.v(1, j), d.v(2, j));
    kd.intervals[e.idx()] = -0.5;
    bad.insert(e.idx());
  }
  const auto all = validate(with(d.ts, kd));
  const auto neg = of_kind(all, ViolationKind::kNegativeInterval);
  EXPECT_EQ(neg.size(), 3u);
  EXPECT_EQ(ids(neg, &Violation::edges), bad);
  for (const Violation& v : neg) {
    EXPECT_EQ(v.severity, Severity::kError);
    EXPECT_NE(v.message.find("-0.5"), std::string::npos) << v.message;
    expect_names_its_elements(v);
  }
  EXPECT_TRUE(of_kind(all, ViolationKind::kFaceSum).empty());
  EXPECT_FALSE(is_valid(all));
}

TEST(ValidateIntervals, NegativePhantomInterval) {
  const Drawn d = draw(full_grid_lines({0, 1, 2}, {0, 1, 2}));
  KnotData kd = d.ts.knots();
  const EdgeId e = d.edge(d.v(0, 0), d.v(1, 0));  // on the bottom boundary
  kd.phantoms[e.idx()] = {0.5, -0.25};
  const auto neg = of_kind(validate(with(d.ts, kd)), ViolationKind::kNegativeInterval);
  ASSERT_EQ(neg.size(), 1u);
  EXPECT_EQ(neg[0].edges, std::vector<EdgeId>{e});
  expect_names_its_elements(neg[0]);
}

TEST(ValidateIntervals, NonFinitePhantomInterval) {
  // A NaN end condition is a non-finite interval, not a negative one.
  const Drawn d = draw(full_grid_lines({0, 1, 2}, {0, 1, 2}));
  KnotData kd = d.ts.knots();
  const EdgeId e = d.edge(d.v(2, 0), d.v(2, 1));  // on the right boundary
  kd.phantoms[e.idx()] = {kNaN, 0};
  const auto all = validate(with(d.ts, kd));
  const auto nf = of_kind(all, ViolationKind::kNonFiniteInterval);
  ASSERT_EQ(nf.size(), 1u) << (all.empty() ? "no violation" : to_string(all[0].kind));
  EXPECT_EQ(nf[0].edges, std::vector<EdgeId>{e});
  expect_names_its_elements(nf[0]);
  EXPECT_TRUE(of_kind(all, ViolationKind::kNegativeInterval).empty());
}

TEST(ValidateIntervals, NonFiniteIntervals) {
  // NaN on all edges between columns 0 and 1, +inf on those between columns 2 and 3.
  const Drawn d = draw(full_grid_lines({0, 1, 2, 3}, {0, 1, 2}));
  KnotData kd = d.ts.knots();
  std::set<std::uint32_t> bad;
  for (int j = 0; j < 3; ++j) {
    const EdgeId a = d.edge(d.v(0, j), d.v(1, j)), b = d.edge(d.v(2, j), d.v(3, j));
    kd.intervals[a.idx()] = kNaN;
    kd.intervals[b.idx()] = kInf;
    bad.insert({a.idx(), b.idx()});
  }
  const auto all = validate(with(d.ts, kd));
  const auto nf = of_kind(all, ViolationKind::kNonFiniteInterval);
  EXPECT_EQ(nf.size(), 6u);
  EXPECT_EQ(ids(nf, &Violation::edges), bad);
  for (const Violation& v : nf) expect_names_its_elements(v);
  EXPECT_FALSE(is_valid(all));
}

TEST(ValidateIntervals, TinyPositiveInterval) {
  // Columns 1 and 2 at 1 and 1 + 1e-14: a positive interval far below 1e-12 of the largest one
  // (1). Every face sums equal, so the four edges between them are the only errors.
  const Drawn d = draw(full_grid_lines({0, 1, 1 + 1e-14, 2}, {0, 1, 2, 3}));
  std::set<std::uint32_t> tiny;
  for (int j = 0; j < 4; ++j) tiny.insert(d.edge(d.v(1, j), d.v(2, j)).idx());
  const auto all = validate(d.ts);
  const auto t = of_kind(all, ViolationKind::kTinyInterval);
  EXPECT_EQ(ids(t, &Violation::edges), tiny);
  EXPECT_EQ(t.size(), 4u);
  ASSERT_EQ(all.size(), 5u);  // and the open boundary all round (a warning, listed last)
  expect_open_boundary(all.back(), outer_edges(d.ts));
  for (const Violation& v : t) expect_names_its_elements(v);
  // An exact zero there is a repeated knot, not an error.
  expect_only_open_boundary(draw(full_grid_lines({0, 1, 1, 2}, {0, 1, 2, 3})).ts);
}

// ---------------------------------------------------------------------------------------------
// Rule 1 and Rule 2.

TEST(ValidateRules, FaceSumNamesTheFace) {
  // Grid s = {0, 1, 2.5}, t = {0, 2, 3}. One boundary edge of the top-left face gets 1.25 instead
  // of 1 (first its top edge, then its left edge), so that face alone has opposite sides summing
  // 1 and 1.25.
  const Drawn d = draw(full_grid_lines({0, 1, 2.5}, {0, 2, 3}));
  const std::array<VertexId, 4> corners{d.v(0, 1), d.v(1, 1), d.v(1, 2), d.v(0, 2)};
  for (const EdgeId e : {d.edge(d.v(0, 2), d.v(1, 2)), d.edge(d.v(0, 1), d.v(0, 2))}) {
    KnotData kd = d.ts.knots();
    kd.intervals[e.idx()] = 1.25;
    const TSpline ts = with(d.ts, kd);
    FaceId f;
    for (std::size_t k = 0; k < ts.mesh().n_faces(); ++k)
      if (ts.mesh().corners(FaceId(k)) == corners) f = FaceId(k);
    ASSERT_TRUE(f.is_valid());
    const auto all = validate(ts);
    const auto fs = of_kind(all, ViolationKind::kFaceSum);
    ASSERT_EQ(fs.size(), 1u) << "edge " << e;
    EXPECT_EQ(fs[0].faces, std::vector<FaceId>{f});
    EXPECT_EQ(std::set<VertexId>(fs[0].vertices.begin(), fs[0].vertices.end()),
              std::set<VertexId>(corners.begin(), corners.end()));
    EXPECT_NE(fs[0].message.find("1.25"), std::string::npos) << fs[0].message;
    expect_names_its_elements(fs[0]);
    EXPECT_FALSE(is_valid(all));
  }
}

TEST(ValidateRules, FaceSumOverATJunctionSide) {
  // Column 1 ends on row 1 from below: face [0,2] x [1,2] has the bottom edges 1 + 1.5 and the
  // top edge 2.5. Changing one bottom edge to 2 breaks Rule 1 on that face and on the face below
  // the edge.
  IndexLines l = full_grid_lines({0, 1, 2.5}, {0, 1, 2});
  l.s_lines[1] = {1, 0, 1};
  const Drawn d = draw(l);
  KnotData kd = d.ts.knots();
  kd.intervals[d.edge(d.v(1, 1), d.v(2, 1)).idx()] = 2;
  const TSpline ts = with(d.ts, kd);
  const auto fs = of_kind(validate(ts), ViolationKind::kFaceSum);
  ASSERT_EQ(fs.size(), 2u);
  std::set<std::set<VertexId>> named;
  for (const Violation& v : fs) {
    ASSERT_EQ(v.faces.size(), 1u);
    const auto c = ts.mesh().corners(v.faces[0]);
    named.insert(std::set<VertexId>(c.begin(), c.end()));
    expect_names_its_elements(v);
  }
  EXPECT_TRUE(named.count({d.v(0, 1), d.v(2, 1), d.v(2, 2), d.v(0, 2)}));
  EXPECT_TRUE(named.count({d.v(1, 0), d.v(2, 0), d.v(2, 1), d.v(1, 1)}));
}

TEST(ValidateRules, ConnectionRuleNamesBothTJunctions) {
  // s = {0, 1, 2.5}, t = {0, 1, 2, 3}. Column 1 has two pieces, [0, 1] and [2, 3]: face
  // [0,2] x [1,2] has T-junctions (1, 1) on its bottom and (1, 2) on its top, both at s = 1.
  // Joining them would split the face into two that satisfy Rule 1, so Rule 2 requires the edge.
  IndexLines l = full_grid_lines({0, 1, 2.5}, {0, 1, 2, 3});
  l.s_lines = {{0, 0, 3}, {1, 0, 1}, {1, 2, 3}, {2, 0, 3}};
  const Drawn d = draw(l);
  const auto all = validate(d.ts);
  const auto cr = of_kind(all, ViolationKind::kConnectionRule);
  ASSERT_EQ(cr.size(), 1u);
  EXPECT_EQ(std::set<VertexId>(cr[0].vertices.begin(), cr[0].vertices.end()),
            (std::set<VertexId>{d.v(1, 1), d.v(1, 2)}));
  ASSERT_EQ(cr[0].faces.size(), 1u);
  EXPECT_EQ(ts_corners_set(d.ts, cr[0].faces[0]),
            (std::set<VertexId>{d.v(0, 1), d.v(2, 1), d.v(2, 2), d.v(0, 2)}));
  expect_names_its_elements(cr[0]);
  ASSERT_EQ(all.size(), 2u);  // and the warning of the open boundary all round
  expect_open_boundary(all[1], outer_edges(d.ts));
  EXPECT_FALSE(is_valid(all));

  // T-junctions facing each other at different knot values are fine.
  IndexLines ok = full_grid_lines({0, 1, 1.5, 2.5}, {0, 1, 2, 3});
  ok.s_lines = {{0, 0, 3}, {1, 0, 1}, {2, 2, 3}, {3, 0, 3}};
  expect_only_open_boundary(draw(ok).ts);
}

TEST(ValidateRules, ConnectionRuleAcrossLeftAndRightSides) {
  // The same mesh transposed: row 1 has two pieces, face [1,2] x [0,2] has T-junctions (1, 1) on
  // its left side and (2, 1) on its right side, both at t = 1.
  IndexLines l = full_grid_lines({0, 1, 2, 3}, {0, 1, 2.5});
  l.t_lines = {{0, 0, 3}, {1, 0, 1}, {1, 2, 3}, {2, 0, 3}};
  const Drawn d = draw(l);
  const auto cr = of_kind(validate(d.ts), ViolationKind::kConnectionRule);
  ASSERT_EQ(cr.size(), 1u);
  EXPECT_EQ(std::set<VertexId>(cr[0].vertices.begin(), cr[0].vertices.end()),
            (std::set<VertexId>{d.v(1, 1), d.v(2, 1)}));
  expect_names_its_elements(cr[0]);
}

// ---------------------------------------------------------------------------------------------
// Geometry.

TEST(ValidateGeometry, NonPositiveOrNonFiniteWeights) {
  const Drawn d = draw(full_grid_lines({0, 1, 2}, {0, 1, 2}));
  std::vector<double> w(d.ts.n_control_points(), 1.0);
  w[d.v(1, 1).idx()] = 0;
  w[d.v(2, 0).idx()] = -2;
  w[d.v(0, 2).idx()] = kNaN;
  w[d.v(2, 2).idx()] = kInf;
  w[d.v(0, 0).idx()] = 1e-300;  // tiny but positive: fine
  const TSpline ts(d.ts.mesh(), d.ts.knots(), d.ts.points(), w);
  const auto all = validate(ts);
  const auto bw = of_kind(all, ViolationKind::kBadWeight);
  EXPECT_EQ(ids(bw, &Violation::vertices),
            (std::set<std::uint32_t>{d.v(1, 1).idx(), d.v(2, 0).idx(), d.v(0, 2).idx(),
                                     d.v(2, 2).idx()}));
  EXPECT_EQ(bw.size(), 4u);
  ASSERT_EQ(all.size(), 5u);  // and the warning of the open boundary all round
  expect_open_boundary(all.back(), outer_edges(d.ts));
  for (const Violation& v : bw) expect_names_its_elements(v);
}

TEST(ValidateGeometry, NonFiniteCoordinates) {
  const Drawn d = draw(full_grid_lines({0, 1, 2}, {0, 1, 2}));
  std::vector<Point3> pts = d.ts.points();
  pts[d.v(1, 0).idx()].y = kNaN;
  pts[d.v(2, 1).idx()].z = -kInf;
  const TSpline ts(d.ts.mesh(), d.ts.knots(), pts, d.ts.weights());
  const auto all = validate(ts);
  const auto nc = of_kind(all, ViolationKind::kNonFiniteCoordinate);
  EXPECT_EQ(ids(nc, &Violation::vertices),
            (std::set<std::uint32_t>{d.v(1, 0).idx(), d.v(2, 1).idx()}));
  EXPECT_EQ(nc.size(), 2u);
  ASSERT_EQ(all.size(), 3u);  // and the warning of the open boundary all round
  expect_open_boundary(all.back(), outer_edges(d.ts));
  for (const Violation& v : nc) expect_names_its_elements(v);
  // set_point is a geometry edit: the same check applies after it
  TSpline edited = d.ts;
  edited.set_point(d.v(0, 0), {0, kNaN, 0});
  EXPECT_EQ(
      ids(of_kind(validate(edited), ViolationKind::kNonFiniteCoordinate), &Violation::vertices),
      (std::set<std::uint32_t>{d.v(0, 0).idx()}));
}

// Two points with one blending function (tests/support/meshes.h): a warning naming both, the
// knots and what to do; the model stays valid. Spread the coincident lines and it is gone.
TEST(ValidateGeometry, DuplicateBlendingFunctionIsAWarning) {
  const Drawn d = draw(testing::coincident_anchor_lines());
  const auto all = validate(d.ts);
  EXPECT_TRUE(is_valid(all));
  const auto dup = of_kind(all, ViolationKind::kDuplicateBlending);
  ASSERT_EQ(dup.size(), 1u);
  EXPECT_EQ(dup[0].severity, Severity::kWarning);
  EXPECT_EQ(ids(dup, &Violation::vertices),
            (std::set<std::uint32_t>{d.v(5, 4).idx(), d.v(4, 5).idx()}));
  EXPECT_NE(dup[0].message.find("s-knots 1, 2, 3, 3, 4; t-knots 1, 2, 3, 3, 4"), std::string::npos)
      << dup[0].message;
  EXPECT_NE(dup[0].message.find("linearly dependent"), std::string::npos) << dup[0].message;
  expect_names_its_elements(dup[0]);
  EXPECT_TRUE(of_kind(validate(draw(testing::coincident_anchor_lines({3, 3.25, 3.5})).ts),
                      ViolationKind::kDuplicateBlending)
                  .empty());
}

TEST(ValidateGeometry, DegenerateBlendingFunction) {
  // s = {0, 0, 0, 1, 2} with clamped ends: a vertex on column 0 casts -s out of the mesh (0, 0)
  // and +s through columns 1 and 2 (0, 0): s = [0, 0, 0, 0, 0], a zero blending function.
  // Column 1 gets [0, 0, 0, 0, 1] and is fine.
  const Drawn d = draw(full_grid_lines({0, 0, 0, 1, 2}, {0, 1, 2, 3}));
  std::set<std::uint32_t> col0;
  for (int j = 0; j < 4; ++j) col0.insert(d.v(0, j).idx());
  const auto all = validate(d.ts);
  const auto dg = of_kind(all, ViolationKind::kDegenerateBlending);
  EXPECT_EQ(ids(dg, &Violation::vertices), col0);
  EXPECT_EQ(dg.size(), 4u);
  // and one warning: s = 2 and both t ends are open. s = 0 is not (column 1's [0, 0, 0, 0, 1]
  // reaches it), so only the outer edges of positive length off column 0 are listed.
  ASSERT_EQ(all.size(), 5u);
  std::set<std::uint32_t> open = outer_edges(d.ts);
  for (int j = 0; j + 1 < 4; ++j) open.erase(d.edge(d.v(0, j), d.v(0, j + 1)).idx());
  expect_open_boundary(all.back(), open);
  for (const Violation& v : dg) expect_names_its_elements(v);
  // the same in t
  const Drawn e = draw(full_grid_lines({0, 1, 2, 3}, {0, 1, 1, 1}));
  std::set<std::uint32_t> row3;
  for (int i = 0; i < 4; ++i) row3.insert(e.v(i, 3).idx());
  EXPECT_EQ(ids(of_kind(validate(e.ts), ViolationKind::kDegenerateBlending), &Violation::vertices),
            row3);
}

// ---------------------------------------------------------------------------------------------
// Topology.

FaceList star_list(int n) {
  // n unit-interval quads around vertex 0.
  FaceList fl;
  fl.points.push_back({0, 0, 0});
  for (int k = 0; k < 2 * n; ++k)
    fl.points.push_back({std::cos(k * 3.14159 / n), std::sin(k * 3.14159 / n), 0});
  for (int k = 0; k < n; ++k) {
    const int a = 1 + 2 * k, b = 2 + 2 * k, c = 1 + (2 * k + 2) % (2 * n);
    fl.faces.push_back({{VertexId(0), VertexId(a), VertexId(b), VertexId(c)}, {}});
    for (auto [x, y] : {std::pair{0, a}, std::pair{a, b}, std::pair{b, c}})
      fl.intervals.push_back({VertexId(x), VertexId(y), 1});
  }
  return fl;
}

TEST(ValidateTopology, StarPointIsAWarning) {
  for (int n : {3, 5}) {
    const auto all = validate(tspline_from_face_list(star_list(n)));
    const auto sp = of_kind(all, ViolationKind::kStarPoint);
    ASSERT_EQ(sp.size(), 1u) << "valence " << n;
    EXPECT_EQ(sp[0].severity, Severity::kWarning);
    EXPECT_EQ(sp[0].vertices, std::vector<VertexId>{VertexId(0u)});
    expect_names_its_elements(sp[0]);
    EXPECT_NE(sp[0].message.find(std::to_string(n)), std::string::npos)
        << sp[0].message;  // the valence
  }
}

TEST(ValidateTopology, DisconnectedSurface) {
  FaceList fl;
  fl.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
               {3, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0}};
  for (int base : {0, 4}) {
    fl.faces.push_back(
        {{VertexId(base), VertexId(base + 1), VertexId(base + 2), VertexId(base + 3)}, {}});
    for (int k = 0; k < 4; ++k)
      fl.intervals.push_back({VertexId(base + k), VertexId(base + (k + 1) % 4), 1});
  }
  const auto all = validate(tspline_from_face_list(fl));
  const auto dc = of_kind(all, ViolationKind::kDisconnected);
  ASSERT_EQ(dc.size(), 1u);
  EXPECT_EQ(dc[0].severity, Severity::kError);
  EXPECT_NE(dc[0].message.find("2"), std::string::npos) << dc[0].message;  // how many pieces
  EXPECT_FALSE(is_valid(all));
}

TEST(ValidateTopology, IsolatedVertex) {
  FaceList fl;
  fl.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {7, 7, 0}};
  fl.faces.push_back({{VertexId(0), VertexId(1), VertexId(2), VertexId(3)}, {}});
  for (int k = 0; k < 4; ++k) fl.intervals.push_back({VertexId(k), VertexId((k + 1) % 4), 1});
  const auto all = validate(tspline_from_face_list(fl));
  const auto iso = of_kind(all, ViolationKind::kIsolatedVertex);
  ASSERT_EQ(iso.size(), 1u);
  EXPECT_EQ(iso[0].vertices, std::vector<VertexId>{VertexId(4u)});
  expect_names_its_elements(iso[0]);
  ASSERT_EQ(all.size(), 2u);  // and the one face's open boundary: a warning, after the error
  const TSpline ts = tspline_from_face_list(fl);
  EXPECT_EQ(outer_edges(ts).size(), 4u);
  expect_open_boundary(all[1], outer_edges(ts));
}

TEST(ValidateTopology, InteriorVertexWithTwoEdges) {
  // Vertex 6 sits in the middle of the edge line shared by two faces, on a side of each: an
  // interior vertex with only two edges.
  //  3---4---5
  //  |   6   |
  //  0---1---2
  FaceList fl;
  fl.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}, {1, 1, 0}};
  fl.faces = {{{VertexId(0), VertexId(1), VertexId(6), VertexId(4), VertexId(3)}, {0, 1, 3, 4}},
              {{VertexId(1), VertexId(2), VertexId(5), VertexId(4), VertexId(6)}, {0, 1, 2, 3}}};
  auto iv = [](int a, int b, double v) { return FaceList::Interval{VertexId(a), VertexId(b), v}; };
  fl.intervals = {iv(0, 1, 1), iv(1, 2, 1), iv(3, 4, 1), iv(4, 5, 1),
                  iv(0, 3, 2), iv(2, 5, 2), iv(1, 6, 1), iv(6, 4, 1)};
  const TSpline ts = tspline_from_face_list(fl);
  ASSERT_FALSE(ts.mesh().is_boundary(VertexId(6)));
  ASSERT_EQ(ts.mesh().valence(VertexId(6)), 2);
  const auto va = of_kind(validate(ts), ViolationKind::kValence);
  ASSERT_EQ(va.size(), 1u);
  EXPECT_EQ(va[0].vertices, std::vector<VertexId>{VertexId(6u)});
  expect_names_its_elements(va[0]);
}

TEST(ValidateTopology, BuildersRejectWhatCannotBeATSpline) {
  // Missing interval: InvalidInput naming the edge's vertices.
  FaceList fl;
  fl.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  fl.faces.push_back({{VertexId(0), VertexId(1), VertexId(2), VertexId(3)}, {}});
  fl.intervals = {
      {VertexId(0), VertexId(1), 1}, {VertexId(1), VertexId(2), 1}, {VertexId(2), VertexId(3), 1}};
  try {
    tspline_from_face_list(fl);
    ADD_FAILURE() << "no InvalidInput for an edge without a knot interval";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(mentions_number(msg, 3) && mentions_number(msg, 0)) << msg;
  }
  // Non-manifold faces: TopologyError.
  FaceList bow;
  bow.points.assign(7, Point3{});
  bow.faces = {{{VertexId(0), VertexId(1), VertexId(2), VertexId(3)}, {}},
               {{VertexId(2), VertexId(4), VertexId(5), VertexId(6)}, {}}};
  EXPECT_THROW(tspline_from_face_list(bow), TopologyError);
}

// ---------------------------------------------------------------------------------------------

// A star point (a warning, found with the topology) and a face-sum error (found after it, with
// Rule 1) on face 0.
TSpline star_with_face_sum_error() {
  FaceList fl = star_list(5);
  fl.intervals[1].value = 2;  // ring edge 1-2, on the boundary of face 0 only
  return tspline_from_face_list(fl);
}

TEST(ValidateReport, ErrorsComeFirstEvenWithAStarPoint) {
  const auto all = validate(star_with_face_sum_error());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].severity, Severity::kError) << all[0].message;
  EXPECT_EQ(all[0].kind, ViolationKind::kFaceSum) << all[0].message;
  EXPECT_EQ(all[1].severity, Severity::kWarning) << all[1].message;
  EXPECT_EQ(all[1].kind, ViolationKind::kStarPoint) << all[1].message;
}

TEST(ValidateStarRegion, StarPointsWithWholeRingsAreValid) {
  for (int n : {3, 5, 6})
    for (bool turned : {false, true}) {
      const auto all = validate(testing::make_star_net(n, turned).ts);
      EXPECT_TRUE(is_valid(all)) << "valence " << n;
      ASSERT_EQ(all.size(), 1u);
      EXPECT_EQ(all[0].kind, ViolationKind::kStarPoint);
    }
}

TEST(ValidateStarRegion, EachBrokenPreconditionIsExplained) {
  auto star_error = [](const TSpline& ts) {
    const auto all = validate(ts);
    const auto e = of_kind(all, ViolationKind::kStarRegion);
    EXPECT_EQ(e.size(), 1u);
    EXPECT_FALSE(is_valid(all));
    if (e.empty()) return std::string();
    EXPECT_EQ(e[0].severity, Severity::kError);
    EXPECT_EQ(e[0].vertices.front(), VertexId(0u));
    expect_names_its_elements(e[0]);
    return e[0].message;
  };
  // Rings that reach the boundary: a star of one ring of faces.
  EXPECT_NE(star_error(tspline_from_face_list(star_list(5))).find("boundary"), std::string::npos);
  // Unequal intervals on its edges.
  const auto uneven = testing::make_star_net(
      5, false, 6, 7, [](int k, int i, double d) { return k == 2 && i == 0 ? 1.25 : d; });
  const std::string why = star_error(uneven.ts);
  EXPECT_NE(why.find("unequal"), std::string::npos) << why;
  EXPECT_NE(why.find("1.25"), std::string::npos) << why;
  // A crease (zero interval) in its 2-ring.
  const auto crease = testing::make_star_net(
      6, true, 6, 7, [](int k, int i, double d) { return k == 4 && i == 1 ? 0.0 : d; });
  EXPECT_NE(star_error(crease.ts).find("zero knot interval"), std::string::npos);
  // Rings too near the boundary: two faces to a sector side.
  EXPECT_NE(star_error(testing::make_star_net(3, false, 2).ts).find("boundary"), std::string::npos);
}

// Equal to the knot tolerance is equal, as for knot lines: intervals that are differences of knot
// coordinates (the refinement round an extrusion's corners) differ by their rounding.
TEST(ValidateStarRegion, IntervalsEqualToTheKnotToleranceAreEqual) {
  auto with_spoke = [](double d0) {
    // One interval of 3 further out: the knot tolerance is 3e-12.
    return testing::make_star_net(5, false, 6, 7, [d0](int k, int i, double d) {
      return k == 2 && i == 0 ? d0 : k == 0 && i == 4 ? 3.0 : d;
    });
  };
  const auto close = with_spoke(1 + 2e-12);  // unequal as a relative 1e-12, equal as knots
  EXPECT_TRUE(of_kind(validate(close.ts), ViolationKind::kStarRegion).empty());
  const auto apart = with_spoke(1 + 1e-9);
  EXPECT_EQ(of_kind(validate(apart.ts), ViolationKind::kStarRegion).size(), 1u);
}

TEST(ValidateReport, RequireValidListsTheErrorsOnly) {
  const TSpline ts = star_with_face_sum_error();
  const auto all = validate(ts);
  const auto errors = of_kind(all, ViolationKind::kFaceSum);
  const auto warnings = of_kind(all, ViolationKind::kStarPoint);
  ASSERT_EQ(errors.size(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(errors[0].faces, std::vector<FaceId>{FaceId(0u)});
  EXPECT_FALSE(is_valid(all));
  try {
    require_valid(ts, "hull surface 2");
    ADD_FAILURE() << "require_valid accepted an invalid surface";
  } catch (const InvalidModel& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("hull surface 2", 0), 0u) << msg;
    EXPECT_NE(msg.find(to_string(ViolationKind::kFaceSum)), std::string::npos) << msg;
    EXPECT_NE(msg.find(errors[0].message), std::string::npos) << msg;
    EXPECT_EQ(msg.find(warnings[0].message), std::string::npos)
        << "warnings are not errors: " << msg;
  }
  // Warnings alone are valid.
  EXPECT_TRUE(is_valid(warnings));
  EXPECT_TRUE(is_valid({}));
}

TEST(ValidateReport, RequireEvaluableRefusesStarPoints) {
  // A star point with its rings whole is only a warning for validate(), but the direct
  // evaluation of blending functions cannot serve it.
  const TSpline star = testing::make_star_net(5).ts;
  EXPECT_NO_THROW(require_valid(star));
  try {
    require_evaluable(star);
    ADD_FAILURE() << "require_evaluable accepted a star point";
  } catch (const InvalidModel& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
  // Errors are refused as by require_valid; a valid mesh passes.
  FaceList bad = star_list(4);
  bad.weights.assign(bad.points.size(), 1.0);
  bad.weights[2] = 0;
  EXPECT_THROW(require_evaluable(tspline_from_face_list(bad)), InvalidModel);
  EXPECT_NO_THROW(require_evaluable(draw(full_grid_lines({0, 1, 2, 3}, {0, 1, 2, 3})).ts));
}

TEST(ValidateReport, KindNamesAreStable) {
  EXPECT_STREQ(to_string(ViolationKind::kFaceSum), "face-sum");
  EXPECT_STREQ(to_string(ViolationKind::kConnectionRule), "connection-rule");
  EXPECT_STREQ(to_string(ViolationKind::kStarPoint), "star-point");
  EXPECT_STREQ(to_string(ViolationKind::kDegenerateBlending), "degenerate-blending");
  EXPECT_STREQ(to_string(ViolationKind::kDuplicateBlending), "duplicate-blending");
  EXPECT_STREQ(to_string(ViolationKind::kOpenBoundary), "open-boundary");
}

}  // namespace
}  // namespace loftsman

namespace loftsman {
namespace {

TEST(ValidatePhantoms, DifferingEndConditionsAlongAStraightBoundaryAreAnError) {
  // A 4 x 4 clamped grid: give one edge of the left boundary a floating end condition and its
  // neighbour another; the ray from their shared vertex would not know which to use.
  IndexLines L;
  L.s_knots = {0, 0, 1, 1};
  L.t_knots = {0, 0, 1, 2, 2};
  for (int i = 0; i < 4; ++i) L.s_lines.push_back({i, 0, 4});
  for (int j = 0; j < 5; ++j) L.t_lines.push_back({j, 0, 3});
  std::vector<std::array<int, 2>> ij;
  FaceList fl = face_list_from_index_lines(L, &ij);
  auto vid = [&](int i, int j) {
    for (std::size_t v = 0; v < ij.size(); ++v)
      if (ij[v][0] == i && ij[v][1] == j) return VertexId(v);
    return VertexId();
  };
  fl.phantoms.push_back({vid(0, 0), vid(0, 1), {0.5, 0.5}});
  fl.phantoms.push_back({vid(0, 1), vid(0, 2), {0.5, 0.5}});
  fl.phantoms.push_back({vid(0, 2), vid(0, 3), {0.25, 0.5}});
  fl.phantoms.push_back({vid(0, 3), vid(0, 4), {0.25, 0.5}});
  const auto v = validate(tspline_from_face_list(fl));
  EXPECT_EQ(std::count_if(
                v.begin(), v.end(),
                [](const Violation& x) { return x.message.find("phantom") != std::string::npos; }),
            1);
  const auto it = std::find_if(v.begin(), v.end(), [](const Violation& x) {
    return x.kind == ViolationKind::kParameterization &&
           x.message.find("phantom") != std::string::npos;
  });
  ASSERT_NE(it, v.end());
  ASSERT_EQ(it->vertices.size(), 1u);
  EXPECT_EQ(it->vertices[0], vid(0, 2));
  // Equal end conditions along the side are fine.
  fl.phantoms[2].value = {0.5, 0.5};
  fl.phantoms[3].value = {0.5, 0.5};
  for (const Violation& x : validate(tspline_from_face_list(fl)))
    EXPECT_EQ(x.message.find("phantom intervals differ"), std::string::npos) << x.message;
}

}  // namespace
}  // namespace loftsman
