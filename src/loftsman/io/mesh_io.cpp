#include "loftsman/io/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/io/atomic_file.h"

namespace loftsman {
namespace {

static_assert(std::endian::native == std::endian::little,
              "binary mesh writers assume a little-endian host");

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

Vec3 facet_normal(const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
  const Vec3 n =
      cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
  const double l = norm(n);
  return l > 0 ? n / l : Vec3();
}

std::string obj(const std::vector<NamedMesh>& meshes, const std::string& units) {
  std::ostringstream os;
  os.precision(17);
  os << "# Loftsman T-spline tessellation; units: " << units << "\n";
  std::size_t base = 1;
  for (const NamedMesh& nm : meshes) {
    os << "o " << nm.name << "\n";
    for (const Point3& p : nm.mesh.positions) os << "v " << p.x << ' ' << p.y << ' ' << p.z << "\n";
    for (const Normal3& n : nm.mesh.normals) os << "vn " << n.x << ' ' << n.y << ' ' << n.z << "\n";
    for (const Param& q : nm.mesh.params) os << "vt " << q.s << ' ' << q.t << "\n";
    for (const auto& t : nm.mesh.triangles) {
      os << 'f';
      for (std::uint32_t v : t) os << ' ' << base + v << '/' << base + v << '/' << base + v;
      os << "\n";
    }
    base += nm.mesh.positions.size();
  }
  return os.str();
}

std::string stl(const std::vector<NamedMesh>& meshes, const std::string& units) {
  std::string out;
  std::string header = "Loftsman binary STL; units: " + units;
  header.resize(80, ' ');
  out += header;
  std::uint64_t n = 0;
  for (const NamedMesh& nm : meshes) n += nm.mesh.triangles.size();
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("too many triangles for STL (more than 2^32)");
  put<std::uint32_t>(out, static_cast<std::uint32_t>(n));
  for (const NamedMesh& nm : meshes)
    for (const auto& t : nm.mesh.triangles) {
      const Vec3 fn = facet_normal(nm.mesh, t);
      for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(fn[k]));
      for (std::uint32_t v : t)
        for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(nm.mesh.positions[v][k]));
      put<std::uint16_t>(out, 0);
    }
  return out;
}

std::string ply(const std::vector<NamedMesh>& meshes, const std::string& units) {
  std::size_t nv = 0, nf = 0;
  bool curvature = true;
  for (const NamedMesh& nm : meshes) {
    nv += nm.mesh.positions.size();
    nf += nm.mesh.triangles.size();
    curvature = curvature && nm.mesh.k1.size() == nm.mesh.positions.size();
  }
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment Loftsman T-spline tessellation\ncomment "
       "units "
    << units << "\nelement vertex " << nv
    << "\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\nproperty "
       "float ny\nproperty float nz\n";
  if (curvature)
    h << "property float k1\nproperty float k2\nproperty float mean_curvature\nproperty float "
         "gaussian_curvature\n";
  h << "element face " << nf << "\nproperty list uchar uint vertex_indices\nend_header\n";
  std::string out = h.str();
  for (const NamedMesh& nm : meshes)
    for (std::size_t v = 0; v < nm.mesh.positions.size(); ++v) {
      for (int k = 0; k < 3; ++k) put<double>(out, nm.mesh.positions[v][k]);
      const Vec3 n = nm.mesh.normals[v].as_vec();
      for (int k = 0; k < 3; ++k) put<float>(out, static_cast<float>(n[k]));
      if (curvature) {
        const double k1 = nm.mesh.k1[v], k2 = nm.mesh.k2[v];
        put<float>(out, static_cast<float>(k1));
        put<float>(out, static_cast<float>(k2));
        put<float>(out, static_cast<float>(0.5 * (k1 + k2)));
        put<float>(out, static_cast<float>(k1 * k2));
      }
    }
  std::uint32_t base = 0;
  for (const NamedMesh& nm : meshes) {
    for (const auto& t : nm.mesh.triangles) {
      put<std::uint8_t>(out, 3);
      for (std::uint32_t v : t) put<std::uint32_t>(out, base + v);
    }
    base += static_cast<std::uint32_t>(nm.mesh.positions.size());
  }
  return out;
}

std::string glb(const std::vector<NamedMesh>& meshes, const std::string& units) {
  const double scale = metres_per_unit(units);
  std::string bin;
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}, {"generator", "Loftsman"}};
  j["scene"] = 0;
  j["scenes"] = nlohmann::json::array({{{"nodes", nlohmann::json::array()}}});
  j["nodes"] = nlohmann::json::array();
  j["meshes"] = nlohmann::json::array();
  j["accessors"] = nlohmann::json::array();
  j["bufferViews"] = nlohmann::json::array();
  auto view = [&](std::size_t offset, std::size_t length, int target) {
    j["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}, {"target", target}});
    return j["bufferViews"].size() - 1;
  };
  for (const NamedMesh& nm : meshes) {
    const TriangleMesh& m = nm.mesh;
    if (m.positions.empty() || m.triangles.empty()) continue;
    // Positions in metres, y up.
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    const std::size_t pos_off = bin.size();
    for (const Point3& p : m.positions) {
      const float v[3] = {static_cast<float>(p.x * scale), static_cast<float>(p.z * scale),
                          static_cast<float>(-p.y * scale)};
      for (int k = 0; k < 3; ++k) {
        put<float>(bin, v[k]);
        lo[k] = std::min(lo[k], static_cast<double>(v[k]));
        hi[k] = std::max(hi[k], static_cast<double>(v[k]));
      }
    }
    const std::size_t pos_view = view(pos_off, bin.size() - pos_off, 34962);
    const std::size_t nrm_off = bin.size();
    for (const Normal3& n : m.normals) {
      Vec3 v(n.x, n.z, -n.y);
      const double l = norm(v);
      v = l > 0 ? v / l : Vec3(0, 1, 0);  // glTF normals must be unit length
      for (int k = 0; k < 3; ++k) put<float>(bin, static_cast<float>(v[k]));
    }
    const std::size_t nrm_view = view(nrm_off, bin.size() - nrm_off, 34962);
    const std::size_t idx_off = bin.size();
    for (const auto& t : m.triangles)
      for (std::uint32_t v : t) put<std::uint32_t>(bin, v);
    const std::size_t idx_view = view(idx_off, bin.size() - idx_off, 34963);
    const std::size_t a0 = j["accessors"].size();
    j["accessors"].push_back({{"bufferView", pos_view},
                              {"componentType", 5126},
                              {"count", m.positions.size()},
                              {"type", "VEC3"},
                              {"min", lo},
                              {"max", hi}});
    j["accessors"].push_back({{"bufferView", nrm_view},
                              {"componentType", 5126},
                              {"count", m.normals.size()},
                              {"type", "VEC3"}});
    j["accessors"].push_back({{"bufferView", idx_view},
                              {"componentType", 5125},
                              {"count", 3 * m.triangles.size()},
                              {"type", "SCALAR"}});
    j["meshes"].push_back(
        {{"name", nm.name},
         {"primitives",
          nlohmann::json::array({{{"attributes", {{"POSITION", a0}, {"NORMAL", a0 + 1}}},
                                  {"indices", a0 + 2},
                                  {"mode", 4}}})}});
    j["nodes"].push_back({{"name", nm.name}, {"mesh", j["meshes"].size() - 1}});
    j["scenes"][0]["nodes"].push_back(j["nodes"].size() - 1);
  }
  j["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
  std::string js = j.dump();
  while (js.size() % 4) js += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string out;
  put<std::uint32_t>(out, 0x46546C67u);  // "glTF"
  put<std::uint32_t>(out, 2);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + bin.size()));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(js.size()));
  put<std::uint32_t>(out, 0x4E4F534Au);  // "JSON"
  out += js;
  put<std::uint32_t>(out, static_cast<std::uint32_t>(bin.size()));
  put<std::uint32_t>(out, 0x004E4942u);  // "BIN\0"
  out += bin;
  return out;
}

}  // namespace

MeshFormat mesh_format_from_path(const std::filesystem::path& path) {
  const std::string e = lower_ext(path);
  if (e == ".obj") return MeshFormat::kObj;
  if (e == ".stl") return MeshFormat::kStl;
  if (e == ".ply") return MeshFormat::kPly;
  if (e == ".glb") return MeshFormat::kGlb;
  throw InvalidInput(path.string() + ": unknown mesh format '" + e +
                     "'; use .obj, .stl, .ply or .glb");
}

double metres_per_unit(const std::string& u) {
  if (u == "m") return 1.0;
  if (u == "mm") return 0.001;
  if (u == "cm") return 0.01;
  if (u == "ft") return 0.3048;
  if (u == "in") return 0.0254;
  throw InvalidInput("unknown length unit '" + u + "'; use m, mm, cm, ft or in");
}

void write_mesh(const std::vector<NamedMesh>& meshes, const std::string& units,
                const std::filesystem::path& path) {
  write_mesh(meshes, units, path, mesh_format_from_path(path));
}

void write_mesh(const std::vector<NamedMesh>& meshes, const std::string& units,
                const std::filesystem::path& path, MeshFormat format) {
  std::string data;
  switch (format) {
    case MeshFormat::kObj:
      data = obj(meshes, units);
      break;
    case MeshFormat::kStl:
      data = stl(meshes, units);
      break;
    case MeshFormat::kPly:
      data = ply(meshes, units);
      break;
    case MeshFormat::kGlb:
      data = glb(meshes, units);
      break;
  }
  write_file_atomic(path, data);
}

namespace {

// Keeps the per-vertex arrays that are filled (one entry per position) in step with `keep`:
// vertex v of the result is old vertex keep[v].
void keep_vertices(TriangleMesh& m, const std::vector<std::uint32_t>& keep) {
  const std::size_t n = m.positions.size();
  auto pick = [&](auto& xs) {
    if (xs.size() != n) return;
    std::remove_reference_t<decltype(xs)> out;
    out.reserve(keep.size());
    for (std::uint32_t v : keep) out.push_back(xs[v]);
    xs = std::move(out);
  };
  pick(m.normals);
  pick(m.locations);
  pick(m.params);
  pick(m.k1);
  pick(m.k2);
  pick(m.positions);
}

}  // namespace

std::size_t weld_and_drop_degenerate(TriangleMesh& m, double weld) {
  const std::size_t n = m.positions.size();
  // Vertices sorted by x, then each matched with the ones within `weld` after it.
  std::vector<std::uint32_t> order(n), same(n);
  for (std::uint32_t v = 0; v < n; ++v) order[v] = same[v] = v;
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return m.positions[a].x < m.positions[b].x; });
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = order[i];
    if (same[a] != a) continue;
    for (std::size_t j = i + 1; j < n && m.positions[order[j]].x - m.positions[a].x <= weld; ++j)
      if (same[order[j]] == order[j] && distance(m.positions[a], m.positions[order[j]]) <= weld)
        same[order[j]] = a;
  }
  std::vector<std::uint32_t> keep, index(n, 0);
  for (std::uint32_t v = 0; v < n; ++v)
    if (same[v] == v) {
      index[v] = static_cast<std::uint32_t>(keep.size());
      keep.push_back(v);
    }
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::size_t dropped = 0;
  for (const auto& t : m.triangles) {
    const std::array<std::uint32_t, 3> r{index[same[t[0]]], index[same[t[1]]], index[same[t[2]]]};
    const Point3 &a = m.positions[keep[r[0]]], &b = m.positions[keep[r[1]]],
                 &c = m.positions[keep[r[2]]];
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2] || norm(cross(b - a, c - a)) == 0) {
      ++dropped;
      continue;
    }
    tris.push_back(r);
  }
  m.triangles = std::move(tris);
  keep_vertices(m, keep);
  return dropped;
}

TriangleMesh mirrored_in_y(const TriangleMesh& half, double weld) {
  TriangleMesh out = half;
  const std::size_t n = half.positions.size();
  std::vector<std::uint32_t> image(n);
  for (std::uint32_t v = 0; v < n; ++v) {
    const Point3& p = half.positions[v];
    if (std::abs(p.y) <= weld) {
      image[v] = v;  // on the centre plane: shared
      continue;
    }
    image[v] = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back({p.x, -p.y, p.z});
    if (half.normals.size() == n)
      out.normals.push_back(Normal3(half.normals[v].x, -half.normals[v].y, half.normals[v].z));
    if (half.locations.size() == n) out.locations.push_back(half.locations[v]);
    if (half.params.size() == n) out.params.push_back(half.params[v]);
    if (half.k1.size() == n) out.k1.push_back(half.k1[v]);
    if (half.k2.size() == n) out.k2.push_back(half.k2[v]);
  }
  for (const auto& t : half.triangles)
    out.triangles.push_back({image[t[0]], image[t[2]], image[t[1]]});
  return out;
}

}  // namespace loftsman
