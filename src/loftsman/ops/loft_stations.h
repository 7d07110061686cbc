#pragma once
/// \file loft_stations.h
/// A hull from offset stations (issue 6; mission.md row 3): each station's points are fitted by a
/// clamped cubic B-spline within a tolerance (ops/curve_fit.h: few control points, each its own
/// knots), the curves are lofted exactly into a T-spline whose rows keep those knots (ops/loft.h,
/// Sederberg & Sederberg 2010). Optionally the approximate loft: every offset point fitted again
/// within a second tolerance by one C2 T-spline on the exact loft's parameterization
/// (ops/fit_points.h: least squares, parameter correction, local refinement where points are off),
/// kept when it has fewer control points than the exact loft. It holds the exact loft's end
/// stations exactly and its keel and sheer lines (the sides through every station's end point)
/// within its tolerance (PointFitOptions::hold_boundary), so separately lofted parts keep their
/// seams as the exact lofts have them, and a side in the centre plane stays in it. The exact loft
/// is only C1 across the stations, and its waterlines can ripple between unevenly spaced, slanted
/// grid rows; the approximate loft is C2 and fairer as well as smaller.
///
/// Accuracy: every offset point is within its station's fit deviation of its curve, and each
/// curve lies on the exact loft (to rounding), so the exact loft passes within the fit tolerance
/// of every offset point; the approximate loft within its own tolerance (foot-point distances).

#include <vector>

#include "loftsman/ops/curve_fit.h"
#include "loftsman/ops/fit_points.h"
#include "loftsman/ops/loft.h"

namespace loftsman {

struct StationLoftOptions {
  CurveFitOptions fit{};  ///< per station; fit.tolerance > 0 is required
  LoftOptions loft{};
  double approximate_tolerance = 0;  ///< > 0: the approximate loft, every point within this
  /// The approximate loft's membrane weight (PointFitOptions::fairness). Between stations it has
  /// no points to hold it: on the Series 60 at 1 cm, 1e-6 bulges at the bow, 1e-3 leaves hooks in
  /// the stern waterlines and a wetted surface 0.3 % above the exact loft's, 1e-2 is as fair as
  /// the exact loft (wetted surface within 0.01 %) for 5 % more control points.
  double approximate_fairness = 1e-2;
};

struct StationLoftReport {
  std::vector<CurveFitReport> stations;
  std::size_t offset_points = 0;
  std::size_t curve_points = 0;    ///< control points of the fitted station curves
  double max_point_deviation = 0;  ///< largest offset-point distance to its station curve
  LoftReport loft;                 ///< of the exact loft
  /// The approximate loft was kept: it has fewer control points than the exact loft.
  bool approximated = false;
  PointFitReport approximate;      ///< when the approximate loft was asked for
  std::size_t control_points = 0;  ///< of the surface returned
};

/// Why the stations cannot be lofted with these options (empty: they can).
std::string check_loft_stations(const std::vector<std::vector<Point3>>& stations,
                                const StationLoftOptions& options);

/// The lofted surface: s along the stations (each fitted curve's parameter, [0, 1]), t across
/// them in the given order. \throw InvalidInput with check_loft_stations's reason, or naming the
/// station whose fit did not converge within fit.max_points.
TSpline loft_stations(const std::vector<std::vector<Point3>>& stations,
                      const StationLoftOptions& options, StationLoftReport* report = nullptr);

}  // namespace loftsman
