// The built-in personal watercraft of `loftsman demo --variant watercraft`: six NURBS patches
// joined at the corners of their box into one closed T-spline (eight valence-3 star points), a
// seat extruded from the deck with no refinement (the deck carries the grid), G1 everywhere and
// watertight, symmetric about y = 0 and floating upright.

#include <gtest/gtest.h>

#include <map>

#include "loftsman/examples/watercraft.h"
#include "loftsman/hull/hydrostatics.h"
#include "loftsman/knots/validate.h"
#include "support/g1_check.h"

using namespace loftsman;

namespace {

TEST(DemoWatercraft, OneClosedValidSurfaceWithSixteenStarPoints) {
  const WatercraftSteps st = make_watercraft_steps();
  ASSERT_EQ(st.parts.size(), 6u);
  EXPECT_EQ(st.joins.size(), 12u);  // the box's edges
  std::map<int, int> joined;
  for (VertexId v : st.join.star_points) ++joined[st.joined.mesh().valence(v)];
  EXPECT_EQ(joined, (std::map<int, int>{{3, 8}}));
  EXPECT_EQ(st.seat.refined, 0u);
  std::map<int, int> valences;
  for (VertexId v : st.seat.star_points) ++valences[st.final_surface.mesh().valence(v)];
  EXPECT_EQ(valences, (std::map<int, int>{{3, 12}, {5, 4}}));
  const TMesh& m = st.final_surface.mesh();
  EXPECT_EQ(m.n_components(), 1);
  for (std::size_t e = 0; e < m.n_edges(); ++e) ASSERT_FALSE(m.is_boundary(EdgeId(e))) << e;
  for (const Violation& v : validate(st.final_surface))
    EXPECT_NE(v.severity, Severity::kError) << v.message;
  loftsman::testing::expect_g1_and_watertight(st.final_surface, st.seat.star_points);
}

TEST(DemoWatercraft, FloatsUprightAndSymmetric) {
  const Model m = make_watercraft_model(make_watercraft_steps());
  const HullModel hull = HullModel::from_tsplines({m.surfaces[0].surface}, false);
  const Hydrostatics h = hydrostatics(hull, {0.2, 0, 0}, {});
  EXPECT_LE(h.closure_error, 1e-9);
  // Inside the box of the waterline's length and breadth and the draft, above a quarter of it.
  const double box = h.lwl * h.bwl * 0.2;
  EXPECT_LT(h.volume, box);
  EXPECT_GT(h.volume, 0.25 * box);
  EXPECT_NEAR(h.tcb, 0.0, 1e-12 * h.bwl);  // the sides mirror each other
}

}  // namespace
