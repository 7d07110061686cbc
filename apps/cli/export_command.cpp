#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/errors.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io/mesh_io.h"
#include "loftsman/io/tsm.h"
#include "loftsman/io_occt/cad_export.h"
#include "loftsman/io_occt/cad_import.h"
#include "loftsman/knots/validate.h"

namespace loftsman::cli {
namespace {

bool is_cad(const std::filesystem::path& p) {
  try {
    cad_format_from_path(p);
    return true;
  } catch (const InvalidInput&) {
    return false;
  }
}

double size_of(const std::vector<const NamedSurface*>& surfaces) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const NamedSurface* ns : surfaces)
    for (const Point3& p : ns->surface.points())
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

}  // namespace

std::string export_surfaces(const Model& model, const std::vector<const NamedSurface*>& surfaces,
                            const std::filesystem::path& out, std::optional<double> tolerance,
                            bool mirror) {
  std::ostringstream os;
  if (mirror && model.symmetry != SymmetryPlane::kXZ)
    throw CliError(out.string(),
                   "--mirror writes a half model (symmetry xz) as the whole hull; "
                   "this model is not a half model");
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (mirror && (ext == ".tsm" || is_cad(out)))
    throw CliError(out.string(),
                   "--mirror is for mesh exports (.obj, .stl, .ply, .glb); IGES, "
                   "STEP and .tsm keep the half model as it is designed");
  if (ext == ".tsm") {
    if (surfaces.size() != 1)
      throw CliError(out.string(), ".tsm holds one surface; the model has " +
                                       std::to_string(surfaces.size()) +
                                       ": choose one with --surface");
    Model sub;
    sub.units = model.units;
    sub.surfaces.push_back(*surfaces.front());
    try {
      export_tsm(sub, "", out);
    } catch (const InvalidModel& e) {
      throw CliError(out.string(), e.what());
    }
    os << "wrote " << out.string() << ": T-Splines T-mesh of '" << surfaces.front()->name << "', "
       << surfaces.front()->surface.n_control_points() << " control points, units " << model.units
       << "\n";
    return os.str();
  }
  if (is_cad(out)) {
    Model sub;
    sub.name = model.name;
    sub.units = model.units;
    sub.symmetry = model.symmetry;
    for (const NamedSurface* ns : surfaces) sub.surfaces.push_back(*ns);
    const CadExportReport r = export_cad(sub, out);
    os << "wrote " << out.string() << ": " << r.faces << " NURBS face(s), " << r.control_points
       << " control points, " << r.shells << " sewn shell(s), " << r.free_edges
       << " free edges, units " << model.units << " (exact conversion)\n";
    return os.str();
  }
  MeshFormat format;
  try {
    format = mesh_format_from_path(out);
  } catch (const InvalidInput&) {
    throw CliError(out.string(),
                   "unknown output format '" + out.extension().string() +
                       "'; use .igs, .iges, .stp, .step, .obj, .stl, .ply, .glb or .tsm");
  }
  const double tol = tolerance ? *tolerance : 1e-3 * size_of(surfaces);
  if (!(tol > 0)) throw CliError(out.string(), "the tessellation tolerance must be positive");
  std::vector<NamedMesh> meshes;
  std::size_t tris = 0, verts = 0, dropped = 0;
  // Vertices closer than this are one point (a collapsed stem's), or on the centre plane.
  const double weld = 1e-9 * size_of(surfaces);
  for (const NamedSurface* ns : surfaces) {
    const BezierMesh bm(ns->surface);
    TriangleMesh m =
        tessellate(bm, {.chordal_tolerance = tol, .curvature = format == MeshFormat::kPly});
    dropped += weld_and_drop_degenerate(m, weld);
    if (mirror) m = mirrored_in_y(m, weld);
    tris += m.triangles.size();
    verts += m.positions.size();
    meshes.push_back({ns->name, std::move(m)});
  }
  write_mesh(meshes, model.units, out, format);
  os << "wrote " << out.string() << ": " << tris << " triangles, " << verts
     << " vertices, chordal tolerance " << tol << " " << model.units
     << (format == MeshFormat::kGlb ? " (glTF: metres, +Y up)" : "")
     << (mirror ? ", mirrored in y = 0 (the whole hull)" : "")
     << (dropped ? ", " + std::to_string(dropped) + " degenerate triangle(s) dropped" : "") << "\n";
  return os.str();
}

int run_export(const ExportOptions& o) {
  const Model model = load_model(o.model);
  const auto surfaces = select_surfaces(model, o.surface, o.model);
  for (const NamedSurface* ns : surfaces) {
    const auto v = validate(ns->surface);
    if (!is_valid(v))
      throw CliError(o.model, "surface '" + ns->name + "' is invalid; run 'loftsman validate " +
                                  o.model + "'");
  }
  if (o.tolerance && !(*o.tolerance > 0)) throw CliError(o.model, "--tolerance must be positive");
  std::cout << export_surfaces(model, surfaces, o.output, o.tolerance, o.mirror);
  return 0;
}

int run_import(const ImportOptions& o) {
  std::string ext = std::filesystem::path(o.input).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".tsm") {
    // Autodesk T-Splines: the T-mesh itself, as one T-spline surface.
    TsmFile file;
    const Model model = import_tsm(o.input, &file);
    write_model(model, o.output);
    std::cout << "read " << o.input << ": T-Splines T-mesh, " << file.n_live_faces() << " faces, "
              << file.n_live_vertices() << " vertices, "
              << model.surfaces.front().surface.n_control_points() << " control points, units "
              << model.units << "\n";
    std::cout << "wrote " << o.output << "\n";
    return 0;
  }
  CadImportReport report;
  const Model model = import_cad(o.input, &report);
  for (const std::string& w : report.warnings)
    std::cerr << "loftsman: warning: " << o.input << ": " << w << "\n";
  write_model(model, o.output);
  std::cout << "read " << o.input << ": " << report.faces << " face(s), " << report.control_points
            << " control points, units " << report.units << "\n";
  for (std::size_t i = 0; i < report.face_info.size(); ++i) {
    const CadFaceInfo& f = report.face_info[i];
    std::cout << "  face_" << i + 1 << ": " << f.surface_type << ", degree " << f.u_degree << " x "
              << f.v_degree << ", " << f.nu << " x " << f.nv << " control points"
              << (f.rational ? ", rational" : "")
              << (f.trimmed ? ", trimmed (imported untrimmed)" : "") << "\n";
  }
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

}  // namespace loftsman::cli
