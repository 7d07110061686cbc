#pragma once
/// \file violation.h
/// One reason a model is invalid (or a warning about it), with the elements involved
/// (openNURBS `IsValid(ON_TextLog*)` in spirit: explain every violation, not just "false").

#include <string>
#include <vector>

#include "loftsman/core/handles.h"

namespace loftsman {

enum class Severity { kError, kWarning };

enum class ViolationKind {
  kTopology,             ///< faces do not form a T-mesh
  kDisconnected,         ///< a surface with several separate pieces
  kIsolatedVertex,       ///< a vertex used by no face
  kValence,              ///< an interior vertex with fewer than 3 edges
  kMissingInterval,      ///< an edge without a knot interval
  kNegativeInterval,     ///< knot interval < 0
  kNonFiniteInterval,    ///< knot interval NaN or infinite
  kTinyInterval,         ///< positive but below the knot tolerance: ambiguous
  kFaceSum,              ///< Rule 1: opposite sides of a face do not sum equal
  kConnectionRule,       ///< Rule 2: T-junctions facing each other are not connected
  kParameterization,     ///< no consistent global (s, t) parameterization
  kStarPoint,            ///< warning: valence other than 4 (what works on such surfaces)
  kStarRegion,           ///< a star point's surroundings break the construction's preconditions
  kBadWeight,            ///< weight <= 0 or not finite
  kNonFiniteCoordinate,  ///< control point coordinate NaN or infinite
  kDegenerateBlending,   ///< a blending function with all s-knots or all t-knots equal
  kDuplicateBlending,    ///< warning: two points with one blending function (linearly dependent)
  kOpenBoundary,         ///< warning: W = 0 on a boundary (open, not clamped): no surface there
  kModel,                ///< the model as a whole: no surfaces, duplicate names, unknown units
};

/// Short stable name of a kind ("face-sum", "connection-rule", ...), used in JSON output.
const char* to_string(ViolationKind kind);

struct Violation {
  ViolationKind kind;
  Severity severity = Severity::kError;
  std::string message;  ///< full sentence naming the elements and what to do
  std::vector<VertexId> vertices;
  std::vector<EdgeId> edges;
  std::vector<FaceId> faces;
};

}  // namespace loftsman
