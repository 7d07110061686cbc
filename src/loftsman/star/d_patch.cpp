#include "loftsman/star/d_patch.h"

#include <cmath>
#include <numbers>
#include <string>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

constexpr int at(int i, int j) {
  return i + 4 * j;
}

// de Casteljau at 1/2: the left and right halves' control points from the whole's.
constexpr double kHalf[2][4][4] = {
    {{1, 0, 0, 0}, {0.5, 0.5, 0, 0}, {0.25, 0.5, 0.25, 0}, {0.125, 0.375, 0.375, 0.125}},
    {{0.125, 0.375, 0.375, 0.125}, {0, 0.25, 0.5, 0.25}, {0, 0, 0.5, 0.5}, {0, 0, 0, 1}}};

}  // namespace

double d_patch_psi(int n, double beta) {
  const double phi = 2 * std::numbers::pi / n;
  return -phi / 2 + std::atan(beta * std::sin(phi));
}

Eigen::MatrixXd d_patch_projector(int n, double beta) {
  const double phi = 2 * std::numbers::pi / n, psi = d_patch_psi(n, beta);
  Eigen::MatrixXd p(3 * n, 3 * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double j = a - b;
      const double one = 1.0 / (3 * n);
      auto wave = [&](double angle) { return (1 + 3 * std::cos(angle)) / (3 * n); };
      // Block rows: b11, b21, b12; block columns: h11, h21, h12.
      p(a, b) = p(a, n + b) = p(a, 2 * n + b) = one;
      p(n + a, b) = one;
      p(n + a, n + b) = wave(j * phi);
      p(n + a, 2 * n + b) = wave(2 * psi + j * phi);
      p(2 * n + a, b) = one;
      p(2 * n + a, n + b) = wave(2 * psi - j * phi);
      p(2 * n + a, 2 * n + b) = wave(j * phi);
    }
  return p;
}

std::array<BezierRows, 4> split_at_half(const BezierRows& patch) {
  std::array<BezierRows, 4> out;
  for (int piece = 0; piece < 4; ++piece) {
    const auto& mu = kHalf[piece % 2];
    const auto& mv = kHalf[piece / 2];
    BezierRows& r = out[static_cast<std::size_t>(piece)];
    r.setZero(16, patch.cols());
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        for (int l = 0; l < 4; ++l)
          for (int k = 0; k < 4; ++k) {
            const double w = mu[i][k] * mv[j][l];
            if (w != 0) r.row(at(i, j)) += w * patch.row(at(k, l));
          }
  }
  return out;
}

std::vector<std::array<BezierRows, 4>> d_patch(const std::vector<BezierRows>& sectors,
                                               const DPatchOptions& options) {
  const int n = static_cast<int>(sectors.size());
  if (n < 3)
    throw InvalidInput("a D-patch needs a star point of valence 3 or more, not " +
                       std::to_string(n));
  const Eigen::Index m = sectors.front().cols();
  std::vector<std::array<BezierRows, 4>> pieces(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) pieces[static_cast<std::size_t>(k)] = split_at_half(sectors[k]);
  auto piece = [&](int k, int which) -> BezierRows& {
    return pieces[static_cast<std::size_t>((k % n + n) % n)][static_cast<std::size_t>(which)];
  };

  // Step 4: (b11, b21, b12) := P (h11, h21, h12) on the n pieces at the star point.
  Eigen::MatrixXd h(3 * n, m);
  for (int k = 0; k < n; ++k) {
    h.row(k) = piece(k, 0).row(at(1, 1));
    h.row(n + k) = piece(k, 0).row(at(2, 1));
    h.row(2 * n + k) = piece(k, 0).row(at(1, 2));
  }
  const Eigen::MatrixXd b = d_patch_projector(n, options.beta) * h;
  // The projection makes every b11 the same point c (algorithms.md 7.3: the corner collapses).
  // Each takes the one row of c, so that b00 = b10 = b01 = b11 hold exactly and not only to
  // rounding: near the star point the first derivatives are differences of these points, and
  // rounding in them would turn the normal there by an angle growing as 1 / r^2.
  const Eigen::RowVectorXd centre = b.topRows(n).colwise().mean();
  for (int k = 0; k < n; ++k) {
    piece(k, 0).row(at(1, 1)) = centre;
    piece(k, 0).row(at(2, 1)) = b.row(n + k);
    piece(k, 0).row(at(1, 2)) = b.row(2 * n + k);
  }

  // Re-average so the complex is C1 again. Spoke k is the v = 0 side of sector k and the u = 0
  // side of sector k - 1; both get the same rows.
  auto set_spoke = [&](int k, int i, const Eigen::RowVectorXd& row) {
    piece(k, 0).row(at(i, 0)) = row;
    piece(k - 1, 0).row(at(0, i)) = row;
  };
  for (int k = 0; k < n; ++k) {
    set_spoke(k, 0, centre);
    set_spoke(k, 1, 0.5 * (piece(k, 0).row(at(1, 1)) + piece(k - 1, 0).row(at(1, 1))));
    set_spoke(k, 2, 0.5 * (piece(k, 0).row(at(2, 1)) + piece(k - 1, 0).row(at(1, 2))));
  }
  for (int k = 0; k < n; ++k) {
    // The middle of spoke k, where the central pieces of sectors k and k - 1 meet their outer
    // neighbours: C1 along the spoke between the halves.
    const Eigen::RowVectorXd mid = 0.5 * (piece(k, 0).row(at(2, 0)) + piece(k, 1).row(at(1, 0)));
    set_spoke(k, 3, mid);
    piece(k, 1).row(at(0, 0)) = mid;      // the outer half of the spoke in sector k
    piece(k - 1, 2).row(at(0, 0)) = mid;  // and in sector k - 1
  }
  for (int k = 0; k < n; ++k) {
    // Across the split lines inside sector k, next to the projected b21 and b12.
    const Eigen::RowVectorXd u_half = 0.5 * (piece(k, 0).row(at(2, 1)) + piece(k, 1).row(at(1, 1)));
    piece(k, 0).row(at(3, 1)) = u_half;
    piece(k, 1).row(at(0, 1)) = u_half;
    const Eigen::RowVectorXd v_half = 0.5 * (piece(k, 0).row(at(1, 2)) + piece(k, 2).row(at(1, 1)));
    piece(k, 0).row(at(1, 3)) = v_half;
    piece(k, 2).row(at(1, 0)) = v_half;
  }
  return pieces;
}

}  // namespace loftsman
