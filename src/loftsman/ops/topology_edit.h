#pragma once
/// \file topology_edit.h
/// Topology edits of a T-mesh that keep vertex ids: split an edge, split a face, insert an
/// axis-aligned knot line across the faces it meets (S03 section 2 and S04 section 4: a T-mesh
/// edit is a change of the face structure plus knot intervals on the new edges). Knot
/// coordinates are kept for every vertex, so the new intervals follow from where the new vertices
/// sit, and a zero knot interval (a crease row at zero distance beside an existing line) is an
/// explicit placement, never a coincidence of floating-point values.
///
/// The edit works on a face-list copy of the T-spline and builds a new TSpline at the end; old
/// vertices keep their ids and points, new vertices are appended (their points are set by the
/// caller, usually by the exact transfer of ops/refine_onto.h). Face and edge ids are renumbered.

#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/tspline.h"

namespace loftsman {

/// Where a knot line goes when an existing line already has the same knot value.
enum class LinePlacement {
  kStrict,  ///< only across faces the value lies strictly inside; existing lines are passed through
  kAfter,   ///< a new line at zero distance on the + side of the existing line(s) at that value
  kBefore,  ///< a new line at zero distance on the - side
};

/// An axis-aligned knot-line segment in knot coordinates: s = value for t in [from, to] when
/// `constant_s`, else t = value for s in [from, to]. It is inserted across every face it meets
/// (side to side), so it ends on existing edges; zero-width faces inside [from, to] are crossed
/// too.
struct KnotLine {
  bool constant_s = true;
  double value = 0;
  double from = 0, to = 0;
  LinePlacement placement = LinePlacement::kStrict;
};

class TopologyEdit {
 public:
  /// \throw InvalidModel if `ts` has no global parameterization (star points).
  explicit TopologyEdit(const TSpline& ts);

  std::size_t n_vertices() const { return params_.size(); }
  std::size_t n_faces() const { return faces_.size(); }
  Param param(VertexId v) const { return params_[v.idx()]; }
  /// The rectangle of face f, from its corners.
  ParamBox box(std::size_t f) const;

  /// Splits edge a-b by a new vertex at knot distance `from_a` from a (0 <= from_a <= interval).
  /// \throw InvalidInput if a-b is not an edge or from_a is outside it.
  VertexId split_edge(VertexId a, VertexId b, double from_a);

  /// Splits face f by a new edge from a to b, two non-corner vertices on opposite sides.
  /// \throw InvalidInput if they are not.
  void split_face(std::size_t f, VertexId a, VertexId b);

  /// Inserts a knot line (see KnotLine). Returns the vertices it created (empty if the line was
  /// there already).
  std::vector<VertexId> insert_line(const KnotLine& line);

  /// Joins T-junctions that face each other across a face at the same knot value (S03 Rule 2),
  /// repeatedly, so that the mesh stays a valid T-mesh after lines end inside it. Returns the
  /// number of edges added.
  std::size_t connect_facing();

  // -- removal (for deletion, S04 section 5) ---------------------------------------------------
  /// The vertices joined to v by an edge.
  std::vector<VertexId> neighbours(VertexId v) const;
  bool is_removed(VertexId v) const { return removed_[v.idx()] != 0; }
  /// Why edge a-b cannot be removed (not an interior edge, or the two faces beside it would not
  /// form a rectangle: a or b is not a corner of both), or empty.
  std::string check_remove_edge(VertexId a, VertexId b) const;
  /// Removes edge a-b, merging the faces beside it. \throw InvalidInput with the reason.
  void remove_edge(VertexId a, VertexId b);
  /// Removes a vertex with two collinear edges (not a corner of its faces), joining the edges into
  /// one with the sum of their intervals. \throw InvalidInput if v is not such a vertex.
  void dissolve(VertexId v);
  /// True if v has exactly two edges along one knot line and is no face's corner.
  bool is_dissolvable(VertexId v) const;

  /// How many knot lines of value c (s = c if constant_s, else t = c) cross the perpendicular
  /// coordinate `at`: 0 if none, m if m lines lie there at zero distance (m - 1 zero-width faces
  /// between them).
  int lines_through(bool constant_s, double c, double at) const;

  /// The edited T-spline: old vertices keep ids, points and weights; new vertices get the
  /// interpolated point of the edge they split (callers transfer the exact points). Removed
  /// vertices are dropped and the ids after them close up: `old_to_new`, if given, receives the
  /// new id of every vertex (invalid for removed ones).
  TSpline build(std::vector<VertexId>* old_to_new = nullptr) const;

 private:
  struct Face {
    std::vector<VertexId> loop;
    std::array<int, 4> corners;  ///< positions into loop, increasing
    Dir d0;                      ///< direction of side 0
  };
  struct EdgeData {
    double interval = 0;
    std::array<double, 2> phantom{0.0, 0.0};
  };
  static std::uint64_t key(VertexId a, VertexId b);
  static std::uint64_t directed(VertexId a, VertexId b) {
    return (static_cast<std::uint64_t>(a.idx()) << 32) | b.idx();
  }
  /// Vertices of side k of face f, in loop order (corner k first, corner k+1 last).
  std::vector<VertexId> side(const Face& f, int k) const;
  /// x, or the existing knot coordinate on that axis within the knot tolerance of it.
  double snap(double x, bool s_axis) const;
  void insert_in_loop(std::size_t f, VertexId a, VertexId b, VertexId v);
  /// A vertex on side k of face f at coordinate c along the side, created if needed.
  /// Vertices with ids >= n_old were made by the current insertion and are reused.
  VertexId vertex_on_side(std::size_t f, int k, double c, LinePlacement placement,
                          std::size_t n_old, std::vector<VertexId>& made);

  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, EdgeData> edges_;
  std::unordered_map<std::uint64_t, std::uint32_t> face_of_;  ///< directed edge -> face
  std::vector<Param> params_;
  std::vector<Point3> points_;
  std::vector<double> weights_;
  std::vector<char> removed_;
  KnotOrigin origin_;
};

}  // namespace loftsman
