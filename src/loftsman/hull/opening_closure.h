#pragma once
/// \file opening_closure.h
/// Internal to hull: closing the hull's planar openings below a waterplane (a flat transom the
/// model does not carry) for hydrostatics.h (docs/hydrostatics.md, "Planar openings"). An opening
/// is a chain of pieces of the hull's open boundary (hull_model.h OpenEdge) that lies in one plane
/// and closes with straight segments on the waterline (and, for a half integrated by symmetry, on
/// the centre line y = 0); its plane cap is integrated exactly from that boundary alone, as a cone
/// from an apex on every closing segment (wetted_integrator.cpp).

#include <array>
#include <vector>

#include "loftsman/hull/hull_model.h"
#include "loftsman/hull/hydrostatics.h"

namespace loftsman::hydro_detail {

/// One opening's cap: piece k is edges[k] over its parameters spans[k], in order along the chain.
struct PlaneCap {
  std::vector<OpenEdge> edges;
  std::vector<std::array<double, 2>> spans;
  Point3 apex;
};

/// The caps of the openings below the waterplane, open chains first (from a piece nothing leads
/// into), then the closed loops. by_symmetry: the hull is a half integrated by symmetry (its
/// mirror image is not added, and a chain may close on the centre line).
std::vector<PlaneCap> planar_opening_caps(const HullModel& hull, const Waterplane& w,
                                          bool by_symmetry);

}  // namespace loftsman::hydro_detail
