#include "loftsman/hull/hydrostatics.h"

// wetted_integrals (hydrostatics.h): the quadrature of its method, every Bezier patch of the hull
// (and its mirror image when heeled) against one waterplane, plus the caps of its planar openings
// (opening_closure.h).

#include <algorithm>
#include <cmath>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/hull/opening_closure.h"
#include "loftsman/hull/patch_geometry.h"

namespace loftsman {
namespace {

using hydro_detail::PlaneCap;

struct Acc {
  double vol = 0, mzz = 0, area = 0, awp = 0, wxi = 0, weta = 0, wxixi = 0, wetaeta = 0, wxieta = 0;
  Vec3 mr, nsum;
  void operator+=(const Acc& o) {
    vol += o.vol;
    mzz += o.mzz;
    area += o.area;
    awp += o.awp;
    wxi += o.wxi;
    weta += o.weta;
    wxixi += o.wxixi;
    wetaeta += o.wetaeta;
    wxieta += o.wxieta;
    mr += o.mr;
    nsum += o.nsum;
  }
  // The same integrals over the mirror image (y -> -y) when the waterplane is symmetric (e.y = 0):
  // eta = +-y flips, zeta and xi do not.
  Acc mirrored() const {
    Acc m = *this;
    m.weta = -weta;
    m.wxieta = -wxieta;
    m.mr.y = -mr.y;
    m.nsum.y = -nsum.y;
    return m;
  }
};

// Integration of one surface (or its mirror image) against one waterplane.
class PatchIntegrator {
 public:
  PatchIntegrator(const Waterplane& w, const HydrostaticsOptions& o)
      : w_(w), o_(o), g_(gauss_legendre(o.gauss_points)), d_(dot(w.e, w.ref.as_vec())) {
    const std::size_t n = g_.x.size();
    bu_.resize(4 * n);
    du_.resize(4 * n);
    for (std::size_t k = 0; k < n; ++k) bernstein_d1(g_.x[k], &bu_[4 * k], &du_[4 * k]);
  }

  // The plane cap bounded by a chain of open-boundary pieces and straight segments through c (the
  // waterline, the centre line): by the divergence theorem on the cone from c, the flux of any
  // field through the cap is a line integral along the curved pieces only,
  //   int_cap f m dA = oint [int_0^1 f(c + tau (p - c)) tau dtau] (p - c) x dp,
  // the segments through c adding nothing ((p - c) x dp = 0 on them). The cap's boundary runs
  // opposite to the surface's, hence the minus sign. f is a polynomial of degree <= 2 in p, so
  // 3 points in tau are exact; along a polynomial curve the rule is exact with 6 points.
  void cap(const PlaneCap& pc, Acc& acc) {
    Acc a;
    acc_ = &a;
    const GaussRule& gt = gauss_legendre(3);
    const Point3& c = pc.apex;
    for (std::size_t k = 0; k < pc.edges.size(); ++k) {
      const double u0 = pc.spans[k][0], u1 = pc.spans[k][1];
      for (std::size_t i = 0; i < g_.x.size(); ++i) {
        const double u = u0 + (u1 - u0) * g_.x[i];
        const Point3 p = pc.edges[k].point(u);
        const Vec3 n = cross(p - c, pc.edges[k].derivative(u)) * (-(u1 - u0) * g_.w[i]);
        for (std::size_t j = 0; j < gt.x.size(); ++j)
          add_n(c + (p - c) * gt.x[j], n * (gt.w[j] * gt.x[j]));
      }
    }
    a.area = norm(a.nsum);  // the cap's area: its normal integral, all of one direction
    acc += a;
  }

  void patch(const BezierPatch& q, double sigma, Acc& acc) {
    sigma_ = sigma;
    acc_ = &acc;
    q_ = &q;
    const ScalarNet c = plane_net(q, w_.e, d_);
    const auto [mn, mx] = std::minmax_element(c.begin(), c.end());
    const int k = std::max(1, o_.subdivisions);
    if (*mx <= 0 && k == 1) return full_patch();
    if (*mn >= 0 && *mx > 0) return;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        const double u0 = double(a) / k, u1 = double(a + 1) / k, v0 = double(b) / k,
                     v1 = double(b + 1) / k;
        clip(k == 1 ? c : subdivide(c, u0, u1, v0, v1), u0, u1, v0, v1, 0);
      }
  }

 private:
  void add(const Point3& p, const Vec3& du, const Vec3& dv, double wt) {
    add_n(p, cross(du, dv) * (sigma_ * wt));
  }
  // One quadrature point: position p, outward normal times area weight n.
  void add_n(const Point3& p, const Vec3& n) {
    const Vec3 r = p - w_.ref;
    const double z = dot(w_.e, r), nz = dot(w_.e, n);
    const double xi = dot(w_.xi, r), eta = dot(w_.eta, r);
    Acc& a = *acc_;
    a.vol += z * nz;
    a.mr += r * (z * nz);
    a.mzz += 0.5 * z * z * nz;
    a.area += norm(n);
    a.awp -= nz;
    a.wxi -= xi * nz;
    a.weta -= eta * nz;
    a.wxixi -= xi * xi * nz;
    a.wetaeta -= eta * eta * nz;
    a.wxieta -= xi * eta * nz;
    a.nsum += n;
  }

  // The whole patch under water: the tensor rule with tabulated Bernstein values, contracting
  // along u once per Gauss abscissa (sum factorisation).
  void full_patch() {
    const BezierPatch& q = *q_;
    const std::size_t n = g_.x.size();
    HPoint r[64][4], ru[64][4];
    for (std::size_t k = 0; k < n; ++k)
      for (int j = 0; j < 4; ++j) {
        HPoint s{}, su{};
        for (int i = 0; i < 4; ++i) {
          const HPoint& h = q[static_cast<std::size_t>(i + 4 * j)];
          s += h * bu_[4 * k + static_cast<std::size_t>(i)];
          su += h * du_[4 * k + static_cast<std::size_t>(i)];
        }
        r[k][j] = s;
        ru[k][j] = su;
      }
    for (std::size_t l = 0; l < n; ++l) {
      const double* bv = &bu_[4 * l];
      const double* dv = &du_[4 * l];
      for (std::size_t k = 0; k < n; ++k) {
        HPoint a{}, au{}, av{};
        for (int j = 0; j < 4; ++j) {
          a += r[k][j] * bv[j];
          au += ru[k][j] * bv[j];
          av += r[k][j] * dv[j];
        }
        const double iw = 1.0 / a.w;
        const Point3 p{a.x * iw, a.y * iw, a.z * iw};
        const Vec3 su = Vec3(au.x - au.w * p.x, au.y - au.w * p.y, au.z - au.w * p.z) * iw;
        const Vec3 sv = Vec3(av.x - av.w * p.x, av.y - av.w * p.y, av.z - av.w * p.z) * iw;
        add(p, su, sv, g_.w[k] * g_.w[l]);
      }
    }
  }

  void box(double u0, double u1, double v0, double v1) {
    const std::size_t n = g_.x.size();
    const double hu = u1 - u0, hv = v1 - v0;
    for (std::size_t l = 0; l < n; ++l)
      for (std::size_t k = 0; k < n; ++k) {
        const PatchJet j = patch_jet(*q_, u0 + hu * g_.x[k], v0 + hv * g_.x[l]);
        add(j.p, j.du, j.dv, g_.w[k] * g_.w[l] * hu * hv);
      }
  }

  static bool monotone(const ScalarNet& c, bool along_v) {
    bool pos = true, neg = true;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 3; ++b) {
        const double d = along_v ? c[static_cast<std::size_t>(a + 4 * (b + 1))] -
                                       c[static_cast<std::size_t>(a + 4 * b)]
                                 : c[static_cast<std::size_t>(b + 1 + 4 * a)] -
                                       c[static_cast<std::size_t>(b + 4 * a)];
        pos &= d > 0;
        neg &= d < 0;
      }
    return pos || neg;
  }

  // c: the plane net on the sub-box [u0, u1] x [v0, v1] of the patch, in the sub-box's own
  // coordinates.
  void clip(const ScalarNet& c, double u0, double u1, double v0, double v1, int depth) {
    const auto [mn, mx] = std::minmax_element(c.begin(), c.end());
    if (*mx <= 0) return box(u0, u1, v0, v1);
    if (*mn >= 0) return;
    const bool mv = monotone(c, true), mu = !mv && monotone(c, false);
    if (!mv && !mu && depth < o_.max_depth) {
      const double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
      clip(subdivide(c, 0, 0.5, 0, 0.5), u0, um, v0, vm, depth + 1);
      clip(subdivide(c, 0.5, 1, 0, 0.5), um, u1, v0, vm, depth + 1);
      clip(subdivide(c, 0, 0.5, 0.5, 1), u0, um, vm, v1, depth + 1);
      clip(subdivide(c, 0.5, 1, 0.5, 1), um, u1, vm, v1, depth + 1);
      return;
    }
    graph(c, u0, u1, v0, v1, !mu);
  }

  // The waterline as a graph over the outer parameter (u when along_v): break the outer range
  // where the waterline meets the inner edges, then per outer Gauss abscissa integrate the inner
  // intervals below water between the exact roots.
  void graph(const ScalarNet& c, double u0, double u1, double v0, double v1, bool along_v) {
    std::array<double, 4> e0, e1;
    for (int k = 0; k < 4; ++k) {
      e0[static_cast<std::size_t>(k)] =
          along_v ? c[static_cast<std::size_t>(k)] : c[static_cast<std::size_t>(4 * k)];
      e1[static_cast<std::size_t>(k)] =
          along_v ? c[static_cast<std::size_t>(k + 12)] : c[static_cast<std::size_t>(3 + 4 * k)];
    }
    // Fixed arrays, not vectors: this runs for every patch the waterline crosses, and the inner
    // roots at every Gauss abscissa.
    std::array<double, 8> cuts{0.0, 1.0};
    std::size_t n_cuts = 2;
    for (double r : bernstein_roots(e0)) cuts[n_cuts++] = r;
    for (double r : bernstein_roots(e1)) cuts[n_cuts++] = r;
    for (std::size_t i = 1; i < n_cuts; ++i)  // insertion sort of at most 8
      for (std::size_t j = i; j > 0 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
    const std::size_t n = g_.x.size();
    const double hu = u1 - u0, hv = v1 - v0;
    for (std::size_t m = 0; m + 1 < n_cuts; ++m) {
      const double a = cuts[m], b = cuts[m + 1];
      if (!(b > a)) continue;
      for (std::size_t k = 0; k < n; ++k) {
        const double x = a + (b - a) * g_.x[k], wx = (b - a) * g_.w[k];
        const std::array<double, 4> inner = restrict_net(c, x, along_v);
        std::array<double, 5> ends{0.0};
        std::size_t n_ends = 1;
        for (double r : bernstein_roots(inner)) ends[n_ends++] = r;
        ends[n_ends++] = 1.0;
        for (std::size_t q = 0; q + 1 < n_ends; ++q) {
          const double p0 = ends[q], p1 = ends[q + 1];
          if (!(p1 > p0) || !(bernstein_value(inner, 0.5 * (p0 + p1)) < 0)) continue;
          for (std::size_t l = 0; l < n; ++l) {
            const double y = p0 + (p1 - p0) * g_.x[l], wy = (p1 - p0) * g_.w[l];
            const double u = along_v ? x : y, v = along_v ? y : x;
            const PatchJet j = patch_jet(*q_, u0 + hu * u, v0 + hv * v);
            add(j.p, j.du, j.dv, wx * wy * hu * hv);
          }
        }
      }
    }
  }

  Waterplane w_;
  const HydrostaticsOptions& o_;
  const GaussRule& g_;
  double d_;
  std::vector<double> bu_, du_;
  double sigma_ = 1;
  Acc* acc_ = nullptr;
  const BezierPatch* q_ = nullptr;
};

Acc integrate(const HullModel& hull, const Waterplane& w, const HydrostaticsOptions& o) {
  if (o.gauss_points < 1 || o.gauss_points > 64)
    throw InvalidInput("hydrostatics: gauss_points must be in [1, 64]");
  PatchIntegrator pi(w, o);
  Acc total, half;
  const bool mirror_by_symmetry = hull.symmetric() && w.e.y == 0;
  for (std::size_t i = 0; i < hull.n_surfaces(); ++i) {
    const BezierMesh& m = hull.mesh(i);
    const double sigma = hull.orientation(i);
    for (std::size_t e = 0; e < m.n_elements(); ++e) pi.patch(m.element(e).patch, sigma, half);
    if (hull.symmetric() && !mirror_by_symmetry) {
      // The mirror image y -> -y reverses ds x dt, so its outward sign flips.
      for (std::size_t e = 0; e < m.n_elements(); ++e) {
        BezierPatch q = m.element(e).patch;
        for (HPoint& h : q) h.y = -h.y;
        pi.patch(q, -sigma, half);
      }
    }
  }
  if (o.close_planar_openings && !hull.open_edges().empty())
    for (const PlaneCap& pc : hydro_detail::planar_opening_caps(hull, w, mirror_by_symmetry))
      pi.cap(pc, half);
  total += half;
  if (mirror_by_symmetry) total += half.mirrored();
  return total;
}

}  // namespace

WettedIntegrals wetted_integrals(const HullModel& hull, const Waterplane& w,
                                 const HydrostaticsOptions& o) {
  const Acc a = integrate(hull, w, o);
  WettedIntegrals r;
  r.volume = a.vol;
  r.moment = a.mr - w.e * a.mzz;
  r.area = a.area;
  r.awp = a.awp;
  r.w_xi = a.wxi;
  r.w_eta = a.weta;
  r.w_xixi = a.wxixi;
  r.w_etaeta = a.wetaeta;
  r.w_xieta = a.wxieta;
  r.normal_sum = a.nsum;
  return r;
}

}  // namespace loftsman
