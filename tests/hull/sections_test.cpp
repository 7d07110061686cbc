#include "loftsman/hull/sections.h"

#include <gtest/gtest.h>

#include <cmath>

#include "loftsman/eval/evaluator.h"
#include "support/hull_shapes.h"
#include "support/meshes.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

using testing::Wigley;

// Every point is on the plane and on the surface (evaluated again at the (s, t) of its location
// by the reference evaluator) to 1e-9 of the model size.
void expect_exact(const TSpline& ts, const BezierMesh& bm, const Plane& pl,
                  const std::vector<SectionBranch>& branches) {
  DirectEvaluator de(ts);
  const double size = testing::max_coordinate(ts), tol = 1e-9 * size, ln = norm(pl.n);
  for (const SectionBranch& b : branches)
    for (const SectionPoint& sp : b.points) {
      EXPECT_LE(std::abs(dot(pl.n, sp.p.as_vec()) - pl.d) / ln, tol);
      EXPECT_LE(distance(de.point(bm.chart_param(sp.at)), sp.p), tol);
    }
}

// Stations of the Wigley hull, one patch and 29 x 29 patches: one branch from the keel to the
// deck, every point on the closed-form section y(z) at x = c.
TEST(Sections, WigleyStationsFollowTheClosedForm) {
  const Wigley w{10, 1.2, 0.6, 0.8};
  for (int n : {1, 29}) {
    const TSpline ts = testing::wigley_surface(w, n, n, 3.0, 2.0);
    BezierMesh bm(ts);
    for (double x : {-4.7, -2.0, 0.0, 1.3, 4.9}) {
      const Plane pl = plane_x(x);
      const auto br = plane_section(bm, pl);
      ASSERT_EQ(br.size(), 1u) << n << " " << x;
      EXPECT_FALSE(br[0].closed);
      expect_exact(ts, bm, pl, br);
      for (const SectionPoint& sp : br[0].points)
        EXPECT_NEAR(sp.p.y, testing::wigley_y(w, sp.p.x, sp.p.z), 1e-9 * 10);
      const Point3 a = br[0].points.front().p, b = br[0].points.back().p;
      EXPECT_NEAR(std::min(a.z, b.z), 0, 1e-12);    // keel
      EXPECT_NEAR(std::max(a.z, b.z), w.D, 1e-12);  // deck edge
      EXPECT_GE(br[0].points.size(), 10u);
    }
  }
}

// Waterlines (z = const) and buttocks (y = const) of the Wigley hull.
TEST(Sections, WigleyWaterlinesAndButtocks) {
  const Wigley w{10, 1.2, 0.6, 0.8};
  const TSpline ts = testing::wigley_surface(w, 7, 5);
  BezierMesh bm(ts);
  for (double z : {0.1, 0.6, 0.75}) {
    const auto br = plane_section(bm, plane_z(z));
    ASSERT_EQ(br.size(), 1u);
    expect_exact(ts, bm, plane_z(z), br);
    for (const SectionPoint& sp : br[0].points)
      EXPECT_NEAR(sp.p.y, testing::wigley_y(w, sp.p.x, z), 1e-9 * 10);
    // Stem to stern: the ends lie on the centre plane at x = -+L/2.
    EXPECT_NEAR(std::abs(br[0].points.front().p.x), 5, 1e-12);
    EXPECT_NEAR(std::abs(br[0].points.back().p.x), 5, 1e-12);
  }
  const auto bt = plane_section(bm, plane_y(0.55));
  ASSERT_EQ(bt.size(), 1u);  // one closed buttock: y > 0.55 only near (0, T), below the deck
  EXPECT_TRUE(bt[0].closed);
  expect_exact(ts, bm, plane_y(0.55), bt);
  for (const SectionPoint& sp : bt[0].points)
    EXPECT_NEAR(sp.p.y, testing::wigley_y(w, sp.p.x, sp.p.z), 1e-9 * 10);
}

// A station of the box barge cuts the bottom and both sides, each a straight branch; a diagonal
// plane too.
TEST(Sections, BoxBargeStationsAndDiagonals) {
  const testing::Box box{40, 10, 6};
  for (const TSpline& ts : testing::box_surfaces(box, false, 2)) {
    BezierMesh bm(ts);
    for (const Plane& pl : {plane_x(13.0), Plane{{0, 0.6, 0.8}, 2.0}}) {
      const auto br = plane_section(bm, pl);
      expect_exact(ts, bm, pl, br);
      for (const SectionBranch& b : br) {
        EXPECT_FALSE(b.closed);
        // Straight: every point on the chord of the ends.
        const Vec3 d = b.points.back().p - b.points.front().p;
        for (const SectionPoint& sp : b.points)
          EXPECT_LE(norm(cross(sp.p - b.points.front().p, d)) / norm(d), 1e-9 * 40);
      }
    }
  }
}

// The plane z = 1 touches the dome z = 1 - x^2 - y^2 at its apex only: nothing, or points that
// all are the apex; just above it nothing; a little below it one closed loop. (Loops smaller than
// a grid cell, max_step, can be missed: see sections.h.)
TEST(Sections, TangentialTouchAtAPointIsDegenerateOrEmpty) {
  testing::Separable f;
  f.fx = {-1, 2, 0};  // x = 2u - 1
  f.fy = {1, 0, 0};
  f.gy = {-1, 2, 0};   // y = 2v - 1
  f.fz = {0, 4, -4};   // 1 - x^2 = 4u - 4u^2
  f.gz = {-1, 4, -4};  // -y^2
  for (int n : {1, 2, 3}) {
    const TSpline ts =
        testing::separable_surface(f, testing::clamped_knots(n), testing::clamped_knots(n));
    BezierMesh bm(ts);
    DirectEvaluator de(ts);
    ASSERT_NEAR(de.point({0.5, 0.5}).z, 1.0, 1e-15);
    const auto touch = plane_section(bm, plane_z(1.0));
    expect_exact(ts, bm, plane_z(1.0), touch);
    for (const SectionBranch& b : touch)
      for (const SectionPoint& sp : b.points) EXPECT_LE(distance(sp.p, {0, 0, 1}), 1e-6);
    EXPECT_TRUE(plane_section(bm, plane_z(1.0 + 1e-12)).empty());
    // A loop of radius 0.1 just below the apex, larger than the grid cells, is found whole.
    const auto loop = plane_section(bm, plane_z(0.99));
    ASSERT_EQ(loop.size(), 1u);
    EXPECT_TRUE(loop[0].closed);
    expect_exact(ts, bm, plane_z(0.99), loop);
    for (const SectionPoint& sp : loop[0].points)
      EXPECT_NEAR(std::hypot(sp.p.x, sp.p.y), 0.1, 1e-12);
  }
}

// The plane z = 1 touches the cylinder z = 1 - x^2 along the line x = 0: whatever comes back lies
// on that line, on the surface and in the plane.
TEST(Sections, TangentialTouchAlongALineStaysOnTheLine) {
  testing::Separable f;
  f.fx = {-1, 2, 0};
  f.fy = {1, 0, 0};
  f.gy = {0, 3, 0};
  f.fz = {0, 4, -4};
  for (int n : {1, 2, 4}) {
    const TSpline ts =
        testing::separable_surface(f, testing::clamped_knots(n), testing::clamped_knots(3));
    BezierMesh bm(ts);
    const auto br = plane_section(bm, plane_z(1.0));
    expect_exact(ts, bm, plane_z(1.0), br);
    for (const SectionBranch& b : br)
      for (const SectionPoint& sp : b.points) EXPECT_LE(std::abs(sp.p.x), 1e-6);
  }
}

// The half hull's keel, stem and stern lie in the centre plane y = 0 (the surface touches it
// along its boundary): the section is that profile as one open branch from the stern's top to
// the stem's top through the keel.
TEST(Sections, CentrePlaneGivesTheProfile) {
  const Wigley w{10, 1.2, 0.6, 0.8};
  const TSpline ts = testing::wigley_surface(w, 3, 2);
  BezierMesh bm(ts);
  const auto br = plane_section(bm, plane_y(0));
  ASSERT_EQ(br.size(), 1u);
  expect_exact(ts, bm, plane_y(0), br);
  const Point3 a = br[0].points.front().p, b = br[0].points.back().p;
  EXPECT_NEAR(std::abs(a.x), 5, 1e-12);
  EXPECT_NEAR(std::abs(b.x), 5, 1e-12);
  EXPECT_NEAR(a.z, w.D, 1e-12);
  EXPECT_NEAR(b.z, w.D, 1e-12);
  bool keel_mid = false;
  for (const SectionPoint& sp : br[0].points)
    keel_mid |= std::abs(sp.p.x) < 1e-12 && std::abs(sp.p.z) < 1e-12;
  EXPECT_TRUE(keel_mid);
}

// A V-shaped trough z = |x - 1| with a C0 crease at the triple knot u = 1: the section across it
// is one branch through the crease point, exact on both sides.
TEST(Sections, CreaseAtTripleKnot) {
  TensorGrid g;
  g.nu = 7;
  g.nv = 4;
  g.u_knots = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
  g.v_knots = {0, 0, 0, 0, 1, 1, 1, 1};
  const double gx[7] = {0, 1.0 / 3, 2.0 / 3, 1, 4.0 / 3, 5.0 / 3, 2};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 7; ++i)
      g.points.push_back({gx[i], 2.0 * j / 3 + 0.1 * gx[i] * gx[i], std::abs(gx[i] - 1)});
  const TSpline ts = tspline_from_tensor_grid(g);
  BezierMesh bm(ts);
  for (const Plane& pl : {plane_y(1.0), Plane{{0.3, 1, 0.2}, 1.2}}) {
    const auto br = plane_section(bm, pl);
    ASSERT_EQ(br.size(), 1u);
    expect_exact(ts, bm, pl, br);
    bool crease = false;
    for (const SectionPoint& sp : br[0].points) {
      EXPECT_NEAR(sp.p.z, std::abs(sp.p.x - 1), 1e-12);
      crease |= std::abs(bm.chart_param(sp.at).s - 1.0) <= 1e-14;  // to rounding
    }
    EXPECT_TRUE(crease);
  }
}

// T-meshes with T-junctions, zero intervals and weights (rational patches, merged elements):
// every section point exact, and each branch either closed or ending on the domain boundary.
TEST(Sections, RandomRationalTMeshesAreExact) {
  std::mt19937 rng(17);
  for (int c = 0; c < 6; ++c) {
    auto ts = testing::random_tmesh(
        rng, {.removals = 3 + c, .zero_intervals = c % 2 == 1, .weights = true});
    ASSERT_TRUE(ts.has_value());
    BezierMesh bm(*ts);
    const ParamBox dom = bm.bounds();
    int points = 0;
    for (const Plane& pl :
         {plane_x(1.1), plane_y(0.9), Plane{{0.3, -0.4, 1.0}, 0.2}, plane_z(0.3)}) {
      const auto br = plane_section(bm, pl);
      expect_exact(*ts, bm, pl, br);
      for (const SectionBranch& b : br) {
        points += static_cast<int>(b.points.size());
        if (b.closed) continue;
        for (const SectionPoint* sp : {&b.points.front(), &b.points.back()}) {
          const Param st = bm.chart_param(sp->at);
          const bool on_boundary =
              st.s == dom.s0 || st.s == dom.s1 || st.t == dom.t0 || st.t == dom.t1;
          EXPECT_TRUE(on_boundary) << st.s << " " << st.t;
        }
      }
    }
    EXPECT_GT(points, 0);
  }
}

// Fine and coarse cell grids on neighbouring elements (the step small, the cells per element
// capped low, so elements of different sizes get different grids along their shared sides): the
// nodes of both grids are shared along each side, so no branch breaks where elements meet, at
// T-junctions or not; every branch is closed or ends on the domain boundary.
TEST(Sections, BranchesContinueAcrossElementSides) {
  std::mt19937 rng(23);
  for (int c = 0; c < 6; ++c) {
    auto ts = testing::random_tmesh(rng, {.removals = 4 + c, .zero_intervals = c % 3 == 2});
    ASSERT_TRUE(ts.has_value());
    BezierMesh bm(*ts);
    const ParamBox dom = bm.bounds();
    const double size = testing::max_coordinate(*ts);
    int crossings = 0;
    for (const SectionOptions& o :
         {SectionOptions{.max_step = size / 300, .max_cells_per_patch = 7},
          SectionOptions{.max_step = size / 40, .max_cells_per_patch = 3}})
      for (const Plane& pl : {plane_x(0.9), Plane{{0.5, 0.3, -1.0}, -0.2}, plane_z(0.25)}) {
        const auto br = plane_section(bm, pl, o);
        expect_exact(*ts, bm, pl, br);
        for (const SectionBranch& b : br) {
          for (std::size_t k = 0; k + 1 < b.points.size(); ++k)
            crossings += b.points[k].at.element != b.points[k + 1].at.element;
          if (b.closed) continue;
          for (const SectionPoint* sp : {&b.points.front(), &b.points.back()}) {
            const Param st = bm.chart_param(sp->at);
            EXPECT_TRUE(st.s == dom.s0 || st.s == dom.s1 || st.t == dom.t0 || st.t == dom.t1)
                << "case " << c << ": a branch ends inside the domain at " << st.s << " " << st.t;
          }
        }
      }
    EXPECT_GT(crossings, 10);
  }
}

// Nothing is missed: on a fine grid of the chart, evaluated by the reference evaluator, every
// grid edge whose ends lie on the two sides of the plane has a section point near its crossing
// (within the edge's length plus the section's step), so every branch the grid sees is found,
// across T-junctions too.
TEST(Sections, EveryCrossingOfAFineReferenceGridIsFound) {
  std::mt19937 rng(41);
  for (int c = 0; c < 4; ++c) {
    auto ts = testing::random_tmesh(rng, {.removals = 5 + c, .weights = c % 2 == 1, .jitter = 0.3});
    ASSERT_TRUE(ts.has_value());
    BezierMesh bm(*ts);
    const DirectEvaluator de(*ts);
    const ParamBox dom = bm.bounds();
    const double step = testing::max_coordinate(*ts) / 50;
    constexpr int kN = 120;
    std::vector<Point3> grid((kN + 1) * (kN + 1));
    for (int j = 0; j <= kN; ++j)
      for (int i = 0; i <= kN; ++i)
        grid[static_cast<std::size_t>(i + (kN + 1) * j)] =
            de.point({i == kN ? dom.s1 : dom.s0 + dom.width() * i / kN,
                      j == kN ? dom.t1 : dom.t0 + dom.height() * j / kN});
    for (const Plane& pl : {plane_x(1.3), Plane{{0.4, -0.7, 0.6}, 0.35}, plane_z(0.1)}) {
      const auto br = plane_section(bm, pl, {.max_step = step});
      std::vector<Point3> pts;
      for (const SectionBranch& b : br)
        for (const SectionPoint& sp : b.points) pts.push_back(sp.p);
      auto f = [&](const Point3& p) { return dot(pl.n, p.as_vec()) - pl.d; };
      int crossings = 0;
      for (int j = 0; j <= kN; ++j)
        for (int i = 0; i <= kN; ++i)
          for (int d = 0; d < 2; ++d) {
            const int i1 = i + (d == 0), j1 = j + (d == 1);
            if (i1 > kN || j1 > kN) continue;
            const Point3& a = grid[static_cast<std::size_t>(i + (kN + 1) * j)];
            const Point3& b = grid[static_cast<std::size_t>(i1 + (kN + 1) * j1)];
            const double fa = f(a), fb = f(b);
            if ((fa < 0) == (fb < 0) || fa == 0 || fb == 0) continue;
            ++crossings;
            const Point3 x = a + (b - a) * (fa / (fa - fb));
            double nearest = 1e300;
            for (const Point3& q : pts) nearest = std::min(nearest, distance(q, x));
            EXPECT_LE(nearest, distance(a, b) + step)
                << "case " << c << ": the crossing between grid nodes (" << i << ", " << j
                << ") and (" << i1 << ", " << j1 << ") has no section point near it";
          }
      EXPECT_GT(crossings, 20) << "case " << c;
    }
  }
}

// Line integrals along the exact curve: the length of a Wigley station and the area under the
// waterline z = c, y dx, against the closed forms (spectral in the Gauss order).
TEST(Sections, IntegrateAlongIsExact) {
  const Wigley w{10, 1.2, 0.6, 0.8};
  const TSpline ts = testing::wigley_surface(w, 2, 2);
  BezierMesh bm(ts);
  SurfaceEvaluator ev(bm);
  const double z = 0.45;
  const auto br = plane_section(bm, plane_z(z));
  ASSERT_EQ(br.size(), 1u);
  const double area = std::abs(integrate_along(
      ev, plane_z(z), br[0], [](const Point3& p, const Vec3& dp) { return p.y * dp.x; }));
  const double g = 1 - std::pow((z - w.T) / w.T, 2);
  EXPECT_NEAR(area, w.B / 2 * g * 2 * w.L / 3, 1e-12 * w.L);
  // The extreme breadth on the waterline is at x = 0, an interior point of the patch.
  const SectionPoint e = extreme_point(ev, plane_z(z), br[0], {0, 1, 0});
  EXPECT_NEAR(e.p.y, w.B / 2 * g, 1e-14);
  EXPECT_NEAR(e.p.x, 0, 1e-7);
}

}  // namespace
}  // namespace loftsman
