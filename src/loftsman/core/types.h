#pragma once
/// \file types.h
/// Vocabulary types: points, vectors, normals, homogeneous points and (s, t) parameters are
/// distinct types (pbrt-v4 style) so that a parameter is never added to a position by mistake.

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace loftsman {

/// A displacement in model space.
struct Vec3 {
  double x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  constexpr double operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(double a) const { return {x * a, y * a, z * a}; }
  constexpr Vec3 operator/(double a) const { return {x / a, y / a, z / a}; }
  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double a) {
    x *= a;
    y *= a;
    z *= a;
    return *this;
  }
  constexpr bool operator==(const Vec3&) const = default;
};
constexpr Vec3 operator*(double a, const Vec3& v) {
  return v * a;
}
constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& v) {
  return std::sqrt(dot(v, v));
}

/// A position in model space.
struct Point3 {
  double x = 0, y = 0, z = 0;
  constexpr Point3() = default;
  constexpr Point3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  constexpr double operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator-(const Point3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Point3 operator+(const Vec3& v) const { return {x + v.x, y + v.y, z + v.z}; }
  constexpr Point3 operator-(const Vec3& v) const { return {x - v.x, y - v.y, z - v.z}; }
  constexpr Vec3 as_vec() const { return {x, y, z}; }
  constexpr bool operator==(const Point3&) const = default;
};
inline double distance(const Point3& a, const Point3& b) {
  return norm(a - b);
}

/// A unit surface normal.
struct Normal3 {
  double x = 0, y = 0, z = 0;
  constexpr Normal3() = default;
  constexpr Normal3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  explicit Normal3(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
  constexpr Vec3 as_vec() const { return {x, y, z}; }
  constexpr bool operator==(const Normal3&) const = default;
};

/// A control point in homogeneous form (w x, w y, w z, w). A trivial aggregate (no default
/// member initializers), so that big arrays of Bezier patches are not zero-filled twice:
/// write HPoint{} for zero.
struct HPoint {
  double x, y, z, w;
  static constexpr HPoint from(const Point3& p, double w) { return {w * p.x, w * p.y, w * p.z, w}; }
  constexpr Point3 project() const { return {x / w, y / w, z / w}; }
  constexpr HPoint operator+(const HPoint& o) const { return {x + o.x, y + o.y, z + o.z, w + o.w}; }
  constexpr HPoint operator*(double a) const { return {x * a, y * a, z * a, w * a}; }
  constexpr HPoint& operator+=(const HPoint& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    w += o.w;
    return *this;
  }
};

/// A parameter (s, t) in the global knot coordinates of a surface.
struct Param {
  double s = 0, t = 0;
  constexpr bool operator==(const Param&) const = default;
};

/// A position in the local frame of one face (knots/face_frames.h): u along the face's side 0,
/// v along its side 1, origin at its corner 0. Not comparable with another face's FaceUV.
struct FaceUV {
  double u = 0, v = 0;
  constexpr bool operator==(const FaceUV&) const = default;
};

/// An axis-aligned rectangle in the local frame of one face.
struct FaceRect {
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  constexpr bool operator==(const FaceRect&) const = default;
};

/// An axis-aligned rectangle in parameter space.
struct ParamBox {
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  constexpr bool contains(const Param& p) const {
    return p.s >= s0 && p.s <= s1 && p.t >= t0 && p.t <= t1;
  }
  /// p, or its nearest point on the box where p is outside by no more than `rel` times the box's
  /// size: a domain's edge is a sum of knot intervals, right only to rounding.
  constexpr Param snap_in(const Param& p, double rel) const {
    const double es = rel * (s1 - s0), et = rel * (t1 - t0);
    const bool near = p.s >= s0 - es && p.s <= s1 + es && p.t >= t0 - et && p.t <= t1 + et;
    return near ? clamp(p) : p;
  }
  /// The nearest parameters in the box.
  constexpr Param clamp(const Param& p) const {
    return {std::clamp(p.s, s0, s1), std::clamp(p.t, t0, t1)};
  }
  constexpr bool operator==(const ParamBox&) const = default;
  constexpr double width() const { return s1 - s0; }
  constexpr double height() const { return t1 - t0; }
};

}  // namespace loftsman
