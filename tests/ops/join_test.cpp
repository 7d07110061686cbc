// Joining several surfaces at corners (ops/join.h): n parts round a point give one surface with a
// star point of valence n (3, 5, 6) that is G1 everywhere and watertight, with equal spoke
// intervals; each part keeps its shape away from the seams; parts are scaled and reflected as
// needed (a cube's corner); refusals with reasons.

#include "loftsman/ops/join.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/editor.h"
#include "support/g1_check.h"
#include "support/surfaces.h"

namespace loftsman {
namespace {

// A bicubic patch of n x n control points over uniform clamped knots 0..n-3 from a map of the
// unit square.
TensorGrid patch(int n, const std::function<Point3(double, double)>& f) {
  TensorGrid g;
  g.nu = g.nv = n;
  std::vector<double> k{0, 0, 0};
  for (int i = 0; i <= n - 3; ++i) k.push_back(i);
  k.insert(k.end(),
           {static_cast<double>(n - 3), static_cast<double>(n - 3), static_cast<double>(n - 3)});
  g.u_knots = g.v_knots = k;
  // Greville abscissae: the net of a map that is at most cubic is its own.
  auto greville = [&](int i) {
    return (k[static_cast<std::size_t>(i) + 1] + k[static_cast<std::size_t>(i) + 2] +
            k[static_cast<std::size_t>(i) + 3]) /
           3 / (n - 3);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.points.push_back(f(greville(i), greville(j)));
  return g;
}

// n quads round the origin, quad k between rays k and k + 1: s runs out along ray k, t along ray
// k + 1, so that quad k's s_min side is quad k + 1's t_min side. A bilinear map with the far
// corner lifted and the rays at heights of their own: the sides shared are straight lines, the
// same in both quads, and the quads meet at an angle along them.
std::vector<TSpline> fan(int n, int points = 7) {
  std::vector<TSpline> parts;
  auto ray = [&](int k) {
    const double a = 2 * std::numbers::pi * k / n;
    return Point3{std::cos(a), std::sin(a), 0.15 * std::sin(3.0 * (k % n))};
  };
  for (int k = 0; k < n; ++k) {
    const Point3 p = ray(k), q = ray(k + 1);
    const double a = 2 * std::numbers::pi * (k + 0.5) / n;
    const Point3 far{1.4 * std::cos(a), 1.4 * std::sin(a), 0.4};
    parts.push_back(tspline_from_tensor_grid(patch(points, [&](double s, double t) {
      const double w0 = (1 - s) * (1 - t), w1 = s * (1 - t), w2 = s * t, w3 = (1 - s) * t;
      return Point3{w1 * p.x + w2 * far.x + w3 * q.x, w1 * p.y + w2 * far.y + w3 * q.y,
                    w1 * p.z + w2 * far.z + w3 * q.z + w0 * 0.0};
    })));
  }
  return parts;
}

std::vector<SideJoin> fan_joins(int n) {
  std::vector<SideJoin> joins;
  for (int k = 0; k < n; ++k)
    joins.push_back({static_cast<std::size_t>(k), DomainSide::kSMin,
                     static_cast<std::size_t>((k + 1) % n), DomainSide::kTMin});
  return joins;
}

class JoinFan : public ::testing::TestWithParam<int> {};

TEST_P(JoinFan, IsOneSurfaceWithAStarPointOfValenceNThatIsG1Everywhere) {
  const int n = GetParam();
  JoinReport rep;
  const TSpline out = join(fan(n), fan_joins(n), {}, &rep);
  EXPECT_TRUE(is_valid(validate(out))) << testing::describe(validate(out));
  EXPECT_EQ(out.mesh().n_components(), 1);
  ASSERT_EQ(rep.star_points.size(), 1u);
  const VertexId star = rep.star_points.front();
  EXPECT_EQ(out.mesh().valence(star), n);
  EXPECT_LT(norm(out.point(star).as_vec()), 1e-15);
  // The spokes all have the spacing h, which is the opened seam width.
  EXPECT_GT(rep.spacing, 0);
  EXPECT_EQ(rep.opened, rep.spacing);
  out.mesh().for_each_outgoing(star, [&](HalfedgeId h) {
    EXPECT_NEAR(out.knots().interval(TMesh::edge(h)), rep.spacing, 1e-15);
  });
  for (char r : rep.reflected) EXPECT_EQ(r, 0);
  const double worst = testing::expect_g1_and_watertight(out, rep.star_points);
  ::testing::Test::RecordProperty("valence", n);
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(rep.nurbs_points, 0u);
}

// Faces three knot units or more from every seam (the parts' own bays are 1) keep their part's
// surface to rounding: the refinement is exact and the opened intervals are in no knot vector
// there.
TEST_P(JoinFan, AwayFromTheSeamsEachPartKeepsItsShape) {
  const int n = GetParam();
  const std::vector<TSpline> parts = fan(n, 9);  // knots 0..6
  JoinReport rep;
  const TSpline out = join(parts, fan_joins(n), {}, &rep);
  const BezierMesh bm(out);
  const SurfaceEvaluator ev(bm);
  const FaceFrames& frames = out.face_frames();
  ASSERT_EQ(rep.face_origin.size(), out.mesh().n_faces());
  std::vector<DirectEvaluator> before;
  for (const TSpline& ts : parts) before.emplace_back(ts);
  double worst = 0;
  int far = 0, near = 0;
  for (std::size_t f = 0; f < out.mesh().n_faces(); ++f) {
    const auto& [part, box] = rep.face_origin[f];
    const auto size = frames.size[f];
    if (size[0] == 0 || size[1] == 0) continue;
    const FaceUV o = frames.at(out.mesh().halfedge(FaceId(f)));
    const auto l = bm.locate_in_face(FaceId(f), FaceUV{o.u + 0.5 * size[0], o.v + 0.5 * size[1]});
    ASSERT_TRUE(l.has_value());
    const Point3 got = ev.point(*l);
    const Point3 want = before[part].point({0.5 * (box.s0 + box.s1), 0.5 * (box.t0 + box.t1)});
    if (box.s0 >= 3 && box.t0 >= 3) {
      ++far;
      worst = std::max(worst, distance(got, want));
    } else {
      ++near;
    }
  }
  EXPECT_GE(far, 9 * n);
  EXPECT_GT(near, 0);
  EXPECT_LT(worst, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Valences, JoinFan, ::testing::Values(3, 5, 6));

// Three faces of a cube round its corner at the origin, each a unit square in a plane of its own
// with its own knot lengths: A in y = 0, B in x = 0, C in z = 0. A's and C's seam runs opposite
// ways, and C's normal points the other way from A's and B's (out of the cube, theirs in), so
// its faces must be reflected to orient the surface.
TEST(JoinCube, ThreeFacesRoundACornerGiveValenceThreeWithScalingAndReflection) {
  auto square = [](const std::function<Point3(double, double)>& f, double length) {
    TensorGrid g = patch(4, f);
    for (double& k : g.u_knots) k *= length;
    return tspline_from_tensor_grid(g);
  };
  const std::vector<TSpline> parts{square(
                                       [](double s, double t) {
                                         return Point3{1 - s, 0, t};
                                       },
                                       1.0),
                                   square(
                                       [](double s, double t) {
                                         return Point3{0, s, t};
                                       },
                                       2.0),
                                   square(
                                       [](double s, double t) {
                                         return Point3{t, s, 0};
                                       },
                                       0.5)};
  const std::vector<SideJoin> joins{{0, DomainSide::kSMax, 1, DomainSide::kSMin},
                                    {0, DomainSide::kTMin, 2, DomainSide::kSMin},
                                    {1, DomainSide::kTMin, 2, DomainSide::kTMin}};
  JoinReport rep;
  const TSpline out = join(parts, joins, {}, &rep);
  EXPECT_TRUE(is_valid(validate(out))) << testing::describe(validate(out));
  ASSERT_EQ(rep.star_points.size(), 1u);
  EXPECT_EQ(out.mesh().valence(rep.star_points.front()), 3);
  EXPECT_EQ(rep.reflected, (std::vector<char>{0, 0, 1}));
  // Joined axes share one knot length, the longest: A's t with B's t (1), A's s with C's t (1),
  // B's s (2) with C's s (0.5, so scaled by 4).
  EXPECT_EQ(rep.scale[0], (std::array<double, 2>{1, 1}));
  EXPECT_EQ(rep.scale[1], (std::array<double, 2>{1, 1}));
  EXPECT_EQ(rep.scale[2], (std::array<double, 2>{4, 1}));
  testing::expect_g1_and_watertight(out, rep.star_points);
}

TEST(JoinRefuses, WithAReason) {
  const std::vector<TSpline> parts = fan(3);
  auto why = [&](const std::vector<SideJoin>& joins) { return check_join(parts, joins); };
  EXPECT_NE(why({}).find("no joins"), std::string::npos);
  EXPECT_NE(why({{0, DomainSide::kSMin, 7, DomainSide::kTMin}}).find("past the 3"),
            std::string::npos);
  // Part 3 left out.
  EXPECT_NE(why({{0, DomainSide::kSMin, 1, DomainSide::kTMin}}).find("part 3 is not joined"),
            std::string::npos);
  // A side used twice.
  EXPECT_NE(why({{0, DomainSide::kSMin, 1, DomainSide::kTMin},
                 {0, DomainSide::kSMin, 2, DomainSide::kTMin}})
                .find("is in two joins"),
            std::string::npos);
  // A part joined to itself.
  EXPECT_NE(why({{0, DomainSide::kSMin, 0, DomainSide::kSMax}}).find("joins a part to itself"),
            std::string::npos);
  // Sides that do not meet.
  const std::string gap = why(
      {{0, DomainSide::kSMax, 1, DomainSide::kTMin}, {1, DomainSide::kSMin, 2, DomainSide::kTMin}});
  EXPECT_NE(gap.find("do not meet"), std::string::npos) << gap;
  // Two of three joins: the corner lies on the boundary with three parts round it.
  const std::string open = why(
      {{0, DomainSide::kSMin, 1, DomainSide::kTMin}, {1, DomainSide::kSMin, 2, DomainSide::kTMin}});
  EXPECT_NE(open.find("3 parts round it on the result's boundary"), std::string::npos) << open;
  EXPECT_THROW(join(parts, {{0, DomainSide::kSMin, 1, DomainSide::kTMin}}), InvalidInput);
  // Two quads round a point, joined on both sides: a closed point with two faces.
  const std::string two = check_join(fan(2), fan_joins(2));
  EXPECT_NE(two.find("only 2 part(s) round it (a point of valence 2)"), std::string::npos) << two;
}

// Four quads round a point give an ordinary vertex: no star point, and the result has a chart.
TEST(Join, FourPartsRoundACornerGiveARegularVertex) {
  JoinReport rep;
  const TSpline out = join(fan(4), fan_joins(4), {}, &rep);
  EXPECT_TRUE(is_valid(validate(out))) << testing::describe(validate(out));
  EXPECT_TRUE(rep.star_points.empty());
  EXPECT_EQ(rep.spacing, 0);
  EXPECT_GT(rep.opened, 0);
  EXPECT_TRUE(out.parameterization_result().ok);
}

TEST(Join, IsOneUndoableEditThroughTheEditor) {
  const std::vector<TSpline> parts = fan(3);
  Editor ed(parts[0]);
  const std::vector<TSpline> others(parts.begin() + 1, parts.end());
  EXPECT_EQ(ed.check_join(others, fan_joins(3)), "");
  const JoinReport rep = ed.join(others, fan_joins(3));
  EXPECT_EQ(ed.undo_name(), "join 3 surfaces");
  const TSpline direct = join(parts, fan_joins(3));
  EXPECT_EQ(ed.surface().points(), direct.points());
  EXPECT_EQ(rep.points_after, direct.n_control_points());
  EXPECT_EQ(ed.bezier().n_elements(), BezierMesh(direct).n_elements());
  ed.undo();
  EXPECT_EQ(ed.surface().points(), parts[0].points());
  EXPECT_FALSE(ed.surface().mesh().has_star_points());
  ed.redo();
  EXPECT_EQ(ed.surface().points(), direct.points());
  EXPECT_TRUE(ed.surface().mesh().has_star_points());
}

}  // namespace
}  // namespace loftsman
