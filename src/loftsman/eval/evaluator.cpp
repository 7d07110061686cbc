#include "loftsman/eval/evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "loftsman/basis/bspline.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/validate.h"

namespace loftsman {
namespace {

std::string fmt(double x) {
  return format_g(x, 10);
}

Side side_for(Approach a, bool below_by_default) {
  if (a == Approach::kFromBelow) return Side::kBelow;
  if (a == Approach::kFromAbove) return Side::kAbove;
  return below_by_default ? Side::kBelow : Side::kAbove;
}

}  // namespace

int DirectEvaluator::Grid::cell(double v, double v0, double d, int n) const {
  const int c = static_cast<int>(std::floor((v - v0) / d));
  return std::clamp(c, 0, n - 1);
}

const std::vector<std::uint32_t>& DirectEvaluator::Grid::at(Param p) const {
  return cells[static_cast<std::size_t>(cell(p.s, s0, ds, ns) + ns * cell(p.t, t0, dt, nt))];
}

DirectEvaluator::DirectEvaluator(const TSpline& ts) : ts_(&ts) {
  const TMesh& m = ts.mesh();
  require_evaluable(ts);
  knots_ = ts.local_knots();
  const Parameterization& par = ts.parameterization();
  hpoints_.resize(m.n_vertices());
  for (std::size_t i = 0; i < m.n_vertices(); ++i) hpoints_[i] = ts.hpoint(VertexId(i));

  for (std::size_t f = 0; f < par.face_box.size(); ++f)
    if (par.face_in_domain[f]) face_boxes_.push_back(par.face_box[f]);
  bounds_ = par.domain;
  if (face_boxes_.empty())
    throw InvalidModel("the surface has no face of positive area in parameter space");

  // Bucket grids over the domain: about one face per cell.
  auto setup = [&](Grid& g) {
    const int n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(face_boxes_.size()))));
    g.ns = g.nt = std::min(n, 512);
    g.s0 = bounds_.s0;
    g.t0 = bounds_.t0;
    g.ds = bounds_.width() / g.ns;
    g.dt = bounds_.height() / g.nt;
    g.cells.assign(static_cast<std::size_t>(g.ns * g.nt), {});
  };
  auto insert = [](Grid& g, const ParamBox& b, std::uint32_t id) {
    const int i0 = g.cell(b.s0, g.s0, g.ds, g.ns), i1 = g.cell(b.s1, g.s0, g.ds, g.ns);
    const int j0 = g.cell(b.t0, g.t0, g.dt, g.nt), j1 = g.cell(b.t1, g.t0, g.dt, g.nt);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) g.cells[static_cast<std::size_t>(i + g.ns * j)].push_back(id);
  };
  setup(face_grid_);
  setup(support_grid_);
  for (std::size_t f = 0; f < face_boxes_.size(); ++f)
    insert(face_grid_, face_boxes_[f], static_cast<std::uint32_t>(f));
  for (std::size_t v = 0; v < knots_.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    const ParamBox sup = knots_[v].support();
    if (sup.s1 < bounds_.s0 || sup.s0 > bounds_.s1 || sup.t1 < bounds_.t0 || sup.t0 > bounds_.t1)
      continue;
    insert(support_grid_, sup, static_cast<std::uint32_t>(v));
  }
}

FaceId DirectEvaluator::find_face(Param p) const {
  p = bounds_.snap_in(p, tol::kKnotRelative);
  int best = -1, best_score = -1;
  for (std::uint32_t f : face_grid_.at(p)) {
    const ParamBox& b = face_boxes_[f];
    if (!b.contains(p)) continue;
    const int score = (p.s < b.s1 ? 2 : 0) + (p.t < b.t1 ? 1 : 0);
    if (score > best_score) {
      best = static_cast<int>(f);
      best_score = score;
    }
  }
  return best < 0 ? FaceId() : FaceId(best);
}

bool DirectEvaluator::in_domain(Param p) const {
  return find_face(p).is_valid();
}

HomogeneousJet DirectEvaluator::homogeneous(Param p, const EvalOptions& opt) const {
  p = bounds_.snap_in(p, tol::kKnotRelative);
  const FaceId f = find_face(p);
  if (!f.is_valid())
    throw InvalidInput("parameter (" + fmt(p.s) + ", " + fmt(p.t) +
                       ") is outside the surface's domain [" + fmt(bounds_.s0) + ", " +
                       fmt(bounds_.s1) + "] x [" + fmt(bounds_.t0) + ", " + fmt(bounds_.t1) + "]");
  const ParamBox& b = face_boxes_[f.idx()];
  const Side ss = side_for(opt.s_side, !(p.s < b.s1));
  const Side st = side_for(opt.t_side, !(p.t < b.t1));
  auto outside = [&](const char* what, double at) {
    throw InvalidInput(
        std::string("there is no surface ") + what + " = " + fmt(at) +
        " (the edge of the domain); approach it from inside, or use Approach::kAuto");
  };
  if (opt.s_side == Approach::kFromBelow && p.s == bounds_.s0) outside("below s", p.s);
  if (opt.s_side == Approach::kFromAbove && p.s == bounds_.s1) outside("above s", p.s);
  if (opt.t_side == Approach::kFromBelow && p.t == bounds_.t0) outside("below t", p.t);
  if (opt.t_side == Approach::kFromAbove && p.t == bounds_.t1) outside("above t", p.t);
  HomogeneousJet h{};
  for (std::uint32_t v : support_grid_.at(p)) {
    const LocalKnots& k = knots_[v];
    if (!k.support().contains(p)) continue;
    const Jet1 a = cubic_basis(k.s, p.s, ss);
    if (a.f == 0 && a.d1 == 0 && a.d2 == 0) continue;
    const Jet1 c = cubic_basis(k.t, p.t, st);
    if (c.f == 0 && c.d1 == 0 && c.d2 == 0) continue;
    const HPoint& P = hpoints_[v];
    h.d[0] += P * (a.f * c.f);
    h.d[1] += P * (a.d1 * c.f);
    h.d[2] += P * (a.f * c.d1);
    h.d[3] += P * (a.d2 * c.f);
    h.d[4] += P * (a.d1 * c.d1);
    h.d[5] += P * (a.f * c.d2);
  }
  return h;
}

SurfaceDerivatives DirectEvaluator::derivatives(Param p, const EvalOptions& opt) const {
  const HomogeneousJet h = homogeneous(p, opt);
  if (!(h.d[0].w > 0))
    throw InvalidInput("the surface is undefined at (" + fmt(p.s) + ", " + fmt(p.t) +
                       "): no blending function is positive there");
  return rational_derivatives(h);
}

Point3 DirectEvaluator::point(Param p, const EvalOptions& opt) const {
  return derivatives(p, opt).p;
}

SurfacePoint DirectEvaluator::evaluate(Param p, const EvalOptions& opt) const {
  return differential_geometry(derivatives(p, opt));
}

void DirectEvaluator::evaluate(std::span<const Param> params, std::span<SurfacePoint> out) const {
  if (out.size() != params.size())
    throw InvalidInput("evaluate: " + std::to_string(params.size()) + " parameters but room for " +
                       std::to_string(out.size()) + " results");
  for (std::size_t i = 0; i < params.size(); ++i) out[i] = evaluate(params[i]);
}

std::vector<std::pair<VertexId, double>> DirectEvaluator::basis_at(Param p,
                                                                   const EvalOptions& opt) const {
  const FaceId f = find_face(p);
  if (!f.is_valid())
    throw InvalidInput("parameter (" + fmt(p.s) + ", " + fmt(p.t) + ") is outside the domain");
  const ParamBox& b = face_boxes_[f.idx()];
  const Side ss = side_for(opt.s_side, !(p.s < b.s1));
  const Side st = side_for(opt.t_side, !(p.t < b.t1));
  std::vector<std::pair<VertexId, double>> out;
  for (std::uint32_t v : support_grid_.at(p)) {
    const LocalKnots& k = knots_[v];
    if (!k.support().contains(p)) continue;
    const double x = cubic_basis(k.s, p.s, ss).f * cubic_basis(k.t, p.t, st).f;
    if (x != 0) out.push_back({VertexId(v), x});
  }
  return out;
}

double DirectEvaluator::basis_sum(Param p) const {
  double s = 0;
  for (auto& [v, x] : basis_at(p)) s += x;
  return s;
}

}  // namespace loftsman
