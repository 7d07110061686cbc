#pragma once
/// \file refine.h
/// Local refinement: insert control points into a T-spline without changing its surface (S04,
/// Sederberg, Cardon, Finnigan, North, Zheng, Lyche, "T-spline simplification and local
/// refinement", SIGGRAPH 2004, section 4.2; algorithms.md 5.3). The requested knot lines are
/// inserted into the T-mesh, the blending functions of the old mesh are split onto the new one
/// (ops/refine_onto.h); where a piece cannot be carried (violation 2) the mesh is made to match the
/// blending function by adding the knot lines Rule 1 needs there, and the loop repeats. The new
/// control points are exact homogeneous combinations of the old ones.
///
/// With `analysis_suitable` the loop also extends T-junctions whose extensions cross (Scott, Li,
/// Sederberg, Hughes, "Local refinement of analysis-suitable T-splines", CMAME 2012; algorithms.md
/// 5.4) until the mesh is analysis-suitable.

#include <string>
#include <vector>

#include "loftsman/ops/topology_edit.h"

namespace loftsman {

/// A control point on edge a-b at `fraction` of its knot interval from a, with the row that makes
/// it a T-junction running into the face(s) beside the edge.
struct EdgePoint {
  enum class Into { kBoth, kLeft, kRight };  ///< faces left / right of a->b
  VertexId a, b;
  double fraction = 0.5;
  Into into = Into::kBoth;
};

/// A control point inside a face: a cross of two knot segments through it, ending on the face's
/// sides (a T-mesh vertex needs at least three edges, so a point alone cannot sit in a face).
struct FacePoint {
  Param at;
};

struct RefineOptions {
  bool analysis_suitable = false;  ///< extend T-junctions until no extensions cross
  int max_rounds = 500;            ///< of the violation loop
};

struct RefineReport {
  std::size_t points_before = 0, points_after = 0;
  std::vector<VertexId> requested;        ///< vertices the requested lines made
  std::vector<VertexId> forced;           ///< added by the violation loop (S04 violation 2)
  std::vector<VertexId> for_suitability;  ///< added to keep the mesh analysis-suitable
  int rounds = 0;                         ///< of the violation loop
  std::size_t terms = 0;                  ///< blending-function terms processed, all rounds
  bool analysis_suitable = false;         ///< of the result
  /// The requested rows that were lengthened, as inserted: beside partial zero-interval rows a
  /// row as asked would give a new point a blending function that is zero everywhere.
  std::vector<KnotLine> lengthened;
};

/// The knot lines that make each kind of request. \throw InvalidInput naming what is wrong (no such
/// edge, a zero-length edge, a point outside every face, a fraction outside (0, 1)).
std::vector<KnotLine> lines_for(const TSpline& ts, const EdgePoint& p);
std::vector<KnotLine> lines_for(const TSpline& ts, const FacePoint& p);

/// Why the lines cannot be inserted (outside the domain, not finite, on a surface without a
/// global parameterization), or empty when they can.
std::string check_refine(const TSpline& ts, const std::vector<KnotLine>& lines);

/// The refined T-spline, equal to `ts` as a surface. Where a requested row would leave a new
/// point with a blending function that is zero everywhere (rows at zero knot distance meeting),
/// the rows are lengthened (doubled about their middles, at most to the domain) until none is:
/// RefineReport::lengthened lists them. \throw InvalidInput with check_refine's reason;
/// InvalidModel if the loop cannot converge within max_rounds, or a zero function remains with
/// the rows across the whole domain.
TSpline refine(const TSpline& ts, const std::vector<KnotLine>& lines,
               const RefineOptions& options = {}, RefineReport* report = nullptr);

}  // namespace loftsman
