// The hull-analysis commands: hydro, sections, lines, curves-of-form, stability, resistance and
// weights. Each loads a model as a hull (load_hull), runs the hull layer and prints a table or one
// JSON object; a library error becomes "loftsman: <file>: <reason>" (exit 1).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/errors.h"
#include "loftsman/hull/lines_plan.h"
#include "loftsman/hull/report.h"
#include "loftsman/hull/resistance.h"
#include "loftsman/hull/stability.h"
#include "loftsman/hull/weights.h"
#include "loftsman/io/atomic_file.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io/model_hull.h"

namespace loftsman::cli {

namespace {

using json = nlohmann::ordered_json;

double metres_per(const std::string& unit) {
  if (unit == "mm") return 1e-3;
  if (unit == "cm") return 1e-2;
  if (unit == "ft") return 0.3048;
  if (unit == "in") return 0.0254;
  return 1.0;
}

// The draft must cut the hull: above its top the open sheer would be under water.
void check_draft(const LoadedHull& h, const std::string& file, double draft) {
  const double lo = h.hull->box_min().z, hi = h.hull->box_max().z;
  if (!(draft > lo))
    throw CliError(file, "draft " + fmt(draft) + " " + h.model.units +
                             " is at or below the bottom of the hull (z = " + fmt(lo) +
                             "): nothing is immersed");
  if (!(draft < hi))
    throw CliError(file, "draft " + fmt(draft) + " " + h.model.units +
                             " is at or above the top of the hull (z = " + fmt(hi) + ")");
}

std::vector<double> linspace(const std::array<double, 3>& r, const std::string& what) {
  const double n = r[2];
  if (!(n >= 1) || n != std::floor(n) || n > 100000)
    throw CliError(what, "the count must be a whole number from 1 to 100000");
  std::vector<double> out;
  const int k = static_cast<int>(n);
  for (int i = 0; i < k; ++i) out.push_back(k == 1 ? r[0] : r[0] + (r[1] - r[0]) * i / (k - 1));
  return out;
}

json criterion_json(const Criterion& c) {
  return {{"name", c.name},
          {"value", c.value},
          {"required", c.required},
          {"unit", c.unit},
          {"pass", c.pass}};
}

json stability_json(const StabilityReport& r) {
  json curve = json::array();
  for (const GzPoint& p : r.curve)
    curve.push_back({{"heel", p.heel_deg},
                     {"gz", p.gz},
                     {"kn", p.kn},
                     {"draft", p.state.draft},
                     {"trim", p.state.trim_deg}});
  json j{{"displacement", r.displacement},
         {"draft", r.draft},
         {"g", {r.g.x, r.g.y, r.g.z}},
         {"open_above", r.open_above_deg ? json(*r.open_above_deg) : json(nullptr)},
         {"curve", curve}};
  if (r.assessment) {
    json cs = json::array();
    for (const Criterion& c : r.assessment->criteria) cs.push_back(criterion_json(c));
    j["criteria"] = cs;
    j["gm0"] = r.assessment->gm0;
    j["max_gz"] = r.assessment->max_gz;
    j["max_gz_heel"] = r.assessment->max_gz_deg;
    j["vanishing_heel"] =
        r.assessment->vanishing_deg ? json(*r.assessment->vanishing_deg) : json(nullptr);
    j["pass"] = r.assessment->pass;
  } else {
    j["criteria"] = nullptr;
    j["note"] = r.note;
  }
  return j;
}

json resistance_json(const HoltropParticulars& p, const std::vector<ResistancePoint>& pts,
                     const ResistanceOptions& o) {
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json part{{"L", p.L},           {"B", p.B},          {"T_F", p.T_F},         {"T_A", p.T_A},
            {"volume", p.volume}, {"lcb", p.lcb},      {"cm", p.cm},           {"cwp", p.cwp},
            {"cp", opt(p.cp)},    {"s", opt(p.s)},     {"a_bt", p.a_bt},       {"h_b", p.h_b},
            {"a_t", p.a_t},       {"i_e", opt(p.i_e)}, {"c_stern", p.c_stern}, {"s_app", p.s_app},
            {"k2_app", p.k2_app}};
  json rows = json::array();
  for (const ResistancePoint& r : pts)
    rows.push_back({{"speed_kn", r.speed_kn},
                    {"speed", r.speed},
                    {"fn", r.fn},
                    {"rn", r.rn},
                    {"cf", r.cf},
                    {"ca", r.ca},
                    {"one_plus_k1", r.one_plus_k1},
                    {"rf", r.rf},
                    {"rapp", r.rapp},
                    {"rw", r.rw},
                    {"rb", r.rb},
                    {"rtr", r.rtr},
                    {"ra", r.ra},
                    {"rt", r.rt},
                    {"pe", r.pe},
                    {"s", r.s},
                    {"cp", r.cp},
                    {"i_e", r.i_e},
                    {"warnings", r.warnings}});
  return {{"method", o.version == HoltropVersion::k1982 ? "holtrop-mennen-1982" : "holtrop-1984"},
          {"units", {{"force", "kN"}, {"power", "kW"}, {"speed", "m/s"}, {"length", "m"}}},
          {"particulars", part},
          {"speeds", rows}};
}

json point_json(const Point3& p) {
  return {p.x, p.y, p.z};
}

json weights_json(const WeightSummary& w, const LoadingResult& r) {
  json groups = json::array();
  for (const GroupTotal& g : w.groups)
    groups.push_back({{"group", g.group},
                      {"items", g.items},
                      {"mass", g.mass},
                      {"cg", point_json(g.cg)},
                      {"cost", g.cost}});
  return {{"items", w.items},
          {"mass", w.mass},
          {"cg", point_json(w.cg)},
          {"cost", w.cost},
          {"groups", groups},
          {"condition",
           {{"draft", r.draft},
            {"draft_ap", r.draft_ap},
            {"draft_fp", r.draft_fp},
            {"trim", r.trim_deg},
            {"heel", r.heel_deg},
            {"gm", r.gm},
            {"b", point_json(r.state.b)}}}};
}

std::vector<WeightItem> parse_weight_items_json(const std::string& text, const std::string& file) {
  const json j = parse_json_strict(text, file);
  const json& arr = j.is_object() && j.contains("items") ? j["items"] : j;
  if (!arr.is_array()) throw InvalidInput("expected an array of items (or {\"items\": [...]})");
  std::vector<WeightItem> out;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const json& it = arr[k];
    auto num = [&](const char* key, bool required) {
      if (!it.contains(key)) {
        if (required) throw InvalidInput("item " + std::to_string(k) + ": no '" + key + "'");
        return 0.0;
      }
      if (!it[key].is_number())
        throw InvalidInput("item " + std::to_string(k) + ": '" + key + "' is not a number");
      return it[key].get<double>();
    };
    WeightItem w;
    w.name = it.value("name", std::string());
    w.mass = num("mass", true);
    w.centroid = {num("x", true), num("y", true), num("z", true)};
    w.cost = num("cost", false);
    w.group = it.value("group", std::string());
    out.push_back(w);
  }
  if (out.empty()) throw InvalidInput("no items");
  return out;
}

}  // namespace

LoadedHull load_hull(const std::string& file) {
  LoadedHull h{load_model(file), nullptr, {}};
  if (h.model.surfaces.empty()) throw CliError(file, "the model has no surfaces");
  if (h.model.symmetry != SymmetryPlane::kNone && h.model.symmetry != SymmetryPlane::kXZ)
    throw CliError(
        file, std::string("a hull must be whole or a half mirrored in y = 0 (symmetry xz); this "
                          "model's symmetry is ") +
                  to_string(h.model.symmetry));
  h.hull = guarded(file, [&] { return std::make_shared<const HullModel>(model_hull(h.model)); });
  h.options.length_unit = std::string(h.model.units);
  h.options.metres_per_unit = metres_per(h.model.units);
  h.options.close_planar_openings = true;
  return h;
}

double default_draft(const LoadedHull& h) {
  const auto it = h.model.metadata.find("design_draft");
  if (it != h.model.metadata.end()) {
    try {
      return std::stod(it->second);
    } catch (const std::exception&) {
      // not a number: fall back to the half height
    }
  }
  return 0.5 * (h.hull->box_min().z + h.hull->box_max().z);
}

// -- hydro ----------------------------------------------------------------------------------------

int run_hydro(const HydroOptions& o) {
  LoadedHull h = load_hull(o.model);
  check_draft(h, o.model, o.draft);
  if (o.density) h.options.density = *o.density;
  h.options.kg = o.kg;
  const Hydrostatics hs = guarded(o.model, [&] {
    return hydrostatics(*h.hull, {o.draft, o.trim, o.heel}, h.options);
  });
  const std::vector<QuantityRow> rows = hydrostatics_rows(hs, h.options);
  if (o.json) {
    json j;
    for (const QuantityRow& r : rows) j[r.key] = r.value;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "model     " << h.model.name << "\nfile      " << o.model << "\ndensity   "
            << fmt(h.options.density) << " t/m^3\n\n";
  std::vector<std::vector<std::string>> cells;
  for (const QuantityRow& r : rows)
    cells.push_back({r.key, fmt(r.value), r.unit.empty() ? "-" : r.unit});
  // The description in a last, left-aligned column.
  const std::vector<std::string> lines = [&] {
    std::vector<std::string> out;
    std::istringstream in(text_table({"quantity", "value", "unit"}, cells));
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }();
  std::cout << lines[0] << "  meaning\n";
  for (std::size_t k = 0; k < rows.size(); ++k)
    std::cout << lines[k + 1] << "  " << rows[k].description << "\n";
  return 0;
}

// -- sections -------------------------------------------------------------------------------------

int run_sections(const SectionsOptions& o) {
  const LoadedHull h = load_hull(o.model);
  struct Cut {
    std::string name;
    Plane plane;
  };
  std::vector<Cut> cuts;
  for (double v : o.x) cuts.push_back({"x=" + fmt(v), plane_x(v)});
  for (double v : o.y) cuts.push_back({"y=" + fmt(v), plane_y(v)});
  for (double v : o.z) cuts.push_back({"z=" + fmt(v), plane_z(v)});
  if (o.plane) {
    const auto& p = *o.plane;
    if (!(std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) > 0))
      throw CliError("--plane", "the normal (NX, NY, NZ) must not be zero");
    cuts.push_back({"plane " + fmt(p[0]) + " " + fmt(p[1]) + " " + fmt(p[2]) + " " + fmt(p[3]),
                    Plane{{p[0], p[1], p[2]}, p[3]}});
  }
  const bool as_json = o.output.size() >= 5 && o.output.ends_with(".json");
  if (!o.output.empty() && !as_json && !o.output.ends_with(".csv"))
    throw CliError(o.output, "the output must end in .csv or .json");
  json planes = json::array();
  std::ostringstream csv;
  csv.precision(17);
  csv << "plane,branch,surface,mirrored,closed,point,x,y,z,s,t\n";
  std::size_t n_branches = 0, n_points = 0;
  for (const Cut& c : cuts) {
    const std::vector<HullBranch> bs =
        guarded(o.model, [&] { return hull_section(*h.hull, c.plane); });
    json branches = json::array();
    for (std::size_t b = 0; b < bs.size(); ++b) {
      const HullBranch& hb = bs[b];
      json pts = json::array();
      for (std::size_t k = 0; k < hb.branch.points.size(); ++k) {
        const SectionPoint& sp = hb.branch.points[k];
        // (s, t) where the surface has a global chart; blank (null) where it has star points.
        const BezierMesh& bm = h.hull->mesh(hb.surface);
        csv << '"' << c.name << "\"," << b << ",\"" << h.model.surfaces[hb.surface].name << "\","
            << (hb.mirrored ? 1 : 0) << "," << (hb.branch.closed ? 1 : 0) << "," << k << ","
            << sp.p.x << "," << sp.p.y << "," << sp.p.z << ",";
        if (bm.has_chart()) {
          const Param st = bm.chart_param(sp.at);
          pts.push_back({sp.p.x, sp.p.y, sp.p.z, st.s, st.t});
          csv << st.s << "," << st.t << "\n";
        } else {
          pts.push_back({sp.p.x, sp.p.y, sp.p.z, nullptr, nullptr});
          csv << ",\n";
        }
        ++n_points;
      }
      ++n_branches;
      branches.push_back({{"surface", h.model.surfaces[hb.surface].name},
                          {"mirrored", hb.mirrored},
                          {"closed", hb.branch.closed},
                          {"points", pts}});
    }
    planes.push_back({{"plane", c.name},
                      {"normal", {c.plane.n.x, c.plane.n.y, c.plane.n.z}},
                      {"d", c.plane.d},
                      {"branches", branches}});
  }
  if (o.output.empty()) {
    std::cout << csv.str();
    return 0;
  }
  const std::string text = as_json ? json{{"model", h.model.name},
                                          {"units", h.model.units},
                                          {"point", {"x", "y", "z", "s", "t"}},
                                          {"sections", planes}}
                                             .dump(1) +
                                         "\n"
                                   : csv.str();
  write_file_atomic(o.output, text);
  std::cout << "wrote " << o.output << ": " << cuts.size() << " plane(s), " << n_branches
            << " branch(es), " << n_points << " points\n";
  return 0;
}

// -- lines ----------------------------------------------------------------------------------------

int run_lines(const LinesOptions& o) {
  const LoadedHull h = load_hull(o.model);
  if (!o.output.ends_with(".svg") && !o.output.ends_with(".pdf"))
    throw CliError(o.output, "the output must end in .svg or .pdf");
  LinesPlanOptions lp;
  lp.name = h.model.name.empty() ? std::string("Hull") : h.model.name;
  lp.design_draft = o.draft ? *o.draft : default_draft(h);
  check_draft(h, o.model, lp.design_draft);
  lp.stations = o.stations;
  lp.bow_at_plus_x = o.bow == "+x";
  lp.bow_right = !o.bow_left;
  lp.metres_per_unit = h.options.metres_per_unit;
  lp.length_unit = std::string(h.model.units);
  const double top = h.hull->box_max().z;
  if (o.waterlines) {
    // Evenly from the baseline through the DWL, and on above it to the top.
    const double dz = lp.design_draft / *o.waterlines;
    for (int k = 1; k * dz < top; ++k) lp.waterlines.push_back(k * dz);
  }
  if (o.buttocks) {
    HydrostaticsOptions ho = h.options;
    ho.closure_tolerance = -1;
    const double b = guarded(o.model, [&] {
      return hydrostatics(*h.hull, {lp.design_draft, 0, 0}, ho).bwl;
    });
    for (int k = 1; k <= *o.buttocks; ++k) lp.buttocks.push_back(0.5 * b * k / (*o.buttocks + 1));
  }
  const bool pdf = o.output.size() > 4 && o.output.compare(o.output.size() - 4, 4, ".pdf") == 0;
  const std::string svg =
      pdf ? std::string() : guarded(o.model, [&] { return lines_plan_svg(*h.hull, lp); });
  if (pdf)
    guarded(o.model, [&] {
      write_lines_plan_pdf(*h.hull, o.output, lp);
      return 0;
    });
  else
    write_file_atomic(o.output, svg);
  std::cout << "wrote " << o.output << ": lines plan, " << o.stations << " stations, DWL "
            << fmt(lp.design_draft) << " " << h.model.units << "\n";
  return 0;
}

// -- curves of form -------------------------------------------------------------------------------

int run_curves_of_form(const CurvesOfFormOptions& o) {
  const LoadedHull h = load_hull(o.model);
  const std::vector<double> drafts = linspace(o.drafts, "--drafts");
  for (double t : drafts) check_draft(h, o.model, t);
  const std::vector<Hydrostatics> cf =
      guarded(o.model, [&] { return curves_of_form(*h.hull, drafts, o.trim, 0, h.options); });
  if (o.json) {
    json rows = json::array();
    for (const Hydrostatics& hs : cf) {
      json j;
      for (const QuantityRow& r : hydrostatics_rows(hs, h.options)) j[r.key] = r.value;
      rows.push_back(j);
    }
    std::cout << json{{"model", h.model.name}, {"units", h.model.units}, {"drafts", rows}}.dump(2)
              << "\n";
    return 0;
  }
  const char* keys[] = {"draft", "volume", "displacement", "lcb", "vcb", "awp",
                        "lcf",   "kmt",    "kml",          "tpc", "mct", "wetted_surface",
                        "cb",    "cm",     "cp",           "cwp"};
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> cells(cf.size());
  for (std::size_t i = 0; i < cf.size(); ++i)
    for (const bool first = i == 0; const QuantityRow& r : hydrostatics_rows(cf[i], h.options))
      for (const char* k : keys)
        if (r.key == k) {
          if (first) head.push_back(r.unit.empty() ? r.key : r.key + " " + r.unit);
          cells[i].push_back(fmt(r.value, 5));
        }
  // hydrostatics_rows is in a fixed order, so the header is complete after the first draft.
  if (head.size() > std::size(keys)) head.resize(std::size(keys));
  std::cout << "curves of form: " << h.model.name << ", trim " << fmt(o.trim) << " deg, density "
            << fmt(h.options.density) << " t/m^3\n\n"
            << text_table(head, cells);
  return 0;
}

// -- stability ------------------------------------------------------------------------------------

int run_stability(const StabilityCliOptions& o) {
  const LoadedHull h = load_hull(o.model);
  StabilityReportOptions so;
  so.hydrostatics = h.options;
  so.kg = o.kg;
  so.lcg = o.lcg;
  so.free_trim = o.free_trim;
  so.to_port = o.port;
  so.max_heel_deg = o.max_heel;
  so.downflooding_deg = o.downflooding;
  so.step_deg = o.step;
  if (o.draft) {
    check_draft(h, o.model, *o.draft);
    so.draft = *o.draft;
  } else {
    so.displacement = *o.displacement;
  }
  const StabilityReport r = guarded(o.model, [&] { return stability_report(*h.hull, so); });
  if (o.json) {
    std::cout << stability_json(r).dump(2) << "\n";
    return 0;
  }
  std::cout << format_stability(r, h.options.length_unit);
  return 0;
}

// -- resistance -----------------------------------------------------------------------------------

int run_resistance(const ResistanceCliOptions& o) {
  const LoadedHull h = load_hull(o.model);
  check_draft(h, o.model, o.draft);
  const std::vector<double> kn = linspace(o.speeds, "--speeds");
  for (double v : kn)
    if (!(v > 0)) throw CliError("--speeds", "speeds must be positive (knots)");
  HoltropParticulars p =
      guarded(o.model, [&] { return measure_holtrop_particulars(*h.hull, o.draft, h.options); });
  if (o.length) p.L = *o.length;
  if (o.breadth) p.B = *o.breadth;
  if (o.volume) p.volume = *o.volume;
  if (o.wetted_surface) p.s = *o.wetted_surface;
  if (o.lcb) p.lcb = *o.lcb;
  if (o.cm) p.cm = *o.cm;
  if (o.cp) p.cp = *o.cp;
  if (o.cwp) p.cwp = *o.cwp;
  if (o.i_e) p.i_e = *o.i_e;
  if (o.a_bt) p.a_bt = *o.a_bt;
  if (o.h_b) p.h_b = *o.h_b;
  if (o.a_t) p.a_t = *o.a_t;
  if (o.c_stern) p.c_stern = *o.c_stern;
  if (o.s_app) p.s_app = *o.s_app;
  if (o.k2_app) p.k2_app = *o.k2_app;
  ResistanceOptions ro;
  ro.version = o.v1982 ? HoltropVersion::k1982 : HoltropVersion::k1984;
  ro.density = 1000 * h.options.density;
  std::vector<double> speeds;
  for (double v : kn) speeds.push_back(v * kKnot);
  const std::vector<ResistancePoint> pts =
      guarded(o.model, [&] { return holtrop_mennen(p, speeds, ro); });
  if (o.json) {
    std::cout << resistance_json(p, pts, ro).dump(2) << "\n";
    return 0;
  }
  std::cout << format_resistance(p, pts, ro);
  return 0;
}

// -- weights --------------------------------------------------------------------------------------

int run_weights(const WeightsOptions& o) {
  const LoadedHull h = load_hull(o.model);
  std::ifstream in(o.items, std::ios::binary);
  if (!in) throw CliError(o.items, "cannot read the items file");
  std::ostringstream text;
  text << in.rdbuf();
  const std::vector<WeightItem> items = [&] {
    try {
      return o.items.ends_with(".json") ? parse_weight_items_json(text.str(), o.items)
                                        : parse_weight_items_csv(text.str());
    } catch (const Error& e) {
      throw CliError(o.items, e.what());
    }
  }();
  LoadingOptions lo;
  lo.stability.hydrostatics = h.options;
  // The library's bound on the whole hull's volume fails on an open sheer: the closure of the
  // equilibrium waterplane is checked here instead.
  lo.stability.hydrostatics.closure_tolerance = -1;
  lo.free_surface_moment = o.fsm;
  const WeightSummary ws = guarded(o.items, [&] { return summarize_weights(items); });
  const LoadingResult lr =
      guarded(o.model, [&] { return solve_loading_condition(*h.hull, items, lo); });
  if (lr.state.closure_error > h.options.closure_tolerance)
    throw CliError(o.model, "the hull is not closed below the equilibrium waterplane (draft " +
                                fmt(lr.draft) + ", heel " + fmt(lr.heel_deg) +
                                " deg; closure error " + fmt(lr.state.closure_error) +
                                "): add the deck");
  if (o.json) {
    std::cout << weights_json(ws, lr).dump(2) << "\n";
    return 0;
  }
  std::cout << format_weights(ws, lr, h.options.length_unit);
  return 0;
}

}  // namespace loftsman::cli
