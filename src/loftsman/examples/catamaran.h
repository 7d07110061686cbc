#pragma once
/// \file catamaran.h
/// The catamaran of `loftsman demo --variant catamaran`: two demihulls and the wet deck between
/// them as ONE T-spline surface, built the way a designer would in a T-spline modeller: a sheet
/// for the wet deck, the two demihulls extruded down from it in one edit (ops/extrude.h, 16 star
/// points where their outlines turn), then their control points moved into hull sections.
/// Particulars after the Catamaran offsets in ../shared/data/offsets (a 90 m catamaran: demihulls
/// 2.75 m wide about y = +-11.6 m, wet deck 3.7 m above the keel).

#include "loftsman/io/model.h"
#include "loftsman/ops/extrude.h"

namespace loftsman {

struct CatamaranSteps {
  TSpline sheet;     ///< the wet deck before the extrusion
  TSpline extruded;  ///< the demihulls as extruded: box sections
  TSpline final_surface;
  ExtrudeReport extrusion;
};
CatamaranSteps make_catamaran_steps();

/// The model: surface "catamaran" (the steps' final surface), symmetry none (both demihulls),
/// units m.
Model make_catamaran_model(const CatamaranSteps& steps);
Model make_catamaran_model();

}  // namespace loftsman
