// End-to-end tests of the `loftsman` command line: the built binary is run with std::system in a
// temporary directory, and its exit code, stdout and stderr are checked.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/examples/catamaran.h"
#include "loftsman/examples/demo_hull.h"
#include "loftsman/io/json_io.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"
#include "support/cli_fixture.h"

namespace fs = std::filesystem;
using namespace loftsman;

namespace {

using namespace loftsman::testing;

// -- help and usage -------------------------------------------------------------------------------

TEST_F(Cli, HelpOnToolAndEverySubcommand) {
  const Result top = run("--help");
  EXPECT_EQ(top.code, 0);
  for (const char* cmd : {"info", "validate", "eval", "demo"})
    EXPECT_NE(top.out.find(cmd), std::string::npos) << "tool help does not list " << cmd;
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"info", {"MODEL", "--json"}},
      {"validate", {"MODEL"}},
      {"eval", {"MODEL", "--surface", "--params", "--grid"}},
      {"demo", {"--output", "loftsman-demo"}}};
  for (const auto& [cmd, words] : expected) {
    const Result r = run(cmd + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_TRUE(r.err.empty()) << cmd << ": " << r.err;
    for (const std::string& w : words)
      EXPECT_NE(r.out.find(w), std::string::npos) << cmd << " help lacks " << w;
  }
}

TEST_F(Cli, UsageErrorsExitTwo) {
  expect_usage_error(run(""));                                    // no command
  expect_usage_error(run("frobnicate"));                          // unknown command
  expect_usage_error(run("info"));                                // missing MODEL
  expect_usage_error(run("info --bogus " + quote(demo_file())));  // unknown flag
  expect_usage_error(run("eval " + quote(demo_file())));          // neither --params nor --grid
  expect_usage_error(run("eval " + quote(demo_file()) + " --grid 3 --params -"));  // both
  expect_usage_error(run("eval " + quote(demo_file()) + " --grid 1"));             // N < 2
  expect_usage_error(run("eval " + quote(demo_file()) + " --grid many"));
}

TEST_F(Cli, UnknownFlagNamesTheFlag) {
  const Result r = run("validate --frob " + quote(demo_file()));
  expect_usage_error(r);
  EXPECT_NE(r.err.find("--frob"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownCommandNamesTheCommands) {
  const Result r = run("frobnicate");
  expect_usage_error(r);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("validate"), std::string::npos) << r.err;
}

// -- one-line errors on bad input -----------------------------------------------------------------

TEST_F(Cli, MissingFileIsOneLineError) {
  const std::string missing = path("no-such-model.tspline.json");
  for (const std::string cmd : {"info", "validate", "eval"}) {
    const Result r = run(cmd + " " + quote(missing) + (cmd == "eval" ? " --grid 2" : ""));
    expect_one_line_error(r, missing);
    EXPECT_TRUE(r.out.empty()) << cmd << ": " << r.out;
  }
}

TEST_F(Cli, MalformedJsonIsOneLineError) {
  const std::string bad = path("malformed.tspline.json");
  spit(bad, "{\n  \"format\": \"loftsman.tspline\",\n  \"version\": 1,\n  \"surfaces\": [\n");
  for (const std::string cmd : {"info", "validate", "eval"}) {
    const Result r = run(cmd + " " + quote(bad) + (cmd == "eval" ? " --grid 2" : ""));
    expect_one_line_error(r, bad);
  }
}

TEST_F(Cli, InvalidModelFailsValidateWithEveryViolation) {
  const std::string bad = invalid_file();
  Model m = read_model(bad);
  const std::vector<Violation> expected = validate(m.surfaces[0].surface);
  ASSERT_FALSE(is_valid(expected));

  const Result r = run("validate " + quote(bad));
  expect_one_line_error(r, bad);
  EXPECT_NE(r.err.find("invalid"), std::string::npos) << r.err;
  // stdout: one line per violation, "surface 'bad': <kind>: <message>".
  const auto out = lines_of(r.out);
  ASSERT_EQ(out.size(), expected.size()) << r.out;
  bool face_sum = false;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::string prefix = std::string("surface 'bad': ") +
                               (expected[i].severity == Severity::kWarning ? "warning: " : "") +
                               to_string(expected[i].kind) + ": ";
    EXPECT_EQ(out[i].rfind(prefix, 0), 0u) << out[i];
    face_sum |= expected[i].kind == ViolationKind::kFaceSum;
  }
  EXPECT_TRUE(face_sum) << "the broken interval must show up as a face-sum violation";
}

TEST_F(Cli, InvalidModelCannotBeEvaluated) {
  const std::string bad = invalid_file();
  expect_one_line_error(run("eval " + quote(bad) + " --grid 2"), bad);
}

TEST_F(Cli, InfoReportsInvalidModelAndSucceeds) {
  const Result r = run("info --json " + quote(invalid_file()));
  EXPECT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_GT(j["errors"].get<int>(), 0);
  EXPECT_FALSE(j["surfaces"][0]["valid"].get<bool>());
}

TEST_F(Cli, BadParamsLineNamesTheLine) {
  const std::string params = path("params.txt");
  spit(params, "# s t\n0.5 0.5\n\n0.25 zero\n");
  const Result r = run("eval " + quote(demo_file()) + " --params " + quote(params));
  expect_one_line_error(r, params + ":4:");
  EXPECT_NE(r.err.find("0.25 zero"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no partial output: " << r.out;
}

TEST_F(Cli, ParamsLineWithExtraNumberIsAnError) {
  const Result r = run("eval " + quote(demo_file()) + " --params -", "0.5 0.5\n0.1 0.2 0.3\n");
  expect_one_line_error(r, "<stdin>:2:");
}

TEST_F(Cli, ParamOutsideDomainNamesLineAndDomain) {
  const Result r = run("eval " + quote(demo_file()) + " --params -", "0.5 0.5\n1.5 0.5\n");
  expect_one_line_error(r, "<stdin>:2:");
  EXPECT_NE(r.err.find("outside the domain"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("s in [0, 1], t in [0, 1]"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(Cli, MissingParamsFileIsOneLineError) {
  const std::string params = path("none.txt");
  expect_one_line_error(run("eval " + quote(demo_file()) + " --params " + quote(params)), params);
}

TEST_F(Cli, UnknownSurfaceListsTheSurfaces) {
  const std::string f = demo_file();
  const Result r = run("eval " + quote(f) + " --surface keel --grid 2");
  expect_one_line_error(r, f);
  EXPECT_NE(r.err.find("'hull'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'deck'"), std::string::npos) << r.err;
}

// -- happy paths
// ------------------------------------------------------------------------------------

TEST_F(Cli, DemoWritesAValidModelThatReadsBack) {
  const std::string out_dir = path("nested/out");
  const Result r = run("demo -o " + quote(out_dir));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const fs::path file = fs::path(out_dir) / "demo_hull.tspline.json";
  ASSERT_TRUE(fs::exists(file));
  EXPECT_NE(r.out.find("wrote " + file.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("T-junctions"), std::string::npos) << "summary as info: " << r.out;

  const Model m = read_model(file);
  for (const SurfaceReport& rep : validate(m)) EXPECT_TRUE(is_valid(rep.violations)) << rep.surface;
  // The file is the demo model: same control points, bit for bit.
  const Model ref = make_demo_model();
  ASSERT_EQ(m.surfaces.size(), ref.surfaces.size());
  EXPECT_EQ(m.surfaces[0].surface.points(), ref.surfaces[0].surface.points());
}

TEST_F(Cli, DemoCatamaranIsOneSurfaceWithItsExportsAndReport) {
  const std::string out_dir = path("cat");
  const Result r = run("demo --variant catamaran -o " + quote(out_dir));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"catamaran.tspline.json", "catamaran.igs", "catamaran.step",
                        "catamaran.glb", "index.html", "lines.svg", "gz.svg"})
    EXPECT_TRUE(fs::exists(fs::path(out_dir) / f)) << f;
  EXPECT_NE(r.out.find("16 star points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 sewn shell"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("T-spline   NURBS (patches)"), std::string::npos) << r.out;
  const Model m = read_model(fs::path(out_dir) / "catamaran.tspline.json");
  ASSERT_EQ(m.surfaces.size(), 1u);
  EXPECT_EQ(m.surfaces[0].surface.points(), make_catamaran_model().surfaces[0].surface.points());
}

TEST_F(Cli, DemoWatercraftIsOneClosedSurfaceWithItsExportsAndReport) {
  const std::string out_dir = path("pwc");
  const Result r = run("demo --variant watercraft -o " + quote(out_dir));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"watercraft.tspline.json", "watercraft.igs", "watercraft.step",
                        "watercraft.glb", "index.html", "lines.svg", "gz.svg"})
    EXPECT_TRUE(fs::exists(fs::path(out_dir) / f)) << f;
  EXPECT_NE(r.out.find("star points                   16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 sewn shell(s), 0 free edges"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("six NURBS patches (box faces)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 star points of valence 3"), std::string::npos) << r.out;
}

TEST_F(Cli, DemoDefaultDirectoryIsLoftsmanDemo) {
  const Result r = run("demo", "", dir_.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "loftsman-demo" / "demo_hull.tspline.json"));
}

TEST_F(Cli, DemoIntoAFileIsOneLineError) {
  spit(path("occupied"), "not a directory");
  expect_one_line_error(run("demo -o " + quote(path("occupied"))), path("occupied"));
}

TEST_F(Cli, ValidateAcceptsDemo) {
  const Result r = run("validate " + quote(demo_file()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("valid (0 errors"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoJsonMatchesTheModel) {
  const std::string f = demo_file();
  const Result r = run("info --json " + quote(f));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object, nothing else
  ASSERT_TRUE(j.is_object());
  const Model m = read_model(f);
  const TSpline& ts = m.surfaces[0].surface;
  const TMesh& mesh = ts.mesh();
  std::size_t tj = 0, star = 0, boundary = 0;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    tj += mesh.is_t_junction(VertexId(v));
    star += mesh.is_star(VertexId(v));
  }
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) boundary += mesh.is_boundary(EdgeId(e));

  EXPECT_EQ(j["file"], f);
  EXPECT_EQ(j["model"], m.name);
  EXPECT_EQ(j["units"], "m");
  EXPECT_EQ(j["symmetry"], "xz");
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["errors"], 0);
  EXPECT_EQ(j["warnings"], 0);
  ASSERT_EQ(j["surfaces"].size(), 2u);
  EXPECT_EQ(j["surfaces"][1]["name"], "deck");
  EXPECT_EQ(j["surfaces"][1]["control_points"], m.surfaces[1].surface.n_control_points());
  const auto& s = j["surfaces"][0];
  EXPECT_EQ(s["name"], "hull");
  EXPECT_EQ(s["control_points"], ts.n_control_points());
  EXPECT_EQ(s["faces"], mesh.n_faces());
  EXPECT_EQ(s["edges"], mesh.n_edges());
  EXPECT_EQ(s["t_junctions"], tj);
  EXPECT_EQ(s["star_points"], star);
  EXPECT_EQ(s["boundary_edges"], boundary);
  EXPECT_GT(tj, 0u);
  const ParamBox b = DirectEvaluator(ts).bounds();
  EXPECT_EQ(s["domain"]["s"][0].get<double>(), b.s0);
  EXPECT_EQ(s["domain"]["s"][1].get<double>(), b.s1);
  EXPECT_EQ(s["domain"]["t"][0].get<double>(), b.t0);
  EXPECT_EQ(s["domain"]["t"][1].get<double>(), b.t1);
  EXPECT_EQ(s["valid"], true);
}

TEST_F(Cli, InfoTableIsAligned) {
  const Result r = run("info " + quote(demo_file()));
  ASSERT_EQ(r.code, 0) << r.err;
  const Model m = read_model(demo_file());
  const TSpline& ts = m.surfaces[0].surface;
  // Every row of the per-surface table ends at the same column, values right-aligned.
  std::vector<std::string> rows;
  for (const std::string& l : lines_of(r.out))
    for (const char* label : {"control points", "faces", "edges", "T-junctions", "star points",
                              "boundary edges", "s domain", "t domain", "validity"})
      if (l.rfind(label, 0) == 0 && l.find("  ") != std::string::npos) rows.push_back(l);
  ASSERT_EQ(rows.size(), 9u) << r.out;
  for (const std::string& row : rows) EXPECT_EQ(row.size(), rows[0].size()) << row;
  // One right-aligned column per surface: hull, then deck.
  const std::string n = std::to_string(m.surfaces[1].surface.n_control_points());
  EXPECT_EQ(rows[0].substr(rows[0].size() - n.size() - 1), " " + n) << rows[0];
  EXPECT_NE(rows[0].find(" " + std::to_string(ts.n_control_points()) + " "), std::string::npos)
      << rows[0];
}

/// Checks "x y z nx ny nz" lines: six numbers, each printed as %.17g, equal to DirectEvaluator.
void expect_eval_output(const std::string& out, const DirectEvaluator& ev,
                        const std::vector<Param>& params) {
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), params.size()) << out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::istringstream in(lines[k]);
    std::vector<std::string> tok;
    for (std::string w; in >> w;) tok.push_back(w);
    ASSERT_EQ(tok.size(), 6u) << lines[k];
    double v[6];
    for (int i = 0; i < 6; ++i) {
      v[i] = std::strtod(tok[i].c_str(), nullptr);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", v[i]);
      EXPECT_EQ(tok[i], buf) << "not printed with 17 significant digits";
    }
    const SurfacePoint sp = ev.evaluate(params[k]);
    const double want[6] = {sp.p.x, sp.p.y, sp.p.z, sp.normal.x, sp.normal.y, sp.normal.z};
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(v[i], want[i]) << "line " << k + 1 << " value " << i << " at (" << params[k].s
                               << ", " << params[k].t << ")";
  }
}

TEST_F(Cli, EvalParamsFileMatchesDirectEvaluator) {
  const std::string f = demo_file();
  const std::string params = path("params.txt");
  spit(params,
       "# stations along the keel and the sheer\n0 0\n0.5 0\n\n  0.3125 0.7  \n1 1\n0.9, 0.2\n"
       "1e-1 +0.5\n");
  const Result r = run("eval " + quote(f) + " --params " + quote(params));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Model m = read_model(f);
  expect_eval_output(r.out, DirectEvaluator(m.surfaces[0].surface),
                     {{0, 0}, {0.5, 0}, {0.3125, 0.7}, {1, 1}, {0.9, 0.2}, {0.1, 0.5}});
}

TEST_F(Cli, EvalReadsStdin) {
  const std::string f = demo_file();
  const Result r =
      run("eval " + quote(f) + " --surface hull --params -", "0.25 0.75\n0.875 0.375\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const Model m = read_model(f);
  expect_eval_output(r.out, DirectEvaluator(m.surfaces[0].surface), {{0.25, 0.75}, {0.875, 0.375}});
}

TEST_F(Cli, EvalGridRowsInTSFastestCornersIncluded) {
  const std::string f = demo_file();
  const int n = 5;
  const Result r = run("eval " + quote(f) + " --grid " + std::to_string(n));
  ASSERT_EQ(r.code, 0) << r.err;
  const Model m = read_model(f);
  const DirectEvaluator ev(m.surfaces[0].surface);
  const ParamBox b = ev.bounds();
  std::vector<Param> params;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      params.push_back({i == n - 1 ? b.s1 : b.s0 + (b.s1 - b.s0) * i / (n - 1),
                        j == n - 1 ? b.t1 : b.t0 + (b.t1 - b.t0) * j / (n - 1)});
  EXPECT_EQ(params.front(), (Param{b.s0, b.t0}));
  EXPECT_EQ(params.back(), (Param{b.s1, b.t1}));
  expect_eval_output(r.out, ev, params);
}

}  // namespace

namespace {

TEST_F(Cli, ExportWritesEveryFormat) {
  const std::string model = demo_file();
  for (const char* ext : {".igs", ".iges", ".step", ".stp", ".obj", ".stl", ".ply", ".glb"}) {
    const std::string out = path(std::string("hull") + ext);
    const Result r = run("export " + quote(model) + " -o " + quote(out));
    EXPECT_EQ(r.code, 0) << ext << ": " << r.err;
    EXPECT_TRUE(fs::exists(out)) << ext;
    EXPECT_GT(fs::file_size(out), 1000u) << ext;
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
  }
  const Result cad = run("export " + quote(model) + " -o " + quote(path("x.step")));
  // The demo as NURBS: hull 195 + deck 44, sewn along the sheer into one shell.
  EXPECT_NE(cad.out.find("239 control points"), std::string::npos) << cad.out;
  EXPECT_NE(cad.out.find("1 sewn shell(s)"), std::string::npos) << cad.out;
  EXPECT_NE(cad.out.find("units m"), std::string::npos) << cad.out;
}

// Each surface's mesh as the OBJ writes it: vertices and 0-based triangles.
struct ObjSurface {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<std::size_t, 3>> f;
};
std::map<std::string, ObjSurface> read_obj(const std::string& file) {
  std::map<std::string, ObjSurface> out;
  std::vector<std::array<double, 3>> all;
  std::ifstream in(file);
  std::string line, name;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string tag;
    is >> tag;
    if (tag == "o") {
      is >> name;
    } else if (tag == "v") {
      std::array<double, 3> p{};
      is >> p[0] >> p[1] >> p[2];
      all.push_back(p);
    } else if (tag == "f") {
      std::array<std::size_t, 3> t{};
      for (std::size_t& k : t) {
        std::string w;
        is >> w;
        k = std::stoul(w.substr(0, w.find('/'))) - 1;
      }
      out[name].f.push_back(t);
    }
  }
  for (auto& [n, s] : out) s.v = all;
  return out;
}

// The demo's half hull written whole with --mirror: twice the triangles, the centre-plane
// vertices shared (no boundary edge left on y = 0), every edge in at most two triangles, and no
// triangle of zero area (the collapsed stem's are dropped, with or without --mirror).
TEST_F(Cli, ExportMirrorWritesTheWholeHullWithoutDegenerateTriangles) {
  const std::string model = demo_file(), half = path("half.obj"), whole = path("whole.obj");
  const Result h = run("export " + quote(model) + " --tolerance 0.002 -o " + quote(half));
  const Result w = run("export " + quote(model) + " --tolerance 0.002 --mirror -o " + quote(whole));
  ASSERT_EQ(h.code, 0) << h.err;
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_NE(w.out.find("mirrored in y = 0"), std::string::npos) << w.out;
  const auto hs = read_obj(half), ws = read_obj(whole);
  for (const char* name : {"hull", "deck"}) {
    ASSERT_TRUE(hs.count(name) && ws.count(name)) << name;
    const ObjSurface &a = hs.at(name), &b = ws.at(name);
    EXPECT_EQ(b.f.size(), 2 * a.f.size()) << name;
    std::map<std::pair<std::size_t, std::size_t>, int> uses;
    for (const auto& t : b.f) {
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
      const auto &p = b.v[t[0]], &q = b.v[t[1]], &r = b.v[t[2]];
      const std::array<double, 3> u{q[0] - p[0], q[1] - p[1], q[2] - p[2]},
          v{r[0] - p[0], r[1] - p[1], r[2] - p[2]};
      const double area2 = std::hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                      u[0] * v[1] - u[1] * v[0]);
      EXPECT_GT(area2, 0) << name;
    }
    std::size_t centre_boundary = 0;
    for (const auto& [e, n] : uses) {
      EXPECT_LE(n, 2) << name << ": a non-manifold edge";
      if (n == 1 && std::abs(b.v[e.first][1]) < 1e-9 && std::abs(b.v[e.second][1]) < 1e-9)
        ++centre_boundary;
    }
    EXPECT_EQ(centre_boundary, 0u) << name;
  }
  // Only mesh formats, and only half models.
  expect_one_line_error(run("export " + quote(model) + " --mirror -o " + quote(path("x.step"))),
                        path("x.step"));
}

TEST_F(Cli, ExportTessellationHonoursTheTolerance) {
  const std::string model = demo_file();
  const Result coarse =
      run("export " + quote(model) + " -o " + quote(path("c.obj")) + " --tolerance 0.05");
  const Result fine =
      run("export " + quote(model) + " -o " + quote(path("f.obj")) + " --tolerance 0.0005");
  ASSERT_EQ(coarse.code, 0) << coarse.err;
  ASSERT_EQ(fine.code, 0) << fine.err;
  EXPECT_GT(fs::file_size(path("f.obj")), 4 * fs::file_size(path("c.obj")));
  expect_one_line_error(
      run("export " + quote(model) + " -o " + quote(path("c.obj")) + " --tolerance -1"), model);
}

TEST_F(Cli, ExportRefusesBadRequests) {
  const std::string model = demo_file();
  const Result r = run("export " + quote(model) + " -o " + quote(path("hull.xyz")));
  expect_one_line_error(r, path("hull.xyz"));
  EXPECT_NE(r.err.find(".igs"), std::string::npos) << r.err;
  expect_one_line_error(run("export " + quote(invalid_file()) + " -o " + quote(path("bad.igs"))),
                        path("invalid.tspline.json"));
  expect_one_line_error(
      run("export " + quote(model) + " -o " + quote(path("a.igs")) + " --surface nope"), model);
  EXPECT_EQ(run("export " + quote(model)).code, 2);  // -o is required
}

// Files a mutation of the demo's exports made, on which OpenCASCADE's readers crash (SIGSEGV):
// the import runs in a child process, so the command says so in one line, exit 1, and writes
// nothing.
TEST_F(Cli, ImportOfFilesThatCrashTheReaderIsOneLineError) {
  const fs::path dir = fs::path(LOFTSMAN_SOURCE_DIR) / "tests" / "fixtures" / "crashers";
  for (const char* name : {"demo_hull_mutated_1.igs", "demo_hull_mutated_2.step"}) {
    const std::string file = (dir / name).string(), out = path("x.tspline.json");
    const Result r = run("import " + quote(file) + " -o " + quote(out));
    expect_one_line_error(r, file);
    EXPECT_NE(r.err.find("the reader crashed on it"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(Cli, ImportReadsTheSeries60Hull) {
  const std::string igs = std::string(LOFTSMAN_SHARED_DATA) + "/nurbs/s60.igs";
  const std::string out = path("s60.tspline.json");
  const Result r = run("import " + quote(igs) + " -o " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 face(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("18 x 54 control points"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("trimmed"), std::string::npos) << r.err;  // the deck face
  const Model m = read_model(out);
  ASSERT_EQ(m.surfaces.size(), 3u);
  EXPECT_EQ(m.units, "mm");
  EXPECT_EQ(m.surfaces[0].surface.n_control_points(), 972u);
  const Result info = run("info --json " + quote(out));
  ASSERT_EQ(info.code, 0);
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["surfaces"][0]["nurbs_control_points"], 972);
  EXPECT_EQ(j["surfaces"][0]["nurbs_patches"], 1);
  EXPECT_GT(j["surfaces"][0]["bezier_elements"].get<int>(), 600);
  expect_one_line_error(run("import " + quote(path("missing.igs")) + " -o " + quote(out)),
                        path("missing.igs"));
  spit(path("junk.step"), "not a step file\n");
  expect_one_line_error(run("import " + quote(path("junk.step")) + " -o " + quote(out)),
                        path("junk.step"));
}

TEST_F(Cli, InfoReportsBezierElementsAndTheNurbsConversion) {
  const Result r = run("info " + quote(demo_file()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Bezier elements"), std::string::npos);
  EXPECT_NE(r.out.find("NURBS control points"), std::string::npos);
  EXPECT_NE(r.out.find("analysis-suitable"), std::string::npos);
  const Result j = run("info --json " + quote(demo_file()));
  EXPECT_EQ(nlohmann::json::parse(j.out)["surfaces"][0]["analysis_suitable"], true);
  const Result bad = run("info --json " + quote(invalid_file()));
  ASSERT_EQ(bad.code, 0);
  EXPECT_TRUE(nlohmann::json::parse(bad.out)["surfaces"][0]["bezier_elements"].is_null());
}

TEST_F(Cli, DemoAlsoWritesIgesStepAndGlb) {
  const Result r = run("demo -o " + quote(path("out")));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"demo_hull.tspline.json", "demo_hull.igs", "demo_hull.step", "demo_hull.glb"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
}

}  // namespace
