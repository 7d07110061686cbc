#include "loftsman/io/model.h"

#include <array>
#include <map>

#include "loftsman/core/errors.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/knots/validate.h"

namespace loftsman {
namespace {

constexpr std::array<std::string_view, 5> kUnits{"m", "mm", "cm", "ft", "in"};

constexpr ViolationKind kModelProblem = ViolationKind::kModel;

std::string quoted(std::string_view s) {
  std::string q(1, '\'');
  q += s;
  q += '\'';
  return q;
}

}  // namespace

const char* to_string(SymmetryPlane p) {
  switch (p) {
    case SymmetryPlane::kNone:
      return "none";
    case SymmetryPlane::kXZ:
      return "xz";
    case SymmetryPlane::kXY:
      return "xy";
    case SymmetryPlane::kYZ:
      return "yz";
  }
  return "unknown";
}

bool is_known_unit(std::string_view units) {
  for (auto u : kUnits)
    if (u == units) return true;
  return false;
}

const NamedSurface& Model::surface(std::string_view wanted) const {
  for (const auto& s : surfaces)
    if (s.name == wanted) return s;
  std::string msg = "the model has no surface named " + quoted(wanted);
  if (surfaces.empty()) {
    msg += ": it has no surfaces at all";
  } else {
    msg += "; its surfaces are ";
    for (std::size_t i = 0; i < surfaces.size(); ++i)
      msg += (i ? ", " : "") + quoted(surfaces[i].name);
  }
  throw InvalidInput(msg);
}

std::vector<SurfaceReport> validate(const Model& m) {
  std::vector<SurfaceReport> out;
  SurfaceReport model_report{"", {}, -1};
  auto model_error = [&](std::string msg) {
    model_report.violations.push_back(
        {kModelProblem, Severity::kError, std::move(msg), {}, {}, {}});
  };

  if (m.surfaces.empty())
    model_error("the model has no surfaces: add at least one T-spline surface");
  if (!is_known_unit(m.units)) {
    std::string msg = "unknown length unit " + quoted(m.units) + ": use one of ";
    for (std::size_t i = 0; i < kUnits.size(); ++i) msg += (i ? ", " : "") + std::string(kUnits[i]);
    model_error(msg);
  }
  std::map<std::string, std::vector<std::size_t>> by_name;
  for (std::size_t i = 0; i < m.surfaces.size(); ++i) {
    if (m.surfaces[i].name.empty())
      model_error("surface " + std::to_string(i) +
                  " has no name: give every surface a unique name");
    else
      by_name[m.surfaces[i].name].push_back(i);
  }
  for (const auto& [name, idx] : by_name) {
    if (idx.size() < 2) continue;
    std::string msg =
        std::to_string(idx.size()) + " surfaces are named " + quoted(name) + " (surfaces ";
    for (std::size_t k = 0; k < idx.size(); ++k) msg += (k ? ", " : "") + std::to_string(idx[k]);
    model_error(msg + "): surface names must be unique, rename all but one");
  }
  if (!model_report.violations.empty()) out.push_back(std::move(model_report));

  for (std::size_t i = 0; i < m.surfaces.size(); ++i) {
    const TSpline& ts = m.surfaces[i].surface;
    std::vector<Violation> vs = loftsman::validate(ts);
    // What only the extraction finds on a surface with star points: a blending function from
    // outside a star point's rings reaching into them.
    if (is_valid(vs) && ts.mesh().has_star_points()) try {
        const BezierMesh check(ts);
      } catch (const InvalidModel& e) {
        vs.push_back({ViolationKind::kStarRegion, Severity::kError, e.what(), {}, {}, {}});
      }
    out.push_back({m.surfaces[i].name, std::move(vs), static_cast<int>(i)});
  }
  return out;
}

}  // namespace loftsman
