// The built-in catamaran of `loftsman demo --variant catamaran`: both demihulls and the wet deck
// as one valid T-spline with 16 star points, made by one extrusion that needed no refinement (the
// wet deck carries the grid the star points need), symmetric about y = 0, floating upright.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <string>

#include "loftsman/examples/catamaran.h"
#include "loftsman/hull/hydrostatics.h"
#include "loftsman/hull/lines_plan.h"
#include "loftsman/hull/stability.h"
#include "loftsman/knots/validate.h"

using namespace loftsman;

namespace {

TEST(DemoCatamaran, OneValidSurfaceWithSixteenStarPoints) {
  const CatamaranSteps st = make_catamaran_steps();
  EXPECT_TRUE(st.sheet.parameterization_result().ok);
  EXPECT_EQ(st.extrusion.refined, 0u);
  std::map<int, int> valences;
  for (VertexId v : st.extrusion.star_points) ++valences[st.final_surface.mesh().valence(v)];
  EXPECT_EQ(valences, (std::map<int, int>{{3, 8}, {5, 8}}));
  EXPECT_EQ(st.final_surface.mesh().n_components(), 1);
  const Model m = make_catamaran_model();
  ASSERT_EQ(m.surfaces.size(), 1u);
  EXPECT_EQ(m.symmetry, SymmetryPlane::kNone);
  for (const SurfaceReport& r : validate(m))
    for (const Violation& v : r.violations)
      EXPECT_NE(v.severity, Severity::kError) << r.surface << ": " << v.message;
}

TEST(DemoCatamaran, FloatsUprightOnItsTwoDemihulls) {
  const Model m = make_catamaran_model();
  const HullModel model = HullModel::from_tsplines({m.surfaces[0].surface}, false);
  StabilityOptions o;
  o.hydrostatics.close_planar_openings = true;  // the wet deck's outline lies in z = 3.7
  const Hydrostatics h = hydrostatics(model, {2.0, 0, 0}, o.hydrostatics);
  EXPECT_LE(h.closure_error, 1e-9);
  EXPECT_NEAR(h.tcb, 0.0, 1e-9 * 26);  // the two demihulls mirror each other
  // Below the demihulls' box (2 x 90.3 m x 2.75 m x 2 m), above half of it.
  const double box = 2 * 90.3 * 2.75 * 2.0;
  EXPECT_LT(h.volume, box);
  EXPECT_GT(h.volume, 0.5 * box);
  const StabilityCondition c{h.displacement, {h.lcb, 0, 6.0}};
  const double heels[] = {0, 5};
  const std::vector<GzPoint> gz = gz_curve(model, c, heels, o);
  ASSERT_EQ(gz.size(), 2u);
  EXPECT_NEAR(gz[0].gz, 0.0, 1e-9);
  EXPECT_GT(gz[1].gz, 0.0);
}

// The lines plan's default buttocks run through the demihulls (10.25 < |y| < 13), not the
// tunnel between them, so the profile shows the keel, the transom and the forefoot.
TEST(DemoCatamaran, TheLinesPlansButtocksCrossTheDemihulls) {
  const Model m = make_catamaran_model();
  const HullModel hull = HullModel::from_tsplines({m.surfaces[0].surface}, false);
  LinesPlanOptions o;
  o.design_draft = 2.0;
  const std::string svg = lines_plan_svg(hull, o);
  const std::regex y("class=\"buttock\" data-y=\"([-0-9.e]+)\"");
  int n = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), y); it != std::sregex_iterator();
       ++it, ++n) {
    const double b = std::stod((*it)[1]);
    EXPECT_GT(b, 10.25);
    EXPECT_LT(b, 13.0);
  }
  EXPECT_GT(n, 0);
}

}  // namespace
