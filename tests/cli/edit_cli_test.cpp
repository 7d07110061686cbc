// End-to-end tests of the editing commands (move, refine, extrude, delete, crease, merge) on the
// built binary: exit codes, what they print, and what they write.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <regex>

#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/delete.h"
#include "support/cli_fixture.h"

namespace loftsman {
namespace {

using testing::Cli;
using testing::expect_one_line_error;
using testing::expect_usage_error;
using testing::quote;
using testing::Result;
namespace fs = std::filesystem;

const TSpline& hull_of(const Model& m) {
  return m.surfaces.front().surface;
}

std::size_t nurbs_points(const TSpline& ts) {
  std::size_t n = 0;
  for (const NurbsPatch& p : to_nurbs(ts)) n += p.n_control_points();
  return n;
}

// The vertex of the surface at knot coordinates p.
VertexId vertex_at(const TSpline& ts, Param p) {
  for (std::size_t v = 0; v < ts.n_control_points(); ++v)
    if (ts.parameterization().param(VertexId(v)) == p) return VertexId(v);
  return {};
}

double max_deviation(const TSpline& a, const TSpline& b) {
  const DirectEvaluator ea(a), eb(b);
  double d = 0;
  for (int i = 0; i <= 30; ++i)
    for (int j = 0; j <= 30; ++j)
      d = std::max(d, distance(ea.point({i / 30.0, j / 30.0}), eb.point({i / 30.0, j / 30.0})));
  return d;
}

TEST_F(Cli, RefinePrintsTheEconomyAndWritesAnExactRefinement) {
  const std::string model = demo_file(), out = path("refined.tspline.json");
  const Result r = run("refine " + quote(model) +
                       " --surface hull --face 0.3 0.55 --analysis-suitable -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const Model before = read_model(model), after = read_model(out);
  const std::size_t n0 = hull_of(before).n_control_points(), n1 = hull_of(after).n_control_points();
  EXPECT_GT(n1, n0);
  EXPECT_NE(r.out.find("refined 'hull' exactly"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("control points " + std::to_string(n0) + " -> " + std::to_string(n1) +
                       " (as NURBS: " + std::to_string(nurbs_points(hull_of(after)))),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("analysis-suitable yes"), std::string::npos) << r.out;
  EXPECT_TRUE(is_valid(validate(hull_of(after))));
  EXPECT_LE(max_deviation(hull_of(before), hull_of(after)), 1e-12 * 12);
}

// Beside the chine's end the rows asked for are lengthened, and the output says so; the refused
// line names the point and the knot value.
TEST_F(Cli, RefineSaysWhichRowsItLengthened) {
  const std::string model = demo_file(), out = path("lengthened.tspline.json");
  const Result r =
      run("refine " + quote(model) +
          " --surface hull --face 0.48756901758052262 0.27270585709540607 -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("lengthened the row s=0.48756"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zero everywhere"), std::string::npos) << r.out;
  EXPECT_TRUE(is_valid(validate(hull_of(read_model(out)))));
  EXPECT_LE(max_deviation(hull_of(read_model(model)), hull_of(read_model(out))), 1e-12 * 12);
  const Result bad = run("refine " + quote(model) + " --surface hull --line s=0.61 --range 0.45 " +
                         "0.9 -o " + quote(path("x.json")));
  expect_one_line_error(bad, model);
  EXPECT_NE(bad.err.find("five t-knots are all 0.375"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(Cli, DeleteExactOnlyWhatCarriesNoShape) {
  const std::string model = demo_file(), refined = path("r.tspline.json");
  ASSERT_EQ(
      run("refine " + quote(model) + " --surface hull --face 0.3 0.3 -o " + quote(refined)).code,
      0);
  const TSpline ts = hull_of(read_model(refined));
  const std::size_t n0 = hull_of(read_model(model)).n_control_points();
  // Of the points the refinement added, one whose removal leaves a mesh that still carries the
  // surface (not every one does: the rules forced points around the cross).
  VertexId centre;
  for (std::size_t v = n0; v < ts.n_control_points() && !centre.is_valid(); ++v)
    if (check_delete(ts, VertexId(v), {.mode = DeleteOptions::Mode::kExact}).empty())
      centre = VertexId(v);
  ASSERT_TRUE(centre.is_valid());
  const std::string out = path("d.tspline.json");
  const Result ok = run("delete " + quote(refined) + " --surface hull --vertex " +
                        std::to_string(centre.idx()) + " --exact -o " + quote(out));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("surface unchanged (exact delete)"), std::string::npos) << ok.out;
  EXPECT_LE(max_deviation(ts, hull_of(read_model(out))), 1e-11 * 12);
  // An original interior point carries shape: refused in exact mode, nothing written.
  const VertexId keep = vertex_at(ts, {0.75, 0.5});
  ASSERT_TRUE(keep.is_valid());
  const Result no = run("delete " + quote(refined) + " --surface hull --vertex " +
                        std::to_string(keep.idx()) + " --exact -o " + quote(path("no.json")));
  expect_one_line_error(no, refined);
  EXPECT_NE(no.err.find("carries shape"), std::string::npos) << no.err;
  EXPECT_FALSE(fs::exists(path("no.json")));
  // The designer's delete goes ahead and says how far the surface moved.
  const Result d = run("delete " + quote(refined) + " --surface hull --vertex " +
                       std::to_string(keep.idx()) + " -o " + quote(path("dd.json")));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("surface changed by up to"), std::string::npos) << d.out;
}

// A delete that the rules make take more points with it lists exactly those, space-separated,
// also when the deleted point comes first among the removed ones.
TEST_F(Cli, DeleteListsThePointsTheRulesForceOut) {
  const std::string model = demo_file();
  const TSpline ts = hull_of(read_model(model));
  int checked = 0, first = 0;
  for (std::size_t v = 0; v < ts.n_control_points() && checked < 4; ++v) {
    if (!check_delete(ts, VertexId(v)).empty()) continue;
    DeleteReport rep;
    delete_point(ts, VertexId(v), {}, &rep);
    if (rep.removed.size() < 2 || (checked >= 2 && rep.removed.front() != VertexId(v))) continue;
    std::string list;
    for (VertexId x : rep.removed)
      if (x != VertexId(v)) {
        if (!list.empty()) list += ' ';
        list += std::to_string(x.idx());
      }
    const Result r = run("delete " + quote(model) + " --surface hull --vertex " +
                         std::to_string(v) + " -o " + quote(path("f.tspline.json")));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(" and " + std::to_string(rep.removed.size() - 1) +
                         " the rules forced out (" + list + ");"),
              std::string::npos)
        << r.out;
    ++checked;
    first += rep.removed.front() == VertexId(v);
  }
  EXPECT_GE(checked, 2);
  EXPECT_GE(first, 1);
}

TEST_F(Cli, MoveByAndTo) {
  const std::string model = demo_file(), out = path("m.tspline.json");
  const Point3 p0 = hull_of(read_model(model)).point(VertexId(40u));
  ASSERT_EQ(
      run("move " + quote(model) + " --surface hull --vertex 40 --by 0 0.5 0 -o " + quote(out))
          .code,
      0);
  EXPECT_EQ(hull_of(read_model(out)).point(VertexId(40u)), (Point3{p0.x, p0.y + 0.5, p0.z}));
  ASSERT_EQ(run("move " + quote(out) + " --surface hull --vertex 40 --to 1 2 3").code,
            0);  // in place
  EXPECT_EQ(hull_of(read_model(out)).point(VertexId(40u)), (Point3{1, 2, 3}));
  expect_one_line_error(run("move " + quote(out) + " --surface hull --vertex 99999 --by 0 0 1"),
                        out);
  expect_usage_error(
      run("move " + quote(out) + " --surface hull --vertex 3"));  // neither --by nor --to
}

TEST_F(Cli, CreaseAndRemoveIt) {
  const std::string model = demo_file(), out = path("c.tspline.json");
  const TSpline ts = hull_of(read_model(model));
  std::string chain;
  for (double s : {0.5, 0.625, 0.75}) {
    const VertexId v = vertex_at(ts, {s, 0.625});
    ASSERT_TRUE(v.is_valid()) << s;
    chain += " " + std::to_string(v.idx());
  }
  const Result r =
      run("crease " + quote(model) + " --surface hull --vertices" + chain + " -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("knot multiplicity 1 -> 3"), std::string::npos) << r.out;
  EXPECT_LE(max_deviation(ts, hull_of(read_model(out))), 1e-12 * 12);
  const std::size_t creased = hull_of(read_model(out)).n_control_points();
  const Result back =
      run("crease " + quote(out) + " --surface hull --vertices" + chain + " --remove");
  ASSERT_EQ(back.code, 0) << back.err;
  EXPECT_NE(back.out.find("surface unchanged"), std::string::npos) << back.out;
  const TSpline uncreased = hull_of(read_model(out));
  EXPECT_LT(uncreased.n_control_points(), creased);  // its rows went (points the rules forced stay)
  EXPECT_LE(max_deviation(ts, uncreased), 1e-11 * 12);
  // Not a chain along one knot line.
  expect_one_line_error(run("crease " + quote(model) + " --surface hull --vertices 0 77"), model);
}

TEST_F(Cli, MergeTwoSheetsAlongASeam) {
  auto sheet = [&](double x0, const std::string& name) {
    std::vector<std::array<int, 2>> ij;
    FaceList fl =
        face_list_from_index_lines(full_grid_lines({0, 0, 1, 2, 3, 4, 4}, {0, 0, 1, 2, 3, 3}), &ij);
    for (std::size_t v = 0; v < fl.points.size(); ++v) {
      const double x = x0 + ij[v][0], y = ij[v][1];
      fl.points[v] = {x, y, 0.1 * x * y};
    }
    Model m;
    m.name = name;
    m.surfaces.push_back({name, tspline_from_face_list(fl)});
    const std::string p = path(name + ".tspline.json");
    write_model(m, p);
    return p;
  };
  const std::string a = sheet(0, "a"), b = sheet(6, "b"), out = path("ab.tspline.json");
  const Result r =
      run("merge " + quote(a) + " " + quote(b) + " --side-a s_max --side-b s_min -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("shared seam points"), std::string::npos) << r.out;
  const TSpline merged = hull_of(read_model(out));
  EXPECT_TRUE(is_valid(validate(merged)));
  EXPECT_EQ(merged.n_control_points(), 2 * 42u - 6u);  // 7 x 6 each, one seam column of 6 shared
  // The wrong sides do not meet: refused with the reason, nothing written.
  const Result bad = run("merge " + quote(a) + " " + quote(b) +
                         " --side-a s_min --side-b s_min -o " + quote(path("x.json")));
  expect_one_line_error(bad, a);
  EXPECT_FALSE(fs::exists(path("x.json")));
  expect_usage_error(run("merge " + quote(a) + " -o " + quote(out)));
}

// Three faces of a cube round its corner, as the three surfaces of one model, joined with --join:
// one surface with a valence-3 star point; a part that is not there is a one-line error, a
// malformed join or --join with the two-surface options a usage error.
TEST_F(Cli, MergeJoinsThreeSurfacesRoundACornerIntoOneWithAStarPoint) {
  auto square = [](const std::function<Point3(double, double)>& f) {
    TensorGrid g;
    g.nu = g.nv = 4;
    g.u_knots = g.v_knots = {0, 0, 0, 0, 1, 1, 1, 1};
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) g.points.push_back(f(i / 3.0, j / 3.0));
    return tspline_from_tensor_grid(g);
  };
  Model m;
  m.name = "cube corner";
  m.surfaces.push_back({"y0", square([](double s, double t) { return Point3{1 - s, 0, t}; })});
  m.surfaces.push_back({"x0", square([](double s, double t) { return Point3{0, s, t}; })});
  m.surfaces.push_back({"z0", square([](double s, double t) { return Point3{t, s, 0}; })});
  const std::string in = path("corner.tspline.json"), out = path("joined.tspline.json");
  write_model(m, in);
  const std::string joins = " --join 1:s_max:2:s_min --join 1:t_min:3:s_min --join 2:t_min:3:t_min";
  const Result r = run("merge " + quote(in) + joins + " -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("joined 3 surfaces (1 'y0', 2 'x0', 3 'z0') along 3 seams, C2; star "
                       "points: 1 of valence 3"),
            std::string::npos)
      << r.out;
  const TSpline joined = hull_of(read_model(out));
  EXPECT_TRUE(is_valid(validate(joined)));
  EXPECT_TRUE(joined.mesh().has_star_points());
  const Result info = run("info " + quote(out));
  EXPECT_TRUE(std::regex_search(info.out, std::regex("star points +1\\n"))) << info.out;

  expect_one_line_error(run("merge " + quote(in) + " --join 1:s_max:4:s_min -o " + quote(out)), in);
  const Result gap = run("merge " + quote(in) + " --join 1:s_min:2:s_min --join 1:t_min:3:s_min " +
                         "--join 2:t_min:3:t_min -o " + quote(path("x.json")));
  expect_one_line_error(gap, in);
  EXPECT_NE(gap.err.find("do not meet"), std::string::npos) << gap.err;
  EXPECT_FALSE(fs::exists(path("x.json")));
  expect_usage_error(run("merge " + quote(in) + " --join 1:s_max:2 -o " + quote(out)));
  expect_usage_error(run("merge " + quote(in) + joins + " --c2 -o " + quote(out)));
}

TEST_F(Cli, ControlPointEconomyOnTheS60Nurbs) {
  // The s60 hull (three NURBS faces from ../shared/data) imported exactly, then edited locally: a
  // point inside a face costs the T-spline 5 control points and the NURBS that represents the same
  // surface whole rows; a partial chine costs 10 against 36. The printed counts are the ones the
  // exact conversion gives.
  const std::string model = path("s60.tspline.json");
  ASSERT_EQ(run("import " + quote(std::string(LOFTSMAN_SHARED_DATA) + "/nurbs/s60.igs") + " -o " +
                quote(model))
                .code,
            0);
  const Model m = read_model(model);
  const TSpline face = m.surface("face_1").surface;
  ASSERT_EQ(face.n_control_points(), 972u);
  ASSERT_EQ(nurbs_points(face), 972u);
  const std::string refined = path("s60-refined.tspline.json");
  const Result r =
      run("refine " + quote(model) + " --surface face_1 --face 0.5 0.5 -o " + quote(refined));
  ASSERT_EQ(r.code, 0) << r.err;
  const TSpline after = read_model(refined).surface("face_1").surface;
  const std::size_t t_added = after.n_control_points() - 972, n_added = nurbs_points(after) - 972;
  std::printf("s60 face_1, a point inside a face: T-spline +%zu, NURBS +%zu\n", t_added, n_added);
  EXPECT_EQ(t_added, 5u);
  EXPECT_GT(n_added, 10 * t_added);
  EXPECT_NE(r.out.find("control points 972 -> " + std::to_string(after.n_control_points()) +
                       " (as NURBS: " + std::to_string(nurbs_points(after)) + ","),
            std::string::npos)
      << r.out;
  std::string chain;
  for (int i = 5; i <= 9; ++i) chain += " " + std::to_string(i + 18 * 20);
  const std::string creased = path("s60-chine.tspline.json");
  const Result c = run("crease " + quote(model) + " --surface face_1 --vertices" + chain + " -o " +
                       quote(creased));
  ASSERT_EQ(c.code, 0) << c.err;
  const TSpline chine = read_model(creased).surface("face_1").surface;
  std::printf("s60 face_1, a partial chine: T-spline +%zu, NURBS +%zu\n",
              chine.n_control_points() - 972, nurbs_points(chine) - 972);
  EXPECT_LT(chine.n_control_points() - 972, nurbs_points(chine) - 972);
}

TEST_F(Cli, ExtrudeMakesStarPointsAndRefusesWithAReason) {
  const std::string model = demo_file(), out = path("extruded.tspline.json");
  const Result r =
      run("extrude " + quote(model) + " --surface hull --faces 60 --distance 0.2 -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("star points: 4 of valence 3, 4 of valence 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("analysis-suitable n/a (star points)"), std::string::npos) << r.out;
  const Model extruded = read_model(out);
  const TSpline& hull = hull_of(extruded);
  EXPECT_TRUE(is_valid(validate(hull)));
  int stars = 0;
  for (std::size_t v = 0; v < hull.n_control_points(); ++v)
    stars += hull.mesh().is_star(VertexId(v));
  EXPECT_EQ(stars, 8);
  // The result exports as one sewn shell.
  const Result step = run("export " + quote(out) + " --surface hull -o " + quote(path("e.step")));
  ASSERT_EQ(step.code, 0) << step.err;
  EXPECT_NE(step.out.find("1 sewn shell"), std::string::npos) << step.out;
  // Refusals: a face that does not exist (also past 2^32), a face on the outline, no
  // displacement (usage).
  expect_one_line_error(
      run("extrude " + quote(model) + " --surface hull --faces 4294967356 --by 0 0 1"), model);
  expect_one_line_error(
      run("extrude " + quote(model) + " --surface hull --faces 40 --distance 0.2 -o " +
          quote(path("x.tspline.json"))),
      model);
  // The whole top extrudes again (its corners carry their grid); one face of it does not.
  const std::string key = "lifted faces (extrude them again with --faces):";
  const std::size_t at = r.out.find(key);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string top = r.out.substr(at + key.size(), r.out.find('\n', at) - at - key.size());
  const Result again = run("extrude " + quote(out) + " --surface hull --faces" + top +
                           " --by 0 0.1 0 -o " + quote(path("twice.tspline.json")));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("star points: 4 of valence 3, 4 of valence 5"), std::string::npos)
      << again.out;
  const std::string first = top.substr(0, top.find(' ', 1));
  expect_one_line_error(run("extrude " + quote(out) + " --surface hull --faces" + first +
                            " --by 0 0.1 0 -o " + quote(path("y.tspline.json"))),
                        out);
  expect_usage_error(run("extrude " + quote(model) + " --surface hull --faces 60"));
}

}  // namespace
}  // namespace loftsman
