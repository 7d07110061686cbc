#include "loftsman/hull/hull_model.h"

#include <algorithm>
#include <cmath>

#include "loftsman/core/errors.h"
#include "loftsman/hull/patch_geometry.h"

namespace loftsman {

namespace {

// Homogeneous value and derivative of a cubic Bezier curve at u.
void curve_jet(const std::array<HPoint, 4>& c, double u, HPoint& a, HPoint& da) {
  double b[4], d[4];
  bernstein_d1(u, b, d);
  a = {0, 0, 0, 0};
  da = {0, 0, 0, 0};
  for (std::size_t k = 0; k < 4; ++k) {
    a += c[k] * b[k];
    da += c[k] * d[k];
  }
}

// The four sides of an element's patch as curves, counter-clockwise in its (u, v): v = 0 (+u),
// u = 1 (+v), v = 1 (-u), u = 0 (-v), as BezierMesh::is_boundary_side numbers them.
std::array<std::array<HPoint, 4>, 4> element_sides(const BezierPatch& q) {
  std::array<std::array<HPoint, 4>, 4> out;
  for (std::size_t k = 0; k < 4; ++k) {
    out[0][k] = q[k];
    out[1][k] = q[3 + 4 * k];
    out[2][k] = q[15 - k];
    out[3][k] = q[4 * (3 - k)];
  }
  return out;
}

// Distance from p to a rational cubic curve: the best of 33 samples refined by Newton on
// c'(u) . (c(u) - p) = 0 (derivative by central differences of c').
double distance_to_curve(const OpenEdge& c, const Point3& p) {
  double best_u = 0, best = 1e300;
  for (int k = 0; k <= 32; ++k) {
    const double u = k / 32.0, d = distance(c.point(u), p);
    if (d < best) {
      best = d;
      best_u = u;
    }
  }
  double u = best_u;
  for (int it = 0; it < 20; ++it) {
    const Vec3 r = c.point(u) - p, d1 = c.derivative(u);
    const double h = 1e-6, f = dot(d1, r);
    const Vec3 d2 = (c.derivative(std::min(1.0, u + h)) - c.derivative(std::max(0.0, u - h))) /
                    (std::min(1.0, u + h) - std::max(0.0, u - h));
    const double fp = dot(d2, r) + dot(d1, d1);
    if (!(fp > 0)) break;
    const double un = std::clamp(u - f / fp, 0.0, 1.0);
    if (std::abs(un - u) < 1e-15) break;
    u = un;
  }
  return std::min(best, distance(c.point(u), p));
}

}  // namespace

Point3 OpenEdge::point(double u) const {
  HPoint a, da;
  curve_jet(curve, u, a, da);
  return a.project();
}

Vec3 OpenEdge::derivative(double u) const {
  HPoint a, da;
  curve_jet(curve, u, a, da);
  const Point3 p = a.project();
  return Vec3(da.x - da.w * p.x, da.y - da.w * p.y, da.z - da.w * p.z) / a.w;
}

HullModel::HullModel(std::vector<BezierMesh> meshes, bool symmetric,
                     std::vector<Orientation> orientations)
    : meshes_(std::move(meshes)), symmetric_(symmetric) {
  if (meshes_.empty()) throw InvalidInput("HullModel: no surface");
  if (!orientations.empty() && orientations.size() != meshes_.size())
    throw InvalidInput("HullModel: give one orientation per surface, or none");
  orientations.resize(meshes_.size(), Orientation::kAuto);
  lo_ = {1e300, 1e300, 1e300};
  hi_ = {-1e300, -1e300, -1e300};
  Vec3 sum{0, 0, 0};
  double count = 0;
  for (const BezierMesh& m : meshes_)
    for (std::size_t e = 0; e < m.n_elements(); ++e)
      for (const HPoint& h : m.element(e).patch) {
        const Point3 p = h.project();
        for (std::size_t k = 0; k < 3; ++k) {
          lo_[k] = std::min(lo_[k], p[k]);
          hi_[k] = std::max(hi_[k], p[k]);
        }
        sum += p.as_vec();
        count += 1;
      }
  Point3 c = Point3{} + sum / count;
  if (symmetric_) {
    const double y = std::max(std::abs(lo_.y), std::abs(hi_.y));
    lo_.y = -y;
    hi_.y = y;
    c.y = 0;
  }
  const GaussRule& g = gauss_legendre(6);
  for (std::size_t i = 0; i < meshes_.size(); ++i) {
    if (orientations[i] != Orientation::kAuto) {
      sign_.push_back(orientations[i] == Orientation::kOutward ? 1.0 : -1.0);
      continue;
    }
    double cone = 0, area = 0;
    for (std::size_t e = 0; e < meshes_[i].n_elements(); ++e) {
      const BezierPatch& q = meshes_[i].element(e).patch;
      for (std::size_t a = 0; a < g.x.size(); ++a)
        for (std::size_t b = 0; b < g.x.size(); ++b) {
          const PatchJet j = patch_jet(q, g.x[a], g.x[b]);
          const Vec3 n = cross(j.du, j.dv);
          cone += g.w[a] * g.w[b] * dot(j.p - c, n);
          area += g.w[a] * g.w[b] * norm(n);
        }
    }
    if (!(std::abs(cone) > 1e-9 * area * size()))
      throw InvalidInput("HullModel: cannot tell which side of surface " + std::to_string(i) +
                         " is outside the hull; give its orientation");
    sign_.push_back(cone > 0 ? 1.0 : -1.0);
  }
  find_open_edges();
}

void HullModel::find_open_edges() {
  // Every element side on the domain boundary of its surface, oriented counter-clockwise in
  // the patch's (u, v) and reversed where du x dv points into the hull.
  struct Candidate {
    OpenEdge edge;
    Point3 lo, hi;  // box of the control points
  };
  std::vector<Candidate> sides;
  for (std::size_t i = 0; i < meshes_.size(); ++i) {
    const BezierMesh& m = meshes_[i];
    for (std::size_t e = 0; e < m.n_elements(); ++e) {
      const auto curves = element_sides(m.element(e).patch);
      for (int k = 0; k < 4; ++k) {
        if (!m.is_boundary_side(e, k)) continue;
        Candidate c;
        c.edge.surface = i;
        c.edge.curve = curves[static_cast<std::size_t>(k)];
        if (sign_[i] < 0) std::reverse(c.edge.curve.begin(), c.edge.curve.end());
        c.lo = {1e300, 1e300, 1e300};
        c.hi = {-1e300, -1e300, -1e300};
        for (const HPoint& h : c.edge.curve)
          for (std::size_t x = 0; x < 3; ++x) {
            c.lo[x] = std::min(c.lo[x], h.project()[x]);
            c.hi[x] = std::max(c.hi[x], h.project()[x]);
          }
        sides.push_back(c);
      }
    }
  }
  const double tol = 1e-9 * size();
  for (std::size_t a = 0; a < sides.size(); ++a) {
    const Candidate& ca = sides[a];
    if (symmetric_) {
      bool centre = true;
      for (const HPoint& h : ca.edge.curve) centre &= std::abs(h.project().y) <= tol;
      if (centre) continue;
    }
    if (distance(ca.lo, ca.hi) <= tol) continue;  // a side collapsed to a point
    bool shared = true;
    for (double u : {0.25, 0.5, 0.75}) {
      const Point3 p = ca.edge.point(u);
      bool on_other = false;
      for (std::size_t b = 0; b < sides.size() && !on_other; ++b) {
        if (b == a) continue;
        const Candidate& cb = sides[b];
        bool inside = true;
        for (std::size_t k = 0; k < 3; ++k)
          inside &= p[k] >= cb.lo[k] - tol && p[k] <= cb.hi[k] + tol;
        on_other = inside && distance_to_curve(cb.edge, p) <= tol;
      }
      shared &= on_other;
    }
    if (!shared) open_.push_back(ca.edge);
  }
}

HullModel HullModel::from_tsplines(const std::vector<TSpline>& surfaces, bool symmetric,
                                   std::vector<Orientation> orientations) {
  std::vector<BezierMesh> meshes;
  meshes.reserve(surfaces.size());
  for (const TSpline& ts : surfaces) meshes.emplace_back(ts);
  return HullModel(std::move(meshes), symmetric, std::move(orientations));
}

std::vector<HullBranch> hull_section(const HullModel& hull, const Plane& plane,
                                     const SectionOptions& options) {
  std::vector<HullBranch> out;
  const Plane mirrored{{plane.n.x, -plane.n.y, plane.n.z}, plane.d};
  const bool plane_symmetric = plane.n.y == 0;
  for (std::size_t i = 0; i < hull.n_surfaces(); ++i) {
    std::vector<SectionBranch> own = plane_section(hull.mesh(i), plane, options);
    if (hull.symmetric()) {
      // The mirror image of the surface meets the plane where the surface meets the mirrored plane.
      std::vector<SectionBranch> m =
          plane_symmetric ? own : plane_section(hull.mesh(i), mirrored, options);
      for (SectionBranch& b : m) {
        for (SectionPoint& sp : b.points) sp.p.y = -sp.p.y;
        out.push_back({i, true, std::move(b)});
      }
    }
    for (SectionBranch& b : own) out.push_back({i, false, std::move(b)});
  }
  return out;
}

}  // namespace loftsman
