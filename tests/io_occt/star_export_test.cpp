// IGES and STEP export of a surface with a star point (no global chart: one NURBS face per T-mesh
// face, extract/nurbs.h), read back by OpenCASCADE: one sewn shell that BRepCheck_Analyzer finds
// valid, free edges only along the surface's outline, and the read-back faces equal to our
// evaluation at 10^4 random surface locations, at the same parameters (the knots are lossless).

#include <gtest/gtest.h>

#include <BRepCheck_Analyzer.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <tuple>

#include "io_occt/occt_read_back.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/examples/watercraft.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io_occt/cad_export.h"
#include "support/meshes.h"
#include "support/star_net.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

// Exports ts, reads it back, and checks the shell and the faces against our evaluation at 10^4
// random surface locations (within 1e-9 of the model size); returns the export's report.
CadExportReport expect_exact_export(const TSpline& ts, const std::string& name, const char* ext,
                                    std::size_t outline) {
  Model m;
  m.name = name;
  m.units = "m";
  m.surfaces.push_back({name, ts});
  const testing::ScratchDir dir(name + std::string(ext).substr(1));
  const fs::path file = dir / (name + ext);
  const CadExportReport rep = export_cad(m, file);
  const BezierMesh bm(ts);
  const std::vector<NurbsPatch> patches = to_nurbs(ts, bm);
  EXPECT_EQ(rep.shells, 1u);
  EXPECT_EQ(rep.faces, patches.size());
  EXPECT_EQ(rep.free_edges, outline);

  const testing::ReadBack rb = testing::read_back(file, "M");
  EXPECT_EQ(rb.faces.size(), patches.size());
  if (rb.faces.size() != patches.size()) return rep;
  EXPECT_EQ(rb.shells, 1);
  EXPECT_EQ(testing::free_edges(rb.shape), static_cast<int>(outline));
  EXPECT_TRUE(BRepCheck_Analyzer(rb.shape).IsValid());

  // Each patch's read-back face: the one through our surface at an element of the patch.
  const SurfaceEvaluator ev(bm);
  std::map<std::size_t, std::pair<std::size_t, FrameMap>> placed;
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (const auto& [f, map] : patches[i].faces) placed[f.idx()] = {i, map};
  auto param = [&](std::size_t e, double u, double v) {
    const FaceRect& r = bm.patch_rect(e);
    const FaceUV q = placed.at(bm.element(e).frame.face.idx())
                         .second.apply(FaceUV{r.u0 + u * (r.u1 - r.u0), r.v0 + v * (r.v1 - r.v0)});
    return Param{q.u, q.v};
  };
  auto value = [&](std::size_t face, const Param& p) {
    const gp_Pnt q = BRep_Tool::Surface(rb.faces[face])->Value(p.s, p.t);
    return Point3(q.X(), q.Y(), q.Z());
  };
  std::vector<std::size_t> face_of(patches.size(), patches.size());
  for (std::size_t e = 0; e < bm.n_elements(); ++e) {
    const std::size_t i = placed.at(bm.element(e).frame.face.idx()).first;
    if (face_of[i] < patches.size()) continue;
    const Point3 ours = ev.point(SurfaceLocation(static_cast<std::uint32_t>(e), 0.5, 0.5));
    const Param p = param(e, 0.5, 0.5);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < rb.faces.size(); ++f) {
      double u0, u1, v0, v1;
      BRep_Tool::Surface(rb.faces[f])->Bounds(u0, u1, v0, v1);
      if (p.s < u0 || p.s > u1 || p.t < v0 || p.t > v1) continue;
      const double d = distance(ours, value(f, p));
      if (d < best) best = d, face_of[i] = f;
    }
    EXPECT_LT(face_of[i], patches.size()) << "no read-back face for patch " << i;
    if (face_of[i] >= patches.size()) return rep;
  }
  const double size = testing::max_coordinate(ts);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, bm.n_elements() - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const SurfaceLocation l(static_cast<std::uint32_t>(pick(rng)), unit(rng), unit(rng));
    const std::size_t i = placed.at(bm.element(l.element).frame.face.idx()).first;
    worst = std::max(worst, distance(ev.point(l), value(face_of[i], param(l.element, l.u, l.v))));
  }
  char relative[32];
  std::snprintf(relative, sizeof relative, "%.3e", worst / size);
  ::testing::Test::RecordProperty("max_distance_relative", relative);
  EXPECT_LE(worst, 1e-9 * size) << "size " << size;
  return rep;
}

class StarExport : public ::testing::TestWithParam<std::tuple<int, const char*>> {};

TEST_P(StarExport, OneValidSewnShellEqualToTheSurface) {
  const auto [n, ext] = GetParam();
  const testing::StarNet net = testing::make_star_net(n, true);
  const std::vector<NurbsPatch> patches = to_nurbs(net.ts, BezierMesh(net.ts));
  // One patch per sector (star points are patch corners), each with two sides on the outline.
  ASSERT_EQ(patches.size(), static_cast<std::size_t>(n));
  const CadExportReport rep =
      expect_exact_export(net.ts, "star_" + std::to_string(n), ext, 2 * patches.size());
  // Away from the star point the surface is C2: its lines are written as simple knots.
  EXPECT_GT(rep.knots_lowered, 0u);
  std::size_t bezier_points = 0;
  for (const NurbsPatch& p : patches) bezier_points += p.n_control_points();
  EXPECT_LT(rep.control_points, bezier_points);
}

// The watercraft demo: six NURBS joined at the corners of their box and a seat extruded, 16 star
// points, closed: one shell without free edges.
TEST(StarExportWatercraft, OneClosedValidShellEqualToTheSurface) {
  const TSpline ts = make_watercraft_steps().final_surface;
  for (const char* ext : {".igs", ".step"}) expect_exact_export(ts, "watercraft", ext, 0);
}

INSTANTIATE_TEST_SUITE_P(Valences, StarExport,
                         ::testing::Combine(::testing::Values(3, 5, 6),
                                            ::testing::Values(".igs", ".step")));

}  // namespace
}  // namespace loftsman
