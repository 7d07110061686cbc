// loftsman: the command-line tool. Parses the command line and maps outcomes to exit codes:
// 0 success, 1 bad input or an invalid model (one "loftsman: <file>: <problem>" line on stderr),
// 2 usage error. Each command is registered by its register_* function below (options, help and
// the action that runs it); the commands themselves live in *_command.cpp.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/errors.h"

namespace {

using namespace loftsman::cli;

// Numbers must be finite: CLI11 reads "nan" and "inf" as doubles, which no length, angle or
// density can be.
const CLI::Validator& finite() {
  static const CLI::Validator v(
      [](std::string& x) -> std::string {
        try {
          std::size_t used = 0;
          const double d = std::stod(x, &used);
          if (std::isfinite(d)) return {};
        } catch (const std::exception&) {
          return {};  // not a number at all: the option's own conversion says so
        }
        return "'" + x + "' is not a finite number";
      },
      "FINITE");
  return v;
}

constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

int report(const std::string& message) {
  std::cout.flush();
  std::cerr << "loftsman: " << loftsman::cli::one_line(message) << std::endl;
  return kExitBadInput;
}

// --help and --version (exit 0), or CLI11's message and a hint to use --help (exit 2).
int usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
  // The hint names the subcommand the user was running, if any.
  std::string cmd;
  for (const CLI::App* sub : app.get_subcommands()) cmd = " " + sub->get_name();
  std::string what = e.what();
  if (cmd.empty() && argc > 1 && argv[1][0] != '-') {  // CLI11 says "A subcommand is required"
    what = std::string("unknown command '") + argv[1] + "'; the commands are";
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      what += " " + sub->get_name();
  }
  std::cerr << "loftsman" << cmd << ": " << what << "\n"
            << "Run 'loftsman" << cmd << " --help' for more information.\n";
  return kExitUsage;
}

// A registered subcommand and its action. The action owns the options CLI11 parses into, so they
// live as long as the command.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command register_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* c = app.add_subcommand("info", "Summarise a model: counts, parameter domain, validity");
  c->add_option("MODEL", o->model, "model file (*.tspline.json)")->required()->type_name("FILE");
  c->add_flag("--json", o->json, "print one JSON object instead of the table");
  c->footer(
      "Per surface: control points, faces, edges, T-junctions, star points, boundary edges, the\n"
      "parameter domain (the s and t ranges 'eval' accepts; for a NURBS its standard domain),\n"
      "error and warning counts. Exit 0 even when the model is invalid (use 'validate' to test).");
  return {c, [o] { return run_info(*o); }};
}

Command register_validate(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  auto* c = app.add_subcommand("validate", "Check a model and print every violation");
  c->add_option("MODEL", o->model, "model file (*.tspline.json)")->required()->type_name("FILE");
  c->footer(
      "Prints one line per violation: surface 'NAME': KIND: MESSAGE (warnings marked).\n"
      "Exit 0 if valid (warnings allowed), 1 if not.");
  return {c, [o] { return run_validate(*o); }};
}

Command register_eval(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  auto* c =
      app.add_subcommand("eval", "Evaluate a surface: points and normals at (s, t) or by face");
  c->add_option("MODEL", o->model, "model file (*.tspline.json)")->required()->type_name("FILE");
  c->add_option("--surface", o->surface, "surface to evaluate (default: the first)")
      ->type_name("NAME");
  auto* input = c->add_option_group("input", "where the (s, t) parameters come from");
  input
      ->add_option("--params", o->params,
                   "one \"s t\" pair per line, '#' comments and blank lines skipped; '-' is stdin")
      ->type_name("FILE");
  input
      ->add_option("--face-params", o->face_params,
                   "one \"face u v\" line per point: a face id (its place in the model's faces) "
                   "and (u, v) in [0, 1] across the face; '-' is stdin")
      ->type_name("FILE");
  input->add_option("--grid", o->grid, "N x N grid over the domain, corners included")
      ->type_name("N")
      ->check(CLI::Range(2, 100000));
  input->require_option(1);
  c->footer(
      "Prints \"x y z nx ny nz\" per point, in input order (--grid: rows of constant t, s\n"
      "fastest), with 17 significant digits; (nx, ny, nz) is the unit normal ds x dt, zero where\n"
      "the surface has no tangent plane. A parameter outside the domain is an error.\n"
      "A surface with star points has no global (s, t): name its points by face with\n"
      "--face-params, where (u, v) runs from the face's corner 0 along its first side (u) and\n"
      "its second (v) and the normal is du x dv; --grid then gives N x N points on each face of\n"
      "the domain in turn, in face order.");
  return {c, [o] { return run_eval(*o); }};
}

Command register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* c = app.add_subcommand("export", "Write a model as IGES, STEP, OBJ, STL, PLY, GLB or .tsm");
  c->add_option("MODEL", o->model, "model file (*.tspline.json)")->required()->type_name("FILE");
  c->add_option("-o,--output", o->output, "output file; the extension picks the format")
      ->required()
      ->type_name("FILE");
  c->add_option("--surface", o->surface, "export only this surface")->type_name("NAME");
  c->add_option("--tolerance", o->tolerance, "chordal tolerance of mesh formats, model units")
      ->type_name("T");
  c->add_flag("--mirror", o->mirror,
              "mesh formats: a half model (symmetry xz) written as the whole hull, its mirror "
              "image in y = 0 added and the centre-plane vertices shared");
  c->footer(
      ".igs/.iges and .stp/.step: the exact NURBS conversion, sewn into a shell per surface, in "
      "the\n"
      "model's units. .obj, .stl, .ply (with curvature) and .glb (metres, +Y up): a watertight\n"
      "triangulation within --tolerance of the surface (default 0.1 % of the model's size).\n"
      ".tsm: one surface as an Autodesk T-Splines T-mesh with Bezier end conditions (a clamped\n"
      "surface as 'import' reads them; star points, creases and floating boundaries are refused).");
  return {c, [o] { return run_export(*o); }};
}

Command register_import(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  auto* c =
      app.add_subcommand("import", "Read IGES or STEP NURBS faces, or a .tsm T-mesh, into a model");
  c->add_option("FILE", o->input, "IGES (.igs/.iges), STEP (.stp/.step) or T-Splines (.tsm) file")
      ->required()
      ->type_name("FILE");
  c->add_option("-o,--output", o->output, "model file to write (*.tspline.json)")
      ->required()
      ->type_name("MODEL");
  c->footer(
      "Each face becomes one T-spline surface, exactly, keeping its (u, v) parameterization;\n"
      "trimmed faces come in untrimmed, with a warning. Coordinates stay in the file's unit.\n"
      "A .tsm file (Autodesk T-Splines for Rhino) becomes one T-spline surface: its T-mesh, knot\n"
      "intervals and control points, with its Bezier end conditions as clamped boundaries\n"
      "(docs/tsm_format.md); what cannot be represented yet is refused naming the record.");
  return {c, [o] { return run_import(*o); }};
}

Command register_demo(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* c = app.add_subcommand("demo", "Build a demo hull and write it to DIR");
  c->add_option("-o,--output", o->dir, "output directory, created if missing")
      ->type_name("DIR")
      ->capture_default_str();
  c->add_option("--variant", o->variant, "motor-yacht, catamaran or watercraft")
      ->check(CLI::IsMember({"motor-yacht", "catamaran", "watercraft"}))
      ->capture_default_str();
  c->footer(
      "motor-yacht: a 12 m half hull (a T-spline with T-junctions at the bow, a refined bow row\n"
      "and a disappearing chine) and its cambered deck, as DIR/demo_hull.*.\n"
      "catamaran: a 90 m catamaran, both demihulls and the wet deck as ONE T-spline with 16 star\n"
      "points (the demihulls extruded from the wet deck), as DIR/catamaran.*.\n"
      "watercraft: a 3.2 m personal watercraft, ONE closed T-spline with 16 star points (six "
      "NURBS\n"
      "patches joined at the corners of their box, a seat extruded from the deck), as "
      "DIR/watercraft.*.\n"
      "Each is validated and written with its IGES, STEP and GLB exports and the hull report\n"
      "(DIR/index.html); the summary and the control-point economy are printed.");
  return {c, [o] { return run_demo(*o); }};
}

Command register_offsets(CLI::App& app) {
  auto o = std::make_shared<OffsetsCliOptions>();
  auto* c =
      app.add_subcommand("offsets", "Loft T-spline hulls from offset tables within a tolerance");
  c->add_option("FILES", o->files,
                "offset files: x/y/z grid triples, x y z point lists, y z stations, CSV")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", o->output, "the model written (*.tspline.json)")
      ->required()
      ->type_name("MODEL");
  c->add_option("--tolerance", o->tolerance,
                "largest offset-point deviation of each station's curve")
      ->required()
      ->check(CLI::PositiveNumber)
      ->type_name("T");
  c->add_option("--approximate", o->approximate,
                "also fit every offset point within this by a C2 T-spline (kept if fewer points)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("T");
  c->add_option("--fairness", o->fairness, "weight of the station curves' fairness term")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--units", o->units, "length unit of the offsets (the tables do not say)")
      ->check(CLI::IsMember({"m", "mm", "cm", "ft", "in"}))
      ->capture_default_str();
  c->add_option("--draft", o->draft, "print the hydrostatics at this draft")
      ->check(finite())
      ->type_name("T");
  c->footer(
      "Each station is fitted by a cubic B-spline with its own knots (ends exact, closest-point\n"
      "deviation within --tolerance), the curves are lofted exactly into one T-spline per surface\n"
      "(Sederberg & Sederberg 2010: rows keep their own knots, T-junctions between), so the hull\n"
      "passes within the tolerance of every offset point. --approximate T then fits all offset\n"
      "points again by one C2 T-spline on the loft's parameterization (least squares, parameter\n"
      "correction, local refinement) within T: fairer between rows and usually far smaller.\n"
      "A table whose y are all >= 0 is a half hull (symmetry xz).");
  return {c, [o] { return run_offsets(*o); }};
}

Command register_loft(CLI::App& app) {
  auto o = std::make_shared<LoftCliOptions>();
  auto* c = app.add_subcommand("loft", "Loft a T-spline exactly through cubic B-spline curves");
  c->add_option("CURVES", o->curves,
                "JSON: {\"units\", \"curves\": [{\"knots\", \"points\", \"weights\"}], \"params\"}")
      ->required()
      ->type_name("FILE");
  c->add_option("-o,--output", o->output, "the model written (*.tspline.json)")
      ->required()
      ->type_name("MODEL");
  c->add_option("--simplify", o->simplify,
                "also simplify the loft within this (kept if fewer points)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("T");
  c->footer(
      "Each curve (clamped cubic, its own knots; optional weights) becomes two rows of the "
      "T-spline\n"
      "at its across parameter (default: by mean chord length), so it lies on the surface exactly\n"
      "and the surface is C1 across it (Sederberg & Sederberg 2010; docs/editing.md, \"Loft\").\n"
      "Prints the control points against the same surface as NURBS and a C2 NURBS skin.");
  return {c, [o] { return run_loft(*o); }};
}

Command register_fit(CLI::App& app) {
  auto o = std::make_shared<FitCliOptions>();
  auto* c = app.add_subcommand(
      "fit", "Simplify NURBS or T-spline surfaces into T-splines within a tolerance");
  c->add_option("TARGET", o->target,
                "model (*.tspline.json), IGES, STEP, a triangle mesh (STL, OBJ) or points (x y "
                "z lines, CSV)")
      ->required()
      ->type_name("FILE");
  c->add_option("-o,--output", o->output, "the fitted model (*.tspline.json)")
      ->required()
      ->type_name("MODEL");
  c->add_option("--tolerance", o->tolerance, "largest deviation, in the target's units")
      ->required()
      ->check(CLI::NonNegativeNumber)
      ->type_name("T");
  c->add_option("--surface", o->surface, "fit only this surface (default: every one)")
      ->type_name("NAME");
  c->add_option("--fairness", o->fairness, "weight of the control-net fairness term")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_flag("--not-analysis-suitable", o->not_analysis_suitable,
              "let T-junction extensions cross (fewer points, no AS guarantee)");
  c->add_flag("--free-boundary", o->free_boundary,
              "fit the sides with the rest (default: a surface target's sides are "
              "simplified as curves within the tolerance and held exactly, so seams shared "
              "by two targets stay shared; a mesh fitted on --base keeps its outline as "
              "the sides)");
  c->add_flag("--hold-boundary", o->hold_boundary,
              "point targets with --base: hold the base's sides, each simplified within "
              "the tolerance");
  c->add_option("--max-rounds", o->max_rounds, "of fit-and-refine")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_option("--draft", o->draft, "also compare the displaced volumes at this draft")
      ->check(finite())
      ->type_name("T");
  c->add_option("--base", o->base, "mesh targets: a model whose surface parameterizes the points")
      ->type_name("MODEL");
  c->add_option("--base-surface", o->base_surface, "that model's surface (default: the only one)")
      ->type_name("NAME");
  c->add_option("--units", o->units, "mesh targets: their length unit")
      ->check(CLI::IsMember({"m", "mm", "cm", "ft", "in"}))
      ->capture_default_str();
  c->footer(
      "Top-down simplification (Sederberg et al. 2004, section 5): from one Bezier patch, least\n"
      "squares onto the target's control points, faces with a residual above the tolerance split\n"
      "at the target's knots by exact local refinement, until every residual is within it. For a\n"
      "polynomial target the residual bounds the deviation everywhere. Prints per surface the\n"
      "control points before and after, the bound and the deviation sampled at the same (s, t).\n"
      "A triangle mesh's vertices or a point cloud (.xyz/.txt/.dat: x y z lines; .csv: x, y, z\n"
      "columns) are fitted by one T-spline: parameters by projection onto\n"
      "--base (or the plane of the points' principal directions), then least squares with a\n"
      "small fairness term, parameter correction and local refinement until every vertex is\n"
      "within the tolerance (foot-point distance). The model is written either way; exit 1 if\n"
      "the tolerance was not reached.");
  return {c, [o] { return run_fit(*o); }};
}

// -- editing ---------------------------------------------------------------------------------

// MODEL, --surface and -o of the commands that edit one surface.
void add_edit_args(CLI::App* c, std::string& model, std::string& surface, std::string& output) {
  c->add_option("MODEL", model, "model file (*.tspline.json)")->required()->type_name("FILE");
  c->add_option("--surface", surface, "the surface to edit (default: the only one)")
      ->type_name("NAME");
  c->add_option("-o,--output", output, "write the edited model here (default: in place)")
      ->type_name("FILE");
}

Command register_move(CLI::App& app) {
  auto o = std::make_shared<MoveOptions>();
  auto* c = app.add_subcommand("move", "Move a control point (--by a vector or --to a position)");
  add_edit_args(c, o->model, o->surface, o->output);
  c->add_option("--vertex", o->vertex, "the control point's id (see 'info', 'eval')")
      ->required()
      ->type_name("V");
  auto* where = c->add_option_group("where", "the move");
  where->add_option("--by", o->by, "displacement dx dy dz, model units")->type_name("DX DY DZ");
  where->add_option("--to", o->to, "new position x y z, model units")->type_name("X Y Z");
  where->require_option(1);
  c->footer("Only the Bezier patches in the point's support are recomputed.");
  return {c, [o] { return run_move(*o); }};
}

Command register_refine(CLI::App& app) {
  auto o = std::make_shared<RefineCliOptions>();
  auto* c = app.add_subcommand("refine", "Insert control points without changing the surface");
  add_edit_args(c, o->model, o->surface, o->output);
  auto* what = c->add_option_group("request", "what to insert");
  what->add_option("--edge", o->edge, "a point on the edge between vertices A and B")
      ->type_name("A B");
  what->add_option("--face", o->face, "a point (s, t) inside a face: a cross of two short rows")
      ->type_name("S T");
  what->add_option("--line", o->line, "a partial row: s=VALUE or t=VALUE, over --range")
      ->type_name("s=V|t=V");
  what->require_option(1);
  c->add_option("--at", o->at, "with --edge: where, as a fraction of the edge from A")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--into", o->into, "with --edge: the row runs into the left, right or both faces")
      ->check(CLI::IsMember({"left", "right", "both"}))
      ->capture_default_str();
  c->add_option("--range", o->range, "with --line: from and to in the other coordinate")
      ->type_name("FROM TO");
  c->add_flag("--analysis-suitable", o->analysis_suitable,
              "extend T-junctions until no extensions cross");
  c->footer(
      "Exact local refinement (Sederberg et al. 2004): the new points are exact combinations of "
      "the old\n"
      "ones; points the rules force are added and listed. Prints the control points before and "
      "after\n"
      "and what the exact NURBS conversion would need.");
  return {c, [o] { return run_refine(*o); }};
}

Command register_extrude(CLI::App& app) {
  auto o = std::make_shared<ExtrudeCliOptions>();
  auto* c = app.add_subcommand(
      "extrude", "Lift faces off the surface, joined back by a ring of faces with star points");
  add_edit_args(c, o->model, o->surface, o->output);
  c->add_option("--faces", o->faces, "the faces to lift: places in the surface's faces array")
      ->required()
      ->type_name("F...");
  auto* how = c->add_option_group("how far", "the displacement");
  how->add_option("--distance", o->distance,
                  "along the surface normal (ds x dt) at each point, model units; negative goes "
                  "against it")
      ->type_name("D");
  how->add_option("--by", o->by, "a translation dx dy dz, model units")->type_name("DX DY DZ");
  how->require_option(1);
  c->footer(
      "The outline's corners become star points (valence 5 and 3 at a convex corner, 3 and 5 at a\n"
      "concave one). Round each corner the surface is first refined exactly, so every star point\n"
      "has three rings of whole faces of one spacing; the surface elsewhere keeps its shape "
      "except\n"
      "where its blending functions reach the lifted points. One edit: the model is written once.\n"
      "On a surface with star points it refines in a chart of the faces round the selection (or\n"
      "not at all where the corners are ready: the whole top of an earlier extrusion, whose faces\n"
      "it prints).");
  return {c, [o] { return run_extrude(*o); }};
}

Command register_delete(CLI::App& app) {
  auto o = std::make_shared<DeleteCliOptions>();
  auto* c = app.add_subcommand("delete", "Delete a control point, refitting its neighbours");
  add_edit_args(c, o->model, o->surface, o->output);
  c->add_option("--vertex", o->vertex, "the control point's id")->required()->type_name("V");
  c->add_flag("--exact", o->exact, "refuse unless the surface stays the same");
  c->add_option("--line", o->line, "for a crossing point: cut its s or t line (default auto)")
      ->check(CLI::IsMember({"s", "t", "auto"}))
      ->capture_default_str();
  c->footer(
      "Removes the point and the edges the T-mesh rules then force, and refits the neighbours by "
      "least\n"
      "squares so the shape changes only near it (reported). Ids after the deleted point close "
      "up.");
  return {c, [o] { return run_delete(*o); }};
}

Command register_crease(CLI::App& app) {
  auto o = std::make_shared<CreaseCliOptions>();
  auto* c = app.add_subcommand(
      "crease", "Crease a chain of edges (C0, or C1 with --soft), or remove a crease");
  add_edit_args(c, o->model, o->surface, o->output);
  c->add_option("--vertices", o->vertices, "consecutive control points along one knot line")
      ->required()
      ->expected(2, 1000000)
      ->type_name("V...");
  c->add_flag("--soft", o->soft, "one zero knot interval: tangent-continuous (C1)");
  c->add_flag("--remove", o->remove,
              "remove the crease along the chain (refits if its rows were moved)");
  c->footer(
      "Inserts rows at zero knot distance beside the chain by exact refinement: nothing moves "
      "until the\n"
      "new points are moved. A chain ending inside the surface makes a disappearing chine: C0 "
      "along it,\n"
      "fading through C1 to C2 within two faces past its end.");
  return {c, [o] { return run_crease(*o); }};
}

Command register_merge(CLI::App& app) {
  auto o = std::make_shared<MergeCliOptions>();
  auto* c = app.add_subcommand(
      "merge", "Join surfaces along boundaries into one T-spline (star points at corners)");
  c->add_option("MODELS", o->inputs,
                "models (*.tspline.json): two to merge, or with --join any number")
      ->required()
      ->type_name("FILE...");
  c->add_option("-o,--output", o->output, "model to write")->required()->type_name("FILE");
  auto* join = c->add_option("--join", o->joins,
                             "join part I's side to part J's (repeat; parts are every surface of "
                             "the models in order, from 1)")
                   ->type_name("I:SIDE:J:SIDE")
                   ->check(CLI::Validator(
                       [](std::string& v) -> std::string {
                         static const std::regex re(
                             "[1-9][0-9]*:(s_min|s_max|t_min|t_max):[1-9][0-9]*:"
                             "(s_min|s_max|t_min|t_max)");
                         return std::regex_match(v, re)
                                    ? std::string()
                                    : "'" + v +
                                          "' is not I:SIDE:J:SIDE (e.g. 1:s_max:2:t_min; sides "
                                          "s_min, s_max, t_min, t_max)";
                       },
                       "I:SIDE:J:SIDE"));
  auto* sa = c->add_option("--surface-a", o->surface_a, "surface of A (default: the only one)")
                 ->type_name("NAME");
  auto* sb = c->add_option("--surface-b", o->surface_b, "surface of B (default: the only one)")
                 ->type_name("NAME");
  auto* side_a = c->add_option("--side-a", o->side_a, "seam side of A")
                     ->check(CLI::IsMember({"s_min", "s_max", "t_min", "t_max"}))
                     ->capture_default_str();
  auto* side_b = c->add_option("--side-b", o->side_b, "seam side of B")
                     ->check(CLI::IsMember({"s_min", "s_max", "t_min", "t_max"}))
                     ->capture_default_str();
  auto* c2 = c->add_flag("--c2", o->c2, "a smooth (C2) join; changes the shape near the seam");
  auto* rev = c->add_flag("--reverse", o->reverse, "B's seam runs the other way");
  for (CLI::Option* x : {sa, sb, side_a, side_b, c2, rev}) join->excludes(x);
  c->add_option("--gap-tolerance", o->gap_tolerance, "largest seam gap, relative to model size")
      ->capture_default_str();
  c->add_option("--name", o->name, "name of the merged surface")->capture_default_str();
  c->parse_complete_callback([o] {
    if (o->joins.empty() && o->inputs.size() != 2)
      throw CLI::ValidationError("MODELS", "merge takes two models without --join, got " +
                                               std::to_string(o->inputs.size()) +
                                               "; to join more, name the sides with --join");
  });
  c->footer(
      "Two models: C0 keeps both shapes exactly with one shared seam row (the seam knots "
      "matched by\n"
      "exact refinement on each side); --c2 joins smoothly. Sides must be clamped, full and "
      "straight.\n"
      "--join: every surface of the models is a part (numbered from 1 in order); the joins are "
      "C2, and\n"
      "a corner with 3, 5 or more parts round it becomes a star point (G1 there), refined round "
      "first.");
  return {c, [o] { return run_merge(*o); }};
}

// -- hull analysis ---------------------------------------------------------------------------

void add_hull_model(CLI::App* c, std::string& model) {
  c->add_option("MODEL", model,
                "model file (*.tspline.json): the hull's surfaces; symmetry xz = a half hull")
      ->required()
      ->type_name("FILE");
}

constexpr const char* kHullFooter =
    "The hull is every surface of the model (mirrored in y = 0 for symmetry xz), in the model's "
    "units;\n"
    "x forward, y to port, z up from the baseline; a planar opening below the water (an open "
    "transom)\n"
    "is closed exactly. Exit 1 with 'loftsman: <file>: <reason>' on bad input.";

Command register_hydro(CLI::App& app) {
  auto o = std::make_shared<HydroOptions>();
  auto* c = app.add_subcommand("hydro", "Hydrostatics at a draft, trim and heel: every quantity");
  add_hull_model(c, o->model);
  c->add_option("--draft", o->draft, "draft T at midship from the baseline z = 0, model units")
      ->check(finite())
      ->required()
      ->type_name("T");
  c->add_option("--trim", o->trim, "trim, degrees, positive by the stern")
      ->check(finite())
      ->type_name("DEG")
      ->capture_default_str();
  c->add_option("--heel", o->heel, "heel, degrees, positive to starboard")
      ->check(finite())
      ->type_name("DEG")
      ->capture_default_str();
  c->add_option("--density", o->density,
                "water density, t/m^3 (default 1.025 sea water; 1.000 fresh)")
      ->check(finite())
      ->type_name("RHO");
  c->add_option("--kg", o->kg, "KG for MCT (GMl = KMl - KG; default GMl = BMl)")
      ->check(finite())
      ->type_name("KG");
  c->add_flag("--json", o->json, "one JSON object, keys as in docs/hydrostatics.md");
  c->footer(std::string("Prints draft, trim, heel, x_ref, lpp, lwl, bwl, volume, "
                        "displacement, lcb, tcb, vcb, awp, lcf, tcf,\n"
                        "it, il, bmt, bml, kmt, kml, tpc, mct, wetted_surface, am, cb, cm, "
                        "cp, cwp, cvp and closure_error\n"
                        "with units and meaning (docs/hydrostatics.md).\n") +
            kHullFooter);
  return {c, [o] { return run_hydro(*o); }};
}

Command register_sections(CLI::App& app) {
  auto o = std::make_shared<SectionsOptions>();
  auto* c = app.add_subcommand(
      "sections", "Plane sections of the hull: stations, waterlines, buttocks, any plane");
  add_hull_model(c, o->model);
  auto* cut = c->add_option_group("planes", "the cutting planes");
  cut->add_option("--x", o->x, "stations x = V")
      ->check(finite())
      ->type_name("V...")
      ->expected(1, 10000);
  cut->add_option("--y", o->y, "buttocks y = V")
      ->check(finite())
      ->type_name("V...")
      ->expected(1, 10000);
  cut->add_option("--z", o->z, "waterlines z = V")
      ->check(finite())
      ->type_name("V...")
      ->expected(1, 10000);
  cut->add_option("--plane", o->plane, "the plane NX x + NY y + NZ z = D")
      ->check(finite())
      ->type_name("NX NY NZ D");
  cut->require_option(1);
  c->add_option("-o,--output", o->output, "write .csv or .json (default: CSV on stdout)")
      ->type_name("FILE");
  c->footer(
      std::string(
          "Every point is an exact root on the surface, with its (s, t). CSV columns: plane, "
          "branch,\n"
          "surface, mirrored (1: the mirrored half), closed, point, x, y, z, s, t (17 digits).\n") +
      kHullFooter);
  return {c, [o] { return run_sections(*o); }};
}

Command register_lines(CLI::App& app) {
  auto o = std::make_shared<LinesOptions>();
  auto* c = app.add_subcommand("lines", "Draw the lines plan (SVG or PDF)");
  add_hull_model(c, o->model);
  c->add_option("-o,--output", o->output, "lines.svg or lines.pdf")->required()->type_name("FILE");
  c->add_option("--draft", o->draft,
                "design draft (default: metadata design_draft, else half the height)")
      ->check(finite())
      ->type_name("T");
  c->add_option("--stations", o->stations, "stations 0 (AP) .. N (FP)")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  c->add_option("--waterlines", o->waterlines,
                "waterlines every T/N from the baseline to the top (default T/4)")
      ->check(CLI::Range(1, 100))
      ->type_name("N");
  c->add_option("--buttocks", o->buttocks, "N buttocks evenly across the half breadth (default 3)")
      ->check(CLI::Range(1, 100))
      ->type_name("N");
  c->add_option("--bow", o->bow, "the model's bow direction")
      ->check(CLI::IsMember({"+x", "-x"}))
      ->capture_default_str();
  c->add_flag("--bow-left", o->bow_left, "draw the bow to the left (default right)");
  c->footer(std::string(
                "Profile with buttocks, half-breadth plan with waterlines, body plan with stations "
                "(forward on the\n"
                "right, aft on the left), one scale, exact sections; PDF through rsvg-convert.\n") +
            kHullFooter);
  return {c, [o] { return run_lines(*o); }};
}

Command register_curves_of_form(CLI::App& app) {
  auto o = std::make_shared<CurvesOfFormOptions>();
  auto* c = app.add_subcommand("curves-of-form", "Hydrostatics over a range of drafts");
  add_hull_model(c, o->model);
  c->add_option("--drafts", o->drafts, "from, to and the number of drafts")
      ->required()
      ->type_name("FROM TO N");
  c->add_option("--trim", o->trim, "trim, degrees")
      ->check(finite())
      ->type_name("DEG")
      ->capture_default_str();
  c->add_flag("--json", o->json, "one JSON object: {model, units, drafts: [hydro objects]}");
  c->footer(std::string("A table of draft, volume, displacement, lcb, vcb, awp, lcf, kmt, "
                        "kml, tpc, mct, wetted surface and\n"
                        "the coefficients per draft (--json: every quantity of 'hydro').\n") +
            kHullFooter);
  return {c, [o] { return run_curves_of_form(*o); }};
}

Command register_stability(CLI::App& app) {
  auto o = std::make_shared<StabilityCliOptions>();
  auto* c = app.add_subcommand("stability", "GZ curve and the IMO 2008 intact stability criteria");
  add_hull_model(c, o->model);
  auto* load = c->add_option_group("load", "the loading");
  load->add_option("--displacement", o->displacement, "displacement, t")->type_name("D");
  load->add_option("--draft", o->draft, "or the upright draft that displaces it")
      ->check(finite())
      ->type_name("T");
  load->require_option(1);
  c->add_option("--kg", o->kg, "KG, model units above the baseline")
      ->check(finite())
      ->required()
      ->type_name("KG");
  c->add_option("--lcg", o->lcg, "LCG (default: the upright LCB)")->type_name("X");
  c->add_flag("--free-trim", o->free_trim, "trim freely at each heel (LCB under LCG)");
  c->add_flag("--port", o->port, "heel to port");
  c->add_option("--max-heel", o->max_heel, "last heel of the curve, degrees")
      ->check(CLI::Range(1.0, 180.0))
      ->capture_default_str();
  c->add_option("--step", o->step, "heel step of the printed curve, degrees")
      ->check(CLI::Range(0.1, 45.0))
      ->capture_default_str();
  c->add_option("--downflooding", o->downflooding, "downflooding angle theta_f, degrees")
      ->type_name("DEG");
  c->add_flag("--json", o->json,
              "one JSON object: displacement, draft, g, curve, criteria, gm0, ...");
  c->footer(std::string("IS Code 2008 Part A 2.2: areas 0-30, 0-40, 30-40 deg, GZ >= "
                        "0.20 m at >= 30 deg, max GZ angle,\n"
                        "GM0, each with value, required value and pass. A hull open "
                        "above some heel (no deck) is\n"
                        "assessed only if it stays closed to 40 deg; otherwise the "
                        "curve stops there, with a note.\n") +
            kHullFooter);
  return {c, [o] { return run_stability(*o); }};
}

Command register_resistance(CLI::App& app) {
  auto o = std::make_shared<ResistanceCliOptions>();
  auto* c = app.add_subcommand("resistance", "Holtrop-Mennen resistance and effective power");
  add_hull_model(c, o->model);
  c->add_option("--draft", o->draft, "even-keel draft, model units")
      ->check(finite())
      ->required()
      ->type_name("T");
  c->add_option("--speeds", o->speeds, "from, to (knots) and the number of speeds")
      ->required()
      ->type_name("FROM TO N");
  c->add_option("--length", o->length, "override L (waterline length), m")->type_name("M");
  c->add_option("--breadth", o->breadth, "override B, m")->type_name("M");
  c->add_option("--volume", o->volume, "override the displacement volume, m^3")->type_name("M3");
  c->add_option("--wetted-surface", o->wetted_surface,
                "override S, m^2 (default: measured, less A_T)")
      ->type_name("M2");
  c->add_option("--lcb", o->lcb, "override lcb, % of L forward of 0.5 L")->type_name("PCT");
  c->add_option("--cm", o->cm, "override CM")->type_name("C");
  c->add_option("--cp", o->cp, "override CP")->type_name("C");
  c->add_option("--cwp", o->cwp, "override CWP")->type_name("C");
  c->add_option("--ie", o->i_e, "override the half angle of entrance, deg")->type_name("DEG");
  c->add_option("--abt", o->a_bt, "bulb transverse area A_BT, m^2")->type_name("M2");
  c->add_option("--hb", o->h_b, "bulb centre height h_B, m")->type_name("M");
  c->add_option("--at", o->a_t, "immersed transom area A_T, m^2")->type_name("M2");
  c->add_option("--cstern", o->c_stern, "afterbody form: -25 pram, -10 V, 0 normal, 10 U")
      ->type_name("C");
  c->add_option("--sapp", o->s_app, "appendage wetted area, m^2")->type_name("M2");
  c->add_option("--k2", o->k2_app, "appendage form factor 1 + k2")->type_name("K");
  c->add_flag("--1982", o->v1982, "the 1982 paper as printed (default: the 1984 update)");
  c->add_flag("--json", o->json, "one JSON object: particulars and every component per speed");
  c->footer(std::string("RT = RF (1 + k1) + RAPP + RW + RB + RTR + RA (kN), PE = RT V "
                        "(kW), per speed, with Fn, Rn, CF. The\n"
                        "particulars are measured on the hull at the draft "
                        "(docs/hydrostatics.md); options override.\n") +
            kHullFooter);
  return {c, [o] { return run_resistance(*o); }};
}

Command register_weights(CLI::App& app) {
  auto o = std::make_shared<WeightsOptions>();
  auto* c = app.add_subcommand("weights", "Weight totals and the loading condition they float at");
  add_hull_model(c, o->model);
  c->add_option("--items", o->items, "items: .csv (header name,mass,x,y,z[,cost][,group]) or .json")
      ->required()
      ->type_name("FILE");
  c->add_option("--fsm", o->fsm, "free-surface moment of slack tanks, t m")->capture_default_str();
  c->add_flag("--json", o->json, "one JSON object: totals, groups, condition");
  c->footer(std::string("Mass in t, centroids in model units. Prints the totals per "
                        "group (mass, LCG, TCG, KG, cost) and the\n"
                        "equilibrium: draft, drafts aft and forward, trim, heel, GM.\n") +
            kHullFooter);
  return {c, [o] { return run_weights(*o); }};
}

Command register_report(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* c = app.add_subcommand("report", "Write the HTML hull report with its SVG plots into DIR");
  add_hull_model(c, o->model);
  c->add_option("-o,--output", o->dir, "output directory (index.html and *.svg)")
      ->required()
      ->type_name("DIR");
  c->add_option("--draft", o->draft,
                "design draft (default: metadata design_draft, else half the height)")
      ->check(finite())
      ->type_name("T");
  c->add_option("--kg", o->kg, "KG for the stability (default 0.6 of the depth)")
      ->check(finite())
      ->type_name("KG");
  c->add_option("--speeds", o->speeds,
                "resistance speeds: from, to (knots), count (default Fn 0.10-0.45)")
      ->type_name("FROM TO N");
  c->footer(std::string("index.html: the hydrostatic table, curves of form, sectional "
                        "area curve, lines plan, GZ curve with\n"
                        "the IS Code criteria, resistance and power curves; each plot "
                        "also a file. Files are written\n"
                        "atomically, index.html last.\n") +
            kHullFooter);
  return {c, [o] { return run_report(*o); }};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Loftsman: T-spline surfaces for hull design.", "loftsman"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "loftsman 0.1.0");
  // In this order in --help (a braced list is evaluated left to right).
  const std::vector<Command> commands{
      register_info(app),           register_validate(app),  register_eval(app),
      register_export(app),         register_import(app),    register_demo(app),
      register_offsets(app),        register_loft(app),      register_fit(app),
      register_move(app),           register_refine(app),    register_extrude(app),
      register_delete(app),         register_crease(app),    register_merge(app),
      register_hydro(app),          register_sections(app),  register_lines(app),
      register_curves_of_form(app), register_stability(app), register_resistance(app),
      register_weights(app),        register_report(app),
  };
  // After the subcommands, which would otherwise inherit it.
  app.footer("Run 'loftsman COMMAND --help' for the options of a command.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e, argc, argv);
  }

  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
    return kExitUsage;                 // unreachable: require_subcommand(1)
  } catch (const std::exception& e) {  // CliError, loftsman::Error (IoError names its file), ...
    return report(e.what());
  } catch (...) {
    return report("internal error: unknown exception");
  }
}
