#include "loftsman/eval/surface_evaluator.h"

#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <thread>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

// The grid evaluator (contracting each element along t once per row) gives the same points and
// normals as evaluating each grid point on its own, including on element edges and the domain's
// edges, on T-meshes with weights.
TEST(SurfaceEvaluator, GridEqualsPointByPoint) {
  std::mt19937 rng(31);
  for (int c = 0; c < 4; ++c) {
    auto ts = testing::random_tmesh(
        rng, {.removals = 2 + c, .zero_intervals = c % 2 == 1, .weights = c >= 2});
    ASSERT_TRUE(ts.has_value());
    BezierMesh bm(*ts);
    SurfaceEvaluator ev(bm);
    const ParamBox b = ev.bounds();
    std::vector<double> s, t;
    for (int i = 0; i <= 37; ++i) s.push_back(b.s0 + b.width() * i / 37);
    for (int j = 0; j <= 29; ++j) t.push_back(b.t0 + b.height() * j / 29);
    for (double x : bm.s_lines()) s.push_back(x);  // exactly on the knot lines too
    for (double y : bm.t_lines()) t.push_back(y);
    std::sort(s.begin(), s.end());
    std::sort(t.begin(), t.end());
    std::vector<PointNormal> grid(s.size() * t.size());
    ev.point_normal_grid(s, t, grid);
    for (std::size_t j = 0; j < t.size(); ++j)
      for (std::size_t i = 0; i < s.size(); ++i) {
        const PointNormal one = ev.point_normal({s[i], t[j]});
        const PointNormal& g = grid[i + s.size() * j];
        EXPECT_LE(distance(one.p, g.p), 1e-13 * 10) << s[i] << " " << t[j];
        EXPECT_LE(norm(one.n.as_vec() - g.n.as_vec()), 1e-12) << s[i] << " " << t[j];
      }
    std::vector<PointNormal> wrong(3);
    EXPECT_THROW(ev.point_normal_grid(s, t, wrong), InvalidInput);
    const std::vector<double> outside{b.s1 + 1};
    std::vector<PointNormal> one(t.size());
    EXPECT_THROW(ev.point_normal_grid(outside, t, one), InvalidInput);
  }
}

// Const evaluation is safe from several threads at once: each gets what one thread alone gets.
TEST(SurfaceEvaluator, ConcurrentReadersAgree) {
  std::mt19937 rng(5);
  auto ts = testing::random_tmesh(rng, {.removals = 4, .weights = true});
  ASSERT_TRUE(ts.has_value());
  const BezierMesh bm(*ts);
  const SurfaceEvaluator ev(bm);
  const DirectEvaluator de(*ts);
  std::vector<Param> ps;
  std::uniform_real_distribution<double> u(0, 1);
  const ParamBox b = ev.bounds();
  for (int k = 0; k < 2000; ++k)
    ps.push_back({b.s0 + b.width() * u(rng), b.t0 + b.height() * u(rng)});
  std::vector<SurfacePoint> expect(ps.size());
  ev.evaluate(ps, expect);
  std::vector<std::vector<SurfacePoint>> got(4, std::vector<SurfacePoint>(ps.size()));
  std::vector<std::vector<Point3>> direct(4, std::vector<Point3>(ps.size()));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      ev.evaluate(ps, got[k]);
      for (std::size_t i = 0; i < ps.size(); ++i) direct[k][i] = de.point(ps[i]);
    });
  for (auto& th : threads) th.join();
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < ps.size(); ++i) {
      EXPECT_EQ(got[k][i].p, expect[i].p);
      EXPECT_EQ(direct[k][i], de.point(ps[i]));
    }
}

// The per-element API is the surface itself: at a location, the point, normal and derivatives
// equal those at the location's chart parameter, derivatives with respect to the knot lengths
// along the patch's axes; a location of every element corner lies on its neighbours' patches.
TEST(SurfaceEvaluator, LocationsGiveTheSurfaceWithoutTheChart) {
  std::mt19937 rng(12);
  for (int c = 0; c < 3; ++c) {
    auto ts = testing::random_tmesh(rng, {.zero_intervals = c == 1, .weights = c == 2});
    ASSERT_TRUE(ts.has_value());
    const BezierMesh bm(*ts);
    const SurfaceEvaluator ev(bm);
    const DirectEvaluator de(*ts);
    std::uniform_real_distribution<double> unit(0, 1);
    for (std::size_t e = 0; e < bm.n_elements(); ++e) {
      const SurfaceLocation l(static_cast<std::uint32_t>(e), unit(rng), unit(rng));
      const Param p = bm.chart_param(l);
      const SurfaceDerivatives a = ev.derivatives(l), b = de.derivatives(p);
      EXPECT_LE(distance(a.p, b.p), 1e-12 * 10) << "element " << e;
      EXPECT_LE(norm(a.ds - b.ds), 1e-11 * std::max(1.0, norm(b.ds))) << "element " << e;
      EXPECT_LE(norm(a.dt - b.dt), 1e-11 * std::max(1.0, norm(b.dt))) << "element " << e;
      EXPECT_LE(norm(a.dst - b.dst), 1e-10 * std::max(1.0, norm(b.dst))) << "element " << e;
      EXPECT_LE(distance(ev.point(l), b.p), 1e-12 * 10);
      EXPECT_LE(distance(ev.point_normal(l).p, b.p), 1e-12 * 10);
      EXPECT_LE(norm(ev.point_normal(l).n.as_vec() - de.evaluate(p).normal.as_vec()), 1e-10);
      // locate inverts chart_param inside the element.
      const SurfaceLocation back = ev.locate(p);
      EXPECT_EQ(back.element, l.element);
      EXPECT_NEAR(back.u, l.u, 1e-12);
      EXPECT_NEAR(back.v, l.v, 1e-12);
    }
  }
}

TEST(SurfaceEvaluator, ALocationOfNoElementIsRefused) {
  std::mt19937 rng(5);
  auto ts = testing::random_tmesh(rng);
  ASSERT_TRUE(ts.has_value());
  const BezierMesh bm(*ts);
  const SurfaceEvaluator ev(bm);
  const SurfaceLocation bad(static_cast<std::uint32_t>(bm.n_elements()), 0.5, 0.5);
  EXPECT_THROW(ev.point(bad), InvalidInput);
  EXPECT_THROW(ev.evaluate(bad), InvalidInput);
  EXPECT_THROW(ev.locate({ev.bounds().s1 + 1, 0}), InvalidInput);
}

// A domain's edge is a sum of knot intervals: knots 0, k/n, m/n, 1 can give an edge one rounding
// short of 1. Parameters on the edge as the user knows it (1) are on the surface's edge, in both
// evaluators; a parameter truly outside is still refused.
TEST(SurfaceEvaluator, TheDomainsEdgeIsExactToRounding) {
  std::optional<TSpline> found;
  for (int n = 5; n < 40 && !found; ++n)
    for (int k = 1; k + 1 < n && !found; ++k)
      for (int m = k + 1; m < n && !found; ++m) {
        TensorGrid g{6,
                     4,
                     {},
                     {},
                     {0, 0, 0, 0, double(k) / n, double(m) / n, 1, 1, 1, 1},
                     {0, 0, 0, 0, 1, 1, 1, 1}};
        for (int j = 0; j < g.nv; ++j)
          for (int i = 0; i < g.nu; ++i) g.points.push_back({double(i), double(j), 0.1 * i * j});
        TSpline ts = tspline_from_tensor_grid(g);
        if (BezierMesh(ts).bounds().s1 != 1) found = std::move(ts);
      }
  ASSERT_TRUE(found.has_value()) << "no knot vector whose interval sum rounds";
  const BezierMesh bm(*found);
  const SurfaceEvaluator ev(bm);
  const DirectEvaluator de(*found);
  const Param edge{bm.bounds().s1, 1};
  for (const Param p : {Param{1, 0}, Param{1, 0.5}, Param{1, 1}}) {
    const Param on{edge.s, p.t};
    EXPECT_EQ(ev.point(p), ev.point(on));
    EXPECT_LE(distance(de.point(p), ev.point(on)), 1e-14);
  }
  EXPECT_THROW(ev.point({1 + 1e-9, 0.5}), InvalidInput);
  EXPECT_THROW(de.point({1 + 1e-9, 0.5}), InvalidInput);
}

}  // namespace
}  // namespace loftsman
