// Evaluation on a surface with a star point (issue 15, point 6): points with normals at scattered
// surface locations and on a grid per element, on a valence-5 star net against the star-free net
// of the same layout and size (valence 4: the centre a regular vertex), both through the Bezier
// cache's per-element API. main.cpp prints the ratios (target: within 2x).

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <vector>

#include "loftsman/eval/surface_evaluator.h"
#include "support/star_net.h"

using namespace loftsman;

namespace {

struct StarFixture {
  testing::StarNet net;
  BezierMesh bm;
  std::vector<SurfaceLocation> scattered;
  explicit StarFixture(int valence) : net(testing::make_star_net(valence, true, 24)), bm(net.ts) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::uint32_t> e(0,
                                                   static_cast<std::uint32_t>(bm.n_elements() - 1));
    std::uniform_real_distribution<double> x(0, 1);
    for (int i = 0; i < (1 << 14); ++i) scattered.emplace_back(e(rng), x(rng), x(rng));
  }
};
const StarFixture& star_fx(int valence) {
  static std::map<int, std::unique_ptr<StarFixture>> m;
  auto& p = m[valence];
  if (!p) p = std::make_unique<StarFixture>(valence);
  return *p;
}

void BM_StarScattered(benchmark::State& st) {
  const StarFixture& f = star_fx(static_cast<int>(st.range(0)));
  const SurfaceEvaluator ev(f.bm);
  for (auto _ : st)
    for (const SurfaceLocation& l : f.scattered) benchmark::DoNotOptimize(ev.point_normal(l));
  st.SetItemsProcessed(st.iterations() * static_cast<long>(f.scattered.size()));
  st.counters["elements"] = static_cast<double>(f.bm.n_elements());
}

void BM_StarGrid(benchmark::State& st) {
  const StarFixture& f = star_fx(static_cast<int>(st.range(0)));
  const SurfaceEvaluator ev(f.bm);
  constexpr int kG = 8;  // an 8 x 8 grid on every element
  for (auto _ : st)
    for (std::uint32_t e = 0; e < f.bm.n_elements(); ++e)
      for (int j = 0; j < kG; ++j)
        for (int i = 0; i < kG; ++i)
          benchmark::DoNotOptimize(
              ev.point_normal(SurfaceLocation(e, (i + 0.5) / kG, (j + 0.5) / kG)));
  st.SetItemsProcessed(st.iterations() * static_cast<long>(f.bm.n_elements()) * kG * kG);
}

BENCHMARK(BM_StarScattered)->Arg(4)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StarGrid)->Arg(4)->Arg(5)->Unit(benchmark::kMillisecond);

}  // namespace
