#pragma once
// Reading IGES and STEP files back with OpenCASCADE, independently of the adapter under test
// (its own readers, its own free-edge analysis), for the io_occt tests.

#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Surface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "loftsman/core/types.h"

namespace loftsman::testing {

/// A fresh directory under the build tree for one test's files; removed afterwards unless the
/// test failed (then kept for inspection).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::path(LOFTSMAN_BINARY_DIR) / "test_io_occt" /
              (name + "." + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }

 private:
  std::filesystem::path path_;
};

struct ReadBack {
  TopoDS_Shape shape;
  std::vector<TopoDS_Face> faces;
  int shells = 0;
  std::string file_unit;  ///< IGES: unit flag as "flag:<n>"; STEP: OpenCASCADE's unit name
  int iges_version = 0;
};

/// Reads the file with OpenCASCADE in session unit `session_unit` ("M", "MM", ...).
inline ReadBack read_back(const std::filesystem::path& p, const char* session_unit) {
  ReadBack r;
  const std::string ext = p.extension().string();
  if (ext == ".igs" || ext == ".iges") {
    IGESControl_Reader reader;
    // Read by the IGES reader when the file is loaded.
    Interface_Static::SetCVal("xstep.cascade.unit", session_unit);
    EXPECT_EQ(reader.ReadFile(p.c_str()), IFSelect_RetDone) << p;
    const IGESData_GlobalSection& gs = reader.IGESModel()->GlobalSection();
    r.file_unit = "flag:" + std::to_string(gs.UnitFlag());
    r.iges_version = gs.IGESVersion();
    reader.TransferRoots();
    r.shape = reader.OneShape();
  } else {
    STEPControl_Reader reader;
    EXPECT_EQ(reader.ReadFile(p.c_str()), IFSelect_RetDone) << p;
    TColStd_SequenceOfAsciiString len, ang, sol;
    reader.FileUnits(len, ang, sol);
    if (len.Length() > 0) r.file_unit = len(1).ToCString();
    Interface_Static::SetCVal("xstep.cascade.unit", session_unit);
    reader.TransferRoots();
    r.shape = reader.OneShape();
  }
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  for (TopExp_Explorer ex(r.shape, TopAbs_FACE); ex.More(); ex.Next())
    r.faces.push_back(TopoDS::Face(ex.Current()));
  for (TopExp_Explorer ex(r.shape, TopAbs_SHELL); ex.More(); ex.Next()) ++r.shells;
  return r;
}

/// Free edges by ShapeAnalysis_FreeBounds: edges of the free-boundary wires.
inline int free_edges(const TopoDS_Shape& s) {
  ShapeAnalysis_FreeBounds fb(s, Standard_False, Standard_False);
  int n = 0;
  for (TopExp_Explorer ex(fb.GetClosedWires(), TopAbs_EDGE); ex.More(); ex.Next())
    if (!BRep_Tool::Degenerated(TopoDS::Edge(ex.Current()))) ++n;
  for (TopExp_Explorer ex(fb.GetOpenWires(), TopAbs_EDGE); ex.More(); ex.Next())
    if (!BRep_Tool::Degenerated(TopoDS::Edge(ex.Current()))) ++n;
  return n;
}

/// Distance from p to the nearest of the faces' surfaces, over each face's parameter bounds.
inline double distance_to_faces(const Point3& p, const std::vector<TopoDS_Face>& faces) {
  double best = std::numeric_limits<double>::infinity();
  for (const TopoDS_Face& f : faces) {
    double u0, u1, v0, v1;
    BRepTools::UVBounds(f, u0, u1, v0, v1);
    GeomAPI_ProjectPointOnSurf proj(gp_Pnt(p.x, p.y, p.z), BRep_Tool::Surface(f), u0, u1, v0, v1);
    if (proj.NbPoints() > 0) best = std::min(best, proj.LowerDistance());
  }
  return best;
}

}  // namespace loftsman::testing
