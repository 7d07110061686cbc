#include "loftsman/ops/simplify.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/boundary.h"
#include "loftsman/ops/fit_common.h"
#include "loftsman/ops/refine.h"
#include "loftsman/ops/refine_onto.h"

namespace loftsman {
namespace {

bool is_full_grid(const TSpline& ts) {
  for (std::size_t v = 0; v < ts.mesh().n_vertices(); ++v)
    if (ts.mesh().is_t_junction(VertexId(v))) return false;
  return true;
}

// The target as a tensor-product T-spline: itself, or its exact NURBS conversion.
TSpline tensor_target(const TSpline& ts) {
  if (is_full_grid(ts)) return ts;
  const std::vector<NurbsPatch> patches = to_nurbs(ts);
  if (patches.size() != 1)
    throw InvalidInput("simplify: the target's domain is not a rectangle (" +
                       std::to_string(patches.size()) +
                       " NURBS patches); simplify each patch on its own");
  const NurbsPatch& p = patches.front();
  // A polynomial T-spline's NURBS is polynomial: weights 1 exactly, not to the conversion's
  // rounding.
  const bool polynomial =
      std::all_of(ts.weights().begin(), ts.weights().end(), [](double w) { return w == 1; });
  return tspline_from_tensor_grid(
      {p.nu, p.nv, p.points, polynomial ? std::vector<double>{} : p.weights, p.u_knots, p.v_knots});
}

// Distinct knot values strictly inside (lo, hi).
std::vector<double> interior_values(std::vector<double> v, double lo, double hi) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  std::vector<double> out;
  for (double x : v)
    if (x > lo && x < hi) out.push_back(x);
  return out;
}

// The value of `values` strictly inside (lo, hi) nearest the middle, and how many lie inside.
std::pair<double, std::size_t> split_value(const std::vector<double>& values, double lo,
                                           double hi) {
  const auto b = std::upper_bound(values.begin(), values.end(), lo);
  const auto e = std::lower_bound(values.begin(), values.end(), hi);
  double best = 0, mid = 0.5 * (lo + hi), dist = std::numeric_limits<double>::infinity();
  for (auto it = b; it != e; ++it)
    if (std::abs(*it - mid) < dist) {
      dist = std::abs(*it - mid);
      best = *it;
    }
  return {best, static_cast<std::size_t>(e > b ? e - b : 0)};
}

}  // namespace

std::string check_simplify(const TSpline& target, const SimplifyOptions& o) {
  if (!(o.tolerance >= 0) || !std::isfinite(o.tolerance))
    return "the tolerance must be a finite length >= 0";
  if (!(o.fairness >= 0) || !std::isfinite(o.fairness)) return "the fairness weight must be >= 0";
  if (o.max_rounds < 1) return "max_rounds must be at least 1";
  if (target.n_control_points() == 0) return "the target has no control points";
  if (target.mesh().has_star_points())
    return "the target has star points; simplification needs a rectangular parameter domain";
  return {};
}

TSpline simplify(const TSpline& target_in, const SimplifyOptions& o, SimplifyReport* report) {
  if (const std::string why = check_simplify(target_in, o); !why.empty())
    throw InvalidInput("simplify: " + why);
  const TSpline target = tensor_target(target_in);
  const ParamBox dom = DirectEvaluator(target).bounds();
  const Parameterization& tpar = target.parameterization();
  const std::size_t nt = target.n_control_points();
  std::vector<double> sv, tv;
  for (std::size_t v = 0; v < nt; ++v) {
    sv.push_back(tpar.param(VertexId(v)).s);
    tv.push_back(tpar.param(VertexId(v)).t);
  }
  const std::vector<double> s_values = interior_values(sv, dom.s0, dom.s1);
  const std::vector<double> t_values = interior_values(tv, dom.t0, dom.t1);
  // The target's control points (homogeneous) and where each one acts: its Greville abscissae.
  Eigen::MatrixXd P(static_cast<Eigen::Index>(nt), 4);
  std::vector<Param> greville(nt);
  bool polynomial = true;
  for (std::size_t j = 0; j < nt; ++j) {
    const HPoint h = target.hpoint(VertexId(j));
    P.row(static_cast<Eigen::Index>(j)) << h.x, h.y, h.z, h.w;
    polynomial &= target.weight(VertexId(j)) == 1;
    const LocalKnots& lk = target.local_knots()[j];
    greville[j] = {(lk.s[1] + lk.s[2] + lk.s[3]) / 3, (lk.t[1] + lk.t[2] + lk.t[3]) / 3};
  }

  TSpline fit = fit_detail::start_patch(target, dom, o.keep_repeated_knots ? 2 : 0);
  SimplifyReport rep;
  // Boundaries: each side of the target simplified on its own, then held (ops/boundary.h), so a
  // side two targets share is the same curve in both fits.
  fit_detail::HeldSides held;
  if (o.keep_boundary) {
    for (std::size_t k = 0; k < kSides.size(); ++k) {
      CurveSimplifyReport cr;
      held[k] = simplify_curve(
          boundary_curve(target, kSides[k]),
          {.tolerance = o.tolerance, .keep_repeated_knots = o.keep_repeated_knots}, &cr);
      rep.boundary_residual = std::max(rep.boundary_residual, cr.max_residual);
    }
    fit = fit_detail::with_boundary_knots(std::move(fit), held, dom, o.analysis_suitable);
  }

  rep.target_points = nt;
  rep.residual_bounds_deviation = polynomial;
  std::vector<double> residual(nt);
  for (int round = 1; round <= o.max_rounds; ++round) {
    const RefineOntoResult r = refine_onto(fit, target);
    if (!r.nested)
      throw InvalidModel(
          "simplify: the fit's knot lines are not nested in the target's (" +
          (r.problems.empty() ? std::string("no reason given") : r.problems.front()) + ")");
    const Eigen::SparseMatrix<double> M = r.matrix;  // target x fit
    Eigen::SparseMatrix<double> N = M.transpose() * M;
    if (o.fairness > 0) fit_detail::add_fairness(N, fit_detail::membrane(fit), o.fairness);
    Eigen::MatrixXd X = fit_detail::solve_held(N, Eigen::MatrixXd(M.transpose() * P),
                                               fit_detail::held_points(fit, held), "simplify");
    // A polynomial target's weight column is the constant 1, which the fit's space holds (its
    // functions sum to one): keep the fit polynomial exactly rather than to rounding.
    if (polynomial) X.col(3).setOnes();
    for (std::size_t v = 0; v < fit.n_control_points(); ++v) {
      const auto i = static_cast<Eigen::Index>(v);
      const double w = X(i, 3);
      if (!(w > 0))
        throw InvalidModel("simplify: a fitted weight is not positive (" + std::to_string(w) +
                           "); the target's weights vary too much for this fit");
      fit.set_weight(VertexId(v), w);
      fit.set_point(VertexId(v), {X(i, 0) / w, X(i, 1) / w, X(i, 2) / w});
    }
    const Eigen::MatrixXd MX = M * X;
    double worst = 0;
    for (std::size_t j = 0; j < nt; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      // Cartesian residual of the refined fit's point against the target's.
      const double w = MX(i, 3);
      const double dx = MX(i, 0) / w - P(i, 0) / P(i, 3);
      const double dy = MX(i, 1) / w - P(i, 1) / P(i, 3);
      const double dz = MX(i, 2) / w - P(i, 2) / P(i, 3);
      residual[j] = std::sqrt(dx * dx + dy * dy + dz * dz);
      worst = std::max(worst, residual[j]);
    }
    rep.rounds = round;
    rep.history.push_back({fit.n_control_points(), worst});
    rep.max_residual = worst;
    if (o.progress) o.progress(round, fit.n_control_points(), worst);
    if (worst <= o.tolerance) {
      rep.converged = true;
      break;
    }
    if (round == o.max_rounds) break;

    // Faces holding a residual above the tolerance, split at the target knot nearest the middle.
    // Only the worst faces each round: least squares is global, so a split near the largest
    // residuals often brings smaller ones elsewhere within the tolerance without splitting there.
    // Faces at the target's resolution cannot split; then every face above the tolerance may.
    const std::vector<ParamBox> boxes = fit_detail::face_boxes(fit);
    auto lines_above = [&](double split_above) {
      const std::vector<bool> bad =
          fit_detail::boxes_holding(boxes, dom, greville, residual, split_above);
      std::vector<KnotLine> out;
      for (std::size_t f = 0; f < boxes.size(); ++f) {
        if (!bad[f]) continue;
        const ParamBox& b = boxes[f];
        const auto [s, ns] = split_value(s_values, b.s0, b.s1);
        const auto [t, nt_in] = split_value(t_values, b.t0, b.t1);
        if (ns == 0 && nt_in == 0) continue;  // already at the target's resolution here
        const bool along_s = ns > nt_in || (ns == nt_in && b.width() / (dom.s1 - dom.s0) >=
                                                               b.height() / (dom.t1 - dom.t0));
        out.push_back(along_s ? KnotLine{true, s, b.t0, b.t1} : KnotLine{false, t, b.s0, b.s1});
      }
      return out;
    };
    std::vector<KnotLine> lines = lines_above(std::max(o.tolerance, o.split_fraction * worst));
    if (lines.empty()) lines = lines_above(o.tolerance);
    if (lines.empty()) break;
    TSpline next = refine(fit, lines, {.analysis_suitable = o.analysis_suitable});
    if (o.max_points > 0 && next.n_control_points() > o.max_points) break;
    fit = std::move(next);
  }
  rep.control_points = fit.n_control_points();

  // The two surfaces at the same parameters: a 4 x 4 grid per target element and its edges.
  {
    const DirectEvaluator ef(fit), et(target);
    std::vector<double> ss = s_values, ts = t_values;
    ss.insert(ss.begin(), dom.s0);
    ss.push_back(dom.s1);
    ts.insert(ts.begin(), dom.t0);
    ts.push_back(dom.t1);
    auto grid = [](const std::vector<double>& k) {
      std::vector<double> out;
      for (std::size_t i = 0; i + 1 < k.size(); ++i)
        for (int q = 0; q < 4; ++q) out.push_back(k[i] + (k[i + 1] - k[i]) * q / 4.0);
      out.push_back(k.back());
      return out;
    };
    double sum = 0;
    for (double t : grid(ts))
      for (double s : grid(ss)) {
        const double d = distance(ef.point({s, t}), et.point({s, t}));
        rep.max_deviation = std::max(rep.max_deviation, d);
        sum += d * d;
        ++rep.samples;
      }
    rep.rms_deviation = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(rep.samples, 1)));
  }
  if (report) *report = rep;
  return fit;
}

}  // namespace loftsman
