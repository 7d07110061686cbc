#pragma once
/// \file stability.h
/// Large-angle intact stability on the exact surface: the free-floating waterplane at any heel
/// (free sinkage, optionally free trim), the righting lever GZ, cross curves KN, and the general
/// criteria of the IMO International Code on Intact Stability 2008 (IS Code, resolution
/// MSC.267(85)), Part A, 2.2 (hull-analysis.md, "Large-angle stability").
///
/// Conventions (docs/hydrostatics.md): heel positive to starboard (y < 0 down), trim positive by
/// the stern. The waterplane of heel phi and trim theta has the upward normal
/// e = (sin theta, cos theta sin phi, cos theta cos phi) in hull axes and passes through
/// (x_ref, 0, 0) + h e; h is solved so that the immersed volume is the target. Its in-plane axes
/// are xi (the projection of +x) and eta = e x xi = (0, cos phi, -sin phi).
///
/// GZ = (G - B) . eta: the horizontal lever, in the heeled frame, between the weight through G and
/// the buoyancy through B; positive when it rights the ship. KN = (K - B) . eta with K on the
/// baseline at the centre line, so GZ = KN - KG sin phi - TCG cos phi (TCG = 0: the usual
/// GZ = KN - KG sin phi). Free trim also solves (G - B) . xi = 0 (B and G on one vertical).
///
/// Closure: heeled far enough the deck edge goes under, so the surfaces must close the hull below
/// every waterplane used (a deck, a transom), the centre plane excepted for a symmetric half. Each
/// waterplane's closure error (hydrostatics.md) is checked and a hull open under water throws
/// InvalidModel naming the heel: build the deck, or stop the curve before deck-edge immersion.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "loftsman/hull/hydrostatics.h"

namespace loftsman {

struct StabilityOptions {
  HydrostaticsOptions hydrostatics{};  ///< density, units, quadrature, closure tolerance
  /// Where the draft is measured and the plane turns: default the middle of the hull's box in x.
  std::optional<double> x_ref{};
  bool free_trim = false;           ///< also balance LCB under LCG (else trim stays at `trim_deg`)
  double trim_deg = 0;              ///< the fixed trim (and the start of the free-trim iteration)
  double volume_tolerance = 1e-13;  ///< |V - V_target| / V_target at convergence
  double trim_tolerance = 1e-12;    ///< |(G - B) . xi| / model size at convergence (free trim)
  int max_iterations = 60;
  /// Free-surface correction GG' (model units, sum of the tanks' free-surface moments divided by
  /// the displacement): subtracted from GM0, and GG' sin phi from GZ.
  double free_surface_correction = 0;
};

/// The loaded ship: its mass and centre of gravity (LCG, TCG, KG in hull axes).
struct StabilityCondition {
  double displacement = 0;  ///< t
  Point3 g;
};

/// One free-floating state.
struct FloatingState {
  double heel_deg = 0, trim_deg = 0;
  double h = 0;      ///< offset of the waterplane along e from (x_ref, 0, 0)
  double draft = 0;  ///< z where the waterplane meets the line (x_ref, 0, z); NaN at heel 90
  double volume = 0;
  Point3 b;  ///< centre of buoyancy
  Waterplane waterplane;
  double awp = 0;
  double bmt = 0;            ///< It / V of this waterplane (about the axis along xi)
  double closure_error = 0;  ///< as in Hydrostatics
  int iterations = 0;        ///< integrations used so far by the call that found it
};

/// The waterplane at the given heel (and trim, or free trim) whose immersed volume is `volume`
/// (model units^3). `g` is needed for free trim. \throw InvalidInput for a volume not in
/// (0, volume of the whole closed hull); InvalidModel for a hull open below the waterplane;
/// Error if the iteration does not converge.
FloatingState float_at_heel(const HullModel& hull, double volume, double heel_deg,
                            const std::optional<Point3>& g = std::nullopt,
                            const StabilityOptions& options = {});

/// Equilibrium with both trim and heel free (B under G): used by the loading conditions of
/// weights.h. Starts from `start` (heel, trim); Newton on (trim, heel) with the draft solved at
/// each. \throw Error if it does not converge (an unstable upright state may still converge to
/// the angle of loll).
FloatingState free_equilibrium(const HullModel& hull, double volume, const Point3& g,
                               const StabilityOptions& options = {}, double start_heel_deg = 0,
                               double start_trim_deg = 0);

/// The immersed volume (model units^3) of a displacement (t).
double volume_of(double displacement, const HydrostaticsOptions& o);

struct GzPoint {
  double heel_deg = 0;
  double gz = 0;  ///< righting lever (free-surface corrected)
  double kn = 0;  ///< (K - B) . eta
  FloatingState state;
};

/// GZ at each heel (degrees, any order, in (-180, 180]).
std::vector<GzPoint> gz_curve(const HullModel& hull, const StabilityCondition& c,
                              std::span<const double> heels_deg,
                              const StabilityOptions& options = {});

/// Cross curves: KN (model units) for each displacement (rows) at each heel (columns). With free
/// trim, G is needed for the trim balance: `lcg` (x) is used with TCG = 0 and KG = 0 (KN does not
/// depend on KG; the trim does only through B under G, which here is taken along x only).
struct CrossCurves {
  std::vector<double> displacements, heels_deg;
  std::vector<std::vector<double>> kn;  ///< kn[i][j]: displacement i, heel j
};
CrossCurves cross_curves(const HullModel& hull, std::span<const double> displacements,
                         std::span<const double> heels_deg, const StabilityOptions& options = {},
                         double lcg = 0);

/// One criterion of IS Code 2008 Part A 2.2: its value, the required value, pass/fail.
struct Criterion {
  std::string name;  ///< e.g. "area 0-30 deg"
  std::string unit;  ///< "m rad", "m", "deg"
  double value = 0, required = 0;
  bool pass = false;
};

struct CriteriaOptions {
  std::optional<double> downflooding_deg{};  ///< theta_f: the areas stop there when < 40 deg
  double max_heel_deg = 90;  ///< the curve is searched for its maximum and vanishing up to here
  double step_deg = 1;       ///< sampling step for the maximum and the vanishing angle
  int gauss_points = 8;      ///< per piece of the area integrals (5 deg, halved adaptively)
  /// m rad: a piece is halved until its halves agree to this, or to 1e-10 of the piece's area
  /// where that is larger (the rounding of GZ on a large hull).
  double area_tolerance = 1e-11;
  bool to_port = false;  ///< heel to port (negative heel) instead of starboard
};

struct StabilityAssessment {
  std::vector<Criterion> criteria;  ///< in IS Code order: 2.2.1 (three areas), 2.2.2, 2.2.3, 2.2.4
  bool pass = false;                ///< all criteria pass
  double gm0 = 0;                   ///< initial metacentric height (free-surface corrected)
  double max_gz = 0, max_gz_deg = 0;
  std::optional<double> vanishing_deg{};  ///< angle of vanishing stability, if within max_heel_deg
  std::vector<GzPoint> curve;             ///< the sampled curve, 0 to max_heel_deg
};

/// IS Code 2008 Part A 2.2 general criteria:
///   2.2.1 area under GZ 0-30 deg >= 0.055 m rad; 0-40 deg (or theta_f) >= 0.09 m rad;
///         30-40 deg (or theta_f) >= 0.03 m rad;
///   2.2.2 GZ >= 0.20 m at an angle >= 30 deg (value: the largest GZ at or beyond 30 deg);
///   2.2.3 maximum GZ at an angle >= 25 deg;
///   2.2.4 initial GM0 >= 0.15 m.
/// Lengths in metres (model units times metres_per_unit). Areas by adaptive Gauss-Legendre on
/// 5-degree pieces of the exact GZ; the maximum and the vanishing angle refined from the sampled
/// curve (golden section to 1e-6 deg, bisection to 1e-8 deg).
StabilityAssessment assess_intact_stability(const HullModel& hull, const StabilityCondition& c,
                                            const StabilityOptions& options = {},
                                            const CriteriaOptions& criteria = {});

}  // namespace loftsman
