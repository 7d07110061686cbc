// The built-in demo hull of `loftsman demo`: a valid T-spline with T-junctions that looks like a
// half hull (starboard side of y = 0, keel and stem in the centre plane).

#include "loftsman/examples/demo_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/hull/hydrostatics.h"
#include "loftsman/hull/stability.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/refine.h"
#include "support/meshes.h"

using namespace loftsman;

namespace {

const TSpline& hull(const Model& m) {
  return m.surface("hull").surface;
}

TEST(DemoHull, ModelIsValidWithoutWarnings) {
  const Model m = make_demo_model();
  EXPECT_EQ(m.units, "m");
  EXPECT_EQ(m.symmetry, SymmetryPlane::kXZ);
  ASSERT_EQ(m.surfaces.size(), 2u);
  EXPECT_EQ(m.surfaces[0].name, "hull");
  EXPECT_EQ(m.surfaces[1].name, "deck");
  for (const SurfaceReport& r : validate(m))
    for (const Violation& v : r.violations)
      ADD_FAILURE() << r.surface << ": " << to_string(v.kind) << ": " << v.message;
}

TEST(DemoHull, HasInteriorTJunctionsAndNoStarPoints) {
  const Model m = make_demo_model();
  const TMesh& mesh = hull(m).mesh();
  int t_junctions = 0;
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const VertexId v(i);
    EXPECT_FALSE(mesh.is_star(v)) << "vertex " << i;
    if (!mesh.is_t_junction(v)) continue;
    ++t_junctions;
    // A T-junction ends a segment inside the mesh: it is not on the boundary and has valence 3.
    EXPECT_FALSE(mesh.is_boundary(v)) << "vertex " << i;
    EXPECT_EQ(mesh.valence(v), 3) << "vertex " << i;
  }
  EXPECT_GE(t_junctions, 3);
}

TEST(DemoHull, NoTJunctionFacesAnotherAcrossAFace) {
  // Rule 2 (S03 section 4) in its strong form, checked on the mesh itself rather than through
  // validate(): no face has T-junctions on two opposite sides, so none could be connected.
  const Model m = make_demo_model();
  const TMesh& mesh = hull(m).mesh();
  int faces_with_t = 0;
  for (std::size_t fi = 0; fi < mesh.n_faces(); ++fi) {
    const FaceId f(fi);
    bool on_side[4] = {false, false, false, false};
    for (HalfedgeId h : mesh.face_halfedges(f))
      if (!mesh.starts_at_corner(h)) on_side[mesh.side_of(h)] = true;
    faces_with_t += on_side[0] || on_side[1] || on_side[2] || on_side[3];
    EXPECT_FALSE(on_side[0] && on_side[2]) << "face " << fi;
    EXPECT_FALSE(on_side[1] && on_side[3]) << "face " << fi;
  }
  EXPECT_GT(faces_with_t, 0);
  for (const Violation& v : validate(hull(m)))
    EXPECT_NE(v.kind, ViolationKind::kConnectionRule) << v.message;
}

TEST(DemoHull, KeelRowAndStemLieInTheCentrePlane) {
  const Model m = make_demo_model();
  const TSpline& ts = hull(m);
  const ParamBox b = ts.parameterization().bounds;
  const BigVector<LocalKnots>& knots = ts.local_knots();
  int keel = 0, stem = 0;
  for (std::size_t i = 0; i < ts.n_control_points(); ++i) {
    const VertexId v(i);
    // The boundary rows a clamped surface interpolates have a four-fold boundary knot, which
    // tells them from the tangency-handle rows at the same knot value.
    if (knots[i].t[3] == b.t0) {
      ++keel;
      EXPECT_EQ(ts.point(v).y, 0.0) << "keel control point " << i;
    }
    if (knots[i].s[1] == b.s1) {
      ++stem;
      EXPECT_EQ(ts.point(v).y, 0.0) << "stem control point " << i;
    }
    EXPECT_GE(ts.point(v).y, 0.0) << "control point " << i << " is on the port side";
  }
  EXPECT_EQ(keel, 14);  // one per s index line
  EXPECT_EQ(stem, 11);  // one per t index line
}

TEST(DemoHull, SurfaceLooksLikeAHalfHull) {
  const Model m = make_demo_model();
  const DirectEvaluator ev(hull(m));
  const ParamBox b = ev.bounds();
  const int n = 41;
  double x0 = 1e300, x1 = -1e300, y1 = -1e300, z0 = 1e300, z1 = -1e300;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Param q{b.s0 + b.width() * i / (n - 1), b.t0 + b.height() * j / (n - 1)};
      const SurfacePoint sp = ev.evaluate(q);
      x0 = std::min(x0, sp.p.x), x1 = std::max(x1, sp.p.x);
      y1 = std::max(y1, sp.p.y);
      z0 = std::min(z0, sp.p.z), z1 = std::max(z1, sp.p.z);
      EXPECT_GE(sp.p.y, 0.0) << "the half hull crosses the centre plane at " << q.s << ", " << q.t;
      // Seen from the side the surface never folds back: the normal never changes side.
      ASSERT_TRUE(sp.regular) << q.s << ", " << q.t;
      EXPECT_LT(sp.normal.y, 0.0) << "fold at " << q.s << ", " << q.t;
    }
  // Principal dimensions: 12 m long, 4 m beam, keel on the baseline, sheer above 2 m.
  EXPECT_NEAR(x0, 0.0, 1e-12);
  EXPECT_NEAR(x1, 12.0, 1e-12);
  EXPECT_NEAR(2 * y1, 4.0, 0.05);
  EXPECT_GE(z0, 0.0);  // control points have z >= 0: the convex hull property keeps it
  EXPECT_LT(z0, 1e-3);
  EXPECT_GT(z1, 2.0);

  // The clamped boundaries interpolate: keel and stem on y = 0, transom at x = 0.
  for (int k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) / (n - 1);
    EXPECT_NEAR(ev.point({b.s0 + b.width() * u, b.t0}).y, 0.0, 1e-12) << "keel at s = " << u;
    EXPECT_NEAR(ev.point({b.s1, b.t0 + b.height() * u}).y, 0.0, 1e-12) << "stem at t = " << u;
    EXPECT_NEAR(ev.point({b.s0, b.t0 + b.height() * u}).x, 0.0, 1e-12) << "transom at t = " << u;
  }

  // Sections: the half-breadth grows from keel to sheer, and is fullest amidships.
  auto half_breadth = [&](double s) { return ev.point({s, b.t1}).y; };
  for (double s : {0.0, 0.25, 0.5, 0.75, 0.9}) {
    double prev = -1;
    for (int k = 0; k < n; ++k) {
      const double y = ev.point({s, b.t0 + b.height() * k / (n - 1)}).y;
      EXPECT_GT(y, prev) << "section s = " << s << " narrows going up at k = " << k;
      prev = y;
    }
  }
  EXPECT_GT(half_breadth(0.5), half_breadth(0.0));
  EXPECT_GT(half_breadth(0.5), half_breadth(0.9));
  EXPECT_GT(half_breadth(0.9), half_breadth(1.0));
}

}  // namespace

namespace {

// The girthwise tangent at (s, t = 0.375) from below and from above the chine row.
std::pair<Vec3, Vec3> tangents_across_chine(const DirectEvaluator& ev, double s) {
  const Param p{s, 0.375};
  const SurfaceDerivatives lo = ev.derivatives(p, {.t_side = Approach::kFromBelow});
  const SurfaceDerivatives hi = ev.derivatives(p, {.t_side = Approach::kFromAbove});
  return {lo.dt, hi.dt};
}

double angle(const Vec3& a, const Vec3& b) {
  const double c =
      (a.x * b.x + a.y * b.y + a.z * b.z) /
      std::sqrt((a.x * a.x + a.y * a.y + a.z * a.z) * (b.x * b.x + b.y * b.y + b.z * b.z));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

TEST(DemoHull, TheChineIsAKnuckleAftAndFadesOutForward) {
  // A hard crease along t = 0.375 from the transom to s = 0.375: a knuckle (tangent direction
  // jumps) aft, shrinking forward, gone (C1, and C2) two faces past the chine's end.
  const Model m = make_demo_model();
  const DirectEvaluator ev(hull(m));
  const auto [a0, b0] = tangents_across_chine(ev, 0.05);
  const auto [a1, b1] = tangents_across_chine(ev, 0.25);
  const auto [a2, b2] = tangents_across_chine(ev, 0.7);
  EXPECT_GT(angle(a0, b0), 0.05);  // radians: a visible knuckle at the transom
  EXPECT_GT(angle(a0, b0), angle(a1, b1));
  EXPECT_GT(angle(a1, b1), 0.0);
  EXPECT_LT(angle(a2, b2), 1e-9);  // round bilge forward
  const Vec3 d{a2.x - b2.x, a2.y - b2.y, a2.z - b2.z};
  EXPECT_LT(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), 1e-9);
}

TEST(DemoHull, EachConstructionStepBeforeShapingIsExact) {
  // The refinement and the crease are exact: before their points are moved the surface is the one
  // of the step before.
  const DemoSteps st = make_demo_steps();
  const DirectEvaluator base(st.base), refined(st.refined_exact), shaped(st.refined),
      creased(st.creased_exact);
  double worst_refine = 0, worst_crease = 0;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Param p{i / 40.0, j / 40.0};
      worst_refine = std::max(worst_refine, distance(base.point(p), refined.point(p)));
      worst_crease = std::max(worst_crease, distance(shaped.point(p), creased.point(p)));
    }
  EXPECT_LE(worst_refine, 1e-12 * 12);
  EXPECT_LE(worst_crease, 1e-12 * 12);
  EXPECT_LT(st.final_surface.n_control_points(), 200u);
}

}  // namespace

namespace {

TEST(DemoHull, DeckMeetsTheHullExactlyAlongTheSheer) {
  const Model m = make_demo_model();
  const DirectEvaluator h(hull(m)), d(m.surface("deck").surface);
  double worst = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double s = i / 1000.0;
    worst = std::max(worst, distance(h.point({s, 1}), d.point({s, 0})));
    // The deck's other edge is the centre line; it is cambered up from the sheer.
    const Point3 c = d.point({s, 1});
    EXPECT_EQ(c.y, 0.0) << s;
    EXPECT_GE(c.z, h.point({s, 1}).z - 1e-12) << s;
  }
  EXPECT_LE(worst, 1e-12 * 12);
  // Camber beam / 50 amidships: the deck's centre line stands 2 y_sheer / 50 above the sheer.
  const Point3 sheer = h.point({0.5, 1}), centre = d.point({0.5, 1});
  EXPECT_NEAR(centre.z - sheer.z, 2 * sheer.y / 50, 2e-3);
}

TEST(DemoHull, WithItsDeckTheHullIsClosedToLargeHeels) {
  // Hull and deck bound the whole half hull; the one opening left is the flat transom (x = 0),
  // which hydrostatics caps exactly. So the GZ curve runs past the deck edge's immersion and the
  // IMO criteria can be assessed.
  const Model m = make_demo_model();
  const HullModel model = HullModel::from_tsplines({hull(m), m.surface("deck").surface}, true);
  for (const OpenEdge& e : model.open_edges())
    for (double u : {0.0, 0.5, 1.0}) EXPECT_NEAR(e.point(u).x, 0.0, 1e-12) << e.surface;
  StabilityOptions o;
  o.hydrostatics.close_planar_openings = true;
  HydrostaticsOptions ho = o.hydrostatics;
  const Hydrostatics h = hydrostatics(model, {1.2, 0, 0}, ho);
  EXPECT_LE(h.closure_error, 1e-9);
  const StabilityCondition c{h.displacement, {h.lcb, 0, 1.3}};
  const double heels[] = {0, 20, 40, 60};
  const std::vector<GzPoint> gz = gz_curve(model, c, heels, o);
  ASSERT_EQ(gz.size(), 4u);
  for (const GzPoint& p : gz) EXPECT_LE(p.state.closure_error, 1e-9) << p.heel_deg;
  EXPECT_NEAR(gz[0].gz, 0.0, 1e-9);
  EXPECT_GT(gz[1].gz, 0.0);
}

TEST(DemoHull, HeelsWithItsOpenSheerUntilTheSheerImmerses) {
  // The hull surface without its deck is open above: its whole volume is undefined, which must
  // not stop a GZ curve at the heels where the sheer stays dry; beyond, the open hull is refused.
  const Model m = make_demo_model();
  const HullModel model = HullModel::from_tsplines({hull(m)}, true);
  StabilityOptions o;
  o.hydrostatics.close_planar_openings = true;  // the flat transom
  HydrostaticsOptions ho = o.hydrostatics;
  const Hydrostatics h = hydrostatics(model, {1.2, 0, 0}, ho);
  const StabilityCondition c{h.displacement, {h.lcb, 0, 1.3}};
  const double heels[] = {0, 5, 10, 20};
  const std::vector<GzPoint> gz = gz_curve(model, c, heels, o);
  ASSERT_EQ(gz.size(), 4u);
  EXPECT_NEAR(gz[0].gz, 0.0, 1e-9);
  EXPECT_GT(gz[1].gz, 0.0);
  EXPECT_GT(gz[3].gz, gz[2].gz);
  const double wet[] = {45};
  EXPECT_THROW(gz_curve(model, c, wet, o), InvalidModel);
}

}  // namespace

namespace loftsman {
namespace {

// A refined surface that validates must convert to NURBS exactly. Beside the disappearing chine a
// refinement can leave a vertex whose ray sees four rows at one knot value (its function is
// discontinuous there, the jumps cancelling in the surface): the conversion cuts the patch along
// that line. Over random points inside faces of the hull, every refinement either is refused with
// a reason or converts, each patch equal to the T-spline at random parameters to 1e-12.
void expect_converts_exactly(const TSpline& ts, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<NurbsPatch> patches;
  ASSERT_NO_THROW(patches = to_nurbs(ts));
  const DirectEvaluator direct(ts);
  const double size = testing::max_coordinate(ts);
  for (const NurbsPatch& np : patches) {
    const TSpline nurbs = tspline_from_tensor_grid(
        TensorGrid{np.nu, np.nv, np.points, np.weights, np.u_knots, np.v_knots});
    const DirectEvaluator patch(nurbs);
    std::uniform_real_distribution<double> us(np.domain.s0, np.domain.s1),
        ut(np.domain.t0, np.domain.t1);
    for (int k = 0; k < 40; ++k) {
      const Param p{us(rng), ut(rng)};
      EXPECT_LE(distance(direct.point(p), patch.point(p)), 1e-12 * size);
    }
  }
}

TEST(DemoHullRefined, TheCaseBesideTheChineConvertsExactly) {
  const TSpline ts = make_demo_model().surface("hull").surface;
  const TSpline fine = refine(ts, lines_for(ts, FacePoint{{0.4097, 0.2478}}));
  EXPECT_TRUE(is_valid(validate(fine)));
  expect_converts_exactly(fine, 3);
  // The conversion is cut along the line of four rows: one more patch than before.
  EXPECT_GT(to_nurbs(fine).size(), to_nurbs(ts).size());
}

// Beside the chine's end a cross of two short rows would give a new point a blending function
// that is zero everywhere: the rows are lengthened until none is, and the result is valid (every
// weight positive) and exact.
TEST(DemoHullRefined, RowsThatWouldMakeAZeroFunctionAreLengthened) {
  const TSpline ts = make_demo_model().surface("hull").surface;
  const std::vector<KnotLine> asked =
      lines_for(ts, FacePoint{{0.48756901758052262, 0.27270585709540607}});
  RefineReport rep;
  const TSpline fine = refine(ts, asked, {}, &rep);
  ASSERT_EQ(rep.lengthened.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(rep.lengthened[i].from, asked[i].from);
    EXPECT_GE(rep.lengthened[i].to, asked[i].to);
    EXPECT_GT(rep.lengthened[i].to - rep.lengthened[i].from, asked[i].to - asked[i].from);
  }
  EXPECT_TRUE(is_valid(validate(fine)));
  for (std::size_t v = 0; v < fine.n_control_points(); ++v) EXPECT_GT(fine.weight(VertexId(v)), 0);
  const DirectEvaluator a(ts), b(fine);
  std::mt19937 rng(9);
  const ParamBox dom = ts.parameterization().bounds;
  std::uniform_real_distribution<double> us(dom.s0, dom.s1), ut(dom.t0, dom.t1);
  for (int k = 0; k < 400; ++k) {
    const Param p{us(rng), ut(rng)};
    EXPECT_LE(distance(a.point(p), b.point(p)), 1e-12 * testing::max_coordinate(ts));
  }
  expect_converts_exactly(fine, 4);
}

TEST(DemoHullRefined, EveryRandomFaceRefinementIsRefusedOrConvertsExactly) {
  const TSpline ts = make_demo_model().surface("hull").surface;
  const ParamBox dom = ts.parameterization().bounds;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> us(dom.s0, dom.s1), ut(dom.t0, dom.t1);
  int refined = 0, refused = 0;
  for (int c = 0; c < 100; ++c) {
    const Param p{us(rng), ut(rng)};
    SCOPED_TRACE("face point " + std::to_string(p.s) + " " + std::to_string(p.t));
    TSpline fine;
    try {
      fine = refine(ts, lines_for(ts, FacePoint{p}));
    } catch (const InvalidInput&) {
      ++refused;  // a point on a knot line, or what the refinement cannot do (issue 19, item 3)
      continue;
    }
    ++refined;
    expect_converts_exactly(fine, static_cast<unsigned>(c));
  }
  ::testing::Test::RecordProperty("refined", refined);
  ::testing::Test::RecordProperty("refused", refused);
  EXPECT_GE(refined, 90);
}

}  // namespace
}  // namespace loftsman
