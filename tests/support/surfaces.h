#pragma once
// Surfaces and surface comparisons shared by the edit suites (ops/).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/violation.h"
#include "support/meshes.h"

namespace loftsman::testing {

struct Deviation {
  double max = 0;   ///< largest distance between the two surfaces at the samples
  int samples = 0;  ///< samples inside the domain of the first
};

/// Distance between two surfaces on the same knot coordinates at `n` random parameters.
inline Deviation surface_deviation(const TSpline& a, const TSpline& b, unsigned seed,
                                   int n = 1000) {
  DirectEvaluator ea(a), eb(b);
  const ParamBox box = ea.bounds();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> us(box.s0, box.s1), ut(box.t0, box.t1);
  Deviation d;
  for (int k = 0; k < n; ++k) {
    const Param p{us(rng), ut(rng)};
    if (!ea.in_domain(p)) continue;
    ++d.samples;
    d.max = std::max(d.max, distance(ea.point(p), eb.point(p)));
  }
  return d;
}

/// Every message of a validation, one per line, for assertion output.
inline std::string describe(const std::vector<Violation>& vs) {
  std::string out;
  for (const Violation& v : vs) out += v.message + "\n";
  return out;
}

/// Distance from q to the surface by brute force, independent of eval/closest_point.h: the 8
/// best samples of a 41 x 41 grid over the domain, each narrowed 14 times by a 21 x 21 grid
/// around its best sample (to ~1e-10 of the domain); the least. Any evaluator with bounds() and
/// point() (DirectEvaluator, or the faster SurfaceEvaluator).
template <class Evaluator>
double nearest_distance(const Evaluator& ev, const Point3& q) {
  const ParamBox b = ev.bounds();
  std::vector<std::pair<double, Param>> coarse;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Param p{b.s0 + (b.s1 - b.s0) * i / 40.0, b.t0 + (b.t1 - b.t0) * j / 40.0};
      coarse.push_back({distance(q, ev.point(p)), p});
    }
  std::partial_sort(coarse.begin(), coarse.begin() + 8, coarse.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  double overall = std::numeric_limits<double>::infinity();
  for (int start = 0; start < 8; ++start) {
    double best = coarse[static_cast<std::size_t>(start)].first;
    double bs = coarse[static_cast<std::size_t>(start)].second.s,
           bt = coarse[static_cast<std::size_t>(start)].second.t;
    double hs = (b.s1 - b.s0) / 40, ht = (b.t1 - b.t0) / 40;
    for (int level = 0; level < 14; ++level) {
      const double s0 = std::max(b.s0, bs - hs), s1 = std::min(b.s1, bs + hs);
      const double t0 = std::max(b.t0, bt - ht), t1 = std::min(b.t1, bt + ht);
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 20; ++j) {
          const double s = s0 + (s1 - s0) * i / 20.0, t = t0 + (t1 - t0) * j / 20.0;
          const double d = distance(q, ev.point({s, t}));
          if (d < best) {
            best = d;
            bs = s;
            bt = t;
          }
        }
      hs = (s1 - s0) / 10;
      ht = (t1 - t0) / 10;
    }
    overall = std::min(overall, best);
  }
  return overall;
}

}  // namespace loftsman::testing
