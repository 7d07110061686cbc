#pragma once
/// \file parameterization.h
/// Global knot coordinates of a T-mesh without star points (S03 section 2: knot intervals plus a
/// knot origin give knot coordinates; algorithms.md 1.3). Each halfedge gets a parameter direction
/// (+s, +t, -s, -t) from the face corners: side k of a face runs in direction (d0 + k) mod 4, and a
/// halfedge and its opposite run in opposite directions. Each vertex gets (s, t) by walking edges
/// from the origin. Knot values that agree to the knot tolerance are snapped to one value so that
/// Rule-1 ray casting compares them exactly.

#include <cstdint>
#include <vector>

#include "loftsman/core/huge_page_allocator.h"
#include "loftsman/core/types.h"
#include "loftsman/knots/knot_data.h"
#include "loftsman/knots/violation.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// A parameter direction. Adding 1 (mod 4) turns a quarter counter-clockwise.
enum class Dir : std::uint8_t { kPlusS = 0, kPlusT = 1, kMinusS = 2, kMinusT = 3 };
constexpr Dir rotate(Dir d, int quarter_turns) {
  return static_cast<Dir>((static_cast<int>(d) + quarter_turns % 4 + 4) % 4);
}
constexpr bool is_s_dir(Dir d) {
  return d == Dir::kPlusS || d == Dir::kMinusS;
}
constexpr int sign_of(Dir d) {
  return (d == Dir::kPlusS || d == Dir::kPlusT) ? 1 : -1;
}
const char* to_string(Dir d);

/// A full side of a rectangular parameter domain (merge seams, boundary tangency handles).
enum class DomainSide : std::uint8_t { kSMin, kSMax, kTMin, kTMax };
const char* to_string(DomainSide side);  ///< "s_min", "s_max", "t_min", "t_max"

struct Parameterization {
  BigVector<Dir> halfedge_dir;    ///< per halfedge
  BigVector<Param> vertex_param;  ///< per vertex
  BigVector<ParamBox> face_box;   ///< per face: the rectangle spanned by its corners
  /// Per face: part of the surface's domain. A face is not when it has zero area, or when it lies
  /// on a floating boundary (a side on a boundary edge with nonzero phantom intervals): there
  /// fewer than a full set of blending functions overlap, as outside [u_3, u_n] of an unclamped
  /// NURBS, which the T-spline then reproduces exactly on the NURBS's own domain.
  BigVector<char> face_in_domain;
  ParamBox bounds;  ///< of all vertices
  /// The surface's parameter domain: the rectangle spanned by the faces in the domain
  /// (face_in_domain). For a NURBS this is the standard [u_3, u_(n+1)] x [v_3, v_(m+1)] that the
  /// exact conversion and CAD readers use; evaluation, `info` and export all mean this one.
  /// Empty (s0 > s1) when no face is in the domain.
  ParamBox domain{1, 0, 1, 0};
  /// The distinct s and t values of the vertices, sorted: the chart's knot lines.
  std::vector<double> s_lines, t_lines;
  /// Knot values closer than this to a line are that line (the snapping tolerance).
  double s_tolerance = 0, t_tolerance = 0;

  Dir dir(HalfedgeId h) const { return halfedge_dir[h.idx()]; }
  Param param(VertexId v) const { return vertex_param[v.idx()]; }
  /// The coordinate of v along the axis of d (s for +-s, t for +-t).
  double along(VertexId v, Dir d) const { return is_s_dir(d) ? param(v).s : param(v).t; }
  /// The coordinate of v across the axis of d.
  double across(VertexId v, Dir d) const { return is_s_dir(d) ? param(v).t : param(v).s; }
  /// x replaced by the knot line of the axis of d that it agrees with to the tolerance, if any:
  /// knot values found along different paths of the mesh then compare equal exactly.
  double snap(double x, Dir d) const;
  /// The same, searching outward from line `hint` of that axis (a line near x): O(log distance).
  double snap(double x, Dir d, std::size_t hint) const;
  /// The index of knot line x of the axis of d (x must be one).
  std::size_t line_index(double x, Dir d) const;
};

struct ParameterizationResult {
  bool ok = false;
  Parameterization param;
  std::vector<Violation> problems;  ///< why it could not be formed (empty when ok)
};

/// Directions from the face corners (face 0's side 0 is +s), coordinates from the intervals.
/// Fails, with reasons, on star points, disconnected or periodic meshes and contradicting sums.
ParameterizationResult compute_parameterization(const TMesh& mesh, const KnotData& knots);

}  // namespace loftsman
