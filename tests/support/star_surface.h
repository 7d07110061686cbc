#pragma once
// The surface of a star net (star_net.h) from a set of elements in their faces' frames (the star
// layer's, or the Bezier cache's), evaluated at sector coordinates: (A, B) in sector k, with
// derivatives along A and B in knot length.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <vector>

#include "loftsman/basis/bernstein.h"
#include "loftsman/star/star_region.h"
#include "support/star_net.h"

namespace loftsman::testing {

struct Jet {
  Eigen::Vector3d p, du, dv, duu, dvv, duv;
};

inline Jet eval_jet(const std::array<Eigen::Vector3d, 16>& b, double u, double v) {
  const Bernstein3 bu = bernstein3(u), bv = bernstein3(v);
  Jet j{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
        Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const Eigen::Vector3d& q = b[static_cast<std::size_t>(x + 4 * y)];
      j.p += bu.b[x] * bv.b[y] * q;
      j.du += bu.d1[x] * bv.b[y] * q;
      j.dv += bu.b[x] * bv.d1[y] * q;
      j.duu += bu.d2[x] * bv.b[y] * q;
      j.dvv += bu.b[x] * bv.d2[y] * q;
      j.duv += bu.d1[x] * bv.d1[y] * q;
    }
  return j;
}

// Mean and Gaussian curvature of the surface at a jet.
inline std::array<double, 2> curvatures(const Jet& j) {
  const Eigen::Vector3d n = j.du.cross(j.dv).normalized();
  const double e = j.du.dot(j.du), f = j.du.dot(j.dv), g = j.dv.dot(j.dv);
  const double l = j.duu.dot(n), m = j.duv.dot(n), nn = j.dvv.dot(n);
  const double det = e * g - f * f;
  return {(e * nn - 2 * f * m + g * l) / (2 * det), (l * nn - m * m) / det};
}

class StarSurface {
 public:
  StarSurface(const StarNet& net, std::vector<StarElement> elements)
      : net_(net), elements_(std::move(elements)) {}

  const std::vector<StarElement>& elements() const { return elements_; }

  // The Bezier points of an element with the control points moved by `move`.
  template <class Move>
  std::array<Eigen::Vector3d, 16> points(const StarElement& e, Move move) const {
    std::array<Eigen::Vector3d, 16> b;
    b.fill(Eigen::Vector3d::Zero());
    for (std::size_t a = 0; a < e.vertices.size(); ++a) {
      const Point3 p = net_.ts.point(e.vertices[a]);
      const Eigen::Vector3d q = move(Eigen::Vector3d(p.x, p.y, p.z));
      for (int i = 0; i < 16; ++i)
        b[static_cast<std::size_t>(i)] += e.rows[a][static_cast<std::size_t>(i)] * q;
    }
    return b;
  }
  std::array<Eigen::Vector3d, 16> points(const StarElement& e) const {
    return points(e, [](const Eigen::Vector3d& q) { return q; });
  }

  // The surface at sector coordinates (A, B) of sector k, with derivatives along A and B in knot
  // length, evaluated in the element on the side the nudge (dA, dB) points to.
  Jet at(int k, double A, double B, double dA, double dB) const {
    const int a = std::min(static_cast<int>(std::floor(A + dA)), net_.N - 1),
              b = std::min(static_cast<int>(std::floor(B + dB)), net_.N - 1);
    const FaceId f = net_.face.at({k, a, b});
    const double w = net_.e[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)],
                 h = net_.e[static_cast<std::size_t>((k + 1) % net_.n)]
                           [static_cast<std::size_t>(b)];
    // Where (A, B) and the nudged point lie in the face's frame, turned by r quarter turns from
    // the sector's axes (r = 1: its u axis runs along +B, its v axis along -A).
    const int r = net_.turn[f.idx()];
    auto frame = [&](double fa, double fb) -> std::array<double, 2> {
      switch (r) {
        case 1:
          return {fb * h, (1 - fa) * w};
        case 2:
          return {(1 - fa) * w, (1 - fb) * h};
        case 3:
          return {(1 - fb) * h, fa * w};
        default:
          return {fa * w, fb * h};
      }
    };
    const auto [x, y] = frame(A - a, B - b);
    const auto [xn, yn] = frame(A + dA - a, B + dB - b);
    for (const StarElement& e : elements_) {
      if (e.face != f || xn < e.local.u0 || xn > e.local.u1 || yn < e.local.v0 || yn > e.local.v1)
        continue;
      // The patch's axes are the face frame's; derivatives in knot length along A and B.
      const double lx = e.local.u1 - e.local.u0, ly = e.local.v1 - e.local.v0;
      const Jet p = eval_jet(points(e), (x - e.local.u0) / lx, (y - e.local.v0) / ly);
      const Eigen::Vector3d sx = p.du / lx, sy = p.dv / ly, sxx = p.duu / (lx * lx),
                            syy = p.dvv / (ly * ly), sxy = p.duv / (lx * ly);
      Jet j{p.p, sx, sy, sxx, syy, sxy};
      if (r == 1) j = {p.p, -sy, sx, syy, sxx, -sxy};
      if (r == 2) j = {p.p, -sx, -sy, sxx, syy, sxy};
      if (r == 3) j = {p.p, sy, -sx, syy, sxx, -sxy};
      return j;
    }
    ADD_FAILURE() << "no element at sector " << k << " (" << A << ", " << B << ")";
    return {};
  }

 private:
  const StarNet& net_;
  std::vector<StarElement> elements_;
};

}  // namespace loftsman::testing
