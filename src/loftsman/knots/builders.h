#pragma once
/// \file builders.h
/// Ways to make a T-spline: from a tensor grid (a cubic NURBS control net with its knot vectors,
/// S03 section 3: a T-mesh that is a full grid is a NURBS), from a face list with knot intervals,
/// and, for tests and examples, from axis-aligned knot-line segments in index space.

#include <vector>

#include "loftsman/knots/tspline.h"

namespace loftsman {

/// A cubic NURBS surface. Control point (i, j) is points[i + nu * j]; u runs along s.
struct TensorGrid {
  int nu = 0, nv = 0;
  std::vector<Point3> points;
  std::vector<double> weights;  ///< empty: all 1
  std::vector<double> u_knots;  ///< nu + 4 values, nondecreasing
  std::vector<double> v_knots;  ///< nv + 4 values, nondecreasing
};

/// The T-spline equal to the NURBS: vertex (i, j) sits at knot coordinates
/// (u_knots[i + 2], v_knots[j + 2]) (the middle knot of its basis function), intervals between
/// neighbours are knot differences and the end knots become phantom intervals, so evaluating the
/// T-spline at (u, v) gives the NURBS point at (u, v). Vertex ids are i + nu * j.
/// \throw InvalidInput on wrong sizes or decreasing knots.
TSpline tspline_from_tensor_grid(const TensorGrid& grid);

/// A T-mesh given as faces and knot intervals.
struct FaceList {
  struct Interval {
    VertexId a, b;
    double value = 0;
  };
  struct Phantom {
    VertexId a, b;
    std::array<double, 2> value{0.0, 0.0};
  };
  std::vector<Point3> points;
  std::vector<double> weights;  ///< empty: all 1
  std::vector<FaceLoop> faces;
  std::vector<Interval> intervals;  ///< exactly one per edge (a, b unordered)
  std::vector<Phantom> phantoms;    ///< optional, on boundary edges; default clamped (0, 0)
  KnotOrigin origin;
};

/// \throw TopologyError if the faces are not a T-mesh; InvalidInput if an edge has no interval,
/// two, or an interval or phantom names a vertex pair that is not an edge.
TSpline tspline_from_face_list(const FaceList& list);

/// A T-mesh drawn in index space: index line i has knot value s_knots[i] (equal neighbours are
/// zero intervals). `s_lines` are segments of constant s (vertical), `t_lines` of constant t.
struct IndexLines {
  struct Segment {
    int line;      ///< index of the constant coordinate
    int from, to;  ///< index range of the other coordinate, from < to
  };
  std::vector<double> s_knots, t_knots;
  std::vector<Segment> s_lines, t_lines;
};

/// A full grid of index lines over the given knot values (every line across the whole domain):
/// a tensor-product T-mesh to start from; zero intervals are repeated values.
IndexLines full_grid_lines(std::vector<double> s_knots, std::vector<double> t_knots);

/// The face list of the mesh the segments draw: vertices at every segment end and crossing (in
/// order of t index, then s index; vertex_ij receives their (i, j)), edges between consecutive
/// vertices, faces from the bounded regions, knot intervals from the knot values, clamped ends.
/// Points are set to (s, t, 0) and weights to 1; callers move them.
/// \throw InvalidInput if a region is not a rectangle with four corners.
FaceList face_list_from_index_lines(const IndexLines& lines,
                                    std::vector<std::array<int, 2>>* vertex_ij = nullptr);

}  // namespace loftsman
