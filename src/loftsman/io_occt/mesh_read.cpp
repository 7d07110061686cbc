#include "loftsman/io_occt/mesh_read.h"

#include <Poly_Triangulation.hxx>
#include <RWObj.hxx>
#include <RWStl.hxx>
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "loftsman/core/errors.h"

namespace loftsman {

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
  const Handle(Poly_Triangulation) t = ext == ".stl" ? RWStl::ReadFile(path.string().c_str())
                                                     : RWObj::ReadFile(path.string().c_str());
  if (t.IsNull() || t->NbTriangles() == 0)
    throw IoError(where, "holds no triangles OpenCASCADE can read (is it a valid " + ext.substr(1) +
                             " file?)");
  TriangleMesh out;
  out.positions.reserve(static_cast<std::size_t>(t->NbNodes()));
  for (Standard_Integer i = 1; i <= t->NbNodes(); ++i) {
    const gp_Pnt p = t->Node(i);
    out.positions.push_back({p.X(), p.Y(), p.Z()});
  }
  for (Standard_Integer i = 1; i <= t->NbTriangles(); ++i) {
    Standard_Integer a = 0, b = 0, c = 0;
    t->Triangle(i).Get(a, b, c);
    out.triangles.push_back({static_cast<std::uint32_t>(a - 1), static_cast<std::uint32_t>(b - 1),
                             static_cast<std::uint32_t>(c - 1)});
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
