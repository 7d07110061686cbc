// End-to-end tests of the hull-analysis commands (hydro, sections, lines, curves-of-form,
// stability, resistance, weights, report, and the report in demo): the built binary on the demo
// hull and on a box barge and a Wigley hull written as models, against closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "loftsman/io/json_io.h"
#include "support/cli_fixture.h"
#include "support/hull_shapes.h"

namespace loftsman {
namespace {

using namespace loftsman::testing;
using json = nlohmann::json;

class HullCli : public Cli {
 protected:
  // The box barge 40 x 10 x 6 (half, symmetry xz) without its aft end: open transom, open deck.
  std::string box_file(bool with_aft_end) const {
    Model m;
    m.name = std::string("box");
    m.symmetry = SymmetryPlane::kXZ;
    std::vector<TSpline> s = box_surfaces({}, true, 1);
    if (!with_aft_end) s.erase(s.begin() + 2);
    for (std::size_t k = 0; k < s.size(); ++k) {
      std::string name = std::to_string(k);  // appended: g++ 12 -Wrestrict on "f" + string
      name.insert(0, 1, 'f');
      m.surfaces.push_back({name, s[k]});
    }
    const std::string p = path(with_aft_end ? "box.tspline.json" : "box_open.tspline.json");
    write_model(m, p);
    return p;
  }
  std::string wigley_file(const Wigley& w) const {
    Model m;
    m.name = std::string("wigley");
    m.symmetry = SymmetryPlane::kXZ;
    m.surfaces.push_back({std::string("hull"), wigley_surface(w, 3, 3)});
    const std::string p = path("wigley.tspline.json");
    write_model(m, p);
    return p;
  }
  json run_json(const std::string& args) const {
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }
};

void expect_rel(double a, double b, double rel, const std::string& what) {
  EXPECT_NEAR(a, b, rel * std::max(1.0, std::abs(b))) << what;
}

TEST_F(HullCli, HydroJsonOfTheOpenBoxMatchesClosedForms) {
  const double L = 40, B = 10, T = 3;
  for (const std::string& f : {box_file(false), box_file(true)}) {
    const json j = run_json("hydro " + quote(f) + " --draft 3 --json");
    expect_rel(j["volume"], L * B * T, 1e-12, "V");
    expect_rel(j["vcb"], T / 2, 1e-12, "KB");
    expect_rel(j["bmt"], B * B / (12 * T), 1e-12, "BMt");
    expect_rel(j["bml"], L * L / (12 * T), 1e-12, "BMl");
    expect_rel(j["wetted_surface"], L * B + 2 * T * (L + B), 1e-12, "S (the transom cap counted)");
    expect_rel(j["displacement"], 1.025 * L * B * T, 1e-12, "displacement");
    EXPECT_LE(j["closure_error"].get<double>(), 1e-12);
    for (const char* k :
         {"draft", "trim", "heel", "x_ref", "lpp", "lwl", "bwl", "lcb", "tcb", "awp", "lcf", "tcf",
          "it",    "il",   "kmt",  "kml",   "tpc", "mct", "am",  "cb",  "cm",  "cp",  "cwp", "cvp"})
      EXPECT_TRUE(j.contains(k)) << k;
  }
  // Trimmed, the open transom's cap matters: the same as the box that carries it.
  const json a = run_json("hydro " + quote(box_file(false)) + " --draft 2.5 --trim 2 --json");
  const json b = run_json("hydro " + quote(box_file(true)) + " --draft 2.5 --trim 2 --json");
  for (const char* k : {"volume", "lcb", "vcb", "awp", "lcf", "it", "il", "wetted_surface"})
    expect_rel(a[k], b[k], 1e-12, k);
  const json fresh = run_json("hydro " + quote(box_file(true)) + " --draft 3 --density 1 --json");
  expect_rel(fresh["displacement"], L * B * T, 1e-12, "fresh water");
}

TEST_F(HullCli, HydroJsonOfTheWigleyHullMatchesClosedForms) {
  const Wigley w{10, 1, 0.625, 1};
  const json j = run_json("hydro " + quote(wigley_file(w)) + " --draft 0.625 --json");
  expect_rel(j["volume"], 4.0 / 9 * w.L * w.B * w.T, 1e-10, "V");
  expect_rel(j["cb"], 4.0 / 9, 1e-10, "Cb");
  expect_rel(j["awp"], 2.0 / 3 * w.L * w.B, 1e-10, "Awp");
  expect_rel(j["vcb"], 5 * w.T / 8, 1e-10, "KB");
  expect_rel(j["bmt"], 3 * w.B * w.B / (35 * w.T), 1e-10, "BMt");
  expect_rel(j["bml"], 3 * w.L * w.L / (40 * w.T), 1e-10, "BMl");
}

TEST_F(HullCli, HydroTableOnTheDemoHull) {
  const Result r = run("hydro " + quote(demo_file()) + " --draft 1.2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* w : {"displacement", "t/cm", "m^3", "closure_error", "wetted_surface"})
    EXPECT_NE(r.out.find(w), std::string::npos) << w;
  // The open transom is closed exactly; the volume grows with the draft as the waterplane says.
  const json j = run_json("hydro " + quote(demo_file()) + " --draft 1.2 --json");
  EXPECT_LE(j["closure_error"].get<double>(), 1e-10);
  EXPECT_GT(j["volume"].get<double>(), 20);
  EXPECT_LT(j["volume"].get<double>(), 25);
  const json t = run_json("hydro " + quote(demo_file()) + " --draft 1.2 --trim 1 --json");
  EXPECT_LE(t["closure_error"].get<double>(), 1e-10);
}

TEST_F(HullCli, BadInputAndUsage) {
  expect_one_line_error(run("hydro " + quote(demo_file()) + " --draft 9"), demo_file());
  expect_one_line_error(
      run("weights " + quote(demo_file()) + " --items " + quote(path("none.csv"))),
      path("none.csv"));
  expect_one_line_error(run("hydro " + quote(path("missing.tspline.json")) + " --draft 1"),
                        path("missing.tspline.json"));
  expect_usage_error(run("hydro " + quote(demo_file())));                  // no --draft
  expect_usage_error(run("sections " + quote(demo_file())));               // no plane
  expect_usage_error(run("stability " + quote(demo_file()) + " --kg 1"));  // no load
  expect_usage_error(run("curves-of-form " + quote(demo_file()) + " --drafts 1 2"));
  expect_usage_error(run("lines " + quote(demo_file()) + " -o x.svg --bow up"));
  for (const char* cmd : {"hydro", "sections", "lines", "curves-of-form", "stability", "resistance",
                          "weights", "report"}) {
    std::string args(cmd);
    args.append(" --help");
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("loftsman: <file>: <reason>"), std::string::npos) << cmd;
  }
}

TEST_F(HullCli, SectionsCsvAndJson) {
  const Result r = run("sections " + quote(demo_file()) + " --x 3 6");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("plane,branch,surface,mirrored,closed,point,x,y,z,s,t\n", 0), 0u);
  EXPECT_NE(r.out.find("\"x=6\""), std::string::npos);
  const std::string out = path("wl.json");
  ASSERT_EQ(run("sections " + quote(demo_file()) + " --z 1.2 -o " + quote(out)).code, 0);
  const json j = json::parse(slurp(out));
  ASSERT_EQ(j["sections"].size(), 1u);
  for (const auto& b : j["sections"][0]["branches"])
    for (const auto& p : b["points"]) EXPECT_NEAR(p[2].get<double>(), 1.2, 1e-9);
}

TEST_F(HullCli, LinesCurvesOfFormStabilityResistanceWeights) {
  const std::string svg = path("lines.svg");
  ASSERT_EQ(
      run("lines " + quote(demo_file()) + " -o " + quote(svg) + " --draft 1.2 --stations 12").code,
      0);
  EXPECT_NE(slurp(svg).find("body-plan"), std::string::npos);
  const json cf = run_json("curves-of-form " + quote(demo_file()) + " --drafts 0.6 1.4 5 --json");
  ASSERT_EQ(cf["drafts"].size(), 5u);
  EXPECT_LT(cf["drafts"][0]["volume"].get<double>(), cf["drafts"][4]["volume"].get<double>());
  // With its deck the demo is closed at every heel: the whole curve, and the criteria assessed.
  const json st = run_json("stability " + quote(demo_file()) + " --draft 1.2 --kg 1.3 --json");
  ASSERT_TRUE(st["criteria"].is_array()) << st.dump();
  EXPECT_GE(st["criteria"].size(), 6u);
  EXPECT_TRUE(st["open_above"].is_null());
  EXPECT_EQ(st["curve"].size(), 19u);  // 0 to 90 deg by 5
  const Result stt = run("stability " + quote(demo_file()) + " --draft 1.2 --kg 1.3");
  EXPECT_NE(stt.out.find("GZ curve"), std::string::npos);
  const json rs =
      run_json("resistance " + quote(demo_file()) + " --draft 1.2 --speeds 6 12 4 --json");
  ASSERT_EQ(rs["speeds"].size(), 4u);
  for (const auto& p : rs["speeds"]) {
    const double sum = p["rf"].get<double>() * p["one_plus_k1"].get<double>() +
                       p["rapp"].get<double>() + p["rw"].get<double>() + p["rb"].get<double>() +
                       p["rtr"].get<double>() + p["ra"].get<double>();
    EXPECT_NEAR(p["rt"].get<double>(), sum, 1e-9 * sum);
  }
  const json ov = run_json("resistance " + quote(demo_file()) +
                           " --draft 1.2 --speeds 8 8 1 --wetted-surface 50 --json");
  EXPECT_EQ(ov["particulars"]["s"].get<double>(), 50);
  const std::string items = path("items.csv");
  spit(items,
       "# demo "
       "loading\nname,mass,x,y,z,group\nhull,15,4.5,0,0.9,structure\nengine,5,3,0,0.6,machinery\n");
  const json wj =
      run_json("weights " + quote(demo_file()) + " --items " + quote(items) + " --json");
  EXPECT_NEAR(wj["mass"].get<double>(), 20, 1e-12);
  EXPECT_NEAR(wj["cg"][2].get<double>(), (15 * 0.9 + 5 * 0.6) / 20, 1e-12);
  EXPECT_GT(wj["condition"]["trim"].get<double>(), 0);  // LCG aft of the LCB: by the stern
  spit(items, "name,mass,x,y\nhull,1,2,3\n");
  expect_one_line_error(run("weights " + quote(demo_file()) + " --items " + quote(items)), items);
  // JSON items: a key twice in an item is refused with its pointer, not silently the last kept.
  const std::string jitems = path("items.json");
  spit(jitems,
       "[{\"name\": \"hull\", \"mass\": 15, \"mass\": 1, \"x\": 4.5, \"y\": 0, \"z\": 0.9}]");
  const Result dup = run("weights " + quote(demo_file()) + " --items " + quote(jitems));
  expect_one_line_error(dup, jitems);
  EXPECT_NE(dup.err.find("\"mass\" appears twice"), std::string::npos) << dup.err;
  EXPECT_NE(dup.err.find("/0/mass"), std::string::npos) << dup.err;
}

// Not-a-number and infinite lengths, angles and densities are usage errors, not garbage output.
TEST_F(HullCli, NonFiniteNumbersAreRefused) {
  for (const char* args : {"sections %s --x nan", "sections %s --z 1 inf", "hydro %s --draft inf",
                           "hydro %s --draft 1 --heel nan", "stability %s --draft 1 --kg -inf"}) {
    char cmd[256];
    std::snprintf(cmd, sizeof cmd, args, quote(demo_file()).c_str());
    const Result r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("is not a finite number"), std::string::npos) << cmd << "\n" << r.err;
  }
}

TEST_F(HullCli, ReportAndDemoWriteTheReport) {
  const std::string dir = path("rep");
  const Result r = run("report " + quote(demo_file()) + " -o " + quote(dir) +
                       " --draft 1.2 --kg 1.3 --speeds 4 14 6");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(dir + "/index.html");
  for (const char* w :
       {"Hydrostatics at the design draft", "Curves of form", "Sectional area curve", "lines.svg",
        "gz.svg", "resistance.svg", "power.svg"})
    EXPECT_NE(html.find(w), std::string::npos) << w;
  for (const char* f :
       {"gz.svg", "lines.svg", "sectional_area.svg", "resistance.svg", "cof_displacement.svg"})
    EXPECT_NE(slurp(dir + "/" + f).find("</svg>"), std::string::npos) << f;
  const Result d = run("demo -o " + quote(path("demo-out")));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("hull control-point economy"), std::string::npos);
  EXPECT_NE(d.out.find("index.html"), std::string::npos);
  EXPECT_TRUE(fs::exists(path("demo-out") + "/index.html"));
  // The closed box passes the criteria end to end.
  const Result box = run("report " + quote(box_file(false)) + " -o " + quote(path("box-rep")) +
                         " --draft 3 --kg 4");
  ASSERT_EQ(box.code, 0) << box.err;
}

}  // namespace
}  // namespace loftsman
