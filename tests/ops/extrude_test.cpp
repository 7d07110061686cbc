// Face extrusion (ops/extrude.h): the ring of faces and the star points it makes (valence 5 and 3
// at convex corners, 3 and 5 at concave ones), G1 everywhere and watertight, the surface away from
// the selection unchanged and a translated selection's middle moved exactly, refusals with
// reasons, and one undoable edit through the Editor.

#include "loftsman/ops/extrude.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/editor.h"
#include "support/g1_check.h"
#include "support/meshes.h"
#include "support/neighbours.h"
#include "support/star_surface.h"
#include "support/surfaces.h"

namespace loftsman {
namespace {

// A 16 x 16 cubic net on a wavy sheet, clamped, unit knot intervals: faces [i, i+1] x [j, j+1]
// for i, j in 0..12.
TSpline sheet() {
  std::vector<double> k{0, 0, 0};
  for (int i = 0; i <= 13; ++i) k.push_back(i);
  k.insert(k.end(), {13, 13, 13});
  return tspline_from_tensor_grid(testing::wavy_grid(16, 16, k, k));
}

// The face whose rectangle has (s, t) as its lower-left corner.
FaceId face_at(const TSpline& ts, double s, double t) {
  const Parameterization& p = ts.parameterization();
  for (std::size_t f = 0; f < ts.mesh().n_faces(); ++f)
    if (p.face_box[f].s0 == s && p.face_box[f].t0 == t && p.face_in_domain[f]) return FaceId(f);
  ADD_FAILURE() << "no face at " << s << ", " << t;
  return FaceId();
}

std::vector<FaceId> block(const TSpline& ts, int s0, int t0, int n) {
  std::vector<FaceId> out;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out.push_back(face_at(ts, s0 + i, t0 + j));
  return out;
}

std::map<int, int> valences(const TSpline& ts, const std::vector<VertexId>& stars) {
  std::map<int, int> out;
  for (VertexId v : stars) ++out[ts.mesh().valence(v)];
  return out;
}

TEST(Extrude, OneFaceMakesFourValenceFiveAndFourValenceThreeStarPoints) {
  const TSpline ts = sheet();
  ExtrudeReport rep;
  const TSpline out = extrude(ts, {.faces = {face_at(ts, 6, 6)}, .by = Vec3{0, 0, 2}}, &rep);
  EXPECT_TRUE(is_valid(validate(out))) << testing::describe(validate(out));
  EXPECT_EQ(rep.star_points.size(), 8u);
  EXPECT_EQ(valences(out, rep.star_points), (std::map<int, int>{{3, 4}, {5, 4}}));
  // The star points' edges all have the spacing h: the ring's first and last rows too.
  ASSERT_GE(rep.rows.size(), 4u);
  EXPECT_EQ(rep.rows.front(), rep.spacing);
  EXPECT_EQ(rep.rows.back(), rep.spacing);
  for (VertexId v : rep.star_points)
    out.mesh().for_each_outgoing(v, [&](HalfedgeId h) {
      EXPECT_NEAR(out.knots().interval(TMesh::edge(h)), rep.spacing, 1e-15);
    });
  // Points: the old ones, the refinement's, and a row of the outline per row of the ring.
  const std::size_t outline = rep.ring_faces / rep.rows.size();
  EXPECT_EQ(rep.points_after, rep.points_before + rep.refined + outline * rep.rows.size());
  EXPECT_EQ(out.n_control_points(), rep.points_after);
  EXPECT_EQ(out.mesh().n_components(), 1);
}

TEST(Extrude, AConcaveCornerMakesValenceThreeBelowAndFiveAbove) {
  const TSpline ts = sheet();
  ExtrudeReport rep;
  const std::vector<FaceId> ell{face_at(ts, 5, 5), face_at(ts, 6, 5), face_at(ts, 5, 6)};
  const TSpline out = extrude(ts, {.faces = ell, .by = std::nullopt, .distance = 0.8}, &rep);
  EXPECT_TRUE(is_valid(validate(out))) << testing::describe(validate(out));
  // Five convex corners (5 below, 3 above) and one concave (3 below, 5 above).
  EXPECT_EQ(valences(out, rep.star_points), (std::map<int, int>{{3, 6}, {5, 6}}));
  const VertexId concave(7 + 16 * 7);  // knot (6, 6) is net point (7, 7)
  EXPECT_EQ(out.mesh().valence(concave), 3);
}

struct Case {
  const char* name;
  std::vector<std::array<int, 2>> faces;
  std::optional<Vec3> by;
  double distance = 0;
};

class ExtrudeSurface : public ::testing::TestWithParam<Case> {
 protected:
  static TSpline extruded(const TSpline& ts, ExtrudeReport* rep = nullptr) {
    ExtrudeOptions o;
    for (const auto& f : GetParam().faces) o.faces.push_back(face_at(ts, f[0], f[1]));
    o.by = GetParam().by;
    o.distance = GetParam().distance;
    return extrude(ts, o, rep);
  }
};

TEST_P(ExtrudeSurface, IsG1EverywhereAndWatertight) {
  const TSpline ts = sheet();
  ExtrudeReport rep;
  const TSpline out = extruded(ts, &rep);
  testing::expect_g1_and_watertight(out, rep.star_points);
}

// Faces three knot units or more from the selection keep the surface they had, to rounding: the
// refinement is exact and no function there sees the ring.
TEST_P(ExtrudeSurface, FarFromTheSelectionTheSurfaceIsUnchanged) {
  const TSpline ts = sheet();
  const TSpline out = extruded(ts);
  const Parameterization& p0 = ts.parameterization();
  int lo_s = 99, hi_s = -99, lo_t = 99, hi_t = -99;
  for (const auto& f : GetParam().faces) {
    lo_s = std::min(lo_s, f[0]);
    hi_s = std::max(hi_s, f[0] + 1);
    lo_t = std::min(lo_t, f[1]);
    hi_t = std::max(hi_t, f[1] + 1);
  }
  const BezierMesh bm(out);
  const SurfaceEvaluator ev(bm);
  const DirectEvaluator before(ts);
  const FaceFrames& frames = out.face_frames();
  const TMesh& m = out.mesh();
  const std::size_t n_old = ts.n_control_points();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst = 0;
  int faces = 0;
  for (std::size_t g = 0; g < m.n_faces(); ++g) {
    const auto c = m.corners(FaceId(g));
    if (std::any_of(c.begin(), c.end(), [&](VertexId v) { return v.idx() >= n_old; })) continue;
    const Param a = p0.param(c[0]), b = p0.param(c[1]), d = p0.param(c[3]);
    const double s = std::min({a.s, b.s, d.s}), t = std::min({a.t, b.t, d.t});
    const double S = std::max({a.s, b.s, d.s}), T = std::max({a.t, b.t, d.t});
    if (!(S <= lo_s - 3 || s >= hi_s + 3 || T <= lo_t - 3 || t >= hi_t + 3)) continue;
    const auto size = frames.size[g];
    if (size[0] == 0 || size[1] == 0) continue;
    ++faces;
    for (int q = 0; q < 4; ++q) {
      const double u = unit(rng), v = unit(rng);
      const auto l = bm.locate_in_face(FaceId(g), {u * size[0], v * size[1]});
      if (!l) continue;  // outside the domain (the clamped boundary strip)
      const Param at{a.s + u * (b.s - a.s) + v * (d.s - a.s),
                     a.t + u * (b.t - a.t) + v * (d.t - a.t)};
      worst = std::max(worst, distance(ev.point(*l), before.point(at)));
    }
  }
  EXPECT_GT(faces, 20);
  EXPECT_LT(worst, 1e-12 * testing::max_coordinate(ts));
}

INSTANTIATE_TEST_SUITE_P(
    Selections, ExtrudeSurface,
    ::testing::Values(Case{"OneFaceByAVector", {{6, 6}}, Vec3{0.2, -0.1, 1.5}},
                      Case{"AnLAlongTheNormal", {{5, 5}, {6, 5}, {5, 6}}, std::nullopt, 0.8},
                      Case{"ABlockAgainstTheNormal",
                           {{5, 5}, {6, 5}, {7, 5}, {5, 6}, {6, 6}, {7, 6}, {5, 7}, {6, 7}, {7, 7}},
                           std::nullopt,
                           -1.2}),
    [](const auto& info) { return std::string(info.param.name); });

// A translated selection's middle, where every function is one of its own lifted points with
// its old knots, is the old surface moved by the vector, to rounding.
TEST(Extrude, ATranslatedSelectionsMiddleMovesExactly) {
  const TSpline ts = sheet();
  const Vec3 by{0.3, -0.2, 1.5};
  const TSpline out = extrude(ts, {.faces = block(ts, 3, 3, 8), .by = by});
  const BezierMesh bm(out);
  const SurfaceEvaluator ev(bm);
  const DirectEvaluator before(ts);
  const Parameterization& p0 = ts.parameterization();
  const TMesh& m = out.mesh();
  const FaceFrames& frames = out.face_frames();
  double worst = 0;
  int faces = 0;
  for (std::size_t g = 0; g < m.n_faces(); ++g) {
    const auto c = m.corners(FaceId(g));
    if (std::any_of(c.begin(), c.end(),
                    [&](VertexId v) { return v.idx() >= ts.n_control_points(); }))
      continue;
    const Param a = p0.param(c[0]), b = p0.param(c[1]), d = p0.param(c[3]);
    if (std::min({a.s, b.s, d.s}) < 6 || std::max({a.s, b.s, d.s}) > 8 ||
        std::min({a.t, b.t, d.t}) < 6 || std::max({a.t, b.t, d.t}) > 8)
      continue;
    ++faces;
    for (double u : {0.1, 0.5, 0.9})
      for (double v : {0.2, 0.7}) {
        const auto l = bm.locate_in_face(FaceId(g), {u * frames.size[g][0], v * frames.size[g][1]});
        ASSERT_TRUE(l.has_value());
        const Param at{a.s + u * (b.s - a.s) + v * (d.s - a.s),
                       a.t + u * (b.t - a.t) + v * (d.t - a.t)};
        worst = std::max(worst, distance(ev.point(*l), before.point(at) + by));
      }
  }
  EXPECT_EQ(faces, 4);
  EXPECT_LT(worst, 1e-12 * testing::max_coordinate(ts));
}

TEST(Extrude, RefusesWithAReason) {
  const TSpline ts = sheet();
  const FaceId mid = face_at(ts, 6, 6);
  auto why = [&](const ExtrudeOptions& o) {
    const std::string w = check_extrude(ts, o);
    EXPECT_FALSE(w.empty());
    try {
      extrude(ts, o);
      ADD_FAILURE() << "extrude did not refuse: " << w;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()), w);
    }
    return w;
  };
  EXPECT_NE(why({.faces = {}, .by = Vec3{0, 0, 1}}).find("at least one face"), std::string::npos);
  EXPECT_NE(why({.faces = {mid}, .by = Vec3{0, 0, 0}}).find("zero"), std::string::npos);
  EXPECT_NE(why({.faces = {mid}, .by = std::nullopt, .distance = 0}).find("distance"),
            std::string::npos);
  EXPECT_NE(
      why({.faces = {FaceId(100000u)}, .by = std::nullopt, .distance = 1}).find("no face 100000"),
      std::string::npos);
  EXPECT_NE(why({.faces = {mid, mid}, .by = std::nullopt, .distance = 1}).find("given twice"),
            std::string::npos);
  EXPECT_NE(why({.faces = {face_at(ts, 0, 4)}, .by = std::nullopt, .distance = 1}).find("outline"),
            std::string::npos);
  EXPECT_NE(
      why({.faces = {face_at(ts, 4, 4), face_at(ts, 5, 5)}, .by = std::nullopt, .distance = 1})
          .find("pinch"),
      std::string::npos);
  // Rows round the corners that stop at the corners' own faces leave the functions of the
  // vertices past their ends reaching into the star points' rings: the star layer's check.
  EXPECT_NE(why({.faces = {mid},
                 .by = std::nullopt,
                 .distance = 1,
                 .grid = ExtrudeOptions::Grid::kOwnFacesOnly})
                .find("reaches into its rings"),
            std::string::npos);
  // Once a surface has star points it has no global chart to refine in; the faces round the
  // top's middle face (its corners need refinement) wrap round the extrusion's ring and have
  // none either.
  ExtrudeReport rep;
  const TSpline once = extrude(ts, {.faces = {mid}, .by = std::nullopt, .distance = 1}, &rep);
  FaceId middle = rep.lifted_faces.front();
  for (FaceId f : rep.lifted_faces)
    if (once.face_frames().size[f.idx()][0] > once.face_frames().size[middle.idx()][0]) middle = f;
  const std::string again =
      check_extrude(once, {.faces = {middle}, .by = std::nullopt, .distance = 1});
  EXPECT_NE(again.find("do not unfold into one (s, t) chart"), std::string::npos) << again;
}

// Extruding the whole top of an extrusion again needs no refinement (its corners carry the grid
// they were refined to): the old top corners become regular, the new top's are valence 3.
TEST(Extrude, TheWholeTopOfAnExtrusionExtrudesAgain) {
  const TSpline ts = sheet();
  ExtrudeReport first, second;
  const TSpline once = extrude(ts, {.faces = {face_at(ts, 6, 6)}, .by = Vec3{0, 0, 1.5}}, &first);
  const TSpline twice =
      extrude(once, {.faces = first.lifted_faces, .by = Vec3{0.5, 0, 1}}, &second);
  EXPECT_TRUE(is_valid(validate(twice))) << testing::describe(validate(twice));
  EXPECT_EQ(second.refined, 0u);
  EXPECT_EQ(valences(twice, second.star_points), (std::map<int, int>{{3, 4}, {5, 4}}));
  for (VertexId v : first.star_points)
    if (once.mesh().valence(v) == 3) {
      EXPECT_EQ(twice.mesh().valence(v), 4) << v.idx();
    }
  testing::expect_g1_and_watertight(twice, second.star_points);
  // The faces of the first extrusion far from the second's selection keep their surface.
  const BezierMesh b1(once), b2(twice);
  const SurfaceEvaluator e1(b1), e2(b2);
  std::vector<char> near(once.mesh().n_vertices(), 0);
  for (FaceId f : first.lifted_faces)
    once.mesh().for_each_face_halfedge(
        f, [&](HalfedgeId h) { near[once.mesh().from_vertex(h).idx()] = 1; });
  for (int ring = 0; ring < 4; ++ring) {  // grow by a ring of faces
    std::vector<char> grown = near;
    for (std::size_t g = 0; g < once.mesh().n_faces(); ++g) {
      bool touches = false;
      once.mesh().for_each_face_halfedge(FaceId(g), [&](HalfedgeId h) {
        touches = touches || near[once.mesh().from_vertex(h).idx()];
      });
      if (touches)
        once.mesh().for_each_face_halfedge(
            FaceId(g), [&](HalfedgeId h) { grown[once.mesh().from_vertex(h).idx()] = 1; });
    }
    near = grown;
  }
  double worst = 0;
  int faces = 0;
  for (std::size_t g = 0; g < once.mesh().n_faces(); ++g) {
    bool far = true;
    once.mesh().for_each_face_halfedge(
        FaceId(g), [&](HalfedgeId h) { far = far && !near[once.mesh().from_vertex(h).idx()]; });
    if (!far) continue;
    const auto size = once.face_frames().size[g];
    for (double u : {0.25, 0.75})
      for (double v : {0.3, 0.6}) {
        const auto l1 = b1.locate_in_face(FaceId(g), {u * size[0], v * size[1]});
        const auto l2 = b2.locate_in_face(FaceId(g), {u * size[0], v * size[1]});
        if (!l1) continue;
        ASSERT_TRUE(l2.has_value());
        worst = std::max(worst, distance(e1.point(*l1), e2.point(*l2)));
        ++faces;
      }
  }
  EXPECT_GT(faces, 100);
  EXPECT_LT(worst, 1e-12 * testing::max_coordinate(twice));
}

// On a surface with star points a selection away from them is refined in a chart of the faces
// round it and extruded as on a surface with a chart; the rest keeps its shape.
TEST(Extrude, ASecondExtrusionAwayFromTheFirstRefinesWithoutAChart) {
  const TSpline ts = sheet();
  ExtrudeReport first, second;
  const TSpline once = extrude(ts, {.faces = {face_at(ts, 3, 3)}, .by = Vec3{0, 0, 1}}, &first);
  // The face of `once` over the sheet's face [10, 11] x [10, 11]: its corners keep their ids.
  const Parameterization& p0 = ts.parameterization();
  FaceId target;
  for (std::size_t g = 0; g < once.mesh().n_faces(); ++g) {
    const auto c = once.mesh().corners(FaceId(g));
    if (std::any_of(c.begin(), c.end(),
                    [&](VertexId v) { return v.idx() >= ts.n_control_points(); }))
      continue;
    double s0 = 99, t0 = 99;
    for (VertexId v : c) {
      s0 = std::min(s0, p0.param(v).s);
      t0 = std::min(t0, p0.param(v).t);
    }
    if (s0 == 10 && t0 == 10) target = FaceId(g);
  }
  ASSERT_TRUE(target.is_valid());
  const TSpline twice =
      extrude(once, {.faces = {target}, .by = std::nullopt, .distance = -0.7}, &second);
  EXPECT_TRUE(is_valid(validate(twice))) << testing::describe(validate(twice));
  EXPECT_GT(second.refined, 0u);
  EXPECT_EQ(valences(twice, second.star_points), (std::map<int, int>{{3, 8}, {5, 8}}));
  testing::expect_g1_and_watertight(twice, second.star_points);
  // Far from both selections the sheet is as it was (faces whose corners are the sheet's own).
  const BezierMesh bm(twice);
  const SurfaceEvaluator ev(bm);
  const DirectEvaluator before(ts);
  double worst = 0;
  int faces = 0;
  for (std::size_t g = 0; g < twice.mesh().n_faces(); ++g) {
    const auto c = twice.mesh().corners(FaceId(g));
    if (std::any_of(c.begin(), c.end(),
                    [&](VertexId v) { return v.idx() >= ts.n_control_points(); }))
      continue;
    const Param a = p0.param(c[0]), b = p0.param(c[1]), d = p0.param(c[3]);
    const double s = std::min({a.s, b.s, d.s}), t = std::min({a.t, b.t, d.t});
    auto far = [](double x, double y, double lo, double hi) { return x >= hi + 3 || y <= lo - 3; };
    if (!((far(s, std::max({a.s, b.s, d.s}), 3, 4) || far(t, std::max({a.t, b.t, d.t}), 3, 4)) &&
          (far(s, std::max({a.s, b.s, d.s}), 10, 11) || far(t, std::max({a.t, b.t, d.t}), 10, 11))))
      continue;
    const auto size = twice.face_frames().size[g];
    if (size[0] == 0 || size[1] == 0) continue;
    for (double u : {0.2, 0.7})
      for (double v : {0.4, 0.9}) {
        const auto l = bm.locate_in_face(FaceId(g), {u * size[0], v * size[1]});
        if (!l) continue;
        ++faces;
        const Param at{a.s + u * (b.s - a.s) + v * (d.s - a.s),
                       a.t + u * (b.t - a.t) + v * (d.t - a.t)};
        worst = std::max(worst, distance(ev.point(*l), before.point(at)));
      }
  }
  EXPECT_GT(faces, 100);
  EXPECT_LT(worst, 1e-12 * testing::max_coordinate(ts));
}

TEST(Extrude, IsOneUndoableEditThroughTheEditor) {
  const TSpline ts = sheet();
  Editor ed(ts);
  const ExtrudeOptions o{.faces = {face_at(ts, 6, 6)}, .by = Vec3{0, 0, 1}};
  EXPECT_EQ(ed.check_extrude(o), "");
  const ExtrudeReport rep = ed.extrude(o);
  EXPECT_EQ(ed.undo_name(), "extrude 1 face");
  const TSpline direct = extrude(ts, o);
  EXPECT_EQ(ed.surface().points(), direct.points());
  EXPECT_EQ(ed.bezier().n_elements(), BezierMesh(direct).n_elements());
  EXPECT_EQ(rep.points_after, direct.n_control_points());
  ed.undo();
  EXPECT_EQ(ed.surface().points(), ts.points());
  EXPECT_EQ(ed.surface().mesh().n_faces(), ts.mesh().n_faces());
  EXPECT_FALSE(ed.surface().mesh().has_star_points());
  ed.redo();
  EXPECT_EQ(ed.surface().points(), direct.points());
  EXPECT_TRUE(ed.surface().mesh().has_star_points());
}

}  // namespace
}  // namespace loftsman
