#pragma once
/// \file knot_data.h
/// The parametric layer of a T-spline (S03 sections 2 and 4): a knot interval >= 0 on every edge,
/// end-condition ("phantom") intervals on boundary edges, and the knot origin.
///
/// Phantom intervals (S03 section 2: "end-condition knot intervals are assigned to phantom edges
/// adjacent to each end"): a ray of Rule 1 that leaves the mesh through boundary edge e at knot
/// value a continues with the hits a + e1 and a + e1 + e2, where (e1, e2) = phantom(e). The
/// default (0, 0) is the clamped (Bezier) end condition: together with a zero knot interval on the
/// first edge in from the boundary it gives a 4-fold boundary knot, so the boundary row is
/// interpolated (algorithms.md 1.4).

#include <array>
#include <vector>

#include "loftsman/core/handles.h"
#include "loftsman/core/types.h"

namespace loftsman {

/// Fixes the knot coordinates: `vertex` sits at (s, t) = `value`.
struct KnotOrigin {
  VertexId vertex{0u};
  Param value{0.0, 0.0};
};

struct KnotData {
  std::vector<double> intervals;                ///< per edge
  std::vector<std::array<double, 2>> phantoms;  ///< per edge; read on boundary edges only
  KnotOrigin origin;

  double interval(EdgeId e) const { return intervals[e.idx()]; }
  std::array<double, 2> phantom(EdgeId e) const { return phantoms[e.idx()]; }
};

}  // namespace loftsman
