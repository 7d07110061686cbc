#include "loftsman/basis/bspline.h"

#include <algorithm>

#include "loftsman/core/errors.h"

namespace loftsman {

// Cox-de Boor on the single function: with knots k0..k4 the cubic B-spline restricted to the span
// [k_j, k_j+1) is sum of the recursion's surviving terms. We compute the local triangle of the
// standard algorithm (The NURBS Book A2.2, "basis functions on one span") for a 5-knot vector by
// padding: N_{i,0} is 1 on the chosen span only, then raise the degree, tracking derivatives by
// the derivative recursion N'_{i,p} = p (N_{i,p-1}/(k_{i+p}-k_i) -
// N_{i+1,p-1}/(k_{i+p+1}-k_{i+1})).
Jet1 cubic_basis(const std::array<double, 5>& k, double x, Side side) {
  Jet1 out;
  if (!(k[0] < k[4])) return out;
  if (x < k[0] || x > k[4]) return out;
  // The span j (0..3) with k[j] <= x < k[j+1] (kAbove) or k[j] < x <= k[j+1] (kBelow); empty spans
  // (equal knots) are skipped. At the support's ends the one-sided limit outside is zero.
  int j = -1;
  if (side == Side::kAbove) {
    for (int i = 0; i < 4; ++i)
      if (k[i] <= x && x < k[i + 1]) {
        j = i;
        break;
      }
  } else {
    for (int i = 3; i >= 0; --i)
      if (k[i] < x && x <= k[i + 1]) {
        j = i;
        break;
      }
  }
  if (j < 0) return out;

  // n[p][i] = N_{i,p}(x) for i = 0..3-p, p = 0..3; derivatives of the top level via lower levels.
  double n[4][4] = {};
  n[0][j] = 1.0;
  auto ratio = [&](double num, double den) { return den > 0 ? num / den : 0.0; };
  for (int p = 1; p <= 3; ++p)
    for (int i = 0; i + p <= 3; ++i)
      n[p][i] = ratio(x - k[i], k[i + p] - k[i]) * n[p - 1][i] +
                ratio(k[i + p + 1] - x, k[i + p + 1] - k[i + 1]) * n[p - 1][i + 1];
  out.f = n[3][0];
  // First derivative of N_{0,3} from degree-2 functions; second from degree-1 ones.
  auto dn = [&](int p, int i) {  // derivative of N_{i,p} from level p-1
    return p *
           (ratio(n[p - 1][i], k[i + p] - k[i]) - ratio(n[p - 1][i + 1], k[i + p + 1] - k[i + 1]));
  };
  out.d1 = dn(3, 0);
  // N''_{0,3} = 3 (N'_{0,2}/(k3-k0) - N'_{1,2}/(k4-k1)).
  out.d2 = 3.0 * (ratio(dn(2, 0), k[3] - k[0]) - ratio(dn(2, 1), k[4] - k[1]));
  return out;
}

std::vector<double> refine_cubic(const std::array<double, 5>& k, std::span<const double> fine) {
  constexpr int p = 3;
  if (fine.size() < 5 || fine.front() != k[0] || fine.back() != k[4])
    throw InvalidInput(
        "refine_cubic: the fine knot vector must start and end with the function's end knots");
  std::vector<double> U(k.begin(), k.end()), c{1.0};
  // Insert, in increasing order, every knot of `fine` that U lacks (counting multiplicity).
  std::size_t ui = 0;
  for (std::size_t fi = 0; fi < fine.size(); ++fi) {
    const double x = fine[fi];
    if (ui < U.size() && U[ui] == x) {
      ++ui;
      continue;
    }
    if (ui < U.size() && U[ui] < x)
      throw InvalidInput(
          "refine_cubic: the fine knot vector does not contain the function's knots");
    // Insert x before U[ui]: the span r has U[r] <= x < U[r+1], r = ui - 1.
    const int r = static_cast<int>(ui) - 1;
    std::vector<double> nc(c.size() + 1);
    auto old = [&](int i) { return (i >= 0 && i < static_cast<int>(c.size())) ? c[i] : 0.0; };
    for (int i = 0; i < static_cast<int>(nc.size()); ++i) {
      if (i <= r - p)
        nc[i] = old(i);
      else if (i <= r) {
        const double alpha = (x - U[i]) / (U[i + p] - U[i]);
        nc[i] = alpha * old(i) + (1.0 - alpha) * old(i - 1);
      } else
        nc[i] = old(i - 1);
    }
    c = std::move(nc);
    U.insert(U.begin() + ui, x);
    ++ui;
  }
  if (U.size() != fine.size())
    throw InvalidInput("refine_cubic: the fine knot vector does not contain the function's knots");
  return c;
}

}  // namespace loftsman
