#pragma once
/// \file face_rules.h
/// Bezier points of a face from its neighbourhood by the averaging rules of B-spline to Bezier
/// conversion (Farin, "Curves and Surfaces for CAGD", 5th ed., sections 7.3 and 16.3; Boehm 1980),
/// which is how the star-point layer defines the surface where Rule-1 rays reach a star point
/// (algorithms.md 7.3 steps 1 and 2):
///
///  * inner points: on the face's own control net, the bilinear combination of its four corners
///    at the fractions d_-1 / (d_-1 + d_0 + d_1) and (d_-1 + d_0) / (d_-1 + d_0 + d_1) along
///    each axis, d_0 the face's extent and d_-1, d_1 those of the faces across its two sides;
///  * edge points: the ratio rule between the inner points of the two faces across the edge,
///    (d_R b_L + d_L b_R) / (d_L + d_R);
///  * corner points: at a regular vertex the tensor product of the ratio rule over the four
///    faces around it, at a star point the average of the n inner points next to it.
///
/// On a tensor-product region without T-junctions these are exactly the Bezier points of the
/// B-spline (the test compares them with the Bezier extraction); at a star point they give a C1
/// complex that is C0 at the star point, which d_patch.h then makes tangent-plane continuous.
/// Star points need equal intervals on all edges around them (the average is the uniform rule).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "loftsman/knots/face_frames.h"
#include "loftsman/knots/knot_data.h"
#include "loftsman/star/d_patch.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// The control points a set of Bezier rows is written over: column c is vertex vertices[c].
class LocalColumns {
 public:
  /// The column of v, added if new.
  int add(VertexId v);
  /// The column of v, or -1.
  int find(VertexId v) const;
  int size() const { return static_cast<int>(vertices_.size()); }
  const std::vector<VertexId>& vertices() const { return vertices_; }

 private:
  std::vector<VertexId> vertices_;
  std::unordered_map<std::uint32_t, int> column_;
};

/// Adds to cols every control point the rules use for face f: the corners of the faces that
/// share a vertex with f.
void add_rule_columns(const TMesh& mesh, FaceId f, LocalColumns& cols);

/// The 16 Bezier points of face f by the averaging rules, in f's frame (b_ij with i along side 0
/// from corner 0), as rows over cols. \throw InvalidModel naming the face or vertex where a rule
/// does not apply: a side that is not one edge (a T-junction), a face side on the boundary, or a
/// corner that is neither a regular vertex nor a star point with every face around it a corner.
/// \pre add_rule_columns(mesh, f, cols) was called
BezierRows face_rule_points(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                            FaceId f, const LocalColumns& cols);

}  // namespace loftsman
