#include "loftsman/knots/knot_data.h"

#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/violation.h"

namespace loftsman {

const char* to_string(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::kTopology:
      return "topology";
    case ViolationKind::kDisconnected:
      return "disconnected";
    case ViolationKind::kIsolatedVertex:
      return "isolated-vertex";
    case ViolationKind::kValence:
      return "valence";
    case ViolationKind::kMissingInterval:
      return "missing-interval";
    case ViolationKind::kNegativeInterval:
      return "negative-interval";
    case ViolationKind::kNonFiniteInterval:
      return "non-finite-interval";
    case ViolationKind::kTinyInterval:
      return "tiny-interval";
    case ViolationKind::kFaceSum:
      return "face-sum";
    case ViolationKind::kConnectionRule:
      return "connection-rule";
    case ViolationKind::kParameterization:
      return "parameterization";
    case ViolationKind::kStarPoint:
      return "star-point";
    case ViolationKind::kStarRegion:
      return "star-region";
    case ViolationKind::kBadWeight:
      return "bad-weight";
    case ViolationKind::kNonFiniteCoordinate:
      return "non-finite-coordinate";
    case ViolationKind::kDegenerateBlending:
      return "degenerate-blending";
    case ViolationKind::kDuplicateBlending:
      return "duplicate-blending";
    case ViolationKind::kOpenBoundary:
      return "open-boundary";
    case ViolationKind::kModel:
      return "model";
  }
  return "unknown";
}

const char* to_string(Dir d) {
  switch (d) {
    case Dir::kPlusS:
      return "+s";
    case Dir::kPlusT:
      return "+t";
    case Dir::kMinusS:
      return "-s";
    case Dir::kMinusT:
      return "-t";
  }
  return "?";
}

}  // namespace loftsman
