#pragma once
/// \file analysis_suitable.h
/// Analysis-suitable T-splines (Li, Zheng, Sederberg, Hughes, Scott, "On linear independence of
/// T-spline blending functions", CAGD 29 (2012); Scott, Li, Sederberg, Hughes, CMAME 2012;
/// algorithms.md 4.1). The extension of a T-junction (bicubic): the face extension runs from it in
/// the direction of its missing edge up to the second perpendicular edge it crosses (S03's "two
/// bays"), the edge extension the other way up to the first. A T-mesh is analysis-suitable when
/// no horizontal extension meets a vertical one; then the blending functions are linearly
/// independent.

#include <utility>
#include <vector>

#include "loftsman/knots/tspline.h"

namespace loftsman {

struct TJunctionExtension {
  VertexId t_junction;
  bool along_s = true;      ///< the missing edge runs in +-s (a horizontal extension)
  double across = 0;        ///< the extension's constant coordinate (t if along_s)
  double from = 0, to = 0;  ///< its range in the other coordinate
};

/// The extensions of every interior T-junction. \throw InvalidModel without a parameterization.
std::vector<TJunctionExtension> t_junction_extensions(const TSpline& ts);

struct AnalysisSuitability {
  bool suitable = true;
  std::vector<std::pair<VertexId, VertexId>> crossings;  ///< (horizontal, vertical) T-junctions
};

/// \throw InvalidModel without a parameterization.
AnalysisSuitability check_analysis_suitable(const TSpline& ts);

}  // namespace loftsman
