// A model whose surface has a star point, through the built binary: it validates with the
// star-point warning, tessellates watertight to OBJ, cuts in plane sections (with (s, t) left
// blank: no global chart), and IGES/STEP export, which needs a chart today, is refused with one
// line that says why (exit 1) instead of crashing. A star point that breaks its preconditions is
// an error naming what to do.

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "loftsman/io/json_io.h"
#include "support/cli_fixture.h"
#include "support/star_net.h"

namespace loftsman {
namespace {

using testing::Cli;
using testing::quote;
using testing::Result;

class StarCli : public Cli {
 protected:
  std::string write(const TSpline& ts) const {
    Model m;
    m.name = "star";
    m.surfaces.push_back({"bump", ts});
    const std::string p = path("star.tspline.json");
    write_model(m, p);
    return p;
  }
};

TEST_F(StarCli, ValidatesExportsAMeshAndCutsSections) {
  const std::string file = write(testing::make_star_net(5, true).ts);
  Result r = run("validate " + quote(file));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE((r.out + r.err).find("star-point"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("valid (0 errors, 1 warning)"), std::string::npos) << r.out;

  r = run("export " + quote(file) + " -o " + quote(path("star.obj")));
  ASSERT_EQ(r.code, 0) << r.err;
  // Watertight: every edge of the OBJ's triangles is used twice, or once on the outline.
  std::istringstream obj(testing::slurp(path("star.obj")));
  std::map<std::pair<int, int>, int> uses;
  std::string line;
  while (std::getline(obj, line)) {
    if (line.rfind("f ", 0) != 0) continue;
    std::istringstream f(line.substr(2));
    int v[3];
    for (int& x : v) {
      std::string tok;
      f >> tok;
      x = std::stoi(tok);
    }
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(v[k], v[(k + 1) % 3])];
  }
  ASSERT_FALSE(uses.empty());
  std::size_t once = 0;
  for (const auto& [edge, n] : uses) {
    EXPECT_LE(n, 2);
    once += n == 1;
  }
  EXPECT_GT(once, 0u);
  EXPECT_LT(once, uses.size() / 10);  // only the outline

  r = run("sections " + quote(file) + " --z 0.1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = testing::lines_of(r.out);
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows[0], "plane,branch,surface,mirrored,closed,point,x,y,z,s,t");
  EXPECT_TRUE(rows[1].ends_with(",,")) << rows[1];  // no (s, t) without a chart

  for (const char* cad : {"star.igs", "star.step"}) {
    r = run("export " + quote(file) + " -o " + quote(path(cad)));
    EXPECT_EQ(r.code, 1) << cad;
    EXPECT_NE(r.err.find("star point"), std::string::npos) << r.err;
    EXPECT_EQ(testing::lines_of(r.err).size(), 1u) << r.err;
  }
}

TEST_F(StarCli, ABrokenPreconditionIsAnError) {
  const std::string file = write(testing::make_star_net(6, false, 6, 7, [](int k, int i, double d) {
                                   return k == 1 && i == 0 ? 1.5 : d;
                                 }).ts);
  const Result r = run("validate " + quote(file));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE((r.out + r.err).find("star-region"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("unequal knot intervals"), std::string::npos) << r.out << r.err;
}

}  // namespace
}  // namespace loftsman
