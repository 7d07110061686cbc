#include "loftsman/io/model_hull.h"

#include <vector>

namespace loftsman {

HullModel model_hull(const Model& model) {
  std::vector<TSpline> surfaces;
  for (const NamedSurface& ns : model.surfaces) surfaces.push_back(ns.surface);
  return HullModel::from_tsplines(surfaces, model.symmetry == SymmetryPlane::kXZ);
}

}  // namespace loftsman
