#pragma once
/// \file sections.h
/// Plane sections of a T-spline surface on the exact surface: stations (x = const), waterlines
/// (z = const), buttocks (y = const) and general planes n.p = d (diagonals, heeled waterplanes).
///
/// Method (marching squares, Lorensen & Cline, SIGGRAPH 1987, with the saddle decided by the cell
/// centre; every point an exact root), per Bezier element and through the per-element API only
/// (no global chart): each element is one rational bicubic patch, so creases (C0 knot lines) are
/// element sides. An element whose plane net (patch_geometry.h) has one sign is skipped; the others
/// are cut into a grid of cells whose control polygon is at most max_step long. Where elements
/// meet, the nodes of both grids along the shared piece of side (and the T-junction points) are
/// the nodes of both, shared: a cell beside an element side is the polygon of all of them, so
/// the roots on a side are the same points for the elements on either side and branches continue
/// across element sides, T-junctions and faces. On each cell edge where f = n.S - d changes sign,
/// the root is found by safeguarded Newton along the edge on the exact surface. A cell with four
/// or more crossings joins them so that the region of the centre's sign passes through it.
///
/// Degenerate cases: f = 0 at a node counts as positive. A plane touching the surface at a point
/// gives either nothing or a branch whose points all coincide with the touching point; a plane
/// touching along a line gives points on that line. A domain boundary lying in the plane (the keel
/// and stem of a half hull in y = 0) is returned as its own branch. A closed loop that fits inside
/// one cell (no cell edge crosses it; the plane only just cuts a bump) is not found: make max_step
/// smaller than the loops that matter.

#include <functional>
#include <vector>

#include "loftsman/eval/surface_evaluator.h"

namespace loftsman {

/// The plane n.p = d (n need not be unit length; the section normalises it).
struct Plane {
  Vec3 n{0, 0, 1};
  double d = 0;
};
inline Plane plane_x(double x) {
  return {{1, 0, 0}, x};
}
inline Plane plane_y(double y) {
  return {{0, 1, 0}, y};
}
inline Plane plane_z(double z) {
  return {{0, 0, 1}, z};
}

struct SectionOptions {
  /// |n.p - d| of every returned point is at most tolerance x the model size (the diagonal of
  /// the control points' bounding box). The root finder converges far below it in practice.
  double tolerance = 1e-12;
  /// Longest chord between consecutive points along the grid (model units); 0: size / 64.
  double max_step = 0;
  /// At most this many grid cells per patch and direction.
  int max_cells_per_patch = 64;
};

struct SectionPoint {
  Point3 p;
  SurfaceLocation at;  ///< where it lies on the surface (BezierMesh::chart_param gives (s, t))
};

/// A start for Newton between two points of a branch, a fraction f of the way from a to b: the
/// interpolated (u, v) when both lie on one element, else the nearer of the two.
SurfaceLocation between(const SectionPoint& a, const SectionPoint& b, double f);

/// One connected piece of the intersection curve. A closed branch does not repeat its first
/// point. An open branch ends on the domain boundary.
struct SectionBranch {
  std::vector<SectionPoint> points;
  bool closed = false;
};

/// The intersection of the surface with the plane. \throw InvalidInput if n is zero.
std::vector<SectionBranch> plane_section(const BezierMesh& mesh, const Plane& plane,
                                         const SectionOptions& options = {});

/// The point of the surface on both planes nearest to `guess`, by Newton on the two plane
/// equations in knot lengths, walking across element sides (BezierMesh::walk) and sliding along
/// the domain boundary; false if it does not converge (parallel planes, tangent surface).
bool intersect_two_planes(const SurfaceEvaluator& ev, const Plane& a, const Plane& b,
                          SurfaceLocation guess, SectionPoint& out, double tolerance);

/// Integrates f(p, dp/dl) dl along the exact curve of a branch (l the arc parameter of each
/// chord): n Gauss-Legendre points per segment, each projected onto the exact curve by
/// intersect_two_planes with the plane across the chord. Converges spectrally in n for smooth
/// pieces. \pre the branch is a section of the surface of `ev` by `plane`.
double integrate_along(const SurfaceEvaluator& ev, const Plane& plane, const SectionBranch& branch,
                       const std::function<double(const Point3&, const Vec3&)>& f, int n = 8);

/// The point of the branch where dot(dir, p) is largest, refined from the best sample to the
/// exact stationary point (Lagrange condition solved by Newton with second derivatives) when the
/// best sample is not a branch end.
SectionPoint extreme_point(const SurfaceEvaluator& ev, const Plane& plane,
                           const SectionBranch& branch, const Vec3& dir);

}  // namespace loftsman
