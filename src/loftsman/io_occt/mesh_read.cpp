#include "loftsman/io_occt/mesh_read.h"

#include <Poly_Triangulation.hxx>
#include <RWObj.hxx>
#include <RWStl.hxx>
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string_view>

#include "loftsman/core/errors.h"
#include "loftsman/io/isolated.h"

namespace loftsman {
namespace {

template <class T>
void put(std::string& out, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  out.append(b, sizeof(T));
}

template <class T>
T get(const std::string& in, std::size_t& at, const FileLocation& where) {
  if (in.size() - at < sizeof(T)) throw IoError(where, "the reader's answer is cut");
  T x;
  std::memcpy(&x, in.data() + at, sizeof(T));
  at += sizeof(T);
  return x;
}

// A binary STL is 84 + 50 n bytes for the n triangles its header announces; one that is not (and
// does not read as ASCII) is truncated or damaged, which OpenCASCADE would accept in part.
void check_stl_size(const std::filesystem::path& path, const FileLocation& where) {
  std::ifstream f(path, std::ios::binary);
  char head[84] = {};
  f.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(f.gcount());
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return;
  if (got < sizeof head) {
    if (std::string_view(head, got).substr(0, 5) == "solid") return;  // a short ASCII file
    throw IoError(where,
                  "is " + std::to_string(size) +
                      " bytes: too short for a binary STL (84 bytes of header) and not ASCII");
  }
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);
  const std::uint64_t binary = 84 + 50ull * n;
  if (binary == size) return;
  if (std::string_view(head, 5) == "solid") return;  // ASCII
  throw IoError(where, "is a truncated or damaged binary STL: its header announces " +
                           std::to_string(n) + " triangles (" + std::to_string(binary) +
                           " bytes) but the file has " + std::to_string(size) + " bytes");
}

}  // namespace

TriangleMesh read_mesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const FileLocation where{path.string(), 0, ""};
  if (ext != ".stl" && ext != ".obj")
    throw InvalidInput(path.string() + ": a triangle mesh to fit must be .stl or .obj, not \"" +
                       path.extension().string() + "\"");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(where, "cannot open: no such file");
  if (ext == ".stl") check_stl_size(path, where);
  // OpenCASCADE's mesh readers crash, hang or allocate without bound on damaged files: they run
  // in a child process with limits (io/isolated.h), which sends the mesh back packed.
  const std::string bytes = run_isolated(
      [&] {
        const Handle(Poly_Triangulation) t = ext == ".stl" ? RWStl::ReadFile(path.string().c_str())
                                                           : RWObj::ReadFile(path.string().c_str());
        if (t.IsNull() || t->NbTriangles() == 0)
          throw IoError(where, "holds no triangles OpenCASCADE can read (is it a valid " +
                                   ext.substr(1) + " file?)");
        std::string out;
        put(out, static_cast<std::uint64_t>(t->NbNodes()));
        for (Standard_Integer i = 1; i <= t->NbNodes(); ++i) {
          const gp_Pnt p = t->Node(i);
          for (double x : {p.X(), p.Y(), p.Z()}) put(out, x);
        }
        put(out, static_cast<std::uint64_t>(t->NbTriangles()));
        for (Standard_Integer i = 1; i <= t->NbTriangles(); ++i) {
          Standard_Integer a = 0, b = 0, c = 0;
          t->Triangle(i).Get(a, b, c);
          for (Standard_Integer k : {a, b, c}) put(out, static_cast<std::uint32_t>(k - 1));
        }
        return out;
      },
      path.string());
  TriangleMesh out;
  std::size_t at = 0;
  const auto nodes = get<std::uint64_t>(bytes, at, where);
  out.positions.reserve(static_cast<std::size_t>(nodes));
  for (std::uint64_t i = 0; i < nodes; ++i) {
    const double x = get<double>(bytes, at, where), y = get<double>(bytes, at, where),
                 z = get<double>(bytes, at, where);
    out.positions.push_back({x, y, z});
  }
  const auto tris = get<std::uint64_t>(bytes, at, where);
  for (std::uint64_t i = 0; i < tris; ++i) {
    std::array<std::uint32_t, 3> tri{};
    for (std::uint32_t& k : tri) {
      k = get<std::uint32_t>(bytes, at, where);
      if (k >= nodes) throw IoError(where, "a triangle names a vertex the file does not have");
    }
    out.triangles.push_back(tri);
  }
  return out;
}

std::vector<Point3> read_mesh_points(const std::filesystem::path& path) {
  return read_mesh(path).positions;
}

std::vector<std::size_t> boundary_vertices(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[static_cast<std::size_t>(k)],
                          b = tri[static_cast<std::size_t>((k + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::set<std::size_t> out;
  for (const auto& [e, n] : uses)
    if (n == 1) {
      out.insert(e.first);
      out.insert(e.second);
    }
  return {out.begin(), out.end()};
}

}  // namespace loftsman
