#pragma once
/// \file demo_hull.h
/// The built-in example of `loftsman demo`: a hull-like half-hull T-spline (starboard side of
/// the centre plane y = 0) whose T-junctions carry local detail at the bow, with a locally refined
/// bow row and a disappearing chine aft (issue 4).

#include <vector>

#include "loftsman/io/model.h"

namespace loftsman {

/// The demo surface after each step of its construction, for the control-point economy report:
/// the T-mesh with bow T-junctions, an exactly refined bow row, the row moved onto the hull, the
/// chine creased exactly, the chine shaped.
struct DemoSteps {
  TSpline base, refined_exact, refined, creased_exact, final_surface;
  /// The sheer row (the t = 1 boundary row) from the transom to the stem: its ids are kept by
  /// every step, since refinement and creasing add points but never renumber.
  std::vector<VertexId> sheer;
};
DemoSteps make_demo_steps();

/// The deck on a hull's sheer row (the ids in order along it, all on the hull's t = 1 boundary):
/// one Bezier span across to the centre line y = 0, cambered beam / 50, meeting the hull exactly.
TSpline make_demo_deck(const TSpline& hull, const std::vector<VertexId>& sheer);

/// The model `loftsman demo` writes: surface "hull", the final surface of make_demo_steps(), and
/// surface "deck" on its sheer.
Model make_demo_model();
/// The same from steps already made (their final surface).
Model make_demo_model(const DemoSteps& steps);

}  // namespace loftsman
