#pragma once
/// \file cad_exchange.h
/// IGES 5.3 and STEP (AP214) exchange through OpenCASCADE (formats.md): export of the exact NURBS
/// conversion (extract/nurbs.h) as a sewn B-rep shell with the model's length unit written
/// explicitly, and import of B-spline / NURBS faces (analytic faces converted to B-splines by
/// OpenCASCADE) as one exact T-spline per face, keeping the (u, v) parameterization.
/// OpenCASCADE is confined to this adapter (target loftsman_io_occt).

#include <filesystem>
#include <string>
#include <vector>

#include "loftsman/extract/nurbs.h"
#include "loftsman/io/model.h"

namespace loftsman {

enum class CadFormat { kIges, kStep };
/// From the extension: .igs/.iges or .stp/.step (case-insensitive). \throw InvalidInput otherwise.
CadFormat cad_format_from_path(const std::filesystem::path& path);

struct CadExportOptions {
  /// Sewing tolerance as a fraction of the model's bounding-box diagonal.
  double sew_tolerance_relative = 1e-9;
};

struct CadExportReport {
  std::size_t surfaces = 0;      ///< T-spline surfaces exported
  std::size_t faces = 0;         ///< NURBS faces written
  std::size_t control_points = 0;  ///< of all NURBS faces
  std::size_t free_edges = 0;    ///< boundary edges of the sewn shells (collapsed sides not counted)
  std::size_t shells = 0;
};

/// Writes every surface of the model, converted exactly to NURBS, sewn together into shells (one
/// per connected piece: surfaces that meet edge to edge, like a hull and its deck, share a shell)
/// in one compound, atomically. The format follows the extension: IGES 5.3 (B-rep
/// faces, entity 128 surfaces) or STEP AP214; coordinates are written in Model::units with that
/// unit declared in the file, and every real with 17 significant digits (lossless).
/// \throw IoError on write failure; InvalidModel for a surface that cannot be converted;
/// InvalidInput for an unknown extension or unit.
CadExportReport export_cad(const Model& model, const std::filesystem::path& path, const CadExportOptions& opt = {});

/// The same, from already converted patches (one inner vector per surface).
CadExportReport export_cad_patches(const std::vector<std::vector<NurbsPatch>>& shells, const std::string& units,
                                   const std::filesystem::path& path, const CadExportOptions& opt = {});

/// What one imported face was and what it became.
struct CadFaceInfo {
  std::string surface_type;   ///< OpenCASCADE's type of the face's surface, e.g. "BSplineSurface", "Plane"
  int u_degree = 0, v_degree = 0;  ///< as in the file (after OpenCASCADE's conversion to B-spline)
  int nu = 0, nv = 0;         ///< control points of the imported (cubic) net; u runs along s
  bool rational = false;
  bool trimmed = false;       ///< the face's boundary is not the surface's natural boundary
  bool reversed = false;      ///< the face's normal is opposite to the surface's (s, t) normal
};

struct CadImportReport {
  std::size_t faces = 0;
  std::size_t control_points = 0;     ///< of all imported surfaces
  std::vector<CadFaceInfo> face_info;  ///< one per face, in order (face 1 first)
  std::vector<std::string> warnings;  ///< e.g. "face 2 is trimmed; imported untrimmed"
  std::string units;                  ///< the file's length unit (the model's, see warnings if converted)
};

/// One T-spline surface per face, named "face_<i>" with i from 1 in the file's face order, in the
/// file's own length unit (m, mm, cm, ft or in; any other unit is converted to mm, with a
/// warning). Each T-spline is the face's B-spline surface, raised to cubic where its degree is
/// lower, with the same (u, v) parameterization: evaluating the T-spline at (u, v) gives the
/// face surface's point at (u, v). A face on any other surface (plane, cylinder, revolution, ...)
/// comes in as OpenCASCADE's exact B-spline conversion of that surface over the face's parameter
/// range, with that B-spline's (u, v). Trimmed faces come in untrimmed, with a warning. Calls are
/// serialised (OpenCASCADE's exchange settings are process-wide; they are restored afterwards)
/// and write nothing to stdout.
/// \throw InvalidInput for an unknown extension; IoError naming the file and the reason
/// (missing, unreadable, not IGES/STEP, no faces, a surface of degree above 3 or with no exact
/// B-spline form).
Model import_cad(const std::filesystem::path& path, CadImportReport* report = nullptr);

}  // namespace loftsman
