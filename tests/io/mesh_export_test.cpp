// Each mesh export re-read: OBJ, binary STL, PLY (with curvature) and GLB (also by the Khronos
// validator when npm could install it).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "loftsman/io/atomic_file.h"
#include "loftsman/io/mesh_io.h"
#include "support/random_tmesh.h"

namespace loftsman {
namespace {

template <class T>
T get(const std::string& s, std::size_t& at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

class MeshExport : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(12);
    auto ts = testing::random_tmesh(rng, {.removals = 3, .weights = true});
    ASSERT_TRUE(ts.has_value());
    ts_ = *ts;
    BezierMesh bm(ts_);
    meshes_.push_back({"hull", tessellate(bm, {.segments_per_span = 2, .curvature = true})});
    dir_ = std::filesystem::temp_directory_path() / ("loftsman_mesh_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  const TriangleMesh& mesh() const { return meshes_[0].mesh; }

  TSpline ts_;
  std::vector<NamedMesh> meshes_;
  std::filesystem::path dir_;
};

TEST_F(MeshExport, ObjReadsBackExactly) {
  const auto path = dir_ / "a.obj";
  write_mesh(meshes_, "m", path);
  std::istringstream in(read_file(path));
  std::vector<Point3> v;
  std::vector<std::array<int, 3>> f;
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    ls >> tag;
    if (tag == "v") {
      Point3 p;
      ls >> p.x >> p.y >> p.z;
      v.push_back(p);
    } else if (tag == "f") {
      std::array<int, 3> t;
      for (int& k : t) {
        std::string w;
        ls >> w;
        k = std::stoi(w.substr(0, w.find('/'))) - 1;
      }
      f.push_back(t);
    }
  }
  ASSERT_EQ(v.size(), mesh().positions.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(v[i], mesh().positions[i]);  // 17 digits: exact
  ASSERT_EQ(f.size(), mesh().triangles.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(static_cast<std::uint32_t>(f[i][k]), mesh().triangles[i][k]);
}

TEST_F(MeshExport, BinaryStlReadsBack) {
  const auto path = dir_ / "a.stl";
  write_mesh(meshes_, "m", path);
  const std::string s = read_file(path);
  ASSERT_GE(s.size(), 84u);
  EXPECT_NE(s.substr(0, 5), "solid");
  std::size_t at = 80;
  const auto n = get<std::uint32_t>(s, at);
  ASSERT_EQ(n, mesh().triangles.size());
  ASSERT_EQ(s.size(), 84u + 50u * n);
  for (std::uint32_t i = 0; i < n; ++i) {
    at += 12;  // facet normal
    for (int k = 0; k < 3; ++k) {
      const Point3& p = mesh().positions[mesh().triangles[i][k]];
      EXPECT_EQ(get<float>(s, at), static_cast<float>(p.x));
      EXPECT_EQ(get<float>(s, at), static_cast<float>(p.y));
      EXPECT_EQ(get<float>(s, at), static_cast<float>(p.z));
    }
    at += 2;
  }
}

TEST_F(MeshExport, PlyCarriesCurvature) {
  const auto path = dir_ / "a.ply";
  write_mesh(meshes_, "m", path);
  const std::string s = read_file(path);
  const std::size_t end = s.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = s.substr(0, end);
  EXPECT_NE(header.find("element vertex " + std::to_string(mesh().positions.size())),
            std::string::npos);
  EXPECT_NE(header.find("property float k1"), std::string::npos);
  EXPECT_NE(header.find("property float gaussian_curvature"), std::string::npos);
  std::size_t at = end + 11;
  for (std::size_t v = 0; v < mesh().positions.size(); ++v) {
    EXPECT_EQ(get<double>(s, at), mesh().positions[v].x);
    EXPECT_EQ(get<double>(s, at), mesh().positions[v].y);
    EXPECT_EQ(get<double>(s, at), mesh().positions[v].z);
    at += 12;
    EXPECT_EQ(get<float>(s, at), static_cast<float>(mesh().k1[v]));
    EXPECT_EQ(get<float>(s, at), static_cast<float>(mesh().k2[v]));
    at += 8;
  }
  for (const auto& t : mesh().triangles) {
    EXPECT_EQ(get<std::uint8_t>(s, at), 3);
    for (std::uint32_t k : t) EXPECT_EQ(get<std::uint32_t>(s, at), k);
  }
  EXPECT_EQ(at, s.size());
}

TEST_F(MeshExport, GlbIsMetresYUpAndValid) {
  const auto path = dir_ / "a.glb";
  write_mesh(meshes_, "mm", path);  // millimetre model: the GLB is in metres
  const std::string s = read_file(path);
  std::size_t at = 0;
  ASSERT_EQ(get<std::uint32_t>(s, at), 0x46546C67u);
  ASSERT_EQ(get<std::uint32_t>(s, at), 2u);
  ASSERT_EQ(get<std::uint32_t>(s, at), s.size());
  const auto jlen = get<std::uint32_t>(s, at);
  ASSERT_EQ(get<std::uint32_t>(s, at), 0x4E4F534Au);
  const auto j = nlohmann::json::parse(s.substr(at, jlen));
  at += jlen;
  const auto blen = get<std::uint32_t>(s, at);
  ASSERT_EQ(get<std::uint32_t>(s, at), 0x004E4942u);
  const std::size_t bin = at;
  ASSERT_EQ(bin + blen, s.size());
  EXPECT_EQ(j["asset"]["version"], "2.0");
  const auto& pos = j["accessors"][0];
  ASSERT_EQ(pos["count"], mesh().positions.size());
  const std::size_t off =
      bin + j["bufferViews"][pos["bufferView"].get<int>()]["byteOffset"].get<std::size_t>();
  std::size_t p = off;
  for (const Point3& q : mesh().positions) {
    EXPECT_EQ(get<float>(s, p), static_cast<float>(q.x * 0.001));
    EXPECT_EQ(get<float>(s, p), static_cast<float>(q.z * 0.001));  // z up becomes y up
    EXPECT_EQ(get<float>(s, p), static_cast<float>(-q.y * 0.001));
  }
  const std::filesystem::path validator = std::filesystem::path(LOFTSMAN_SOURCE_DIR) / "tools/gltf";
  if (!std::filesystem::exists(validator / "node_modules/gltf-validator"))
    GTEST_SKIP() << "Khronos glTF validator not installed (make deps installs it with npm)";
  const std::string cmd = "node " + (validator / "validate.mjs").string() + " " + path.string() +
                          " > " + (dir_ / "report.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << read_file(dir_ / "report.txt");
}

TEST_F(MeshExport, UnknownExtensionIsRejected) {
  EXPECT_THROW(write_mesh(meshes_, "m", dir_ / "a.xyz"), InvalidInput);
  EXPECT_THROW(write_mesh(meshes_, "furlongs", dir_ / "a.glb"), InvalidInput);
}

}  // namespace
}  // namespace loftsman
