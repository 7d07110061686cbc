// One notion of a surface's parameter domain: `info` (table and JSON), `eval` and the exact NURBS
// conversion agree on it, and for a NURBS it is the standard [u_3, u_(n+1)] x [v_3, v_(m+1)],
// also when the NURBS is unclamped or the T-spline has floating (phantom) ends.

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "loftsman/basis/bspline.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io/json_io.h"
#include "loftsman/knots/builders.h"
#include "support/cli_fixture.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

using testing::Cli;
using testing::quote;
using testing::Result;

TensorGrid grid(int nu, int nv, std::vector<double> u, std::vector<double> v) {
  return testing::wavy_grid(nu, nv, std::move(u), std::move(v));
}

// The NURBS at (u, v) by its tensor-product basis functions: the independent reference.
Point3 nurbs_point(const TensorGrid& g, double u, double v) {
  Point3 p;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      std::array<double, 5> ku, kv;
      for (int a = 0; a < 5; ++a) {
        ku[a] = g.u_knots[i + a];
        kv[a] = g.v_knots[j + a];
      }
      // At the closed upper end of the domain, the piece below.
      const Side side_u = u == g.u_knots[g.nu] ? Side::kBelow : Side::kAbove;
      const Side side_v = v == g.v_knots[g.nv] ? Side::kBelow : Side::kAbove;
      const double b = cubic_basis(ku, u, side_u).f * cubic_basis(kv, v, side_v).f;
      const Point3& c = g.points[i + g.nu * j];
      p = p + Vec3(b * c.x, b * c.y, b * c.z);
    }
  return p;
}

// A number as `info` prints it: the shortest form that reads back the same.
std::string shortest(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

class DomainCli : public Cli {
 protected:
  std::string write(const TensorGrid& g) const {
    Model m;
    m.name = std::string("grid");
    m.surfaces.push_back({std::string("sheet"), tspline_from_tensor_grid(g)});
    const std::string p = path("grid.tspline.json");
    write_model(m, p);
    return p;
  }

  // info's domain (JSON), eval's acceptance of its corners and refusal just outside, and the
  // exact NURBS conversion's domain all equal `want`; eval at the corners is the NURBS there.
  void expect_domain(const TensorGrid& g, const ParamBox& want) const {
    const std::string file = write(g);
    const Result info = run("info --json " + quote(file));
    ASSERT_EQ(info.code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    const auto& d = j["surfaces"][0]["domain"];
    EXPECT_EQ(d["s"][0].get<double>(), want.s0);
    EXPECT_EQ(d["s"][1].get<double>(), want.s1);
    EXPECT_EQ(d["t"][0].get<double>(), want.t0);
    EXPECT_EQ(d["t"][1].get<double>(), want.t1);

    const Result table = run("info " + quote(file));
    ASSERT_EQ(table.code, 0) << table.err;
    auto range = [](double a, double b) {
      std::string r(1, '[');
      r.append(shortest(a)).append(", ").append(shortest(b)).push_back(']');
      return r;
    };
    EXPECT_NE(table.out.find(range(want.s0, want.s1)), std::string::npos) << table.out;
    EXPECT_NE(table.out.find(range(want.t0, want.t1)), std::string::npos) << table.out;

    const Result corners = run("eval " + quote(file) + " --grid 2");
    ASSERT_EQ(corners.code, 0) << corners.err;
    std::istringstream in(corners.out);
    for (const Param c : {Param{want.s0, want.t0}, Param{want.s1, want.t0}, Param{want.s0, want.t1},
                          Param{want.s1, want.t1}}) {
      double x, y, z, nx, ny, nz;
      ASSERT_TRUE(in >> x >> y >> z >> nx >> ny >> nz);
      EXPECT_LE(distance({x, y, z}, nurbs_point(g, c.s, c.t)), 1e-13)
          << "(" << c.s << ", " << c.t << ")";
    }
    const double below = want.s0 - 0.25 * (want.s1 - want.s0);
    const Result outside = run("eval " + quote(file) + " --params -",
                               shortest(below) + " " + shortest(want.t0) + "\n");
    EXPECT_EQ(outside.code, 1);
    EXPECT_NE(outside.err.find("outside the domain"), std::string::npos) << outside.err;

    const auto patches = to_nurbs(tspline_from_tensor_grid(g));
    ASSERT_EQ(patches.size(), 1u);
    EXPECT_EQ(patches[0].domain, want);
  }
};

TEST_F(DomainCli, UnclampedNurbsHasTheStandardDomainEverywhere) {
  // Knots 0..8 in u (5 points) and 0..7 in v (4 points): the domain is [u_3, u_5] x [v_3, v_4].
  expect_domain(grid(5, 4, {0, 1, 2, 3, 4, 5, 6, 7, 8}, {0, 1, 2, 3, 4, 5, 6, 7}), {3, 5, 3, 4});
}

TEST_F(DomainCli, PhantomEndsOnA4x4BSplineGiveTheMiddleFace) {
  // Vertices at 0, 0.5, 1, 1.5 with phantom intervals (0.5, 0.5): knots -1 .. 2.5, domain
  // [u_3, u_4] = [0.5, 1] in both directions.
  const std::vector<double> k{-1, -0.5, 0, 0.5, 1, 1.5, 2, 2.5};
  expect_domain(grid(4, 4, k, k), {0.5, 1, 0.5, 1});
}

TEST_F(DomainCli, ClampedNurbsDomainIsItsKnotRange) {
  expect_domain(grid(5, 4, {0, 0, 0, 0, 1, 2.5, 2.5, 2.5, 2.5}, {0, 0, 0, 0, 2, 2, 2, 2}),
                {0, 2.5, 0, 2});
}

}  // namespace
}  // namespace loftsman
