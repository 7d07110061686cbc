#pragma once
/// \file commands.h
/// The subcommands of `loftsman`. Each returns the process exit code (0 success, 1 invalid
/// model) and throws CliError, IoError or another loftsman::Error on bad input.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "loftsman/hull/hydrostatics.h"
#include "loftsman/io/model.h"

namespace loftsman {
class Editor;
}

namespace loftsman::cli {

struct InfoOptions {
  std::string model;
  bool json = false;
};
int run_info(const InfoOptions& o);

struct ValidateOptions {
  std::string model;
};
int run_validate(const ValidateOptions& o);

struct EvalOptions {
  std::string model;
  std::string surface;                ///< empty: the first surface
  std::optional<std::string> params;  ///< file of "s t" lines; "-" reads stdin
  /// file of "face u v" lines ((u, v) in [0, 1]^2 across the face's frame); "-" reads stdin
  std::optional<std::string> face_params;
  std::optional<int> grid;  ///< N x N samples over the domain bounds
};
int run_eval(const EvalOptions& o);

struct ExportOptions {
  std::string model;
  std::string output;
  std::string surface;              ///< empty: every surface
  std::optional<double> tolerance;  ///< chordal tolerance of mesh formats (model units)
  bool mirror = false;              ///< a half model written with its mirror image
};
int run_export(const ExportOptions& o);

struct ImportOptions {
  std::string input;
  std::string output;
};
int run_import(const ImportOptions& o);

// -- fitting (fit_command.cpp) --------------------------------------------------------------------

struct FitCliOptions {
  std::string target;   ///< *.tspline.json, .igs/.iges, .stp/.step
  std::string output;   ///< model file written
  std::string surface;  ///< empty: every surface
  double tolerance = 0;
  double fairness = 0;
  bool not_analysis_suitable = false;
  bool free_boundary = false;  ///< fit the sides with the rest (no held sides, no mesh outline)
  bool hold_boundary = false;  ///< point targets with a base: hold the base's sides
  int max_rounds = 200;
  std::optional<double> draft;     ///< compare displaced volumes at this draft
  std::string base, base_surface;  ///< mesh targets: the surface that parameterizes the points
  std::string units = "m";         ///< mesh targets: their length unit
};
int run_fit(const FitCliOptions& o);

struct OffsetsCliOptions {
  std::vector<std::string> files;
  std::string output;
  double tolerance = 0;    ///< per station fit
  double approximate = 0;  ///< > 0: the approximate (C2) loft, every point within this
  /// Of the station curves: a little keeps a curve from looping past its data near a sharp end
  /// (the Series 60 stem: a control point 0.43 below the keel without it).
  double fairness = 1e-4;
  std::string units = "m";
  std::optional<double> draft;
};
int run_offsets(const OffsetsCliOptions& o);

struct LoftCliOptions {
  std::string curves;  ///< JSON file of cubic B-spline curves
  std::string output;
  double simplify = 0;  ///< > 0: simplify the exact loft within this
};
int run_loft(const LoftCliOptions& o);

struct DemoOptions {
  std::string dir = "loftsman-demo";
  std::string variant = "motor-yacht";  ///< motor-yacht (two surfaces) or catamaran (one)
};
int run_demo(const DemoOptions& o);

// -- editing (edit_commands.cpp) -----------------------------------------------------------------

/// One surface of a model opened for editing: loads MODEL, picks the surface (--surface, or the
/// only one), edits it through an Editor, writes the model back (to -o if given).
class EditTarget {
 public:
  EditTarget(const std::string& file, const std::string& surface, const std::string& output);
  ~EditTarget();
  Editor& editor() { return *editor_; }
  const std::string& surface_name() const;
  /// "control points 140 -> 146 (as NURBS: 168, T-spline/NURBS 0.87), analysis-suitable yes"
  std::string economy() const;
  /// \throw CliError("<file>: surface 'NAME': <why>") unless why is empty.
  void refuse_if(const std::string& why) const;
  void write();

 private:
  std::string file_, output_;
  Model model_;
  std::size_t index_ = 0;
  std::unique_ptr<Editor> editor_;
  std::size_t before_ = 0;
};

struct MoveOptions {
  std::string model, surface, output;
  std::size_t vertex = 0;
  std::optional<std::array<double, 3>> by, to;
};
int run_move(const MoveOptions& o);

struct RefineCliOptions {
  std::string model, surface, output;
  std::optional<std::array<std::size_t, 2>> edge;  ///< a point on the edge between two vertices
  double at = 0.5;                                 ///< where on the edge (fraction from the first)
  std::string into = "both";                       ///< left, right or both faces beside the edge
  std::optional<std::array<double, 2>> face;       ///< a point (s, t) inside a face
  std::optional<std::string> line;                 ///< "s=V" or "t=V": a partial row
  std::optional<std::array<double, 2>> range;      ///< of the other coordinate, for --line
  bool analysis_suitable = false;
};
int run_refine(const RefineCliOptions& o);

struct ExtrudeCliOptions {
  std::string model, surface, output;
  std::vector<std::size_t> faces;           ///< places in the surface's faces array
  std::optional<double> distance;           ///< along the surface normal
  std::optional<std::array<double, 3>> by;  ///< a translation
};
int run_extrude(const ExtrudeCliOptions& o);

struct DeleteCliOptions {
  std::string model, surface, output;
  std::size_t vertex = 0;
  bool exact = false;         ///< refuse unless the surface stays the same
  std::string line = "auto";  ///< s, t or auto: which line of a crossing point to cut
};
int run_delete(const DeleteCliOptions& o);

struct CreaseCliOptions {
  std::string model, surface, output;
  std::vector<std::size_t> vertices;  ///< consecutive vertices along one knot line
  bool soft = false;                  ///< one zero interval (C1) instead of two (C0)
  bool remove = false;                ///< remove the crease along the chain instead
};
int run_crease(const CreaseCliOptions& o);

struct MergeCliOptions {
  std::vector<std::string> inputs;  ///< two models, or with joins any number (each surface a part)
  std::vector<std::string> joins;   ///< "I:SIDE:J:SIDE", parts numbered from 1
  std::string output;
  std::string surface_a, surface_b;
  std::string side_a = "s_max", side_b = "s_min";
  bool c2 = false, reverse = false;
  double gap_tolerance = 1e-9;
  std::string name = "merged";
};
int run_merge(const MergeCliOptions& o);

// -- hull analysis (hull_commands.cpp, report_command.cpp) --------------------------------------

/// The hull of a model for analysis: every surface, mirrored in y = 0 when the model's symmetry
/// is xz, with planar openings below the water (an open transom) closed exactly.
struct LoadedHull {
  Model model;
  std::shared_ptr<const HullModel> hull;
  HydrostaticsOptions options;  ///< units and metres_per_unit from the model, closure on
};
/// \throw CliError naming `file` for a model that is not a hull (no surface, symmetry yz or xy,
/// an invalid surface).
LoadedHull load_hull(const std::string& file);
/// The design draft to use when none is given: the model's metadata "design_draft", else half
/// the height of the hull.
double default_draft(const LoadedHull& h);

struct HydroOptions {
  std::string model;
  double draft = 0, trim = 0, heel = 0;
  std::optional<double> density, kg;
  bool json = false;
};
int run_hydro(const HydroOptions& o);

struct SectionsOptions {
  std::string model;
  std::vector<double> x, y, z;
  std::optional<std::array<double, 4>> plane;  ///< nx ny nz d
  std::string output;                          ///< .csv or .json; empty: CSV on stdout
};
int run_sections(const SectionsOptions& o);

struct LinesOptions {
  std::string model, output;
  std::optional<double> draft;
  int stations = 10;
  std::optional<int> waterlines, buttocks;
  std::string bow = "+x";
  bool bow_left = false;
};
int run_lines(const LinesOptions& o);

struct CurvesOfFormOptions {
  std::string model;
  std::array<double, 3> drafts{};  ///< from, to, count
  double trim = 0;
  bool json = false;
};
int run_curves_of_form(const CurvesOfFormOptions& o);

struct StabilityCliOptions {
  std::string model;
  std::optional<double> displacement, draft;
  double kg = 0;
  std::optional<double> lcg, downflooding;
  double max_heel = 90, step = 5;
  bool free_trim = false, port = false, json = false;
};
int run_stability(const StabilityCliOptions& o);

struct ResistanceCliOptions {
  std::string model;
  double draft = 0;
  std::array<double, 3> speeds{};  ///< knots: from, to, count
  std::optional<double> wetted_surface, lcb, cm, cp, cwp, i_e, a_bt, h_b, a_t, c_stern, s_app,
      k2_app, length, breadth, volume;
  bool v1982 = false, json = false;
};
int run_resistance(const ResistanceCliOptions& o);

struct WeightsOptions {
  std::string model, items;
  bool json = false;
  double fsm = 0;
};
int run_weights(const WeightsOptions& o);

struct ReportOptions {
  std::string model, dir;
  std::optional<double> draft, kg;
  std::optional<std::array<double, 3>> speeds;  ///< knots: from, to, count
};
int run_report(const ReportOptions& o);
/// Writes the report of `h` into `dir` (index.html and its SVG plots); returns the index path.
std::string write_report(const LoadedHull& h, const std::string& file, const ReportOptions& o);

}  // namespace loftsman::cli
