#pragma once
/// \file cad_import.h
/// IGES and STEP import through OpenCASCADE (formats.md) of B-spline / NURBS faces (analytic
/// faces converted to B-splines by OpenCASCADE) as one exact T-spline per face, keeping the
/// (u, v) parameterization. OpenCASCADE is confined to this adapter (target loftsman_io_occt;
/// export: io_occt/cad_export.h).

#include <filesystem>
#include <string>
#include <vector>

#include "loftsman/io/model.h"
#include "loftsman/io_occt/cad_format.h"

namespace loftsman {

/// What one imported face was and what it became.
struct CadFaceInfo {
  /// OpenCASCADE's type of the face's surface, e.g. "BSplineSurface", "Plane"
  std::string surface_type;
  int u_degree = 0, v_degree = 0;  ///< as in the file (after OpenCASCADE's conversion to B-spline)
  int nu = 0, nv = 0;              ///< control points of the imported (cubic) net; u runs along s
  bool rational = false;
  bool trimmed = false;   ///< the face's boundary is not the surface's natural boundary
  bool reversed = false;  ///< the face's normal is opposite to the surface's (s, t) normal
};

struct CadImportReport {
  std::size_t faces = 0;
  std::size_t control_points = 0;      ///< of all imported surfaces
  std::vector<CadFaceInfo> face_info;  ///< one per face, in order (face 1 first)
  std::vector<std::string> warnings;   ///< e.g. "face 2 is trimmed; imported untrimmed"
  std::string units;  ///< the file's length unit (the model's, see warnings if converted)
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
