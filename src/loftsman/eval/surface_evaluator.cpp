#include "loftsman/eval/surface_evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"

namespace loftsman {
namespace {

// Homogeneous patch value and first derivatives (in the patch's own u, v) from Bernstein tables.
struct Hom1 {
  double x, y, z, w, xu, yu, zu, wu, xv, yv, zv, wv;
};

inline Hom1 patch_d1(const std::array<HPoint, 16>& q, const double* bu, const double* du,
                     const double* bv, const double* dv) {
  Hom1 r{};
  for (int j = 0; j < 4; ++j) {
    // Row j contracted along u first.
    double px = 0, py = 0, pz = 0, pw = 0, ux = 0, uy = 0, uz = 0, uw = 0;
    for (int i = 0; i < 4; ++i) {
      const HPoint& h = q[i + 4 * j];
      px += bu[i] * h.x;
      py += bu[i] * h.y;
      pz += bu[i] * h.z;
      pw += bu[i] * h.w;
      ux += du[i] * h.x;
      uy += du[i] * h.y;
      uz += du[i] * h.z;
      uw += du[i] * h.w;
    }
    r.x += bv[j] * px;
    r.y += bv[j] * py;
    r.z += bv[j] * pz;
    r.w += bv[j] * pw;
    r.xu += bv[j] * ux;
    r.yu += bv[j] * uy;
    r.zu += bv[j] * uz;
    r.wu += bv[j] * uw;
    r.xv += dv[j] * px;
    r.yv += dv[j] * py;
    r.zv += dv[j] * pz;
    r.wv += dv[j] * pw;
  }
  return r;
}

// inv_hs, inv_ht: 1 / the element's width and height (d/ds = d/du / hs).
inline PointNormal to_point_normal(const Hom1& h, double inv_hs, double inv_ht, bool polynomial) {
  Point3 p(h.x, h.y, h.z);
  Vec3 ss(h.xu, h.yu, h.zu), st(h.xv, h.yv, h.zv);
  if (!polynomial) {
    // S_s = (A_u - W_u S) / (W hs); the common 1/W factor changes neither the normal's direction
    // nor the singularity test below, so it is skipped.
    const double iw = 1.0 / h.w;
    p = Point3(h.x * iw, h.y * iw, h.z * iw);
    ss = Vec3(h.xu - h.wu * p.x, h.yu - h.wu * p.y, h.zu - h.wu * p.z);
    st = Vec3(h.xv - h.wv * p.x, h.yv - h.wv * p.y, h.zv - h.wv * p.z);
  }
  ss *= inv_hs;
  st *= inv_ht;
  const Vec3 n = cross(ss, st);
  const double len2 = dot(n, n);
  const double m = tol::kSingularRelative * std::max(dot(ss, ss), dot(st, st));
  PointNormal out{p, {}};
  if (len2 > m * m) out.n = Normal3(n * (1.0 / std::sqrt(len2)));
  return out;
}

std::string fmt(double x) {
  return format_g(x, 10);
}

// A star-layer element's patch less its first point, o. Near a star point the D-patch's first
// derivatives vanish and the normal comes from small differences of Bezier points; taken from
// coordinates the size of the model they lose the digits the patch's own size keeps (measured on
// extruded surfaces: normals across element sides 50 times further apart, 9e-10 against 4e-12
// rad). Other elements are regular and are evaluated as stored.
bool shifted(const BezierMesh& mesh, std::uint32_t e, const BezierPatch& patch, BezierPatch& out,
             Point3& o) {
  if (mesh.operator_kind(e) != OperatorKind::kDense) return false;
  o = patch[0].project();
  for (std::size_t i = 0; i < 16; ++i) {
    const HPoint& h = patch[i];
    out[i] = {h.x - h.w * o.x, h.y - h.w * o.y, h.z - h.w * o.z, h.w};
  }
  return true;
}

}  // namespace

BezierElement SurfaceEvaluator::element(const SurfaceLocation& l) const {
  if (l.element >= mesh_->n_elements())
    throw InvalidInput("element " + std::to_string(l.element) +
                       " does not exist: the surface has " + std::to_string(mesh_->n_elements()) +
                       " Bezier elements");
  return mesh_->element(l.element);
}

void SurfaceEvaluator::outside(Param p) const {
  const ParamBox b = mesh_->bounds();
  throw InvalidInput("parameter (" + fmt(p.s) + ", " + fmt(p.t) +
                     ") is outside the surface's domain [" + fmt(b.s0) + ", " + fmt(b.s1) +
                     "] x [" + fmt(b.t0) + ", " + fmt(b.t1) + "]");
}

SurfaceLocation SurfaceEvaluator::locate(Param p) const {
  const auto l = mesh_->locate(p);
  if (!l) outside(p);
  return *l;
}

HomogeneousJet SurfaceEvaluator::homogeneous(const SurfaceLocation& l) const {
  const BezierElement el = element(l);
  const double hs = el.length_u, ht = el.length_v;
  const Bernstein3 bu = bernstein3(l.u), bv = bernstein3(l.v);
  BezierPatch local;
  Point3 o;
  const bool shift = shifted(*mesh_, l.element, el.patch, local, o);
  const BezierPatch& patch = shift ? local : el.patch;
  HomogeneousJet h{};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const HPoint& q = patch[i + 4 * j];
      h.d[0] += q * (bu.b[i] * bv.b[j]);
      h.d[1] += q * (bu.d1[i] * bv.b[j] / hs);
      h.d[2] += q * (bu.b[i] * bv.d1[j] / ht);
      h.d[3] += q * (bu.d2[i] * bv.b[j] / (hs * hs));
      h.d[4] += q * (bu.d1[i] * bv.d1[j] / (hs * ht));
      h.d[5] += q * (bu.b[i] * bv.d2[j] / (ht * ht));
    }
  if (shift)  // back to the model's coordinates: (w P) = (w (P - o)) + w o, in every derivative
    for (HPoint& d : h.d) {
      d.x += d.w * o.x;
      d.y += d.w * o.y;
      d.z += d.w * o.z;
    }
  return h;
}

SurfaceDerivatives SurfaceEvaluator::derivatives(const SurfaceLocation& l) const {
  const HomogeneousJet h = homogeneous(l);
  if (!(h.d[0].w > 0))
    throw InvalidInput("the surface is undefined at (" + fmt(l.u) + ", " + fmt(l.v) +
                       ") of element " + std::to_string(l.element) + ": weight sum " +
                       fmt(h.d[0].w));
  return rational_derivatives(h);
}

Point3 SurfaceEvaluator::point(const SurfaceLocation& l) const {
  const BezierElement el = element(l);
  const Bernstein3 bu = bernstein3(l.u), bv = bernstein3(l.v);
  HPoint h{};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) h += el.patch[i + 4 * j] * (bu.b[i] * bv.b[j]);
  return h.project();
}

PointNormal SurfaceEvaluator::point_normal(const SurfaceLocation& l) const {
  const BezierElement el = element(l);
  double bu[4], du[4], bv[4], dv[4];
  bernstein_d1(l.u, bu, du);
  bernstein_d1(l.v, bv, dv);
  BezierPatch local;
  Point3 o;
  const bool shift = shifted(*mesh_, l.element, el.patch, local, o);
  PointNormal out = to_point_normal(patch_d1(shift ? local : el.patch, bu, du, bv, dv),
                                    1.0 / el.length_u, 1.0 / el.length_v, el.polynomial);
  if (shift) out.p = out.p + o.as_vec();
  if (out.n.x == 0 && out.n.y == 0 && out.n.z == 0) out.n = evaluate(l).normal;  // singular
  return out;
}

SurfacePoint SurfaceEvaluator::evaluate(const SurfaceLocation& l) const {
  // A singular point's normal is its limit from inside the element (at a corner, along the
  // diagonal).
  return differential_geometry(derivatives(l), {l.u < 0.5 ? 1.0 : -1.0, l.v < 0.5 ? 1.0 : -1.0});
}

HomogeneousJet SurfaceEvaluator::homogeneous(Param p) const {
  return homogeneous(locate(p));
}

SurfaceDerivatives SurfaceEvaluator::derivatives(Param p) const {
  const HomogeneousJet h = homogeneous(p);
  if (!(h.d[0].w > 0))
    throw InvalidInput("the surface is undefined at (" + fmt(p.s) + ", " + fmt(p.t) +
                       "): weight sum " + fmt(h.d[0].w));
  return rational_derivatives(h);
}

Point3 SurfaceEvaluator::point(Param p) const {
  return point(locate(p));
}

PointNormal SurfaceEvaluator::point_normal(Param p) const {
  // The hot path of scattered evaluation: the chart's element and its patch directly, without
  // forming the location.
  const std::int64_t e = mesh_->find(p);
  if (e < 0) outside(p);
  const BezierElement el = mesh_->element(static_cast<std::size_t>(e));
  const double ih = 1.0 / el.length_u, iv = 1.0 / el.length_v;
  double bu[4], du[4], bv[4], dv[4];
  bernstein_d1((p.s - el.box.s0) * ih, bu, du);
  bernstein_d1((p.t - el.box.t0) * iv, bv, dv);
  return to_point_normal(patch_d1(el.patch, bu, du, bv, dv), ih, iv, el.polynomial);
}

SurfacePoint SurfaceEvaluator::evaluate(Param p) const {
  return differential_geometry(derivatives(p));
}

void SurfaceEvaluator::evaluate(std::span<const Param> params, std::span<SurfacePoint> out) const {
  if (out.size() != params.size())
    throw InvalidInput("evaluate: output size differs from the number of parameters");
  for (std::size_t i = 0; i < params.size(); ++i) out[i] = evaluate(params[i]);
}

void SurfaceEvaluator::point_normal(std::span<const Param> params,
                                    std::span<PointNormal> out) const {
  if (out.size() != params.size())
    throw InvalidInput("point_normal: output size differs from the number of parameters");
  for (std::size_t i = 0; i < params.size(); ++i) out[i] = point_normal(params[i]);
}

void SurfaceEvaluator::point_normal_grid(std::span<const double> s, std::span<const double> t,
                                         std::span<PointNormal> out) const {
  if (out.size() != s.size() * t.size())
    throw InvalidInput("point_normal_grid: output size must be s.size() * t.size()");
  // The tensor structure: per grid row, each element it crosses is contracted along t once (four
  // homogeneous curve points for the value and four for the t-derivative), then every grid
  // column inside that element costs one cubic in s.
  const ParamBox b = mesh_->bounds();
  std::vector<int> col(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) col[i] = mesh_->s_locator().span(s[i]);
  for (std::size_t j = 0; j < t.size(); ++j) {
    const int row = mesh_->t_locator().span(t[j]);
    const bool t_in = t[j] >= b.t0 && t[j] <= b.t1;
    std::int32_t cur = -1;
    HPoint C[4], D[4];
    double inv_w = 0, inv_h = 0, s0 = 0;
    bool poly = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::int32_t e =
          t_in && s[i] >= b.s0 && s[i] <= b.s1
              ? mesh_->cell_element(static_cast<std::size_t>(col[i]), static_cast<std::size_t>(row))
              : -1;
      if (e < 0) {  // outside, or a boundary case of a non-rectangular domain: the general path
        out[i + s.size() * j] = point_normal(Param{s[i], t[j]});
        cur = -1;
        continue;
      }
      if (e != cur) {
        const BezierElement& el = mesh_->element(static_cast<std::size_t>(e));
        inv_w = 1.0 / el.box.width();
        inv_h = 1.0 / el.box.height();
        s0 = el.box.s0;
        poly = el.polynomial;
        double bv[4], dv[4];
        bernstein_d1((t[j] - el.box.t0) * inv_h, bv, dv);
        for (int k = 0; k < 4; ++k) {
          C[k] = el.patch[k] * bv[0] + el.patch[k + 4] * bv[1] + el.patch[k + 8] * bv[2] +
                 el.patch[k + 12] * bv[3];
          D[k] = el.patch[k] * dv[0] + el.patch[k + 4] * dv[1] + el.patch[k + 8] * dv[2] +
                 el.patch[k + 12] * dv[3];
        }
        cur = e;
      }
      double bu[4], du[4];
      bernstein_d1((s[i] - s0) * inv_w, bu, du);
      Hom1 h;
      h.x = bu[0] * C[0].x + bu[1] * C[1].x + bu[2] * C[2].x + bu[3] * C[3].x;
      h.y = bu[0] * C[0].y + bu[1] * C[1].y + bu[2] * C[2].y + bu[3] * C[3].y;
      h.z = bu[0] * C[0].z + bu[1] * C[1].z + bu[2] * C[2].z + bu[3] * C[3].z;
      h.w = bu[0] * C[0].w + bu[1] * C[1].w + bu[2] * C[2].w + bu[3] * C[3].w;
      h.xu = du[0] * C[0].x + du[1] * C[1].x + du[2] * C[2].x + du[3] * C[3].x;
      h.yu = du[0] * C[0].y + du[1] * C[1].y + du[2] * C[2].y + du[3] * C[3].y;
      h.zu = du[0] * C[0].z + du[1] * C[1].z + du[2] * C[2].z + du[3] * C[3].z;
      h.wu = du[0] * C[0].w + du[1] * C[1].w + du[2] * C[2].w + du[3] * C[3].w;
      h.xv = bu[0] * D[0].x + bu[1] * D[1].x + bu[2] * D[2].x + bu[3] * D[3].x;
      h.yv = bu[0] * D[0].y + bu[1] * D[1].y + bu[2] * D[2].y + bu[3] * D[3].y;
      h.zv = bu[0] * D[0].z + bu[1] * D[1].z + bu[2] * D[2].z + bu[3] * D[3].z;
      h.wv = bu[0] * D[0].w + bu[1] * D[1].w + bu[2] * D[2].w + bu[3] * D[3].w;
      out[i + s.size() * j] = to_point_normal(h, inv_w, inv_h, poly);
    }
  }
}

}  // namespace loftsman
