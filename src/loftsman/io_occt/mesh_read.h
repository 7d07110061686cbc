#pragma once
/// \file mesh_read.h
/// Reading a triangle mesh for fitting: the vertices and triangles of an STL (binary or ASCII,
/// coincident corners merged) or OBJ file, through OpenCASCADE's RWStl / RWObj readers, and its
/// boundary (the outline a fit keeps).

#include <filesystem>
#include <vector>

#include "loftsman/core/types.h"
#include "loftsman/eval/tessellate.h"

namespace loftsman {

/// The mesh: positions and triangles (normals, parameters and curvatures left empty).
/// \throw IoError naming the file when it cannot be read or holds no triangles; InvalidInput for
/// another extension (PLY: write OBJ or STL instead).
TriangleMesh read_mesh(const std::filesystem::path& path);

/// read_mesh(path).positions.
std::vector<Point3> read_mesh_points(const std::filesystem::path& path);

/// The vertices on the mesh's boundary: on an edge that only one triangle has. In increasing
/// order.
std::vector<std::size_t> boundary_vertices(const TriangleMesh& mesh);

}  // namespace loftsman
