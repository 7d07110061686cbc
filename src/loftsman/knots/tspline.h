#pragma once
/// \file tspline.h
/// A cubic T-spline surface (S03 eq. 1-4): P(s,t) = sum_i w_i P_i B_i(s,t) / sum_i w_i B_i(s,t),
/// B_i(s,t) = N[s_i](s) N[t_i](t) with the Rule-1 knot vectors of control point i.
///
/// Three kinds of state kept apart (docs/architecture.md): connectivity (TMesh), parametric data
/// (KnotData) and geometry (a control point and a weight per vertex). Derived data (the face-local
/// frames, the Rule-1 knot vectors in them, and where the frames agree the global chart with the
/// knot vectors in its coordinates) is computed on first use and cached; geometry
/// edits keep it, anything else builds a new TSpline. The cache is filled under a lock, so const
/// TSplines may be shared between threads.

#include <memory>
#include <mutex>
#include <vector>

#include "loftsman/knots/face_frames.h"
#include "loftsman/knots/knot_data.h"
#include "loftsman/knots/parameterization.h"
#include "loftsman/knots/rule1.h"
#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

class TSpline {
 public:
  TSpline() = default;
  /// \pre knots has one interval and phantom per edge; points and weights one per vertex
  /// (weights empty means all 1). \throw InvalidInput if the sizes disagree.
  TSpline(TMesh mesh, KnotData knots, std::vector<Point3> points, std::vector<double> weights = {});
  TSpline(const TSpline& o);
  TSpline& operator=(const TSpline& o);
  TSpline(TSpline&&) noexcept;
  TSpline& operator=(TSpline&&) noexcept;
  ~TSpline();

  const TMesh& mesh() const { return mesh_; }
  const KnotData& knots() const { return knots_; }
  const std::vector<Point3>& points() const { return points_; }
  const std::vector<double>& weights() const { return weights_; }
  std::size_t n_control_points() const { return points_.size(); }
  Point3 point(VertexId v) const { return points_[v.idx()]; }
  double weight(VertexId v) const { return weights_[v.idx()]; }
  HPoint hpoint(VertexId v) const { return HPoint::from(points_[v.idx()], weights_[v.idx()]); }

  /// Geometry edits: derived knot data stays valid.
  void set_point(VertexId v, const Point3& p) { points_[v.idx()] = p; }
  void set_weight(VertexId v, double w) { weights_[v.idx()] = w; }

  /// The frame of every face, or the faces that break Rule 1 (face sums).
  const FaceFramesResult& face_frames_result() const;
  /// \throw InvalidModel with the reasons if a face breaks Rule 1.
  const FaceFrames& face_frames() const;
  /// Rule-1 knot vectors in face-local frames, one per vertex; on any topology (undefined, with
  /// the star point named, for a vertex whose rays meet a star point). \throw as face_frames().
  const BigVector<AnchorKnots>& anchor_knots() const;

  /// The global parameterization (chart), or the reasons it cannot be formed.
  const ParameterizationResult& parameterization_result() const;
  /// \throw InvalidModel with the reasons if there is no global parameterization.
  const Parameterization& parameterization() const;
  /// Rule-1 knot vectors in the chart, one per vertex. \throw InvalidModel as parameterization().
  const BigVector<LocalKnots>& local_knots() const;

 private:
  struct Derived;
  const Derived& derived() const;

  TMesh mesh_;
  KnotData knots_;
  std::vector<Point3> points_;
  std::vector<double> weights_;
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const Derived> derived_;
};

}  // namespace loftsman
