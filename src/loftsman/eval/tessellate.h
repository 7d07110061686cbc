#pragma once
/// \file tessellate.h
/// Watertight triangulation of a T-spline from its Bezier cache, per element through the
/// per-element API (eval/element_grids.h; no global chart). Each element is cut into a grid of
/// cells; along a side two elements share, the grid nodes of both and the T-junction points are
/// one set of vertices (S03 5.2: "each T-junction must map to a triangle vertex in the
/// tessellation to assure that cracks will not appear"), each evaluated once, so neighbouring
/// triangles share their vertices exactly: no cracks at T-junctions, element or face sides. A
/// cell with extra vertices on its sides is a fan about a vertex at its centre; the others are
/// split along the shorter diagonal. Uniform (a fixed number of segments per element side) or
/// adaptive: each element gets enough segments for a chordal tolerance, from its Bezier control
/// net's second differences, and for cells of bounded aspect ratio, then measured and refined
/// until every triangle edge meets the tolerance.

#include <array>
#include <cstdint>
#include <vector>

#include "loftsman/eval/surface_evaluator.h"

namespace loftsman {

struct TriangleMesh {
  std::vector<Point3> positions;
  std::vector<Normal3> normals;            ///< surface normals at the vertices
  std::vector<SurfaceLocation> locations;  ///< where each vertex lies on the surface
  std::vector<Param> params;   ///< (s, t) of each vertex in the chart (none without one)
  std::vector<double> k1, k2;  ///< principal curvatures, when asked for
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise about the normal
};

struct TessellateOptions {
  int segments_per_span = 4;        ///< uniform mode: segments per element side (>= 1)
  double chordal_tolerance = 0;     ///< > 0: adaptive mode, in model units
  int max_segments_per_span = 256;  ///< cap of the adaptive mode, per element side
  /// Adaptive mode: cells at most this many times longer than wide (by the control polygon),
  /// so that flat regions still get triangles a viewer, a solver or a fit can use; 0: no limit.
  double max_aspect = 4;
  /// Adaptive mode: no cell longer than this (by the control polygon), in model units; 0: the
  /// model size (the diagonal of the control points' box) / 64; < 0: no limit. Even sampling where
  /// the surface is flat: what a fit of the mesh, or a solver, needs.
  double max_edge = 0;
  bool curvature = false;  ///< also fill k1, k2
};

/// \throw InvalidInput on bad options.
TriangleMesh tessellate(const BezierMesh& mesh, const TessellateOptions& opt = {});

}  // namespace loftsman
