#include "loftsman/ops/fit_points.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/eval/closest_point.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/boundary.h"
#include "loftsman/ops/curve_fit.h"
#include "loftsman/ops/fit_common.h"
#include "loftsman/ops/refine.h"

namespace loftsman {
namespace {

// The sides fitted to the target's own boundary points (a mesh's outline), by their foot points
// on the base: each point goes to the side its parameters are nearest (points farther than 5 %
// of the domain from every side, on a hole's edge, to none); each corner to the point nearest
// it; each side's points, in order along it between its two corners, are fitted by a curve
// (ops/curve_fit.h: end points exact, so neighbouring sides share their corner) whose knots are
// mapped onto the side's parameter range.
fit_detail::HeldSides sides_from_points(std::span<const Point3> points,
                                        const std::vector<Param>& uv,
                                        const std::vector<std::size_t>& boundary,
                                        const ParamBox& dom, double tolerance) {
  auto normalized = [&](Param p) {
    return Param{(p.s - dom.s0) / dom.width(), (p.t - dom.t0) / dom.height()};
  };
  // Corners in the order (s0 t0), (s1 t0), (s0 t1), (s1 t1).
  const std::array<Param, 4> corner_at{Param{0, 0}, Param{1, 0}, Param{0, 1}, Param{1, 1}};
  std::array<std::size_t, 4> corner{};
  std::array<double, 4> corner_d;
  corner_d.fill(std::numeric_limits<double>::infinity());
  std::array<std::vector<std::pair<double, std::size_t>>, 4> on_side;
  for (std::size_t b : boundary) {
    const Param q = normalized(uv[b]);
    for (std::size_t c = 0; c < 4; ++c) {
      const double d = std::hypot(q.s - corner_at[c].s, q.t - corner_at[c].t);
      if (d < corner_d[c]) corner_d[c] = d, corner[c] = b;
    }
    const std::array<double, 4> d{q.s, 1 - q.s, q.t, 1 - q.t};  // kSides order
    const auto k = static_cast<std::size_t>(std::min_element(d.begin(), d.end()) - d.begin());
    if (d[k] <= 0.05) on_side[k].push_back({k < 2 ? q.t : q.s, b});
  }
  // Each side's corners, first and last along it (kSides order).
  const std::array<std::array<std::size_t, 2>, 4> ends{{{0, 2}, {1, 3}, {0, 1}, {2, 3}}};
  fit_detail::HeldSides held;
  for (std::size_t k = 0; k < 4; ++k) {
    std::sort(on_side[k].begin(), on_side[k].end());
    const std::size_t first = corner[ends[k][0]], last = corner[ends[k][1]];
    // In order along the side at the base's parameters (normalized: corners at 0 and 1), so the
    // side follows the base's parameterization as the interior does.
    std::vector<Point3> pts{points[first]};
    std::vector<double> along{0};
    for (const auto& [x, b] : on_side[k])
      if (b != first && b != last && x > along.back() && x < 1) {
        pts.push_back(points[b]);
        along.push_back(x);
      }
    pts.push_back(points[last]);
    along.push_back(1);
    const CurveFitOptions co{.tolerance = tolerance, .fairness = 1e-4, .params = along};
    if (!check_fit_curve(pts, co).empty()) continue;  // a collapsed side, one point: left free
    CurveFitReport cr;
    BSplineCurve c = fit_curve(pts, co, &cr);
    if (!cr.converged)
      throw InvalidInput(std::string("fit_points: the boundary points on ") + to_string(kSides[k]) +
                         " do not fit a curve within the tolerance (" +
                         format_g(cr.max_deviation, 4) + "); fit without keeping the boundary");
    const double a = k < 2 ? dom.t0 : dom.s0, b = k < 2 ? dom.t1 : dom.s1;
    for (double& x : c.knots) x = x == 0 ? a : x == 1 ? b : a + (b - a) * x;
    held[k] = std::move(c);
  }
  return held;
}

}  // namespace

TSpline plane_base(std::span<const Point3> points) {
  if (points.size() < 3) throw InvalidInput("plane_base: needs at least 3 points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point3& p : points) mean += Eigen::Vector3d(p.x, p.y, p.z);
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point3& p : points) {
    const Eigen::Vector3d r = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    cov += r * r.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d e1 = eig.eigenvectors().col(2), e2 = eig.eigenvectors().col(1);
  double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
  for (const Point3& p : points) {
    const Eigen::Vector3d r = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    lo1 = std::min(lo1, r.dot(e1));
    hi1 = std::max(hi1, r.dot(e1));
    lo2 = std::min(lo2, r.dot(e2));
    hi2 = std::max(hi2, r.dot(e2));
  }
  if (!(hi2 - lo2 > 0)) throw InvalidInput("plane_base: the points are collinear");
  const double m1 = 0.01 * (hi1 - lo1), m2 = 0.01 * (hi2 - lo2);
  lo1 -= m1, hi1 += m1, lo2 -= m2, hi2 += m2;
  TensorGrid g{4, 4, {}, {}, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 0, 1, 1, 1, 1}};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d q =
          mean + (lo1 + (hi1 - lo1) * i / 3.0) * e1 + (lo2 + (hi2 - lo2) * j / 3.0) * e2;
      g.points.push_back({q.x(), q.y(), q.z()});
    }
  return tspline_from_tensor_grid(g);
}

std::string check_fit_points(const TSpline& base, std::span<const Point3> points,
                             const PointFitOptions& o) {
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    return "the tolerance must be a finite length > 0";
  if (!(o.fairness > 0) || !std::isfinite(o.fairness))
    return "the fairness weight must be > 0 (it fixes control points no point reaches)";
  if (o.max_rounds < 1) return "max_rounds must be at least 1";
  if (points.size() < 16)
    return "at least 16 points are needed, not " + std::to_string(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    if (!std::isfinite(points[k].x) || !std::isfinite(points[k].y) || !std::isfinite(points[k].z))
      return "point " + std::to_string(k) + " is not finite";
  if (base.mesh().has_star_points()) return "the base surface has star points";
  if (!o.boundary_points.empty()) {
    if (std::any_of(o.hold_boundary.begin(), o.hold_boundary.end(),
                    [](double h) { return h >= 0; }))
      return "keep either the points' boundary or the base's sides, not both";
    if (o.boundary_points.size() < 8)
      return "at least 8 boundary points are needed to fit four sides, not " +
             std::to_string(o.boundary_points.size());
    for (std::size_t b : o.boundary_points)
      if (b >= points.size())
        return "boundary point " + std::to_string(b) + " is not one of the " +
               std::to_string(points.size()) + " points";
  }
  for (std::size_t k = 0; k < kSides.size(); ++k) {
    if (!(o.hold_boundary[k] < 0) &&
        !(o.hold_boundary[k] >= 0 && std::isfinite(o.hold_boundary[k])))
      return std::string("the boundary tolerance on ") + to_string(kSides[k]) +
             " must be a finite length >= 0 (or < 0 for a free side)";
    if (o.hold_boundary[k] < 0) continue;
    const std::string why = check_boundary_curve(base, kSides[k]);
    if (!why.empty()) return "cannot hold the base's boundary: " + why;
    const BSplineCurve c = boundary_curve(base, kSides[k]);
    if (!c.weights.empty())
      return std::string("the base's boundary on ") + to_string(kSides[k]) +
             " is rational; a point fit is polynomial and cannot hold it";
    for (std::size_t i = 5; i + 4 < c.knots.size(); ++i)
      if (o.hold_boundary[k] == 0 && c.knots[i] == c.knots[i - 1])
        return std::string("the base's boundary on ") + to_string(kSides[k]) +
               " has a repeated knot; hold it within a tolerance > 0 (the fit is C2 along it)";
  }
  return {};
}

TSpline fit_points(const TSpline& base, std::span<const Point3> points, const PointFitOptions& o,
                   PointFitReport* report) {
  if (const std::string why = check_fit_points(base, points, o); !why.empty())
    throw InvalidInput("fit_points: " + why);
  const std::size_t np = points.size();
  // Parameters: foot points on the base.
  // Each point's base normal there: the side of the surface the fit must face the same way.
  std::vector<Param> uv(np);
  std::vector<Vec3> base_normal(np);
  ParamBox dom;
  {
    const BezierMesh bm(base);
    const SurfaceEvaluator ev(bm);
    dom = bm.bounds();
    for (std::size_t k = 0; k < np; ++k) {
      uv[k] = closest_point(bm, ev, points[k]).uv;
      base_normal[k] = ev.point_normal(uv[k]).n.as_vec();
    }
  }
  const std::vector<Param> base_uv = uv;
  // (Not with the outline kept: a crease row meeting a side fitted to the points folded the fit
  // there, the demo hull's chine at its transom.)
  const bool creases = o.keep_creases && o.boundary_points.empty();
  TSpline fit = fit_detail::start_patch(base, dom, creases ? 3 : 0);
  fit_detail::HeldSides held;
  for (std::size_t k = 0; k < kSides.size(); ++k)
    if (o.hold_boundary[k] >= 0)
      held[k] = simplify_curve(boundary_curve(base, kSides[k]),
                               {.tolerance = o.hold_boundary[k], .keep_repeated_knots = false});
  if (!o.boundary_points.empty())
    held = sides_from_points(points, uv, o.boundary_points, dom, o.tolerance);
  fit = fit_detail::with_boundary_knots(std::move(fit), held, dom, o.analysis_suitable);
  Eigen::MatrixXd Q(static_cast<Eigen::Index>(np), 3);
  for (std::size_t k = 0; k < np; ++k)
    Q.row(static_cast<Eigen::Index>(k)) << points[k].x, points[k].y, points[k].z;

  PointFitReport rep;
  rep.points = np;
  std::vector<double> err(np, 0);
  for (int round = 1; round <= o.max_rounds; ++round) {
    // Least squares on the points at their parameters.
    {
      const BezierMesh fm(fit);
      std::vector<Eigen::Triplet<double>> at;
      std::vector<std::vector<std::array<double, 16>>> rows(fm.n_elements());
      for (std::size_t k = 0; k < np; ++k) {
        const std::int64_t e = fm.find(uv[k]);
        if (e < 0) throw InvalidModel("fit_points: a point's parameters left the domain");
        const auto ei = static_cast<std::size_t>(e);
        if (rows[ei].empty()) rows[ei] = fm.operator_rows(ei);
        const ParamBox& b = fm.boxes()[ei];
        double bu[4], du[4], bv[4], dv[4];
        bernstein_d1((uv[k].s - b.s0) / b.width(), bu, du);
        bernstein_d1((uv[k].t - b.t0) / b.height(), bv, dv);
        const auto fns = fm.functions(ei);
        for (std::size_t a = 0; a < fns.size(); ++a) {
          double v = 0;
          for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
              v += rows[ei][a][static_cast<std::size_t>(i + 4 * j)] * bu[i] * bv[j];
          if (v != 0) at.push_back({static_cast<int>(k), static_cast<int>(fns[a]), v});
        }
      }
      Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(np),
                                    static_cast<Eigen::Index>(fit.n_control_points()));
      A.setFromTriplets(at.begin(), at.end());
      Eigen::SparseMatrix<double> N = A.transpose() * A;
      fit_detail::add_fairness(N, fit_detail::membrane(fit), o.fairness);
      const Eigen::MatrixXd X = fit_detail::solve_held(
          N, Eigen::MatrixXd(A.transpose() * Q), fit_detail::held_points(fit, held), "fit_points");
      for (std::size_t v = 0; v < fit.n_control_points(); ++v) {
        const auto i = static_cast<Eigen::Index>(v);
        fit.set_point(VertexId(v), {X(i, 0), X(i, 1), X(i, 2)});
      }
    }
    // Parameter correction and the deviations: foot points on the new fit.
    double worst = 0, sum = 0;
    ParamBox fdom;  // the fit's domain: the base's to rounding (edges are sums of intervals)
    {
      const BezierMesh fm(fit);
      const SurfaceEvaluator ev(fm);
      fdom = fm.bounds();
      auto reversed = [&](const FootPoint& f, std::size_t k) {
        return dot(ev.point_normal(f.uv).n.as_vec(), base_normal[k]) < 0;
      };
      for (std::size_t k = 0; k < np; ++k) {
        FootPoint f = closest_point_from(ev, points[k], uv[k], o.correction_steps);
        // Beyond the tolerance a tracked foot point held against the domain's edge may be stuck
        // there (near a corner): a global search may find a nearer one.
        const bool at_edge =
            !(f.uv.s > fdom.s0 && f.uv.s < fdom.s1 && f.uv.t > fdom.t0 && f.uv.t < fdom.t1);
        if (f.distance > o.tolerance && at_edge)
          if (const FootPoint g = closest_point(fm, ev, points[k]); g.distance < f.distance) f = g;
        // A foot point where the fit faces away from the base lies on a sheet folded back over
        // the data (least squares on parameters that drifted out of order): the point goes back
        // to its base parameters (to the foot point tracked from them where the fit faces the
        // right way there), its deviation the distance there, until the fold is gone.
        if (reversed(f, k)) {
          const FootPoint g = closest_point_from(ev, points[k], base_uv[k], o.correction_steps);
          if (!reversed(g, k)) {
            f = g;
          } else {
            const Point3 at = ev.point(base_uv[k]);
            f = {base_uv[k], at, distance(at, points[k])};
          }
        }
        uv[k] = f.uv;
        err[k] = f.distance;
        worst = std::max(worst, f.distance);
        sum += f.distance * f.distance;
      }
    }
    rep.rounds = round;
    rep.max_deviation = worst;
    rep.rms_deviation = std::sqrt(sum / static_cast<double>(np));
    rep.history.push_back({fit.n_control_points(), worst});
    if (o.progress) o.progress(round, fit.n_control_points(), worst);
    if (worst <= o.tolerance) {
      rep.converged = true;
      break;
    }
    if (round == o.max_rounds) break;
    // Split the faces holding the worst points at their middle, across their longer side.
    const std::vector<ParamBox> boxes = fit_detail::face_boxes(fit);
    const std::vector<bool> bad = fit_detail::boxes_holding(
        boxes, fdom, uv, err, std::max(o.tolerance, o.split_fraction * worst));
    std::vector<KnotLine> lines;
    const double smallest = 1e-9 * std::max(dom.width(), dom.height());
    for (std::size_t f = 0; f < boxes.size(); ++f) {
      if (!bad[f]) continue;
      const ParamBox& b = boxes[f];
      const bool along_s = b.width() / dom.width() >= b.height() / dom.height();
      if ((along_s ? b.width() : b.height()) < smallest) continue;
      lines.push_back(along_s ? KnotLine{true, 0.5 * (b.s0 + b.s1), b.t0, b.t1}
                              : KnotLine{false, 0.5 * (b.t0 + b.t1), b.s0, b.s1});
    }
    if (lines.empty()) break;
    TSpline next = refine(fit, lines, {.analysis_suitable = o.analysis_suitable});
    if (o.max_points > 0 && next.n_control_points() > o.max_points) break;
    fit = std::move(next);
  }
  rep.control_points = fit.n_control_points();
  if (report) *report = rep;
  return fit;
}

}  // namespace loftsman
