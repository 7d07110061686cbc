#pragma once
// Random valid T-meshes for property tests: a clamped index grid from which random pieces of
// interior lines are removed (leaving T-junctions), kept only when the result validates.

#include <optional>
#include <random>

#include "loftsman/core/errors.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"

namespace loftsman::testing {

struct RandomTMeshOptions {
  int ni = 8, nj = 7;           ///< index lines per direction (incl. the clamped doubles)
  int removals = 4;             ///< line pieces to try removing
  bool zero_intervals = false;  ///< allow interior zero intervals
  bool weights = false;         ///< random weights in [0.5, 2]
  double jitter = 0.3;          ///< random displacement of the control points
  bool jitter_xy = true;        ///< displace x and y too (else z only: the net cannot fold)
};

inline std::vector<double> random_knots(std::mt19937& rng, int n, bool zeros) {
  std::uniform_real_distribution<double> d(0.5, 2.0);
  std::uniform_int_distribution<int> z(0, 5);
  std::vector<double> k{0.0, 0.0};
  for (int i = 2; i < n - 1; ++i)
    k.push_back(k.back() + ((zeros && i > 2 && i < n - 2 && z(rng) == 0) ? 0.0 : d(rng)));
  k.push_back(k.back());
  return k;
}

/// Tries up to 200 random meshes; returns the first valid one with at least one T-junction.
inline std::optional<TSpline> random_tmesh(std::mt19937& rng, const RandomTMeshOptions& o = {}) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    IndexLines L;
    L.s_knots = random_knots(rng, o.ni, o.zero_intervals);
    L.t_knots = random_knots(rng, o.nj, o.zero_intervals);
    std::vector<std::vector<char>> sgap(o.ni, std::vector<char>(o.nj - 1, 0)),
        tgap(o.nj, std::vector<char>(o.ni - 1, 0));
    std::uniform_int_distribution<int> coin(0, 1);
    // Cut interior lines short: each removal takes a line from a random index to one end of the
    // domain, so the line ends in a T-junction (removing a piece between two crossings would
    // leave two T-junctions facing each other, which Rule 2 forbids).
    for (int r = 0; r < o.removals; ++r) {
      const bool toward_end = coin(rng) == 1;
      if (coin(rng)) {
        const int i = std::uniform_int_distribution<int>(2, o.ni - 3)(rng);
        const int j = std::uniform_int_distribution<int>(2, o.nj - 3)(rng);
        for (int y = toward_end ? j : 0; y < (toward_end ? o.nj - 1 : j); ++y) sgap[i][y] = 1;
      } else {
        const int j = std::uniform_int_distribution<int>(2, o.nj - 3)(rng);
        const int i = std::uniform_int_distribution<int>(2, o.ni - 3)(rng);
        for (int x = toward_end ? i : 0; x < (toward_end ? o.ni - 1 : i); ++x) tgap[j][x] = 1;
      }
    }
    for (int i = 0; i < o.ni; ++i)
      for (int j = 0; j + 1 < o.nj; ++j)
        if (!sgap[i][j]) L.s_lines.push_back({i, j, j + 1});
    for (int j = 0; j < o.nj; ++j)
      for (int i = 0; i + 1 < o.ni; ++i)
        if (!tgap[j][i]) L.t_lines.push_back({j, i, i + 1});
    try {
      std::vector<std::array<int, 2>> ij;
      FaceList fl = face_list_from_index_lines(L, &ij);
      std::uniform_real_distribution<double> jit(-o.jitter, o.jitter), w(0.5, 2.0);
      // Control points at their index positions (so the clamped handle rows stand off the
      // boundary rows, as in a real model), on a saddle, displaced at random.
      for (std::size_t v = 0; v < fl.points.size(); ++v) {
        const double x = 0.5 * ij[v][0], y = 0.5 * ij[v][1];
        const double dx = jit(rng), dy = jit(rng);
        fl.points[v] = {x + (o.jitter_xy ? dx : 0.0), y + (o.jitter_xy ? dy : 0.0),
                        jit(rng) + 0.2 * x * y};
      }
      if (o.weights)
        for (std::size_t i = 0; i < fl.points.size(); ++i) fl.weights.push_back(w(rng));
      TSpline ts = tspline_from_face_list(fl);
      bool has_t = false;
      for (std::size_t v = 0; v < ts.mesh().n_vertices(); ++v)
        has_t |= ts.mesh().is_t_junction(VertexId(v)) && !ts.mesh().is_boundary(VertexId(v));
      if (has_t && is_valid(validate(ts))) return ts;
    } catch (const Error&) {
    }
  }
  return std::nullopt;
}

}  // namespace loftsman::testing
