#pragma once
/// \file mesh_io.h
/// Triangle-mesh exports of a tessellated model (formats.md): OBJ (text, 1-based, one `o` per
/// surface, 17 significant digits), binary STL (80-byte header that does not start with "solid"),
/// binary little-endian PLY with normals and principal, mean and Gaussian curvature per vertex,
/// and glTF 2.0 binary (.glb) in metres with +Y up (the model's z-up axes rotated: (x, y, z) ->
/// (x, z, -y)). Every file is written atomically.

#include <filesystem>
#include <string>
#include <vector>

#include "loftsman/eval/tessellate.h"

namespace loftsman {

/// One tessellated surface of a model.
struct NamedMesh {
  std::string name;
  TriangleMesh mesh;
};

enum class MeshFormat { kObj, kStl, kPly, kGlb };
/// From the extension (.obj, .stl, .ply, .glb), case-insensitive. \throw InvalidInput otherwise.
MeshFormat mesh_format_from_path(const std::filesystem::path& path);

/// Metres per model unit ("m", "mm", "cm", "ft", "in"). \throw InvalidInput for other units.
double metres_per_unit(const std::string& units);

/// Coincident vertices (within `weld` of each other: a collapsed edge such as a stem's) made one,
/// and triangles that are then degenerate (two corners one vertex, or no area) dropped, so that
/// mesh exports have no zero-area triangles or the non-manifold edges they make. Returns the
/// number of triangles dropped. Per-vertex data (normals, locations, parameters, curvatures) is
/// kept for the vertices that remain.
std::size_t weld_and_drop_degenerate(TriangleMesh& mesh, double weld);

/// The mesh and its mirror image in y = 0 (a half hull written as the whole one): mirrored
/// triangles wound the other way, so both halves face out, and the vertices within `weld` of the
/// centre plane shared by the halves.
TriangleMesh mirrored_in_y(const TriangleMesh& half, double weld);

/// \throw IoError on failure. `units` is the model's length unit (used by GLB, recorded by the
/// others in their header or comments).
void write_mesh(const std::vector<NamedMesh>& meshes, const std::string& units,
                const std::filesystem::path& path);
void write_mesh(const std::vector<NamedMesh>& meshes, const std::string& units,
                const std::filesystem::path& path, MeshFormat format);

}  // namespace loftsman
