#include "loftsman/ops/fit_common.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "loftsman/core/errors.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/refine.h"
#include "loftsman/ops/topology_edit.h"

namespace loftsman::fit_detail {
namespace {

// Knot values closer than this are one line: a T-mesh's knot coordinates are sums of its
// intervals, so one line's value can differ by rounding from vertex to vertex.
double knot_eps(const std::vector<double>& knots) {
  return tol::kKnotRelative * (knots.back() - knots.front());
}

// The held curve on the fit row's own knot values (each within knot_eps of one of them): moves
// it by rounding only, and makes the row's knot vector hold its knots exactly.
BSplineCurve on_row_knots(BSplineCurve c, const std::vector<double>& row) {
  const double eps = knot_eps(row);
  for (double& k : c.knots) {
    const auto it = std::lower_bound(row.begin(), row.end(), k - eps);
    if (it != row.end() && std::abs(*it - k) <= eps) k = *it;
  }
  return c;
}

// The knot lines that put every interior knot of each held curve into the fit's outer row on its
// side: across the positive-area face beside the side that holds the value. \throw InvalidModel
// for a repeated knot the row has fewer times (local refinement inserts single knots).
std::vector<KnotLine> missing_boundary_knots(const TSpline& fit, const HeldSides& held,
                                             const ParamBox& dom) {
  const std::vector<ParamBox> boxes = face_boxes(fit);
  std::vector<KnotLine> lines;
  for (std::size_t k = 0; k < kSides.size(); ++k) {
    if (!held[k]) continue;
    const DomainSide side = kSides[k];
    std::map<double, int> need;
    for (std::size_t i = 4; i + 4 < held[k]->knots.size(); ++i) ++need[held[k]->knots[i]];
    const std::vector<double> row = boundary_curve(fit, side).knots;
    const double eps = knot_eps(row);
    const bool along_s = side == DomainSide::kTMin || side == DomainSide::kTMax;
    for (const auto& [v, count] : need) {
      const auto have = std::count_if(row.begin(), row.end(),
                                      [&, v = v](double x) { return std::abs(x - v) <= eps; });
      if (have >= count) continue;
      bool found = false;
      for (const ParamBox& b : boxes) {
        const bool beside = side == DomainSide::kTMin   ? b.t0 == dom.t0
                            : side == DomainSide::kTMax ? b.t1 == dom.t1
                            : side == DomainSide::kSMin ? b.s0 == dom.s0
                                                        : b.s1 == dom.s1;
        const double lo = along_s ? b.s0 : b.t0, hi = along_s ? b.s1 : b.t1;
        if (!beside || !(v > lo + eps && v < hi - eps)) continue;
        lines.push_back(along_s ? KnotLine{true, v, b.t0, b.t1} : KnotLine{false, v, b.s0, b.s1});
        found = true;
        break;
      }
      if (!found || have > 0)
        throw InvalidModel(std::string("fit: the boundary curve on ") + to_string(side) +
                           " has a repeated knot the fit's boundary row cannot take");
    }
  }
  return lines;
}

}  // namespace

Eigen::SparseMatrix<double> membrane(const TSpline& ts) {
  std::vector<Eigen::Triplet<double>> lt;
  const TMesh& mesh = ts.mesh();
  for (std::size_t h = 0; h < mesh.n_halfedges(); h += 2) {
    const auto a = static_cast<int>(mesh.from_vertex(HalfedgeId(h)).idx());
    const auto b = static_cast<int>(mesh.to_vertex(HalfedgeId(h)).idx());
    lt.push_back({a, a, 1});
    lt.push_back({b, b, 1});
    lt.push_back({a, b, -1});
    lt.push_back({b, a, -1});
  }
  const auto n = static_cast<Eigen::Index>(ts.n_control_points());
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(lt.begin(), lt.end());
  return L;
}

void add_fairness(Eigen::SparseMatrix<double>& N, const Eigen::SparseMatrix<double>& L,
                  double lambda) {
  double tn = 0, tl = 0;
  for (Eigen::Index k = 0; k < N.rows(); ++k) {
    tn += N.coeff(k, k);
    tl += L.coeff(k, k);
  }
  N += (lambda * tn / std::max(tl, 1e-300)) * L;
}

std::vector<ParamBox> face_boxes(const TSpline& ts) {
  const TopologyEdit te(ts);
  std::vector<ParamBox> boxes;
  for (std::size_t f = 0; f < te.n_faces(); ++f) {
    const ParamBox b = te.box(f);
    if (b.width() > 0 && b.height() > 0) boxes.push_back(b);
  }
  return boxes;
}

std::vector<bool> boxes_holding(const std::vector<ParamBox>& boxes, const ParamBox& dom,
                                const std::vector<Param>& at, const std::vector<double>& error,
                                double above) {
  std::vector<bool> bad(boxes.size(), false);
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (error[k] <= above) continue;
    const Param g = at[k];
    for (std::size_t f = 0; f < boxes.size(); ++f) {
      const ParamBox& b = boxes[f];
      const bool in_s = g.s >= b.s0 && (g.s < b.s1 || (b.s1 == dom.s1 && g.s <= b.s1));
      const bool in_t = g.t >= b.t0 && (g.t < b.t1 || (b.t1 == dom.t1 && g.t <= b.t1));
      if (in_s && in_t) {
        bad[f] = true;
        break;
      }
    }
  }
  return bad;
}

TSpline with_boundary_knots(TSpline fit, const HeldSides& held, const ParamBox& dom,
                            bool analysis_suitable) {
  for (int pass = 0; pass < 200; ++pass) {
    const std::vector<KnotLine> lines = missing_boundary_knots(fit, held, dom);
    if (lines.empty()) return fit;
    fit = refine(fit, lines, {.analysis_suitable = analysis_suitable});
  }
  throw InvalidModel("fit: the boundary rows did not take the boundary curves' knots");
}

std::vector<std::optional<HPoint>> held_points(const TSpline& fit, const HeldSides& held) {
  std::vector<std::optional<HPoint>> out(fit.n_control_points());
  for (std::size_t k = 0; k < kSides.size(); ++k) {
    if (!held[k]) continue;
    const std::vector<VertexId> row = boundary_row(fit, kSides[k]);
    const std::vector<double> knots = boundary_curve(fit, kSides[k]).knots;
    const std::vector<HPoint> x = insert_knots(on_row_knots(*held[k], knots), knots);
    for (std::size_t i = 0; i < row.size(); ++i) out[row[i].idx()] = x[i];
  }
  return out;
}

// The free rows solve N_ff X_f = B_f - N_fx X_x.
Eigen::MatrixXd solve_held(const Eigen::SparseMatrix<double>& N, const Eigen::MatrixXd& B,
                           const std::vector<std::optional<HPoint>>& fixed, const char* what) {
  const Eigen::Index n = N.rows(), cols = B.cols();
  Eigen::MatrixXd X0 = Eigen::MatrixXd::Zero(n, cols);
  std::vector<Eigen::Triplet<double>> st;
  Eigen::Index nf = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& f = fixed[static_cast<std::size_t>(i)];
    if (f) {
      const double h[4] = {f->x, f->y, f->z, f->w};
      for (Eigen::Index c = 0; c < cols; ++c) X0(i, c) = h[c];
    } else {
      st.push_back({static_cast<int>(i), static_cast<int>(nf++), 1.0});
    }
  }
  Eigen::SparseMatrix<double> S(n, nf);
  S.setFromTriplets(st.begin(), st.end());
  const Eigen::SparseMatrix<double> Nf = S.transpose() * N * S;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Nf);
  if (solver.info() != Eigen::Success)
    throw InvalidModel(std::string(what) +
                       ": the least-squares system is singular (the fit's blending functions are "
                       "not independent where the data are)");
  const Eigen::MatrixXd Xf = solver.solve(Eigen::MatrixXd(S.transpose() * (B - N * X0)));
  return X0 + S * Xf;
}

TSpline start_patch(const TSpline& ts, const ParamBox& dom, std::size_t min_mult) {
  auto knots = [&](bool along_s, double lo, double hi) {
    std::map<double, std::size_t> mult;
    for (const LocalKnots& lk : ts.local_knots()) {
      const auto& k = along_s ? lk.s : lk.t;
      for (std::size_t i = 0; i < 5; ++i) {
        const auto c = static_cast<std::size_t>(std::count(k.begin(), k.end(), k[i]));
        mult[k[i]] = std::max(mult[k[i]], c);
      }
    }
    const double eps = tol::kKnotRelative * (hi - lo);
    std::vector<double> out{lo, lo, lo, lo};
    double last = lo;
    for (const auto& [v, m] : mult) {
      if (min_mult < 2 || m < min_mult || !(v > lo + eps && v < hi - eps) || v - last <= eps)
        continue;
      out.insert(out.end(), std::min<std::size_t>(m, 3), v);
      last = v;
    }
    out.insert(out.end(), 4, hi);
    return out;
  };
  TensorGrid g;
  g.u_knots = knots(true, dom.s0, dom.s1);
  g.v_knots = knots(false, dom.t0, dom.t1);
  g.nu = static_cast<int>(g.u_knots.size()) - 4;
  g.nv = static_cast<int>(g.v_knots.size()) - 4;
  g.points.assign(static_cast<std::size_t>(g.nu * g.nv), Point3{});
  return tspline_from_tensor_grid(g);
}

}  // namespace loftsman::fit_detail
