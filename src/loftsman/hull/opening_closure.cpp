#include "loftsman/hull/opening_closure.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "loftsman/hull/patch_geometry.h"

namespace loftsman::hydro_detail {

// The pieces of the open edges below the waterplane are the exact roots of each edge cubic,
// chained end to end; a chain's plane is the least-squares plane of points along it.
std::vector<PlaneCap> planar_opening_caps(const HullModel& hull, const Waterplane& w,
                                          bool by_symmetry) {
  std::vector<PlaneCap> caps;
  std::vector<OpenEdge> edges;
  for (const OpenEdge& e : hull.open_edges()) {
    edges.push_back(e);
    if (hull.symmetric() && !by_symmetry) {  // the mirror image, reversed (a mirror flips it)
      OpenEdge m = e;
      for (HPoint& h : m.curve) h.y = -h.y;
      std::reverse(m.curve.begin(), m.curve.end());
      edges.push_back(m);
    }
  }
  const double d = dot(w.e, w.ref.as_vec()), tol = 1e-9 * hull.size();
  struct Piece {
    const OpenEdge* edge;
    double u0, u1;
    Point3 a, b;
  };
  std::vector<Piece> pieces;
  for (const OpenEdge& e : edges) {
    std::array<double, 4> z;
    for (std::size_t k = 0; k < 4; ++k)
      z[k] = w.e.x * e.curve[k].x + w.e.y * e.curve[k].y + w.e.z * e.curve[k].z - d * e.curve[k].w;
    std::vector<double> u{0.0};
    for (double r : bernstein_roots(z)) u.push_back(r);
    u.push_back(1.0);
    for (std::size_t k = 0; k + 1 < u.size(); ++k)
      if (u[k + 1] > u[k] && bernstein_value(z, 0.5 * (u[k] + u[k + 1])) < 0)
        pieces.push_back({&e, u[k], u[k + 1], e.point(u[k]), e.point(u[k + 1])});
  }
  std::vector<bool> used(pieces.size(), false);
  auto next_after = [&](const Point3& p) -> std::size_t {
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (!used[k] && distance(pieces[k].a, p) <= tol) return k;
    return pieces.size();
  };
  auto has_predecessor = [&](std::size_t k) {
    for (std::size_t j = 0; j < pieces.size(); ++j)
      if (j != k && distance(pieces[j].b, pieces[k].a) <= tol) return true;
    return false;
  };
  // Open chains first (from a piece nothing leads into), then the closed loops left.
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (!has_predecessor(k)) order.push_back(k);
  for (std::size_t k = 0; k < pieces.size(); ++k) order.push_back(k);
  auto zeta = [&](const Point3& p) { return dot(w.e, p - w.ref); };
  for (std::size_t start : order) {
    if (used[start]) continue;
    std::vector<std::size_t> chain{start};
    used[start] = true;
    for (std::size_t k; (k = next_after(pieces[chain.back()].b)) < pieces.size();) {
      used[k] = true;
      chain.push_back(k);
    }
    const Point3 head = pieces[chain.front()].a, tail = pieces[chain.back()].b;
    const bool closed = distance(head, tail) <= tol;
    // The chain's plane: the least-squares plane of points along it, which must hold them all.
    std::vector<Point3> pts;
    for (std::size_t k : chain)
      for (int i = 0; i <= 8; ++i)
        pts.push_back(
            pieces[k].edge->point(pieces[k].u0 + (pieces[k].u1 - pieces[k].u0) * i / 8.0));
    Vec3 mean{0, 0, 0};
    for (const Point3& p : pts) mean += p.as_vec();
    mean = mean / static_cast<double>(pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Point3& p : pts) {
      const Eigen::Vector3d r(p.x - mean.x, p.y - mean.y, p.z - mean.z);
      cov += r * r.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues();
    if (!(ev(1) > 1e-12 * ev(2))) continue;  // collinear: no plane
    const Eigen::Vector3d mv = eig.eigenvectors().col(0);
    const Vec3 m{mv(0), mv(1), mv(2)};
    bool planar = true;
    for (const Point3& p : pts) planar &= std::abs(dot(m, p.as_vec() - mean)) <= tol;
    if (!planar) continue;
    // The apex c: on every straight segment that closes the chain.
    Point3 c{mean.x, mean.y, mean.z};
    if (!closed) {
      bool water = false, centre = false, ok = true;
      for (const Point3& p : {head, tail}) {
        if (std::abs(zeta(p)) <= tol)
          water = true;
        else if (by_symmetry && std::abs(p.y) <= tol)
          centre = true;
        else
          ok = false;
      }
      if (!ok) continue;
      const Point3 on_water = std::abs(zeta(head)) <= tol ? head : tail;
      if (water && centre) {
        Eigen::Matrix3d a;
        a << m.x, m.y, m.z, w.e.x, w.e.y, w.e.z, 0, 1, 0;
        const Eigen::Vector3d rhs(dot(m, mean), d, 0);
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
        if (!lu.isInvertible()) continue;
        const Eigen::Vector3d x = lu.solve(rhs);
        c = {x(0), x(1), x(2)};
      } else {
        c = water ? on_water : head;
      }
    }
    PlaneCap cap;
    for (std::size_t k : chain) {
      cap.edges.push_back(*pieces[k].edge);
      cap.spans.push_back({pieces[k].u0, pieces[k].u1});
    }
    cap.apex = c;
    caps.push_back(std::move(cap));
  }
  return caps;
}

}  // namespace loftsman::hydro_detail
