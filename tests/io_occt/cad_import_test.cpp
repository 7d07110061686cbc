// Import of IGES and STEP B-spline faces as exact T-splines with the faces' own (u, v):
// the Series 60 hull (FreeCAD's example, 3 faces, millimetres), analytic faces, and the errors.

#include "loftsman/io_occt/cad_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS_Compound.hxx>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gp_Ax3.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>
#include <random>
#include <string>

#include "io_occt/occt_read_back.h"
#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/io/model.h"
#include "loftsman/io_occt/cad_export.h"
#include "loftsman/knots/validate.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

const fs::path kNurbs = fs::path(LOFTSMAN_SHARED_DATA) / "nurbs";

double size_of(const Model& m) {
  Point3 lo = m.surfaces[0].surface.points()[0], hi = lo;
  for (const auto& s : m.surfaces)
    for (const Point3& p : s.surface.points())
      for (std::size_t c = 0; c < 3; ++c)
        lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  return distance(lo, hi);
}

// Max distance between each T-spline and OpenCASCADE's face surface at the same random (u, v)
// over that surface's bounds, OpenCASCADE reading the file on its own (session unit `unit`).
double max_deviation(const Model& m, const fs::path& file, const char* unit, int per_face,
                     unsigned seed) {
  const testing::ReadBack rb = testing::read_back(file, unit);
  EXPECT_EQ(rb.faces.size(), m.surfaces.size());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (std::size_t f = 0; f < std::min(rb.faces.size(), m.surfaces.size()); ++f) {
    const opencascade::handle<Geom_Surface> s = BRep_Tool::Surface(rb.faces[f]);
    double u0, u1, v0, v1;
    s->Bounds(u0, u1, v0, v1);
    const DirectEvaluator ev(m.surfaces[f].surface);
    for (int k = 0; k < per_face; ++k) {
      // Corners and edges too: the first four samples are the corners.
      const double a = k < 4 ? (k & 1) : u01(rng), b = k < 4 ? (k >> 1) : u01(rng);
      const double u = u0 + (u1 - u0) * a, v = v0 + (v1 - v0) * b;
      gp_Pnt r;
      s->D0(u, v, r);
      worst = std::max(worst, distance(ev.point({u, v}), Point3(r.X(), r.Y(), r.Z())));
    }
  }
  return worst;
}

class Series60 : public ::testing::TestWithParam<std::string> {};

TEST_P(Series60, ThreeExactFacesInMillimetres) {
  const fs::path file = kNurbs / GetParam();
  CadImportReport rep;
  const Model m = import_cad(file, &rep);
  ASSERT_EQ(m.surfaces.size(), 3u);
  EXPECT_EQ(rep.faces, 3u);
  EXPECT_EQ(m.units, "mm");
  EXPECT_EQ(rep.units, "mm");
  EXPECT_EQ(m.surfaces[0].name, "face_1");
  EXPECT_EQ(m.surfaces[2].name, "face_3");
  ASSERT_EQ(rep.face_info.size(), 3u);
  // The hull sides: 18 x 54 bicubic nets, each T-spline vertex a NURBS control point.
  std::size_t total = 0;
  for (int f = 0; f < 2; ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(rep.face_info[f].nu, 18);
    EXPECT_EQ(rep.face_info[f].nv, 54);
    EXPECT_EQ(rep.face_info[f].u_degree, 3);
    EXPECT_EQ(m.surfaces[f].surface.n_control_points(), 972u);
    EXPECT_FALSE(rep.face_info[f].trimmed);
  }
  // The deck: a bilinear (degree 1) patch raised to cubic, trimmed by the sheer line.
  EXPECT_EQ(rep.face_info[2].u_degree, 1);
  EXPECT_EQ(rep.face_info[2].v_degree, 1);
  EXPECT_EQ(rep.face_info[2].nu, 4);
  EXPECT_EQ(m.surfaces[2].surface.n_control_points(), 16u);
  EXPECT_TRUE(rep.face_info[2].trimmed);
  for (const auto& s : m.surfaces) total += s.surface.n_control_points();
  EXPECT_EQ(rep.control_points, total);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_EQ(rep.warnings[0],
            "face 3 is trimmed; imported untrimmed (the whole underlying surface)");
  RecordProperty("hull_side_control_points", "972");
  // A model the rest of Loftsman accepts.
  for (const SurfaceReport& r : validate(m)) EXPECT_TRUE(is_valid(r.violations)) << r.surface;

  // L about 26.7 m in millimetres: the coordinates were not rescaled.
  const double size = size_of(m);
  EXPECT_GT(size, 26000.0);
  EXPECT_LT(size, 30000.0);
  const double dev = max_deviation(m, file, "MM", 400, 11);
  RecordProperty("max_deviation_relative", sci(dev / size));
  EXPECT_LE(dev, 1e-9 * size);
}

INSTANTIATE_TEST_SUITE_P(Files, Series60, ::testing::Values("s60.igs", "s60.step"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           return i.param.substr(i.param.find('.') + 1);
                         });

TEST(CadImport, IgesAndStepGiveTheSameHull) {
  const Model a = import_cad(kNurbs / "s60.igs"), b = import_cad(kNurbs / "s60.step");
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  const double size = size_of(a);
  for (std::size_t f = 0; f < a.surfaces.size(); ++f) {
    const auto& pa = a.surfaces[f].surface.points();
    const auto& pb = b.surfaces[f].surface.points();
    ASSERT_EQ(pa.size(), pb.size());
    // IGES carries about 10 significant digits in this file, STEP 13.
    for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_LE(distance(pa[k], pb[k]), 1e-8 * size);
  }
}

TEST(CadImport, ExportOfAnImportedHullComesBackUnchanged) {
  const Model m = import_cad(kNurbs / "s60.step");
  const testing::ScratchDir dir("s60_round_trip");
  for (const char* name : {"hull.step", "hull.igs"}) {
    SCOPED_TRACE(name);
    const CadExportReport rep = export_cad(m, dir / name);
    EXPECT_EQ(rep.faces, 3u);
    CadImportReport back_rep;
    const Model back = import_cad(dir / name, &back_rep);
    EXPECT_EQ(back.units, "mm");
    ASSERT_EQ(back.surfaces.size(), 3u);
    EXPECT_TRUE(back_rep.warnings.empty());  // exported untrimmed
    for (std::size_t f = 0; f < 3; ++f) {
      const auto& p0 = m.surfaces[f].surface.points();
      const auto& p1 = back.surfaces[f].surface.points();
      ASSERT_EQ(p0.size(), p1.size());
      double worst = 0;
      for (std::size_t k = 0; k < p0.size(); ++k) worst = std::max(worst, distance(p0[k], p1[k]));
      EXPECT_LE(worst, 1e-12 * size_of(m));
    }
  }
}

// A face of OpenCASCADE's own making, written as STEP in metres.
fs::path write_step(const fs::path& file, const std::vector<TopoDS_Face>& faces) {
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  for (const TopoDS_Face& f : faces) b.Add(c, f);
  // The units are taken when the writer is made (formats.md).
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  Interface_Static::SetCVal("write.step.unit", "M");
  STEPControl_Writer w;
  EXPECT_EQ(w.Transfer(c, STEPControl_AsIs), IFSelect_RetDone);
  EXPECT_EQ(w.Write(file.c_str()), IFSelect_RetDone);
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  Interface_Static::SetCVal("write.step.unit", "MM");
  return file;
}

TEST(CadImport, AnalyticFacesComeInAsTheirBSplineConversion) {
  const testing::ScratchDir dir("analytic");
  const gp_Pln plane(gp_Ax3(gp_Pnt(1, 2, 3), gp_Dir(0, 0.6, 0.8)));
  const gp_Cylinder cyl(gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 2.5);
  const TopoDS_Face pf = BRepBuilderAPI_MakeFace(plane, -1, 3, 0, 2).Face();
  const TopoDS_Face cf = BRepBuilderAPI_MakeFace(cyl, 0, 2.0, -1, 4).Face();
  const fs::path file = write_step(dir / "analytic.step", {pf, cf});
  CadImportReport rep;
  const Model m = import_cad(file, &rep);
  EXPECT_EQ(m.units, "m");
  ASSERT_EQ(m.surfaces.size(), 2u);
  EXPECT_EQ(rep.face_info[0].surface_type, "Plane");
  EXPECT_EQ(rep.face_info[1].surface_type, "CylindricalSurface");
  EXPECT_TRUE(rep.face_info[1].rational);
  EXPECT_TRUE(rep.warnings.empty()) << rep.warnings[0];
  // Every point of the T-splines lies on the analytic surfaces.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  const DirectEvaluator ep(m.surfaces[0].surface), ec(m.surfaces[1].surface);
  double worst_plane = 0, worst_cyl = 0;
  for (int k = 0; k < 300; ++k) {
    const ParamBox bp = ep.bounds(), bc = ec.bounds();
    const Point3 p = ep.point({bp.s0 + bp.width() * u01(rng), bp.t0 + bp.height() * u01(rng)});
    worst_plane = std::max(worst_plane, plane.Distance(gp_Pnt(p.x, p.y, p.z)));
    const Point3 q = ec.point({bc.s0 + bc.width() * u01(rng), bc.t0 + bc.height() * u01(rng)});
    worst_cyl = std::max(worst_cyl, std::abs(std::hypot(q.x, q.y) - 2.5));
    EXPECT_GE(q.z, -1 - 1e-12);
    EXPECT_LE(q.z, 4 + 1e-12);
  }
  EXPECT_LE(worst_plane, 1e-12 * 4);
  EXPECT_LE(worst_cyl, 1e-12 * 4);
  // A plane keeps its parameterisation: (u, v) = (-1, 0) is the face's corner.
  const gp_Pnt c0 = ElSLib::Value(-1, 0, plane);
  EXPECT_LE(distance(ep.point({-1, 0}), Point3(c0.X(), c0.Y(), c0.Z())), 1e-12);
  // Each control net spans the face exactly.
  EXPECT_LE(std::abs(ep.bounds().s0 + 1), 1e-15);
  EXPECT_LE(std::abs(ep.bounds().s1 - 3), 1e-15);
}

TEST(CadImport, TrimmedBSplineFaceWarnsAndComesInWhole) {
  // A bicubic Bezier face trimmed to the middle of its domain.
  TColgp_Array2OfPnt poles(1, 4, 1, 4);
  for (int i = 1; i <= 4; ++i)
    for (int j = 1; j <= 4; ++j) poles.SetValue(i, j, gp_Pnt(i, j, 0.2 * std::sin(1.0 * i * j)));
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0;
  knots(2) = 1;
  TColStd_Array1OfInteger mults(1, 2);
  mults(1) = mults(2) = 4;
  const opencascade::handle<Geom_BSplineSurface> s =
      new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  const TopoDS_Face trimmed = BRepBuilderAPI_MakeFace(s, 0.2, 0.7, 0.1, 0.9, 1e-7).Face();
  const TopoDS_Face whole = BRepBuilderAPI_MakeFace(s, 0, 1, 0, 1, 1e-7).Face();
  const testing::ScratchDir dir("trimmed");
  CadImportReport rep;
  const Model m = import_cad(write_step(dir / "t.stp", {whole, trimmed}), &rep);
  ASSERT_EQ(m.surfaces.size(), 2u);
  EXPECT_FALSE(rep.face_info[0].trimmed);
  EXPECT_TRUE(rep.face_info[1].trimmed);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_EQ(rep.warnings[0],
            "face 2 is trimmed; imported untrimmed (the whole underlying surface)");
  const DirectEvaluator ev(m.surfaces[1].surface);
  EXPECT_EQ(ev.bounds().s0, 0.0);
  EXPECT_EQ(ev.bounds().s1, 1.0);
  const gp_Pnt p = s->Value(0.05, 0.95);  // outside the trimmed face, on the surface
  EXPECT_LE(distance(ev.point({0.05, 0.95}), Point3(p.X(), p.Y(), p.Z())), 1e-12);
}

TEST(CadImport, DegreeAboveThreeIsRejected) {
  TColgp_Array2OfPnt poles(1, 6, 1, 4);
  for (int i = 1; i <= 6; ++i)
    for (int j = 1; j <= 4; ++j) poles.SetValue(i, j, gp_Pnt(i, j, 0.1 * i * j));
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0;
  knots(2) = 1;
  TColStd_Array1OfInteger um(1, 2), vm(1, 2);
  um(1) = um(2) = 6;
  vm(1) = vm(2) = 4;
  const opencascade::handle<Geom_BSplineSurface> s =
      new Geom_BSplineSurface(poles, knots, knots, um, vm, 5, 3);
  const testing::ScratchDir dir("degree5");
  const fs::path file = write_step(dir / "quintic.step", {BRepBuilderAPI_MakeFace(s, 1e-7).Face()});
  try {
    import_cad(file);
    ADD_FAILURE() << "no throw";
  } catch (const IoError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("quintic.step"), std::string::npos) << w;
    EXPECT_NE(w.find("degree 5 x 3"), std::string::npos) << w;
  }
}

TEST(CadImport, ErrorsNameTheFile) {
  const testing::ScratchDir dir("import_errors");
  auto expect_io_error = [](const fs::path& p, const std::string& what) {
    try {
      import_cad(p);
      ADD_FAILURE() << "no throw for " << p;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(e.where().file, p.string());
    }
  };
  expect_io_error(dir / "missing.igs", "no such file");
  expect_io_error(dir / "missing.step", "no such file");
  { std::ofstream(dir / "text.igs") << "This is a text file, not IGES.\n"; }
  { std::ofstream(dir / "text.step") << "This is a text file, not STEP.\n"; }
  { std::ofstream(dir / "empty.stp"); }
  expect_io_error(dir / "text.igs", "IGES");
  expect_io_error(dir / "text.step", "STEP");
  expect_io_error(dir / "empty.stp", "STEP");
  fs::create_directories(dir / "folder.step");
  expect_io_error(dir / "folder.step", "directory");
  try {
    import_cad(kNurbs / "LICENSE");
    ADD_FAILURE() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("LICENSE"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cad_format_from_path("hull.3dm"), InvalidInput);
  EXPECT_EQ(cad_format_from_path("HULL.IGES"), CadFormat::kIges);
  EXPECT_EQ(cad_format_from_path("a/b.Stp"), CadFormat::kStep);
}

}  // namespace
}  // namespace loftsman
