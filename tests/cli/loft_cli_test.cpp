// `loftsman loft` end to end on the binary: curves from a JSON file lofted exactly.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "loftsman/eval/evaluator.h"
#include "loftsman/io/json_io.h"
#include "support/cli_fixture.h"

namespace loftsman::testing {
namespace {

// Three stations of a hull-like shape, each with its own interior knots.
std::string curves_json() {
  return R"({"units": "m", "curves": [
    {"knots": [0, 0, 0, 0, 0.5, 1, 1, 1, 1],
     "points": [[0, 0, 0], [0, 0.5, 0.05], [0, 1, 0.4], [0, 1.1, 0.9], [0, 1.1, 1.5]]},
    {"knots": [0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1],
     "points": [[2, 0, -0.1], [2, 0.7, 0], [2, 1.3, 0.3], [2, 1.5, 0.8], [2, 1.5, 1.2], [2, 1.5, 1.6]]},
    {"knots": [0, 0, 0, 0, 0.6, 1, 1, 1, 1],
     "points": [[4, 0, 0], [4, 0.4, 0.1], [4, 0.9, 0.5], [4, 1.0, 1.0], [4, 1.0, 1.6]]}]})";
}

TEST_F(Cli, LoftThroughCurvesWithTheirOwnKnots) {
  const std::string in = path("curves.json"), out = path("loft.tspline.json");
  std::ofstream(in) << curves_json();
  const Result r = run("loft " + quote(in) + " -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.out, m, std::regex("lofted 3 curves \\(16 control points\\): ([0-9]+) T-spline")))
      << r.out;
  EXPECT_EQ(std::stoul(m[1]), 32u);  // two rows a curve
  const Model model = read_model(out);
  ASSERT_EQ(model.surfaces.size(), 1u);
  EXPECT_EQ(model.units, "m");
  // The first curve is the surface's t = t0 edge: its end points are the surface's corners.
  const DirectEvaluator ev(model.surfaces[0].surface);
  const ParamBox b = ev.bounds();
  EXPECT_LE(distance(ev.point({b.s0, b.t0}), Point3{0, 0, 0}), 1e-12);
  EXPECT_LE(distance(ev.point({b.s1, b.t0}), Point3{0, 1.1, 1.5}), 1e-12);
  EXPECT_LE(distance(ev.point({b.s1, b.t1}), Point3{4, 1.0, 1.6}), 1e-12);
}

TEST_F(Cli, LoftNamesTheBadPartOfTheCurvesFile) {
  const std::string in = path("bad.json");
  std::string j = curves_json();
  j.replace(j.find("[2, 1.3, 0.3]"), 13, "[2, 1.3]");
  std::ofstream(in) << j;
  const Result r = run("loft " + quote(in) + " -o " + quote(path("x.json")));
  expect_one_line_error(r, in);
  EXPECT_NE(r.err.find("/curves/1/points/2"), std::string::npos) << r.err;
  // Too few knots for the points: the loft's own check, with the curve named.
  j = curves_json();
  j.replace(j.find("0, 0, 0, 0, 0.3, 0.7,"), 21, "0, 0, 0, 0, 0.3,");
  std::ofstream(in) << j;
  const Result k = run("loft " + quote(in) + " -o " + quote(path("x.json")));
  expect_one_line_error(k, in);
  EXPECT_FALSE(std::filesystem::exists(path("x.json")));
}

// A key twice in one object, JSON that does not parse, and a directory: one line naming the file
// (and the line or the key), never a library's own message.
TEST_F(Cli, LoftRefusesDuplicateKeysBadJsonAndDirectories) {
  const std::string in = path("dup.json");
  std::string j = curves_json();
  j.replace(j.find("{"), 1, "{\"params\": [0, 1], \"params\": [0, 1],");
  std::ofstream(in) << j;
  const Result d = run("loft " + quote(in) + " -o " + quote(path("x.json")));
  expect_one_line_error(d, in);
  EXPECT_NE(d.err.find("\"params\" appears twice"), std::string::npos) << d.err;
  std::ofstream(in) << "{\"curves\": [";
  const Result b = run("loft " + quote(in) + " -o " + quote(path("x.json")));
  expect_one_line_error(b, in);
  EXPECT_NE(b.err.find("invalid JSON"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find("json.exception"), std::string::npos) << b.err;
  const Result dir = run("loft " + quote(dir_.string()) + " -o " + quote(path("x.json")));
  expect_one_line_error(dir, dir_.string());
  EXPECT_NE(dir.err.find("is a directory"), std::string::npos) << dir.err;
  EXPECT_FALSE(std::filesystem::exists(path("x.json")));
}

}  // namespace
}  // namespace loftsman::testing
