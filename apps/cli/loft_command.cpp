// loftsman offsets: offset tables to T-spline hulls (ops/loft_stations.h): every station fitted
// within the tolerance, the curves lofted exactly (rows keep their own knots), optionally the
// smooth approximate loft; prints the counts, the deviations and, at a draft, the hydrostatics.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/format.h"
#include "loftsman/hull/hydrostatics.h"
#include "loftsman/io/atomic_file.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io/mesh_io.h"
#include "loftsman/io/model_hull.h"
#include "loftsman/io/offsets.h"
#include "loftsman/ops/loft_stations.h"
#include "loftsman/ops/simplify.h"

namespace loftsman::cli {

int run_offsets(const OffsetsCliOptions& o) {
  std::vector<std::filesystem::path> files(o.files.begin(), o.files.end());
  const OffsetTable table = read_offsets(files);
  const std::string& file = o.files.front();
  Model m;
  m.name = std::filesystem::path(o.output).stem().stem().string();
  m.units = o.units;
  m.metadata["source"] = table.source;
  m.metadata["station_tolerance"] = format_g(o.tolerance, 6) + " " + o.units;
  if (o.approximate > 0)
    m.metadata["approximate_tolerance"] = format_g(o.approximate, 6) + " " + o.units;
  bool half = true;
  for (const OffsetSurface& s : table.surfaces) {
    StationLoftOptions lo;
    lo.fit.tolerance = o.tolerance;
    lo.fit.fairness = o.fairness;
    lo.approximate_tolerance = o.approximate;
    StationLoftReport r;
    const TSpline ts = guarded(file, [&] { return loft_stations(s.stations, lo, &r); });
    const OffsetSurfaceInfo info = describe(s);
    half &= info.min.y >= -o.tolerance;
    char line[640];
    std::snprintf(line, sizeof line,
                  "surface '%s': %zu stations, %zu offset points -> station curves %zu control "
                  "points, offset points within %.4g %s of them (rms per station up to %.4g)\n",
                  s.name.c_str(), info.stations, info.points, r.curve_points, r.max_point_deviation,
                  o.units.c_str(),
                  std::max_element(r.stations.begin(), r.stations.end(),
                                   [](const CurveFitReport& a, const CurveFitReport& b) {
                                     return a.rms_deviation < b.rms_deviation;
                                   })
                      ->rms_deviation);
    std::cout << line;
    std::snprintf(
        line, sizeof line,
        "  exact loft: %zu control points (the same surface as NURBS %zu, a C2 NURBS skin "
        "on the union knots %zu: T-spline / skin %.2f), curves on it to %.2g %s\n",
        r.loft.tspline_points, r.loft.nurbs_points, r.loft.skin_nurbs_points,
        static_cast<double>(r.loft.tspline_points) / static_cast<double>(r.loft.skin_nurbs_points),
        r.loft.max_curve_deviation, o.units.c_str());
    std::cout << line;
    if (o.approximate > 0) {
      const PointFitReport& a = r.approximate;
      std::snprintf(
          line, sizeof line,
          "  approximate loft (C2) within %.4g %s: %zu control points (%.2f of the exact loft, "
          "%.2f of the skin), every offset point within %.4g %s (rms %.4g)%s\n",
          o.approximate, o.units.c_str(), a.control_points,
          static_cast<double>(a.control_points) / static_cast<double>(r.loft.tspline_points),
          static_cast<double>(a.control_points) / static_cast<double>(r.loft.skin_nurbs_points),
          a.max_deviation, o.units.c_str(), a.rms_deviation,
          r.approximated
              ? "; kept"
              : (a.converged ? "; not fewer than the exact loft's: the exact loft is kept"
                             : "; NOT within the tolerance: the exact loft is kept"));
      std::cout << line;
    }
    m.surfaces.push_back({s.name, ts});
  }
  m.symmetry = half ? SymmetryPlane::kXZ : SymmetryPlane::kNone;
  if (o.draft) {
    HydrostaticsOptions ho;
    ho.close_planar_openings = true;
    // Separately lofted parts meet within the tolerance, not exactly: report the closure error
    // rather than refuse it.
    ho.closure_tolerance = -1;
    ho.length_unit = o.units;
    ho.metres_per_unit = metres_per_unit(o.units);
    const Hydrostatics h = guarded(file, [&] {
      return hydrostatics(model_hull(m), {*o.draft, 0, 0}, ho);
    });
    char line[512];
    std::snprintf(line, sizeof line,
                  "hydrostatics at draft %.4g %s (%s): volume %.6g %s^3, displacement %.6g t, LCB "
                  "%.5g, KB %.5g, Awp %.6g, wetted surface %.6g, Lwl %.5g, Bwl %.5g, Cb %.4f, Cp "
                  "%.4f, Cwp %.4f, closure error %.2g\n",
                  *o.draft, o.units.c_str(), half ? "both halves" : "as given", h.volume,
                  o.units.c_str(), h.displacement, h.lcb, h.vcb, h.awp, h.wetted_surface, h.lwl,
                  h.bwl, h.cb, h.cp, h.cwp, h.closure_error);
    std::cout << line;
  }
  write_model(m, o.output);
  std::cout << "wrote " << o.output << " (" << (half ? "a half hull, symmetry xz" : "symmetry none")
            << ", units " << o.units << ")\n";
  return 0;
}

namespace {

// Curves file: {"units": "m", "curves": [{"knots": [...], "points": [[x, y, z], ...],
// "weights": [...]}, ...], "params": [...]}; "units", "weights" and "params" optional.
struct CurvesFile {
  std::vector<BSplineCurve> curves;
  std::vector<double> params;
  std::string units = "m";
};

CurvesFile read_curves(const std::string& file) {
  if (std::filesystem::is_directory(file))
    throw IoError({file, 0, ""}, "is a directory, not a curves file");
  const nlohmann::json j = parse_json_strict(read_file(file), file);
  CurvesFile out;
  auto numbers = [&](const nlohmann::json& a, const std::string& ptr) {
    if (!a.is_array()) throw IoError({file, 0, ptr}, "must be an array of numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number())
        throw IoError({file, 0, ptr + "/" + std::to_string(i)}, "must be a number");
      v.push_back(a[i].get<double>());
    }
    return v;
  };
  if (!j.is_object() || !j.contains("curves") || !j["curves"].is_array())
    throw IoError({file, 0, ""}, "must be an object with an array \"curves\"");
  if (j.contains("units")) {
    if (!j["units"].is_string())
      throw IoError({file, 0, "/units"}, "must be a string (m, mm, cm, ft, in)");
    out.units = j["units"].get<std::string>();
  }
  if (j.contains("params")) out.params = numbers(j["params"], "/params");
  for (std::size_t c = 0; c < j["curves"].size(); ++c) {
    const std::string ptr = "/curves/" + std::to_string(c);
    const nlohmann::json& jc = j["curves"][c];
    if (!jc.is_object() || !jc.contains("knots") || !jc.contains("points"))
      throw IoError({file, 0, ptr}, "a curve needs \"knots\" and \"points\"");
    BSplineCurve bc;
    bc.knots = numbers(jc["knots"], ptr + "/knots");
    if (!jc["points"].is_array())
      throw IoError({file, 0, ptr + "/points"}, "must be an array of [x, y, z]");
    for (std::size_t i = 0; i < jc["points"].size(); ++i) {
      const std::string pp = ptr + "/points/" + std::to_string(i);
      const std::vector<double> xyz = numbers(jc["points"][i], pp);
      if (xyz.size() != 3) throw IoError({file, 0, pp}, "a point is [x, y, z]");
      bc.points.push_back({xyz[0], xyz[1], xyz[2]});
    }
    if (jc.contains("weights")) bc.weights = numbers(jc["weights"], ptr + "/weights");
    out.curves.push_back(std::move(bc));
  }
  return out;
}

}  // namespace

int run_loft(const LoftCliOptions& o) {
  const CurvesFile cf = read_curves(o.curves);
  LoftOptions lo;
  lo.params = cf.params;
  if (const std::string why = check_loft(cf.curves, lo); !why.empty())
    throw CliError(o.curves, why);
  LoftReport r;
  TSpline ts = guarded(o.curves, [&] { return loft(cf.curves, lo, &r); });
  std::size_t n = 0;
  for (const BSplineCurve& c : cf.curves) n += c.points.size();
  char line[512];
  std::snprintf(
      line, sizeof line,
      "lofted %zu curves (%zu control points): %zu T-spline control points; the same surface as "
      "NURBS %zu; a C2 NURBS skin on the union knots %zu (T-spline / skin %.2f); curves on the "
      "surface to %.2g %s\n",
      cf.curves.size(), n, r.tspline_points, r.nurbs_points, r.skin_nurbs_points,
      static_cast<double>(r.tspline_points) / static_cast<double>(r.skin_nurbs_points),
      r.max_curve_deviation, cf.units.c_str());
  std::cout << line;
  if (o.simplify > 0) {
    SimplifyOptions so;
    so.tolerance = o.simplify;
    so.keep_repeated_knots = false;  // the loft's double knots are construction, not creases
    SimplifyReport sr;
    TSpline simpler = guarded(o.curves, [&] { return simplify(ts, so, &sr); });
    const bool kept = simpler.n_control_points() < ts.n_control_points();
    std::snprintf(line, sizeof line, "simplified within %.4g %s: %zu control points, %s\n",
                  o.simplify, cf.units.c_str(), sr.control_points,
                  kept ? "kept (bound on the deviation from the exact loft shown above)"
                       : "not fewer than the exact loft's; the exact loft is kept");
    std::cout << line;
    if (kept) ts = std::move(simpler);
  }
  Model m;
  m.name = std::filesystem::path(o.output).stem().stem().string();
  m.units = cf.units;
  m.metadata["source"] = std::filesystem::path(o.curves).filename().string();
  m.surfaces.push_back({"loft", ts});
  write_model(m, o.output);
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

}  // namespace loftsman::cli
