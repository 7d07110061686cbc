// Runs every benchmark, then prints each Loftsman / baseline ratio measured in this same run.
#include <cstdio>

#include "ratio_reporter.h"

int main(int argc, char** argv) {
  return loftsman::bench::run_benchmarks(argc, argv, [](const loftsman::bench::Measured& m) {
    auto ratio = [&](const char* what, const char* a, const char* b, const char* target) {
      if (m.rate.count(a) && m.rate.count(b))
        std::printf("  %-44s %8.2fx  %s\n", what, m.rate.at(a) / m.rate.at(b), target);
    };
    std::printf(
        "\nLoftsman / OpenCASCADE Geom_BSplineSurface, points with normals per second, one "
        "core:\n");
    ratio("Bezier cache, scattered parameters", "BM_Scattered_Loftsman", "BM_Scattered_OCCT",
          "(target >= 3x)");
    ratio("Bezier cache, grid", "BM_Grid_Loftsman", "BM_Grid_OCCT", "(target >= 10x)");
    ratio("direct blending functions (reference path)", "BM_Direct_PointNormal",
          "BM_Scattered_OCCT", "");
    std::printf(
        "\nStar point (valence 5) / star-free surface of the same layout, per-element API:\n");
    ratio("scattered surface locations", "BM_StarScattered/5", "BM_StarScattered/4",
          "(target >= 0.5x)");
    ratio("8 x 8 grid per element", "BM_StarGrid/5", "BM_StarGrid/4", "(target >= 0.5x)");
    if (m.has("BM_MovePoint/1000") && m.has("BM_MovePoint/100"))
      std::printf("control-point move, 1000x1000 / 100x100 mesh: %.2f (target ~1)\n",
                  m.time.at("BM_MovePoint/1000") / m.time.at("BM_MovePoint/100"));
  });
}
