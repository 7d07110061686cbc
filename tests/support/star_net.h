#pragma once
// A T-mesh with one interior star point of valence n: n sectors of N x N quads around vertex 0.
// Sector k is the grid (a, b) in [0, N]^2 between spoke k (its +a axis) and spoke k + 1 (its +b
// axis); its face (a, b) has corner 0 at (a, b) and side 0 along +a, or, with turned frames, its
// corner 0 turn[face] corners on counter-clockwise (so its frame is turned by that many quarter
// turns). Spoke k carries the knot
// intervals e[k][0..N-1] outward, so sector k's a-intervals are spoke k's and its b-intervals
// spoke k + 1's. The intervals next to the star point are 1 (the star-point rules need them
// equal); the rest vary. Points lie on a wavy surface over a regular n-gon layout, jittered. The
// outer boundary floats (phantom intervals 0.6, 0.4), so the domain is the faces with a, b < N - 1.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/tspline.h"

namespace loftsman::testing {

struct StarNet {
  int n = 0, N = 0;
  std::vector<std::vector<double>> e;
  TSpline ts;
  std::map<std::array<int, 3>, VertexId> id;  // canonical (sector, a, b) -> vertex
  std::map<std::array<int, 3>, FaceId> face;  // (sector, a, b) -> face
  std::vector<int> turn;                      // per face: where its corner 0 is, as above

  // The canonical name of grid point (k, a, b): spoke points belong to the sector they start.
  std::array<int, 3> canonical(int k, int a, int b) const {
    k = (k % n + n) % n;
    if (a == 0 && b == 0) return {0, 0, 0};
    if (b == 0) return {(k + n - 1) % n, 0, a};
    return {k, a, b};
  }
  VertexId vertex(int k, int a, int b) const { return id.at(canonical(k, a, b)); }
};

// interval(k, i, d) may replace spoke k's i-th interval d (tests of the preconditions).
inline StarNet make_star_net(
    int n, bool turned = false, int N = 6, std::uint32_t seed = 7,
    const std::function<double(int, int, double)>& interval = [](int, int, double d) {
      return d;
    }) {
  StarNet s;
  s.n = n;
  s.N = N;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(0.6, 1.5), jitter(-0.04, 0.04);
  s.e.assign(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(N)));
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < N; ++i) {
      const double d = i == 0 ? 1.0 : len(rng);
      s.e[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = interval(k, i, d);
    }
  FaceList fl;
  auto vertex = [&](int k, int a, int b) {
    const auto key = s.canonical(k, a, b);
    auto [it, fresh] = s.id.try_emplace(key, VertexId(fl.points.size()));
    if (fresh) {
      const auto [kk, aa, bb] = key;
      const double ang = 2 * std::numbers::pi *
                         (kk + (aa == 0 ? 1.0 : std::atan2(bb, aa) / (std::numbers::pi / 2))) / n;
      const double r = std::hypot(aa, bb);
      const double x = r * std::cos(ang) + jitter(rng), y = r * std::sin(ang) + jitter(rng);
      fl.points.push_back({x, y, 0.3 * std::sin(0.8 * x) * std::cos(0.6 * y) + jitter(rng)});
    }
    return it->second;
  };
  std::set<std::pair<std::uint32_t, std::uint32_t>> have;
  auto add_interval = [&](VertexId a, VertexId b, double d) {
    if (have.insert({std::min(a.idx(), b.idx()), std::max(a.idx(), b.idx())}).second)
      fl.intervals.push_back({a, b, d});
  };
  for (int k = 0; k < n; ++k)
    for (int b = 0; b < N; ++b)
      for (int a = 0; a < N; ++a) {
        const VertexId v00 = vertex(k, a, b), v10 = vertex(k, a + 1, b),
                       v11 = vertex(k, a + 1, b + 1), v01 = vertex(k, a, b + 1);
        s.face[{k, a, b}] = FaceId(fl.faces.size());
        const int r = turned ? static_cast<int>(rng() % 4) : 0;
        std::vector<VertexId> loop{v00, v10, v11, v01};
        std::rotate(loop.begin(), loop.begin() + r, loop.end());
        s.turn.push_back(r);
        fl.faces.push_back({loop, {}});
        const double du = s.e[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)];
        const double dv = s.e[static_cast<std::size_t>((k + 1) % n)][static_cast<std::size_t>(b)];
        add_interval(v00, v10, du);
        add_interval(v01, v11, du);
        add_interval(v00, v01, dv);
        add_interval(v10, v11, dv);
      }
  // A floating outer boundary (phantom intervals 0.6, 0.4): the outermost faces are outside the
  // domain, and every face inside has a full set of functions.
  const TSpline open = tspline_from_face_list(fl);
  KnotData kd = open.knots();
  for (std::size_t x = 0; x < open.mesh().n_edges(); ++x)
    if (open.mesh().is_boundary(EdgeId(x))) kd.phantoms[x] = {0.6, 0.4};
  s.ts = TSpline(open.mesh(), kd, open.points());
  return s;
}

}  // namespace loftsman::testing
