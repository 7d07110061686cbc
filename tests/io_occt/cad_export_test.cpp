// IGES 5.3 and STEP AP214 export of the exact NURBS conversion, checked by reading each file back
// with OpenCASCADE: the surface lies on the read-back faces, the declared unit is the model's,
// and the sewn shells have free edges only where the T-spline has a boundary.

#include "loftsman/io_occt/cad_export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Surface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "io_occt/occt_read_back.h"
#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io_occt/cad_import.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

// A curved sheet with T-junctions: s-lines 3 and 5 stop short, t-line 4 starts at s-line 2.
// Non-uniform knots, three weights != 1. `offset` moves it in x (a second, disjoint surface).
TSpline t_junction_sheet(double offset = 0.0) {
  IndexLines L;
  L.s_knots = {0, 0, 1, 2.5, 3, 4.5, 6, 6};
  L.t_knots = {0, 0, 1.5, 2, 3.5, 5, 5};
  const int ni = 8, nj = 7;
  for (int i = 0; i < ni; ++i) {
    int from = 0, to = nj - 1;
    if (i == 3) to = 4;    // T-junction at index (3, 4)
    if (i == 5) from = 2;  // T-junction at index (5, 2)
    for (int j = from; j < to; ++j) L.s_lines.push_back({i, j, j + 1});
  }
  for (int j = 0; j < nj; ++j)
    for (int i = (j == 4 ? 2 : 0); i + 1 < ni; ++i)
      L.t_lines.push_back({j, i, i + 1});  // T at (2, 4)
  std::vector<std::array<int, 2>> ij;
  FaceList fl = face_list_from_index_lines(L, &ij);
  fl.weights.assign(fl.points.size(), 1.0);
  for (std::size_t v = 0; v < fl.points.size(); ++v) {
    const double i = ij[v][0], j = ij[v][1];
    fl.points[v] = {offset + 1.3 * i + 0.1 * j, 0.9 * j + 0.05 * i * i,
                    0.6 * std::sin(0.7 * i) * std::cos(0.5 * j) + 0.04 * i * j};
    if ((ij[v][0] == 2 && ij[v][1] == 3) || (ij[v][0] == 4 && ij[v][1] == 2)) fl.weights[v] = 1.7;
    if (ij[v][0] == 6 && ij[v][1] == 4) fl.weights[v] = 0.6;
  }
  TSpline ts = tspline_from_face_list(fl);
  EXPECT_TRUE(is_valid(validate(ts)));
  return ts;
}

int count_t_junctions(const TSpline& ts) {
  int n = 0;
  for (std::size_t v = 0; v < ts.mesh().n_vertices(); ++v)
    n += ts.mesh().is_t_junction(VertexId(v)) && !ts.mesh().is_boundary(VertexId(v));
  return n;
}

double model_size(const TSpline& ts) {
  Point3 lo = ts.points()[0], hi = lo;
  for (const Point3& p : ts.points())
    for (std::size_t c = 0; c < 3; ++c)
      lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  return distance(lo, hi);
}

std::vector<Param> sample_params(const ParamBox& b, int n_grid, int n_random, unsigned seed) {
  std::vector<Param> out;
  for (int a = 0; a <= n_grid; ++a)
    for (int c = 0; c <= n_grid; ++c)
      out.push_back({b.s0 + b.width() * a / n_grid, b.t0 + b.height() * c / n_grid});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < n_random; ++k)
    out.push_back({b.s0 + b.width() * u(rng), b.t0 + b.height() * u(rng)});
  return out;
}

double mm_per(const std::string& unit) {
  return unit == "m" ? 1000.0 : 1.0;
}
const char* occt_unit(const std::string& unit) {
  return unit == "m" ? "M" : "MM";
}

struct ExportCase {
  std::string ext, unit;
};
void PrintTo(const ExportCase& c, std::ostream* os) {
  *os << c.ext << " in " << c.unit;
}

class ExportRoundTrip : public ::testing::TestWithParam<ExportCase> {};

TEST_P(ExportRoundTrip, SurfaceLiesOnReadBackFacesInTheDeclaredUnit) {
  const ExportCase c = GetParam();
  const TSpline ts = t_junction_sheet();
  ASSERT_GE(count_t_junctions(ts), 3);
  Model m;
  m.name = "t-junction sheet";
  m.units = c.unit;
  m.surfaces.push_back({"sheet", ts});
  const testing::ScratchDir dir("roundtrip_" + c.unit + c.ext.substr(1));
  const fs::path file = dir / ("sheet" + c.ext);
  const CadExportReport rep = export_cad(m, file, {});
  EXPECT_EQ(rep.surfaces, 1u);
  EXPECT_EQ(rep.shells, 1u);
  const std::vector<NurbsPatch> patches = to_nurbs(ts);
  EXPECT_EQ(rep.faces, patches.size());
  std::size_t cps = 0;
  for (const NurbsPatch& p : patches) cps += p.n_control_points();
  EXPECT_EQ(rep.control_points, cps);
  EXPECT_TRUE(patches[0].is_rational());
  // A rectangular sheet: its four sides, nothing else.
  EXPECT_EQ(rep.free_edges, 4u);
  // Only the target is left in the directory: no temporary files.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(e.path(), file);
  }
  EXPECT_EQ(entries, 1);

  // Read back in the model's own unit.
  const testing::ReadBack rb = testing::read_back(file, occt_unit(c.unit));
  ASSERT_EQ(rb.faces.size(), patches.size());
  EXPECT_EQ(rb.shells, 1);
  EXPECT_EQ(testing::free_edges(rb.shape), 4);
  if (c.ext == ".igs") {
    EXPECT_EQ(rb.iges_version, 11);  // IGES 5.3
    EXPECT_EQ(rb.file_unit, c.unit == "m" ? "flag:6" : "flag:2");
  } else {
    EXPECT_EQ(rb.file_unit, c.unit == "m" ? "metre" : "millimetre");
  }

  const DirectEvaluator ev(ts);
  const double size = model_size(ts);
  const std::vector<Param> params = sample_params(ev.bounds(), 20, 300, 7);
  ASSERT_GE(params.size(), 500u);
  double worst = 0, worst_same_param = 0;
  for (const Param& q : params) {
    const Point3 p = ev.point(q);
    worst = std::max(worst, testing::distance_to_faces(p, rb.faces));
    // The knots are written losslessly, so the read-back face has our (s, t) as well.
    double best = std::numeric_limits<double>::infinity();
    for (const TopoDS_Face& f : rb.faces) {
      double u0, u1, v0, v1;
      BRep_Tool::Surface(f)->Bounds(u0, u1, v0, v1);
      if (q.s < u0 || q.s > u1 || q.t < v0 || q.t > v1) continue;
      const gp_Pnt r = BRep_Tool::Surface(f)->Value(q.s, q.t);
      best = std::min(best, distance(p, Point3(r.X(), r.Y(), r.Z())));
    }
    worst_same_param = std::max(worst_same_param, best);
  }
  RecordProperty("max_distance_relative", sci(worst / size));
  EXPECT_LE(worst, 1e-9 * size) << "model size " << size;
  EXPECT_LE(worst_same_param, 1e-9 * size);

  // The unit as another CAD system sees it: read in millimetres, the corner point is scaled by
  // the unit's length in mm (1000 for a metre file, 1 for a millimetre file).
  const testing::ReadBack mm = testing::read_back(file, "MM");
  const Point3 corner = ev.point({ev.bounds().s1, ev.bounds().t1});  // far from the origin
  ASSERT_GT(norm(corner.as_vec()), 0.5 * size);
  const Point3 corner_mm{corner.x * mm_per(c.unit), corner.y * mm_per(c.unit),
                         corner.z * mm_per(c.unit)};
  double nearest = std::numeric_limits<double>::infinity();
  for (TopExp_Explorer ex(mm.shape, TopAbs_VERTEX); ex.More(); ex.Next()) {
    const gp_Pnt v = BRep_Tool::Pnt(TopoDS::Vertex(ex.Current()));
    nearest = std::min(nearest, distance(corner_mm, Point3(v.X(), v.Y(), v.Z())));
  }
  EXPECT_LE(nearest, 1e-9 * size * mm_per(c.unit))
      << "corner " << corner_mm.x << " " << corner_mm.y << " " << corner_mm.z;
}

INSTANTIATE_TEST_SUITE_P(Formats, ExportRoundTrip,
                         ::testing::Values(ExportCase{".igs", "m"}, ExportCase{".igs", "mm"},
                                           ExportCase{".step", "m"}, ExportCase{".step", "mm"}),
                         [](const ::testing::TestParamInfo<ExportCase>& i) {
                           return i.param.ext.substr(1) + "_" + i.param.unit;
                         });

TEST(CadExport, ImportOfTheExportIsTheSameSurfaceInTheSameUnit) {
  const TSpline ts = t_junction_sheet();
  const DirectEvaluator ev(ts);
  const double size = model_size(ts);
  const testing::ScratchDir dir("export_import");
  for (const char* unit : {"m", "mm", "cm", "ft", "in"})
    for (const char* ext : {".igs", ".stp"}) {
      SCOPED_TRACE(std::string(unit) + ext);
      Model m;
      m.units = unit;
      m.surfaces.push_back({"sheet", ts});
      const fs::path file = dir / (std::string("sheet_") + unit + ext);
      export_cad(m, file);
      CadImportReport rep;
      const Model back = import_cad(file, &rep);
      EXPECT_EQ(back.units, unit);
      EXPECT_EQ(rep.units, unit);
      EXPECT_TRUE(rep.warnings.empty());
      ASSERT_EQ(back.surfaces.size(), 1u);
      EXPECT_EQ(back.surfaces[0].name, "face_1");
      const DirectEvaluator eb(back.surfaces[0].surface);
      EXPECT_EQ(eb.bounds().s0, ev.bounds().s0);
      EXPECT_EQ(eb.bounds().t1, ev.bounds().t1);
      double worst = 0;
      for (const Param& q : sample_params(ev.bounds(), 10, 200, 3))
        worst = std::max(worst, distance(ev.point(q), eb.point(q)));
      EXPECT_LE(worst, 1e-12 * size);
    }
}

TEST(CadExport, WritesNothingToStandardOutput) {
  const testing::ScratchDir dir("quiet");
  Model m;
  m.units = "m";
  m.surfaces.push_back({"sheet", t_junction_sheet()});
  for (const char* ext : {".igs", ".step"}) {
    ::testing::internal::CaptureStdout();
    export_cad(m, dir / (std::string("q") + ext));
    import_cad(dir / (std::string("q") + ext));
    EXPECT_EQ(::testing::internal::GetCapturedStdout(), "") << ext;
  }
}

TEST(CadExport, TwoDisjointSurfacesMakeTwoShells) {
  Model m;
  m.units = "m";
  m.surfaces.push_back({"port", t_junction_sheet(0.0)});
  m.surfaces.push_back({"starboard", t_junction_sheet(20.0)});
  const testing::ScratchDir dir("two_shells");
  for (const char* ext : {".igs", ".step"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("two") + ext);
    const CadExportReport rep = export_cad(m, file);
    EXPECT_EQ(rep.surfaces, 2u);
    EXPECT_EQ(rep.shells, 2u);
    EXPECT_EQ(rep.free_edges, 8u);
    const testing::ReadBack rb = testing::read_back(file, "M");
    EXPECT_EQ(rb.shells, 2);
    EXPECT_EQ(testing::free_edges(rb.shape), 8);
  }
}

// A 4 x 4 Bezier patch over [u0, u0 + 1] x [0, 1]; column i = 0 sits at x = x0.
NurbsPatch bezier(double u0, double x0, double gap = 0.0) {
  NurbsPatch p;
  p.nu = p.nv = 4;
  p.u_knots = {u0, u0, u0, u0, u0 + 1, u0 + 1, u0 + 1, u0 + 1};
  p.v_knots = {0, 0, 0, 0, 1, 1, 1, 1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const double x = x0 + i / 3.0;
      p.points.push_back({x + (i == 0 ? gap : 0.0), j / 3.0,
                          0.3 * std::sin(2.0 * x) * (j == 1 || j == 2 ? 1 : 0.5)});
    }
  p.weights.assign(16, 1.0);
  p.domain = {u0, u0 + 1, 0, 1};
  return p;
}

TEST(CadExport, FreeEdgesOfOnePatchAreItsFourSides) {
  const testing::ScratchDir dir("one_patch");
  for (const char* ext : {".igs", ".step"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("one") + ext);
    const CadExportReport rep = export_cad_patches({{bezier(0, 0)}}, "mm", file);
    EXPECT_EQ(rep.faces, 1u);
    EXPECT_EQ(rep.shells, 1u);
    EXPECT_EQ(rep.free_edges, 4u);
    const testing::ReadBack rb = testing::read_back(file, "MM");
    EXPECT_EQ(testing::free_edges(rb.shape), 4);
  }
}

TEST(CadExport, TwoPatchesOfOneSurfaceAreSewnAlongTheirSeam) {
  const testing::ScratchDir dir("two_patches");
  // The second patch's first column is the first patch's last column: one seam.
  const std::vector<std::vector<NurbsPatch>> shells{{bezier(0, 0), bezier(1, 1)}};
  ASSERT_EQ(shells[0][0].points[3], shells[0][1].points[0]);
  for (const char* ext : {".igs", ".step"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("two") + ext);
    const CadExportReport rep = export_cad_patches(shells, "m", file);
    EXPECT_EQ(rep.faces, 2u);
    EXPECT_EQ(rep.shells, 1u);
    EXPECT_EQ(rep.free_edges, 6u);  // 8 sides, the seam's two sewn into one shared edge
    const testing::ReadBack rb = testing::read_back(file, "M");
    EXPECT_EQ(rb.shells, 1);
    EXPECT_EQ(testing::free_edges(rb.shape), 6);
  }
  // With a gap of 1e-4 of the model size at the seam, the seam must stay open.
  const std::vector<std::vector<NurbsPatch>> gapped{{bezier(0, 0), bezier(1, 1, 2e-4)}};
  const CadExportReport rep = export_cad_patches(gapped, "m", dir / "gap.step");
  EXPECT_EQ(rep.free_edges, 8u);
}

TEST(CadExport, StepFileDeclaresAp214AndIgesFileItsUnitName) {
  const testing::ScratchDir dir("headers");
  export_cad_patches({{bezier(0, 0)}}, "in", dir / "a.step");
  export_cad_patches({{bezier(0, 0)}}, "ft", dir / "a.igs");
  std::ifstream s(dir / "a.step"), g(dir / "a.igs");
  std::stringstream ss, gs;
  ss << s.rdbuf();
  gs << g.rdbuf();
  EXPECT_NE(ss.str().find("AUTOMOTIVE_DESIGN"), std::string::npos);  // AP214
  EXPECT_NE(ss.str().find("'INCH'"), std::string::npos);
  EXPECT_NE(gs.str().find("2HFT"), std::string::npos);
  // Read back in millimetres: inch and foot coordinates scaled by 25.4 and 304.8.
  for (const auto& [name, factor] : {std::pair{"a.step", 25.4}, std::pair{"a.igs", 304.8}}) {
    SCOPED_TRACE(name);
    const testing::ReadBack rb = testing::read_back(dir / name, "MM");
    const NurbsPatch p = bezier(0, 0);
    // A corner control point is a point of the surface (not the one at the origin).
    const Point3 corner{p.points[15].x * factor, p.points[15].y * factor, p.points[15].z * factor};
    ASSERT_GT(norm(p.points[15].as_vec()), 1.0);
    EXPECT_LE(testing::distance_to_faces(corner, rb.faces), 1e-9 * factor);
  }
}

TEST(CadExport, ReplacesAnExistingFileAndReportsErrorsWithTheFileName) {
  const testing::ScratchDir dir("errors");
  const fs::path file = dir / "x.step";
  { std::ofstream(file) << "old"; }
  export_cad_patches({{bezier(0, 0)}}, "m", file);
  EXPECT_GT(fs::file_size(file), 100u);
  // Unknown extension, unknown unit, missing directory.
  try {
    export_cad_patches({{bezier(0, 0)}}, "m", dir / "x.dwg");
    ADD_FAILURE() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("x.dwg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(export_cad_patches({{bezier(0, 0)}}, "furlong", dir / "y.step"), InvalidInput);
  try {
    export_cad_patches({{bezier(0, 0)}}, "m", dir / "no_such_dir" / "z.igs");
    ADD_FAILURE() << "no throw";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("z.igs"), std::string::npos) << e.what();
  }
  // A non-positive weight cannot go to CAD.
  NurbsPatch bad = bezier(0, 0);
  bad.weights[5] = -1.0;
  EXPECT_THROW(export_cad_patches({{bad}}, "m", dir / "w.step"), InvalidModel);
  EXPECT_FALSE(fs::exists(dir / "w.step"));
}

}  // namespace
}  // namespace loftsman

namespace loftsman {
namespace {

// A T-spline on an L-shaped domain converts to two exact NURBS patches, which sew into one shell
// whose only free edges are the L's outline: the inner seam is closed (the strip's top edge is cut
// where the block ends, so the outline counts 7 edges for its 6 sides).
TEST(CadExportLShape, TwoPatchesSewIntoOneWatertightShell) {
  FaceList fl = face_list_from_index_lines(testing::l_shaped_lines());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> d(-0.2, 0.2);
  for (auto& p : fl.points) p.z = d(rng);
  Model m;
  m.units = "m";
  m.surfaces.push_back({"L", tspline_from_face_list(fl)});
  const auto dir =
      std::filesystem::temp_directory_path() / ("loftsman_lshape_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* name : {"L.igs", "L.step"}) {
    const CadExportReport r = export_cad(m, dir / name);
    EXPECT_EQ(r.faces, 2u) << name;
    EXPECT_EQ(r.shells, 1u) << name;
    EXPECT_EQ(r.free_edges, 7u) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace loftsman
