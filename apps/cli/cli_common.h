#pragma once
/// \file cli_common.h
/// Shared pieces of the `loftsman` command-line tool: the error it reports, model loading and the
/// per-surface summary that `info` and `demo` print.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/io/model.h"

namespace loftsman::cli {

/// Bad input that ends a command with exit code 1. what() is "<file>: <problem>", printed by
/// main as the single stderr line "loftsman: <file>: <problem>".
class CliError : public std::runtime_error {
 public:
  CliError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem) {}
};

/// Runs f, turning a library error into one naming the model file (CliError and IoError, which
/// name their file already, pass through).
template <class F>
auto guarded(const std::string& file, F&& f) {
  try {
    return f();
  } catch (const CliError&) {
    throw;
  } catch (const IoError&) {
    throw;
  } catch (const Error& e) {
    throw CliError(file, e.what());
  }
}

/// `text` on one line: line breaks (multi-reason exception texts) become "; ".
std::string one_line(const std::string& text);

/// The model's surfaces, or only the one named (empty: all). \throw CliError naming `file`.
std::vector<const NamedSurface*> select_surfaces(const Model& m, const std::string& name,
                                                 const std::string& file);

/// Writes the surfaces to `out`: IGES/STEP by exact NURBS conversion, OBJ/STL/PLY/GLB by adaptive
/// tessellation (default tolerance 0.1 % of the control net's size; coincident vertices welded,
/// degenerate triangles dropped; with `mirror`, a half model's meshes with their mirror images in
/// y = 0). Returns the report lines.
std::string export_surfaces(const Model& model, const std::vector<const NamedSurface*>& surfaces,
                            const std::filesystem::path& out, std::optional<double> tolerance,
                            bool mirror = false);

/// read_model(path); IoError passes through (it names the file), any other library error is
/// rethrown as CliError naming `path`.
Model load_model(const std::filesystem::path& path);

/// Counts and validity of one surface, as `info` reports them.
struct SurfaceSummary {
  std::string name;
  std::size_t control_points = 0, faces = 0, edges = 0, t_junctions = 0, star_points = 0,
              boundary_edges = 0;
  std::optional<ParamBox> domain;  ///< none when the surface has no global parameterization
  std::size_t errors = 0, warnings = 0;
  /// Of the Bezier cache and of the exact NURBS conversion; none when the surface is invalid or
  /// has star points.
  std::optional<std::size_t> bezier_elements, nurbs_patches, nurbs_control_points;
  /// T-junction extensions do not cross (L12); none without a global parameterization.
  std::optional<bool> analysis_suitable;
};

struct ModelSummary {
  std::string file;
  std::string name, units, symmetry;
  std::vector<SurfaceSummary> surfaces;
  std::vector<Violation> model_violations;  ///< model-level (not tied to one surface)
  std::size_t errors = 0, warnings = 0;     ///< totals, surfaces and model
  bool valid() const { return errors == 0; }
};

ModelSummary summarize(const Model& model, const std::string& file);

/// The readable table of `info`.
std::string format_summary(const ModelSummary& s);
/// The --json object of `info`, keys in reading order (documented in README.md).
nlohmann::ordered_json summary_json(const ModelSummary& s);

/// "surface 'hull': face-sum: <message>" (warnings carry "warning: " after the surface;
/// model-level problems start with "model: ").
std::string format_violation(const SurfaceReport& r, const Violation& v);

}  // namespace loftsman::cli
