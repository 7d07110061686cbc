#pragma once
/// \file evaluator.h
/// Direct evaluation of a T-spline from its blending functions (S03 eq. 1-4):
/// S(s,t) = sum_A w_A P_A B_A(s,t) / sum_A w_A B_A(s,t), with rational first and second
/// derivatives, unit normal and curvatures. This is the reference that the Bezier cache is tested
/// against. Prepare once, evaluate const (OpenSubdiv Bfr style): construction validates the
/// surface and indexes the faces and the supports in a bucket grid.

#include <span>
#include <vector>

#include "loftsman/eval/differential.h"
#include "loftsman/knots/tspline.h"

namespace loftsman {

/// Where exactly on a knot line to evaluate: derivatives may jump across knot lines, so each
/// parameter can ask for the limit from below or from above. kAuto takes the piece of the face
/// containing the point (from above, except on the domain's upper edge).
enum class Approach { kAuto, kFromBelow, kFromAbove };

struct EvalOptions {
  Approach s_side = Approach::kAuto;
  Approach t_side = Approach::kAuto;
};

class DirectEvaluator {
 public:
  /// \throw InvalidModel if the surface is invalid (the reasons listed) or has star points.
  explicit DirectEvaluator(const TSpline& ts);

  /// The rectangle of global knot coordinates spanned by the faces of positive area.
  ParamBox bounds() const { return bounds_; }
  /// True if (s, t) lies in a face of positive area (closed).
  bool in_domain(Param p) const;

  /// Homogeneous numerator and denominator with derivatives up to second order.
  HomogeneousJet homogeneous(Param p, const EvalOptions& opt = {}) const;
  /// \throw InvalidInput if p is outside the domain or the surface is undefined there (W = 0).
  SurfaceDerivatives derivatives(Param p, const EvalOptions& opt = {}) const;
  Point3 point(Param p, const EvalOptions& opt = {}) const;
  SurfacePoint evaluate(Param p, const EvalOptions& opt = {}) const;
  /// Batched: out[i] = evaluate(params[i]). \pre out.size() == params.size()
  void evaluate(std::span<const Param> params, std::span<SurfacePoint> out) const;

  /// sum_A B_A(s,t) (1 on standard T-splines) and sum_A w_A B_A(s,t).
  double basis_sum(Param p) const;
  /// Every blending function (unweighted B_A, not rational) nonzero at p: (vertex, value).
  std::vector<std::pair<VertexId, double>> basis_at(Param p, const EvalOptions& opt = {}) const;

  const TSpline& tspline() const { return *ts_; }

 private:
  struct Grid {
    double s0 = 0, t0 = 0, ds = 1, dt = 1;
    int ns = 1, nt = 1;
    std::vector<std::vector<std::uint32_t>> cells;
    int cell(double v, double v0, double d, int n) const;
    const std::vector<std::uint32_t>& at(Param p) const;
  };
  FaceId find_face(Param p) const;

  const TSpline* ts_;
  BigVector<LocalKnots> knots_;
  std::vector<HPoint> hpoints_;
  ParamBox bounds_;
  std::vector<ParamBox> face_boxes_;  // positive-area faces only
  Grid face_grid_, support_grid_;
};

}  // namespace loftsman
