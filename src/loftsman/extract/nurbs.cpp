#include "loftsman/extract/nurbs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "loftsman/basis/bspline.h"
#include "loftsman/core/errors.h"
#include "loftsman/extract/bezier_mesh.h"

namespace loftsman {

bool NurbsPatch::is_rational() const {
  return std::any_of(weights.begin(), weights.end(),
                     [&](double w) { return w != weights.front(); });
}

namespace {

// The knot vector of a patch over [lo, hi]: every value of `mult` inside with its multiplicity,
// 4-fold ends.
std::vector<double> patch_knots(const std::map<double, int>& mult, double lo, double hi) {
  std::vector<double> k(4, lo);
  for (auto it = mult.upper_bound(lo); it != mult.end() && it->first < hi; ++it)
    for (int m = 0; m < std::min(it->second, 3); ++m) k.push_back(it->first);
  for (int m = 0; m < 4; ++m) k.push_back(hi);
  return k;
}

// The B-spline coefficients of N[k] on the patch knot vector U over [lo, hi]: the index of the
// first of U's basis functions involved, and the coefficients. N[k] is refined by every knot of U
// inside its support, to U's multiplicity; U's 4-fold patch ends then split the refined functions
// into those entirely inside [lo, hi], which are U's own, and those outside, which are dropped.
std::pair<int, std::vector<double>> coefficients(const std::array<double, 5>& k,
                                                 const std::vector<double>& U) {
  std::map<double, int> m;
  for (double x : k) ++m[x];
  std::map<double, int> mu;
  for (double u : U) ++mu[u];
  for (auto& [u, c] : mu)
    if (u > k[0] && u < k[4]) m[u] = std::max(m[u], c);
  std::vector<double> fine;
  for (auto& [v, c] : m) fine.insert(fine.end(), static_cast<std::size_t>(c), v);
  const std::vector<double> c = refine_cubic(k, fine);
  std::vector<double> out;
  int first = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (fine[i] < U.front() || fine[i + 4] > U.back()) continue;
    if (first < 0) {
      for (std::size_t j = 0; j + 4 < U.size(); ++j)
        if (std::equal(U.begin() + j, U.begin() + j + 5, fine.begin() + i)) {
          first = static_cast<int>(j);
          break;
        }
      if (first < 0)
        throw InvalidModel(
            "NURBS conversion: a blending function does not refine into the patch basis");
    }
    out.push_back(c[i]);
  }
  return {first, out};
}

}  // namespace

std::vector<NurbsPatch> to_nurbs(const TSpline& ts) {
  return to_nurbs(ts, BezierMesh(ts));
}

std::vector<NurbsPatch> to_nurbs(const TSpline& ts, const BezierMesh& bm) {
  // bm exists, so ts passed require_evaluable when it was built.
  const BigVector<LocalKnots>& knots = ts.local_knots();
  const TMesh& mesh = ts.mesh();

  // Multiplicity of every knot value: the largest any blending function has.
  std::map<double, int> ms, mt;
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (mesh.is_isolated(VertexId(v))) continue;
    std::map<double, int> a, b;
    for (double x : knots[v].s) ++a[x];
    for (double x : knots[v].t) ++b[x];
    for (auto& [x, c] : a) ms[x] = std::max(ms[x], c);
    for (auto& [x, c] : b) mt[x] = std::max(mt[x], c);
  }

  // Rectangles: the domain's bounding box when the domain is that rectangle, else a greedy cover of
  // the domain's cells by maximal rectangles (row by row, widest first, then as tall as possible).
  // Knot lines do not stop a patch: inside one, every knot line runs across it in the patch's own
  // knot vectors, which is exact.
  std::vector<ParamBox> rects;
  {
    const auto& S = bm.s_lines();
    const auto& T = bm.t_lines();
    const std::size_t ci = S.size() - 1, cj = T.size() - 1;
    std::vector<char> used(ci * cj, 0);
    auto inside = [&](std::size_t i, std::size_t j) {
      return bm.cell_element(i, j) >= 0 && !used[i + ci * j];
    };
    for (std::size_t j = 0; j < cj; ++j)
      for (std::size_t i = 0; i < ci; ++i) {
        if (!inside(i, j)) continue;
        std::size_t i1 = i + 1;
        while (i1 < ci && inside(i1, j)) ++i1;
        std::size_t j1 = j + 1;
        for (; j1 < cj; ++j1) {
          bool ok = true;
          for (std::size_t x = i; x < i1 && ok; ++x) ok = inside(x, j1);
          if (!ok) break;
        }
        for (std::size_t y = j; y < j1; ++y)
          for (std::size_t x = i; x < i1; ++x) used[x + ci * y] = 1;
        rects.push_back({S[i], S[i1], T[j], T[j1]});
      }
  }

  std::vector<NurbsPatch> out;
  for (const ParamBox& r : rects) {
    NurbsPatch np;
    np.domain = r;
    np.u_knots = patch_knots(ms, r.s0, r.s1);
    np.v_knots = patch_knots(mt, r.t0, r.t1);
    np.nu = static_cast<int>(np.u_knots.size()) - 4;
    np.nv = static_cast<int>(np.v_knots.size()) - 4;
    std::vector<HPoint> hp(static_cast<std::size_t>(np.nu) * np.nv);
    for (std::size_t v = 0; v < knots.size(); ++v) {
      if (mesh.is_isolated(VertexId(v))) continue;
      const LocalKnots& k = knots[v];
      if (k.s[4] <= r.s0 || k.s[0] >= r.s1 || k.t[4] <= r.t0 || k.t[0] >= r.t1) continue;
      const auto [i0, a] = coefficients(k.s, np.u_knots);
      const auto [j0, b] = coefficients(k.t, np.v_knots);
      if (i0 < 0 || j0 < 0) continue;
      const HPoint P = ts.hpoint(VertexId(v));
      for (std::size_t j = 0; j < b.size(); ++j)
        for (std::size_t i = 0; i < a.size(); ++i)
          hp[static_cast<std::size_t>(i0 + static_cast<int>(i)) +
             static_cast<std::size_t>(np.nu) * (j0 + j)] += P * (a[i] * b[j]);
    }
    // A standard polynomial T-spline gives weights that are 1 up to the rounding of the
    // refinement sums; make them exactly 1 so that the patch is exported as polynomial.
    const bool unit_weights =
        std::all_of(ts.weights().begin(), ts.weights().end(), [](double w) { return w == 1.0; });
    const bool standard =
        unit_weights && std::all_of(hp.begin(), hp.end(), [](const HPoint& h) {
          return std::abs(h.w - 1.0) <= 64 * std::numeric_limits<double>::epsilon();
        });
    for (const HPoint& h : hp) {
      const double w = standard ? 1.0 : h.w;
      np.weights.push_back(w);
      np.points.push_back(standard ? Point3(h.x, h.y, h.z) : (h.w != 0 ? h.project() : Point3()));
    }
    out.push_back(std::move(np));
  }
  return out;
}

}  // namespace loftsman
