#pragma once
/// \file model_hull.h
/// A model's hull for analysis (hull/hull_model.h), built one way for every application. The one
/// place io uses the hull layer; hull knows nothing of io (docs/architecture.md).

#include "loftsman/hull/hull_model.h"
#include "loftsman/io/model.h"

namespace loftsman {

/// Every surface of the model, in order, as one hull: one half mirrored in y = 0 when the model's
/// symmetry is xz, taken whole otherwise (no other symmetry plane is mirrored). Orientations are
/// detected (Orientation::kAuto).
/// \throw InvalidInput for a model without surfaces or an orientation that cannot be decided;
/// InvalidModel for a surface without a Bezier cache (HullModel::from_tsplines).
HullModel model_hull(const Model& model);

}  // namespace loftsman
