#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/examples/catamaran.h"
#include "loftsman/examples/demo_hull.h"
#include "loftsman/examples/watercraft.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io_occt/cad_export.h"

namespace loftsman::cli {

namespace {

// NURBS control points as IGES/STEP export writes the exact conversion (knots lowered where
// exact), as 'info' and the editing commands count them.
std::size_t nurbs_points(const std::vector<NurbsPatch>& patches) {
  return exported_control_points(patches);
}

// How the demo surface was built, with its control points against the exact NURBS's at each step.
std::string economy_table(const DemoSteps& st) {
  const struct {
    const char* step;
    const TSpline* ts;
  } rows[] = {{"T-mesh with bow T-junctions", &st.base},
              {"+ refined bow row (exact)", &st.refined_exact},
              {"  its points put on the hull", &st.refined},
              {"+ disappearing chine (exact)", &st.creased_exact},
              {"  chine row pushed out", &st.final_surface}};
  std::string out = "\nhull control-point economy       T-spline   NURBS   ratio\n";
  for (const auto& r : rows) {
    const std::size_t t = r.ts->n_control_points(), n = nurbs_points(to_nurbs(*r.ts));
    char line[128];
    std::snprintf(line, sizeof line, "%-32s %8zu %7zu   %.2f\n", r.step, t, n,
                  static_cast<double>(t) / static_cast<double>(n));
    out += line;
  }
  return out;
}

// The catamaran as built, and as the NURBS patches its exact conversion writes: one T-spline
// against the patches the same shape needs.
std::string catamaran_table(const CatamaranSteps& st) {
  std::string out = "\ncatamaran                        T-spline   NURBS (patches)   ratio\n";
  for (const auto& [step, ts] :
       {std::pair<const char*, const TSpline*>{"wet deck sheet", &st.sheet},
        {"+ demihulls extruded (exact)", &st.extruded},
        {"  shaped into hull sections", &st.final_surface}}) {
    const std::vector<NurbsPatch> patches = to_nurbs(*ts);
    const std::size_t t = ts->n_control_points(), n = nurbs_points(patches);
    char line[160];
    std::snprintf(line, sizeof line, "%-32s %8zu %7zu (%zu)   %9.2f\n", step, t, n, patches.size(),
                  static_cast<double>(t) / static_cast<double>(n));
    out += line;
  }
  char line[200];
  std::snprintf(line, sizeof line,
                "the extrusion: %zu star points, %zu control points of exact refinement round the "
                "outlines' corners, a ring of %zu faces in %zu rows\n",
                st.extrusion.star_points.size(), st.extrusion.refined, st.extrusion.ring_faces,
                st.extrusion.rows.size());
  return out + line;
}

// The watercraft as built: the six NURBS patches, the one T-spline they join into, the seat.
std::string watercraft_table(const WatercraftSteps& st) {
  std::string out = "\nwatercraft                       T-spline   NURBS (patches)   ratio\n";
  std::size_t patch_points = 0;
  for (const TSpline& p : st.parts) patch_points += nurbs_points(to_nurbs(p));
  char line[200];
  std::snprintf(line, sizeof line, "%-32s %8s %7zu (%zu)\n", "six NURBS patches (box faces)", "-",
                patch_points, st.parts.size());
  out += line;
  for (const auto& [step, ts] :
       {std::pair<const char*, const TSpline*>{"+ joined at the box's corners", &st.joined},
        {"+ seat extruded from the deck", &st.final_surface}}) {
    const std::vector<NurbsPatch> patches = to_nurbs(*ts);
    const std::size_t t = ts->n_control_points(), n = nurbs_points(patches);
    std::snprintf(line, sizeof line, "%-32s %8zu %7zu (%zu)   %9.2f\n", step, t, n, patches.size(),
                  static_cast<double>(t) / static_cast<double>(n));
    out += line;
  }
  std::snprintf(line, sizeof line,
                "the join: %zu star points of valence 3, %zu control points of exact refinement "
                "round them (spacing %.4g); the seat: %zu more star points\n",
                st.join.star_points.size(), st.join.refined, st.join.spacing,
                st.seat.star_points.size() - st.join.star_points.size());
  return out + line;
}

}  // namespace

int run_demo(const DemoOptions& o) {
  const bool cat = o.variant == "catamaran", pwc = o.variant == "watercraft";
  // Each built once: the model and the table of its steps come from the same steps.
  std::optional<CatamaranSteps> cat_steps;
  std::optional<WatercraftSteps> pwc_steps;
  std::optional<DemoSteps> demo_steps;
  if (cat)
    cat_steps = make_catamaran_steps();
  else if (pwc)
    pwc_steps = make_watercraft_steps();
  else
    demo_steps = make_demo_steps();
  const Model model = cat   ? make_catamaran_model(*cat_steps)
                      : pwc ? make_watercraft_model(*pwc_steps)
                            : make_demo_model(*demo_steps);
  const std::string stem = cat ? "catamaran" : pwc ? "watercraft" : "demo_hull";
  bool valid = true;
  for (const SurfaceReport& r : validate(model))
    for (const Violation& v : r.violations) {
      if (v.severity != Severity::kError) continue;
      valid = false;
      std::cout << format_violation(r, v) << "\n";
    }
  if (!valid) {
    std::cout.flush();
    throw CliError("demo",
                   "the built-in demo is invalid; this is a bug in Loftsman, please report it");
  }

  const std::filesystem::path dir(o.dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CliError(dir.string(), "cannot create the output directory: " + ec.message());
  const std::filesystem::path file = dir / (stem + ".tspline.json");
  write_model(model, file);

  // Summarise what was written, read back: the file, not the in-memory model, is the product.
  const Model written = load_model(file);
  std::cout << format_summary(summarize(written, file.string()));
  std::cout << (cat   ? catamaran_table(*cat_steps)
                : pwc ? watercraft_table(*pwc_steps)
                      : economy_table(*demo_steps));
  std::cout << "\nwrote " << file.string() << "\n";
  const auto surfaces = select_surfaces(written, "", file.string());
  for (const char* ext : {".igs", ".step", ".glb"})
    std::cout << export_surfaces(written, surfaces, dir / (stem + ext), std::nullopt);
  // The hull report at the design waterline each is drawn for: the motor yacht 1.2 m, KG 1.3 m;
  // the catamaran 2.0 m, KG 6 m; the watercraft 0.2 m (about 200 kg), KG 0.35 m.
  ReportOptions ro;
  ro.model = file.string();
  ro.dir = dir.string();
  ro.draft = cat ? 2.0 : pwc ? 0.2 : 1.2;
  ro.kg = cat ? 6.0 : pwc ? 0.35 : 1.3;
  ro.speeds = cat   ? std::array<double, 3>{10, 30, 11}
              : pwc ? std::array<double, 3>{2, 10, 9}
                    : std::array<double, 3>{4, 16, 13};
  const std::string index = write_report(load_hull(file.string()), file.string(), ro);
  std::cout << "wrote " << index
            << ": hull report with its SVG plots (hydrostatics, curves of form, sectional "
               "areas, lines plan, stability, resistance)\n";
  return 0;
}

}  // namespace loftsman::cli
