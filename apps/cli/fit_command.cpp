// loftsman fit: simplify NURBS or T-spline surfaces into T-splines within a tolerance (ops/fit.h),
// printing the control points before and after, the residual bound and the sampled deviation, and
// optionally the displaced volume of both at a draft.

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/format.h"
#include "loftsman/hull/hydrostatics.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io/mesh_io.h"
#include "loftsman/io/model_hull.h"
#include "loftsman/io/offsets.h"
#include "loftsman/io_occt/cad_import.h"
#include "loftsman/io_occt/mesh_read.h"
#include "loftsman/ops/fit.h"

namespace loftsman::cli {

namespace {

std::string lower_extension(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Targets fitted as points: triangle meshes (their vertices) and point clouds ("x y z" lines or a
// CSV with x, y, z columns, read as an offset point list: io/offsets.h).
bool is_points_file(const std::string& file) {
  const std::string ext = lower_extension(file);
  return ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".xyz" || ext == ".txt" ||
         ext == ".csv" || ext == ".dat";
}

// The points, and for a triangle mesh the indices of its boundary vertices (its outline).
std::pair<std::vector<Point3>, std::vector<std::size_t>> read_points(const std::string& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".stl" || ext == ".obj" || ext == ".ply") {
    TriangleMesh m = read_mesh(file);
    std::vector<std::size_t> boundary = boundary_vertices(m);
    return {std::move(m.positions), std::move(boundary)};
  }
  std::vector<Point3> out;
  for (const OffsetSurface& s : read_offsets({file}).surfaces)
    for (const auto& st : s.stations) out.insert(out.end(), st.begin(), st.end());
  return {out, {}};
}

Model load_target(const std::string& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".igs" || ext == ".iges" || ext == ".stp" || ext == ".step")
    return guarded(file, [&] { return import_cad(file); });
  return load_model(file);
}

// Points (a mesh's vertices, a point cloud) fitted by one T-spline, parameterized by projection
// onto the base (a surface of --base, or the plane of the points' principal directions).
int fit_mesh(const FitCliOptions& o) {
  const auto [pts, outline] = guarded(o.target, [&] { return read_points(o.target); });
  TSpline base;
  std::string base_name = "the plane of the points' principal directions";
  if (!o.base.empty()) {
    const Model bm = load_model(o.base);
    const auto chosen = select_surfaces(bm, o.base_surface, o.base);
    if (chosen.size() != 1)
      throw CliError(o.base, "the base model has " + std::to_string(chosen.size()) +
                                 " surfaces; choose one with --base-surface");
    base = chosen.front()->surface;
    base_name = "'" + chosen.front()->name + "' of " + o.base;
  } else {
    base = guarded(o.target, [&] { return plane_base(pts); });
  }
  PointFitOptions po;
  po.tolerance = o.tolerance;
  if (o.fairness > 0) po.fairness = o.fairness;
  po.analysis_suitable = !o.not_analysis_suitable;
  po.max_rounds = o.max_rounds;
  // With a base the mesh's outline is kept (fitted as the sides); the plane's rectangle does not
  // follow an outline.
  const bool keep_outline =
      !o.base.empty() && !o.free_boundary && !o.hold_boundary && !outline.empty();
  if (keep_outline) po.boundary_points = outline;
  if (o.hold_boundary) {
    if (o.base.empty())
      throw CliError(o.target, "--hold-boundary holds the base's sides: give the base with --base");
    po.hold_boundary.fill(o.tolerance);
  }
  if (isatty(fileno(stderr)) != 0)
    po.progress = [](int round, std::size_t n, double dev) {
      std::fprintf(stderr, "\r  fitting: round %d, %zu control points, deviation %.4g   ", round, n,
                   dev);
    };
  PointFitReport r;
  const TSpline fit = guarded(o.target, [&] {
    const std::string why = check_fit_points(base, pts, po);
    if (!why.empty()) throw CliError(o.target, why);
    return fit_points(base, pts, po, &r);
  });
  if (po.progress) std::fprintf(stderr, "\r%80s\r", "");
  char line[512];
  std::snprintf(line, sizeof line,
                "fit %zu points (parameters from %s): %zu control points, deviation max %.4g "
                "rms %.4g (foot-point distances), %d rounds%s%s\n",
                r.points, base_name.c_str(), r.control_points, r.max_deviation, r.rms_deviation,
                r.rounds,
                keep_outline      ? ", the mesh's outline kept as the sides"
                : o.hold_boundary ? ", the base's sides held"
                                  : "",
                r.converged ? "" : " (NOT within the tolerance: round or point limit reached)");
  std::cout << line;
  Model out;
  out.name = std::filesystem::path(o.target).stem().string();
  out.units = o.units;
  out.metadata["fitted_from"] = std::filesystem::path(o.target).filename().string();
  out.metadata["fit_tolerance"] = format_g(o.tolerance, 6) + " " + o.units;
  out.surfaces.push_back({"fit", fit});
  write_model(out, o.output);
  std::cout << "wrote " << o.output << "\n";
  return r.converged ? 0 : 1;
}

double hull_volume(const Model& m, double draft) {
  const HullModel hull = model_hull(m);
  HydrostaticsOptions o;
  o.close_planar_openings = true;
  o.closure_tolerance = -1;
  o.metres_per_unit = metres_per_unit(m.units);
  return hydrostatics(hull, {draft, 0, 0}, o).volume;
}

}  // namespace

int run_fit(const FitCliOptions& o) {
  if (is_points_file(o.target)) return fit_mesh(o);
  if (!o.base.empty())
    throw CliError(o.base, "--base is for fitting points (a triangle mesh or a point cloud)");
  if (o.hold_boundary)
    throw CliError(o.target,
                   "--hold-boundary is for fitting points with --base; a surface's boundary is "
                   "held unless --free-boundary");
  const Model target = load_target(o.target);
  const auto chosen = select_surfaces(target, o.surface, o.target);
  Model out = target;
  out.surfaces.clear();
  const bool tty = isatty(fileno(stderr)) != 0;
  std::size_t before = 0, after = 0;
  bool all_converged = true;
  for (const NamedSurface* ns : chosen) {
    SimplifyOptions so;
    so.tolerance = o.tolerance;
    so.fairness = o.fairness;
    so.analysis_suitable = !o.not_analysis_suitable;
    so.max_rounds = o.max_rounds;
    so.keep_boundary = !o.free_boundary;
    if (tty)
      so.progress = [&](int round, std::size_t n, double res) {
        std::fprintf(stderr, "\r  fitting '%s': round %d, %zu control points, residual %.4g %s   ",
                     ns->name.c_str(), round, n, res, target.units.c_str());
      };
    SimplifyReport r;
    const TSpline fit = guarded(o.target, [&] {
      const std::string why = check_simplify(ns->surface, so);
      if (!why.empty()) throw CliError(o.target, "surface '" + ns->name + "': " + why);
      return simplify(ns->surface, so, &r);
    });
    if (tty) std::fprintf(stderr, "\r%80s\r", "");
    before += r.target_points;
    after += r.control_points;
    char line[512];
    std::snprintf(line, sizeof line,
                  "fit '%s': %zu -> %zu control points (%.3f), %s %.4g %s%s, sampled deviation "
                  "max %.4g rms %.4g %s at %zu points, %d rounds%s%s\n",
                  ns->name.c_str(), r.target_points, r.control_points,
                  static_cast<double>(r.control_points) / static_cast<double>(r.target_points),
                  r.residual_bounds_deviation ? "deviation <=" : "control-point residual",
                  r.max_residual, target.units.c_str(),
                  r.residual_bounds_deviation ? " (bound)" : "", r.max_deviation, r.rms_deviation,
                  target.units.c_str(), r.samples, r.rounds,
                  so.keep_boundary ? ", boundary held" : "",
                  r.converged ? "" : " (NOT within the tolerance: round limit reached)");
    std::cout << line;
    all_converged &= r.converged;
    out.surfaces.push_back({ns->name, fit});
  }
  if (chosen.size() > 1) {
    char line[160];
    std::snprintf(line, sizeof line, "total: %zu -> %zu control points (%.3f)\n", before, after,
                  static_cast<double>(after) / static_cast<double>(before));
    std::cout << line;
  }
  if (o.draft) {
    const double v0 = guarded(o.target, [&] { return hull_volume(target, *o.draft); });
    const double v1 = guarded(o.target, [&] { return hull_volume(out, *o.draft); });
    char line[256];
    std::snprintf(line, sizeof line,
                  "displaced volume at draft %.6g %s: %.7g -> %.7g %s^3 (%+.4f %%)\n", *o.draft,
                  target.units.c_str(), v0, v1, target.units.c_str(), 100 * (v1 - v0) / v0);
    std::cout << line;
  }
  out.metadata["fitted_from"] = std::filesystem::path(o.target).filename().string();
  out.metadata["fit_tolerance"] = std::to_string(o.tolerance) + " " + target.units;
  write_model(out, o.output);
  std::cout << "wrote " << o.output << "\n";
  return all_converged ? 0 : 1;
}

}  // namespace loftsman::cli
