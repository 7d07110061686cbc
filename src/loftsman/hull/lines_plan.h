#pragma once
/// \file lines_plan.h
/// The lines plan of a hull as an SVG drawing (and PDF through rsvg-convert): the three standard
/// views at one scale (hull-analysis.md, "Sections and lines plan"; the usual arrangement, e.g.
/// Rawson & Tupper, "Basic Ship Theory", 5th ed., 2.1):
///   profile (sheer plan): buttocks as curves, stations and waterlines as straight lines, the
///     hull's edges (keel, stem, stern, sheer, transom) as the outline;
///   half-breadth plan, below the profile and aligned with it: waterlines as curves, stations and
///     buttocks as straight lines, the centre line at its foot;
///   body plan, beside the profile at the same heights: stations as curves, the forward ones on
///     the right of the centre line, the aft ones on the left, midship on both.
/// The design waterline is drawn heavier and in blue, with its label. Every curve is the exact
/// plane section of the surface (sections.h): its points are exact roots, joined by straight
/// chords no longer than SectionOptions::max_step.
///
/// SVG structure (the tests read it): the root's width and height are in mm with a viewBox in mm;
/// each view is a <g id="profile" | "half-breadth" | "body-plan"> with a <rect class="frame"> that
/// contains all its curves; curves are <polyline class="station | waterline | dwl | buttock |
/// outline"> with data-station / data-z / data-y naming the section; grid lines are <line>.

#include <optional>
#include <string>
#include <vector>

#include "loftsman/hull/hydrostatics.h"

namespace loftsman {

struct LinesPlanOptions {
  std::string name = "Hull";
  double design_draft = 0;  ///< T (model units, from the baseline z = 0); > 0 required
  /// Default: the ends of the design waterline (so Lpp = Lwl there).
  std::optional<Perpendiculars> perpendiculars{};
  int stations = 10;                 ///< stations 0 (AP) .. n (FP), spaced Lpp / n
  std::vector<double> station_x{};   ///< explicit stations (x, model units) instead
  std::vector<double> waterlines{};  ///< z values; default T/4 steps from T/4 to the top
  /// |y| values; default a quarter, a half and three quarters of the way across the design
  /// waterplane's half breadth from its innermost |y|: B/8, B/4, 3B/8 for a monohull (B at the
  /// DWL), through the demihulls for a catamaran.
  std::vector<double> buttocks{};
  bool bow_at_plus_x = true;  ///< the model's bow direction: +x (default) or -x forward
  bool bow_right = true;      ///< drawing: bow to the right (traditional) or to the left
  double scale = 0;           ///< N of 1:N; 0 picks the largest standard scale that fits the sheet
  double sheet_width_mm = 420, sheet_height_mm = 297;   ///< ISO A3 landscape
  double metres_per_unit = 1;                           ///< model unit in metres
  std::string length_unit = "m";                        ///< unit of the title block's numbers
  bool labels = true;                                   ///< station numbers, WL and BL heights
  double line_mm = 0.25, dwl_mm = 0.6, grid_mm = 0.12;  ///< line weights on paper
  SectionOptions sections{};
};

/// The drawing as an SVG document. \throw InvalidInput without a positive design draft or when
/// the hull does not meet the design waterline.
std::string lines_plan_svg(const HullModel& hull, const LinesPlanOptions& options);

/// Writes the plan as a PDF (the SVG rendered by `rsvg-convert -f pdf`, Debian package
/// librsvg2-bin), renamed into place whole. (Write the SVG itself with io/atomic_file.h.)
/// \throw Error when the file cannot be written or the converter is missing or fails.
void write_lines_plan_pdf(const HullModel& hull, const std::string& path,
                          const LinesPlanOptions& options);

}  // namespace loftsman
