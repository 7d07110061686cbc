#include "cli_common.h"

#include <algorithm>
#include <charconv>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io_occt/cad_export.h"
#include "loftsman/knots/analysis_suitable.h"
#include "loftsman/knots/validate.h"

namespace loftsman::cli {

std::string one_line(const std::string& text) {
  std::string out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    // Indentation and list bullets carry no meaning once the lines are joined.
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.starts_with("- ") || line.starts_with("* ")) line.remove_prefix(2);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.remove_suffix(1);
    if (line.empty()) continue;
    if (!out.empty()) out += out.back() == ':' ? " " : "; ";
    out += line;
  }
  return out;
}

Model load_model(const std::filesystem::path& path) {
  try {
    return read_model(path);
  } catch (const IoError&) {
    throw;
  } catch (const Error& e) {
    throw CliError(path.string(), e.what());
  }
}

namespace {

SurfaceSummary summarize_surface(const NamedSurface& ns) {
  SurfaceSummary s;
  s.name = ns.name;
  const TSpline& ts = ns.surface;
  const TMesh& m = ts.mesh();
  s.control_points = ts.n_control_points();
  s.faces = m.n_faces();
  s.edges = m.n_edges();
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    if (m.is_isolated(v)) continue;
    if (m.is_t_junction(v)) ++s.t_junctions;
    if (m.is_star(v)) ++s.star_points;
  }
  for (std::size_t i = 0; i < m.n_edges(); ++i)
    if (m.is_boundary(EdgeId(i))) ++s.boundary_edges;
  const ParameterizationResult& pr = ts.parameterization_result();
  if (pr.ok) {
    if (pr.param.domain.s0 <= pr.param.domain.s1) s.domain = pr.param.domain;
    try {
      s.analysis_suitable = check_analysis_suitable(ts).suitable;
    } catch (const Error&) {
      // no Rule-1 knot vectors on this mesh: validate() says why
    }
  }
  return s;
}

std::string number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range(const std::optional<ParamBox>& b, bool s_axis) {
  if (!b) return "-";
  return s_axis ? "[" + number(b->s0) + ", " + number(b->s1) + "]"
                : "[" + number(b->t0) + ", " + number(b->t1) + "]";
}

std::string count(const std::optional<std::size_t>& n) {
  return n ? std::to_string(*n) : "-";
}

nlohmann::ordered_json json_count(const std::optional<std::size_t>& n) {
  return n ? nlohmann::ordered_json(*n) : nlohmann::ordered_json(nullptr);
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string validity(std::size_t errors, std::size_t warnings) {
  return std::string(errors == 0 ? "valid" : "INVALID") + " (" + plural(errors, "error") + ", " +
         plural(warnings, "warning") + ")";
}

}  // namespace

std::vector<const NamedSurface*> select_surfaces(const Model& m, const std::string& name,
                                                 const std::string& file) {
  std::vector<const NamedSurface*> out;
  if (name.empty()) {
    for (const NamedSurface& ns : m.surfaces) out.push_back(&ns);
    if (out.empty()) throw CliError(file, "the model has no surfaces");
    return out;
  }
  try {
    out.push_back(&m.surface(name));
  } catch (const Error& e) {
    throw CliError(file, e.what());
  }
  return out;
}

ModelSummary summarize(const Model& model, const std::string& file) {
  ModelSummary out;
  out.file = file;
  out.name = model.name;
  out.units = model.units;
  out.symmetry = to_string(model.symmetry);
  for (const NamedSurface& ns : model.surfaces) out.surfaces.push_back(summarize_surface(ns));

  for (const SurfaceReport& r : validate(model)) {
    const bool is_surface = r.index >= 0 && static_cast<std::size_t>(r.index) < out.surfaces.size();
    for (const Violation& v : r.violations) {
      const bool err = v.severity == Severity::kError;
      (err ? out.errors : out.warnings)++;
      if (is_surface)
        (err ? out.surfaces[r.index].errors : out.surfaces[r.index].warnings)++;
      else
        out.model_violations.push_back(v);
    }
  }
  for (std::size_t i = 0; i < out.surfaces.size(); ++i) {
    SurfaceSummary& f = out.surfaces[i];
    if (f.errors > 0) continue;
    const TSpline& ts = model.surfaces[i].surface;
    const BezierMesh bm(ts);
    f.bezier_elements = bm.n_elements();
    const std::vector<NurbsPatch> patches = to_nurbs(ts, bm);
    f.nurbs_patches = patches.size();
    f.nurbs_control_points = exported_control_points(patches);  // as IGES/STEP export writes them
  }
  return out;
}

std::string format_summary(const ModelSummary& s) {
  std::ostringstream os;
  os << "model     " << (s.name.empty() ? "(unnamed)" : s.name) << "\n";
  os << "file      " << s.file << "\n";
  os << "units     " << s.units << "\n";
  os << "symmetry  " << s.symmetry << "\n";
  os << "status    " << validity(s.errors, s.warnings) << ", "
     << plural(s.surfaces.size(), "surface") << "\n";
  for (const Violation& v : s.model_violations)
    os << "          " << format_violation(SurfaceReport{}, v) << "\n";
  if (s.surfaces.empty()) return os.str();

  // One row per property, one right-aligned column per surface.
  struct Row {
    const char* label;
    std::vector<std::string> cells;
  };
  std::vector<Row> rows = {{"surface", {}},
                           {"control points", {}},
                           {"faces", {}},
                           {"edges", {}},
                           {"T-junctions", {}},
                           {"star points", {}},
                           {"boundary edges", {}},
                           {"s domain", {}},
                           {"t domain", {}},
                           {"analysis-suitable", {}},
                           {"Bezier elements", {}},
                           {"NURBS patches", {}},
                           {"NURBS control points", {}},
                           {"errors", {}},
                           {"warnings", {}},
                           {"validity", {}}};
  for (const SurfaceSummary& f : s.surfaces) {
    const std::string cells[] = {f.name,
                                 std::to_string(f.control_points),
                                 std::to_string(f.faces),
                                 std::to_string(f.edges),
                                 std::to_string(f.t_junctions),
                                 std::to_string(f.star_points),
                                 std::to_string(f.boundary_edges),
                                 range(f.domain, true),
                                 range(f.domain, false),
                                 f.analysis_suitable ? (*f.analysis_suitable ? "yes" : "no") : "-",
                                 count(f.bezier_elements),
                                 count(f.nurbs_patches),
                                 count(f.nurbs_control_points),
                                 std::to_string(f.errors),
                                 std::to_string(f.warnings),
                                 f.errors == 0 ? "valid" : "INVALID"};
    for (std::size_t r = 0; r < rows.size(); ++r) rows[r].cells.push_back(cells[r]);
  }
  std::size_t label_w = 0;
  for (const Row& r : rows) label_w = std::max(label_w, std::string(r.label).size());
  std::vector<std::size_t> col_w(s.surfaces.size(), 0);
  for (const Row& r : rows)
    for (std::size_t c = 0; c < r.cells.size(); ++c)
      col_w[c] = std::max(col_w[c], r.cells[c].size());
  os << "\n";
  for (const Row& r : rows) {
    std::string line = r.label;
    line.resize(label_w, ' ');
    for (std::size_t c = 0; c < r.cells.size(); ++c)
      line += "  " + std::string(col_w[c] - r.cells[c].size(), ' ') + r.cells[c];
    os << line << "\n";
  }
  return os.str();
}

nlohmann::ordered_json summary_json(const ModelSummary& s) {
  using json = nlohmann::ordered_json;
  json surfaces = json::array();
  for (const SurfaceSummary& f : s.surfaces) {
    json domain = nullptr;
    if (f.domain)
      domain = {{"s", {f.domain->s0, f.domain->s1}}, {"t", {f.domain->t0, f.domain->t1}}};
    surfaces.push_back(
        {{"name", f.name},
         {"control_points", f.control_points},
         {"faces", f.faces},
         {"edges", f.edges},
         {"t_junctions", f.t_junctions},
         {"star_points", f.star_points},
         {"boundary_edges", f.boundary_edges},
         {"domain", domain},
         {"analysis_suitable", f.analysis_suitable ? nlohmann::ordered_json(*f.analysis_suitable)
                                                   : nlohmann::ordered_json(nullptr)},
         {"bezier_elements", json_count(f.bezier_elements)},
         {"nurbs_patches", json_count(f.nurbs_patches)},
         {"nurbs_control_points", json_count(f.nurbs_control_points)},
         {"valid", f.errors == 0},
         {"errors", f.errors},
         {"warnings", f.warnings}});
  }
  json model_violations = json::array();
  for (const Violation& v : s.model_violations)
    model_violations.push_back({{"kind", to_string(v.kind)},
                                {"severity", v.severity == Severity::kError ? "error" : "warning"},
                                {"message", v.message}});
  return {{"file", s.file},         {"model", s.name},
          {"units", s.units},       {"symmetry", s.symmetry},
          {"valid", s.valid()},     {"errors", s.errors},
          {"warnings", s.warnings}, {"model_violations", model_violations},
          {"surfaces", surfaces}};
}

std::string format_violation(const SurfaceReport& r, const Violation& v) {
  std::string out = r.index < 0         ? std::string("model: ")
                    : r.surface.empty() ? "surface " + std::to_string(r.index) + ": "
                                        : "surface '" + r.surface + "': ";
  if (v.severity == Severity::kWarning) out += "warning: ";
  return out + to_string(v.kind) + ": " + one_line(v.message);
}

}  // namespace loftsman::cli
