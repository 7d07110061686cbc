#pragma once
/// \file watercraft.h
/// The personal watercraft of `loftsman demo --variant watercraft`: a closed hull (V bottom,
/// flared sides, crowned deck, raked transom, narrow stem) as ONE T-spline surface, built the way
/// a designer would: six NURBS patches (bottom, deck, two sides, transom, bow) joined along their
/// sides (ops/join.h), which makes a valence-3 star point at each of the box's eight corners, then
/// a seat extruded up from the deck (ops/extrude.h, eight more star points of valence 3 and 5).
/// After the seed paper's personal watercraft (Sederberg et al., "T-splines and T-NURCCs",
/// SIGGRAPH 2003, section 7: one T-spline for the shape of 13 NURBS patches). Length 3.2 m, beam
/// 1.2 m, deck about 0.8 m above the keel.

#include <string>
#include <vector>

#include "loftsman/io/model.h"
#include "loftsman/ops/extrude.h"
#include "loftsman/ops/join.h"

namespace loftsman {

struct WatercraftSteps {
  std::vector<TSpline> parts;  ///< the six patches, as NURBS
  std::vector<std::string> part_names;
  std::vector<SideJoin> joins;  ///< the twelve edges of the box
  TSpline joined;               ///< one surface, eight star points
  JoinReport join;
  TSpline final_surface;  ///< with the seat
  ExtrudeReport seat;
};
WatercraftSteps make_watercraft_steps();

/// The model: surface "watercraft" (the steps' final surface), symmetry none, units m.
Model make_watercraft_model(const WatercraftSteps& steps);

}  // namespace loftsman
