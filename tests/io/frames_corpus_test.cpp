// Face-local Rule 1 against the global walk it replaced (support/frames_check.h), and the Bezier
// elements cut per face against the chart-grid cut they replaced (support/chart_cut.h), on the
// surfaces the rest of the suite works with: every step of the demo hull and its deck, the shipped
// fixtures, a lofted Series 60 hull, a merge of unlike NURBS along a side, and the results of
// refinement, deletion and simplification.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "loftsman/examples/demo_hull.h"
#include "loftsman/io/json_io.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/delete.h"
#include "loftsman/ops/loft_stations.h"
#include "loftsman/ops/merge.h"
#include "loftsman/ops/refine.h"
#include "loftsman/ops/simplify.h"
#include "support/chart_cut.h"
#include "support/frames_check.h"
#include "support/meshes.h"
#include "support/offset_data.h"

namespace loftsman {
namespace {

void check(const TSpline& ts, const std::string& name) {
  testing::expect_frames_match_global(ts, name);
  testing::expect_elements_match_chart_cut(ts, name);
  testing::expect_elements_match_chart_cut(testing::with_turned_frames(ts, 5),
                                           name + ", frames turned");
}

TEST(FramesCorpus, DemoHullEveryStepAndDeck) {
  const DemoSteps d = make_demo_steps();
  check(d.base, "demo base");
  check(d.refined_exact, "demo refined exactly");
  check(d.refined, "demo refined");
  check(d.creased_exact, "demo creased exactly");
  check(d.final_surface, "demo final");
  check(make_demo_deck(d.final_surface, d.sheer), "demo deck");
}

TEST(FramesCorpus, Fixtures) {
  const std::filesystem::path dir =
      std::filesystem::path(LOFTSMAN_SOURCE_DIR) / "tests" / "fixtures";
  int n = 0;
  for (const char* name : {"single_patch.tspline.json", "t_junction.tspline.json"}) {
    const Model m = read_model(dir / name);
    for (const NamedSurface& s : m.surfaces) {
      check(s.surface, std::string(name) + " " + s.name);
      ++n;
    }
  }
  EXPECT_GE(n, 2);
}

TEST(FramesCorpus, LoftedSeries60) {
  StationLoftOptions o;
  o.fit.tolerance = 0.01;
  o.fit.fairness = 1e-4;
  check(loft_stations(testing::series60_stations(), o), "Series 60 loft");
  o.approximate_tolerance = 0.01;
  check(loft_stations(testing::series60_stations(), o), "Series 60 approximate loft");
}

TEST(FramesCorpus, MergedUnlikeNurbs) {
  auto grid = [](int nu, std::vector<double> u, double x0) {
    return testing::wavy_grid(nu, 4, std::move(u), {0, 0, 0, 0, 1, 1, 1, 1}, x0);
  };
  const TensorGrid a = grid(5, {0, 0, 0, 0, 0.4, 1, 1, 1, 1}, 0);
  const TensorGrid b = grid(6, {0, 0, 0, 0, 0.2, 0.5, 1, 1, 1, 1}, 4);
  // The seam is a's last column and b's first, the same curve: unlike knots across it.
  check(merge(a, DomainSide::kSMax, b, DomainSide::kSMin), "merge");
}

TEST(FramesCorpus, RefinedDeletedAndSimplified) {
  const std::vector<double> k{0, 0, 1, 2, 3, 4, 5, 6, 7, 7};
  const TSpline ts = testing::shaped(full_grid_lines(k, k), 1);
  const TSpline fine = refine(ts, lines_for(ts, FacePoint{{3.5, 2.5}}));
  check(fine, "refined");
  // Delete the inserted point again.
  VertexId v;
  for (std::size_t i = 0; i < fine.n_control_points() && !v.is_valid(); ++i)
    if (fine.parameterization().param(VertexId(i)) == Param{3.5, 2.5}) v = VertexId(i);
  ASSERT_TRUE(v.is_valid());
  check(delete_point(fine, v), "deleted");
  const DemoSteps d = make_demo_steps();
  check(simplify(d.final_surface, {.tolerance = 1e-2}), "simplified demo hull");
}

}  // namespace
}  // namespace loftsman
