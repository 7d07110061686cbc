#pragma once
/// \file fit_points.h
/// Fitting unordered points (a point cloud, a triangle mesh's vertices) to a tolerance: each point
/// gets parameters by projection onto a `base` surface near them (its foot point: the fit takes
/// over the base's parameterization), then rounds of least squares on the points (plus a small
/// membrane term on the control net, which also fixes control points no point reaches), parameter
/// correction (every point to its foot point on the new fit, Hoschek 1988) and exact local
/// refinement (ops/refine.h) of the faces holding the worst points, split at their middle, until
/// every point is within the tolerance of the fit (its foot-point distance). A point whose foot
/// point is where the fit faces away from the base (a sheet folded back over the data by
/// parameters that drifted out of order) goes back to its base parameters, and its deviation is
/// measured there, so the rounds go on until the fold is gone. Sides of the base can be held
/// (hold_boundary), as simplify keeps its target's.

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "loftsman/knots/tspline.h"
#include "loftsman/ops/simplify.h"

namespace loftsman {

struct PointFitOptions {
  double tolerance = 0;    ///< > 0, model units: the largest point-to-surface distance
  double fairness = 1e-6;  ///< > 0: membrane weight, relative to the data term
  bool analysis_suitable = true;
  int max_rounds = 60;
  std::size_t max_points = 0;   ///< stop before exceeding this many control points (0: none)
  double split_fraction = 0.9;  ///< as SimplifyOptions::split_fraction
  int correction_steps = 3;     ///< Newton steps of parameter correction per round
  /// Start with the base's creases (knots of multiplicity 3: C0 lines, a hull's chine) as full
  /// rows: the points on a crease land on it by their foot points, and the fit keeps it. Its C1
  /// lines (double knots, e.g. a loft's at each station: construction, not shape) are not kept.
  /// Not with boundary_points (the fit then refines along a crease instead): a crease row
  /// meeting a side fitted to the points folded the fit there.
  bool keep_creases = true;
  /// Per side of the base's domain (ops/boundary.h kSides order: s min, s max, t min, t max):
  /// < 0 the side is fitted with the rest; >= 0 the base's side curve, simplified within this
  /// (0: exactly; ops/boundary.h simplify_curve), is the fit's side exactly. For a base whose
  /// sides are right (an exact loft's end stations, a part's seams).
  std::array<double, 4> hold_boundary{-1, -1, -1, -1};
  /// Indices of the points on the target's own boundary (a triangle mesh's outline,
  /// io_occt/mesh_read.h boundary_vertices): kept as the fit's sides. Each goes to the side of the
  /// base's domain its foot point is nearest (none if farther than 5 % of the domain: a hole),
  /// each corner to the point nearest it, and each side's points are fitted by a curve within the
  /// tolerance (ops/curve_fit.h, corners exact), which the fit then holds (a collapsed side, all
  /// one point, is left free). For a base whose domain's sides follow the outline. Empty: the
  /// sides are fitted with the rest.
  std::vector<std::size_t> boundary_points = {};
  std::function<void(int, std::size_t, double)> progress = {};
};

struct PointFitReport {
  std::size_t points = 0, control_points = 0;
  double max_deviation = 0, rms_deviation = 0;  ///< foot-point distances of the points
  int rounds = 0;
  bool converged = false;
  std::vector<SimplifyRound> history;  ///< control points and max deviation per round
};

/// A base for fit_points when nothing better is at hand: the plane of the points' two largest
/// principal directions, as one flat bicubic patch over their projection (1 % margin). Good for
/// points that are a height field over some plane (a half hull seen from its centre plane, a
/// deck); not for closed or folded shapes.
TSpline plane_base(std::span<const Point3> points);

std::string check_fit_points(const TSpline& base, std::span<const Point3> points,
                             const PointFitOptions& options);

/// \throw InvalidInput with check_fit_points's reason.
TSpline fit_points(const TSpline& base, std::span<const Point3> points,
                   const PointFitOptions& options, PointFitReport* report = nullptr);

}  // namespace loftsman
