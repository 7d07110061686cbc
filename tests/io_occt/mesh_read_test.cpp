// Triangle-mesh input for fitting (io_occt/mesh_read.h): the vertices of STL and OBJ files written
// by Loftsman's own exporter come back through OpenCASCADE's readers.

#include "loftsman/io_occt/mesh_read.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/tessellate.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/io/mesh_io.h"
#include "support/surfaces.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d =
      fs::temp_directory_path() / ("loftsman-mesh-read-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(MeshRead, StlAndObjVerticesComeBack) {
  const TSpline ts = testing::shaped(testing::partial_line_mesh(), 2);
  const TriangleMesh tm = tessellate(BezierMesh(ts), {.chordal_tolerance = 0.01});
  const fs::path dir = temp_dir();
  for (const char* ext : {".stl", ".obj"}) {
    const fs::path f = dir / (std::string("sheet") + ext);
    write_mesh({{"sheet", tm}}, "m", f);
    const std::vector<Point3> pts = read_mesh_points(f);
    // Every vertex read is one of the mesh's (STL stores floats: to float precision), and every
    // mesh vertex is read (STL corners merged back into shared vertices).
    EXPECT_EQ(pts.size(), tm.positions.size()) << ext;
    std::size_t unmatched = 0;
    for (const Point3& p : pts) {
      double best = 1e300;
      for (const Point3& q : tm.positions) best = std::min(best, distance(p, q));
      unmatched += best > 1e-6;
    }
    EXPECT_EQ(unmatched, 0u) << ext;
  }
  fs::remove_all(dir);
}

TEST(MeshRead, TheBoundaryIsTheOutline) {
  // A tessellated sheet: its boundary vertices, read back, are the ones on the domain's sides.
  const TSpline ts = testing::shaped(testing::partial_line_mesh(), 2);
  const TriangleMesh tm = tessellate(BezierMesh(ts), {.chordal_tolerance = 0.01});
  const fs::path f = temp_dir() / "sheet.stl";
  write_mesh({{"sheet", tm}}, "m", f);
  const TriangleMesh back = read_mesh(f);
  EXPECT_EQ(back.triangles.size(), tm.triangles.size());
  const std::vector<std::size_t> boundary = boundary_vertices(back);
  const ParamBox b = DirectEvaluator(ts).bounds();
  std::vector<Point3> sides;
  for (std::size_t v = 0; v < tm.positions.size(); ++v) {
    const Param p = tm.params[v];
    if (p.s == b.s0 || p.s == b.s1 || p.t == b.t0 || p.t == b.t1) sides.push_back(tm.positions[v]);
  }
  ASSERT_EQ(boundary.size(), sides.size());
  for (std::size_t v : boundary) {
    double best = 1e300;
    for (const Point3& q : sides) best = std::min(best, distance(back.positions[v], q));
    EXPECT_LE(best, 1e-6);
  }
  fs::remove_all(f.parent_path());
}

TEST(MeshRead, RefusesWhatItCannotRead) {
  const fs::path dir = temp_dir();
  EXPECT_THROW(read_mesh_points(dir / "none.stl"), IoError);
  std::ofstream(dir / "junk.obj") << "this is not an obj file\n";
  EXPECT_THROW(read_mesh_points(dir / "junk.obj"), IoError);
  EXPECT_THROW(read_mesh_points(dir / "points.ply"), InvalidInput);
  fs::remove_all(dir);
}

// A binary STL cut short (its header announces more triangles than follow) is refused, not read
// in part; one whose header announces 2^28 triangles in a few bytes is refused before any reader
// tries to allocate for them.
TEST(MeshRead, RefusesATruncatedBinaryStl) {
  const TSpline ts = testing::shaped(testing::partial_line_mesh(), 2);
  const TriangleMesh tm = tessellate(BezierMesh(ts), {.chordal_tolerance = 0.01});
  const fs::path dir = temp_dir(), f = dir / "sheet.stl";
  write_mesh({{"sheet", tm}}, "m", f);
  const auto size = fs::file_size(f);
  fs::resize_file(f, size - 30);
  try {
    read_mesh(f);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("truncated or damaged binary STL"), std::string::npos) << e.reason();
    EXPECT_EQ(e.where().file, f.string());
  }
  std::string huge(84, ' ');
  const std::uint32_t n = 268435456u;
  std::memcpy(huge.data() + 80, &n, 4);
  huge += std::string(1000, '\0');
  std::ofstream(dir / "huge.stl", std::ios::binary) << huge;
  EXPECT_THROW(read_mesh(dir / "huge.stl"), IoError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace loftsman
