#include "loftsman/knots/tspline.h"

#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/core/parallel.h"

namespace loftsman {

struct TSpline::Derived {
  FaceFramesResult frames;
  BigVector<AnchorKnots> anchors;
  std::string anchors_error;  // set if Rule 1 could not be applied in the frames
  ParameterizationResult param;
  BigVector<LocalKnots> knots;
  std::string knots_error;  // set if the knot vectors could not be put in the chart
};

TSpline::TSpline(TMesh mesh, KnotData knots, std::vector<Point3> points,
                 std::vector<double> weights)
    : mesh_(std::move(mesh)),
      knots_(std::move(knots)),
      points_(std::move(points)),
      weights_(std::move(weights)) {
  if (weights_.empty()) weights_.assign(points_.size(), 1.0);
  if (knots_.phantoms.empty()) knots_.phantoms.assign(knots_.intervals.size(), {0.0, 0.0});
  if (points_.size() != mesh_.n_vertices() || weights_.size() != mesh_.n_vertices())
    throw InvalidInput("a T-spline needs one control point and one weight per vertex: " +
                       std::to_string(mesh_.n_vertices()) + " vertices, " +
                       std::to_string(points_.size()) + " points, " +
                       std::to_string(weights_.size()) + " weights");
  if (knots_.intervals.size() != mesh_.n_edges() || knots_.phantoms.size() != mesh_.n_edges())
    throw InvalidInput(
        "a T-spline needs one knot interval per edge: " + std::to_string(mesh_.n_edges()) +
        " edges, " + std::to_string(knots_.intervals.size()) + " intervals");
}

TSpline::TSpline(const TSpline& o)
    : mesh_(o.mesh_), knots_(o.knots_), points_(o.points_), weights_(o.weights_) {
  std::lock_guard lock(o.mutex_);
  derived_ = o.derived_;  // immutable, safe to share
}
TSpline& TSpline::operator=(const TSpline& o) {
  if (this == &o) return *this;
  TSpline tmp(o);
  *this = std::move(tmp);
  return *this;
}
TSpline::TSpline(TSpline&& o) noexcept
    : mesh_(std::move(o.mesh_)),
      knots_(std::move(o.knots_)),
      points_(std::move(o.points_)),
      weights_(std::move(o.weights_)),
      derived_(std::move(o.derived_)) {}
TSpline& TSpline::operator=(TSpline&& o) noexcept {
  mesh_ = std::move(o.mesh_);
  knots_ = std::move(o.knots_);
  points_ = std::move(o.points_);
  weights_ = std::move(o.weights_);
  derived_ = std::move(o.derived_);
  return *this;
}
TSpline::~TSpline() = default;

const TSpline::Derived& TSpline::derived() const {
  std::lock_guard lock(mutex_);
  if (!derived_) {
    auto d = std::make_shared<Derived>();
    // The chart does not depend on the frames: it is formed on a second thread meanwhile.
    auto param = async_if_big(mesh_.n_vertices(),
                              [this] { return compute_parameterization(mesh_, knots_); });
    d->frames = compute_face_frames(mesh_, knots_);
    if (d->frames.ok) {
      try {
        d->anchors = compute_anchor_knots(mesh_, knots_, d->frames.frames);
      } catch (const InvalidModel& e) {
        d->anchors_error = e.what();
      }
    }
    d->param = param.get();
    if (d->param.ok) {
      if (!d->frames.ok)
        d->knots_error = d->frames.problems.front().message;
      else if (!d->anchors_error.empty())
        d->knots_error = d->anchors_error;
      else
        try {
          d->knots = chart_knots(mesh_, d->param.param, d->anchors);
        } catch (const InvalidModel& e) {
          d->knots_error = e.what();
        }
    }
    derived_ = std::move(d);
  }
  return *derived_;
}

const FaceFramesResult& TSpline::face_frames_result() const {
  return derived().frames;
}

namespace {

[[noreturn]] void throw_reasons(const char* what, const std::vector<Violation>& problems) {
  std::ostringstream os;
  os << what << ":";
  for (const auto& p : problems) os << "\n  - " << p.message;
  throw InvalidModel(os.str());
}

}  // namespace

const FaceFrames& TSpline::face_frames() const {
  const auto& r = derived().frames;
  if (!r.ok)
    throw_reasons("the surface has faces that are not rectangles in their knot intervals",
                  r.problems);
  return r.frames;
}

const BigVector<AnchorKnots>& TSpline::anchor_knots() const {
  face_frames();
  const auto& d = derived();
  if (!d.anchors_error.empty()) throw InvalidModel(d.anchors_error);
  return d.anchors;
}

const ParameterizationResult& TSpline::parameterization_result() const {
  return derived().param;
}

const Parameterization& TSpline::parameterization() const {
  const auto& r = derived().param;
  if (!r.ok) throw_reasons("the surface has no global knot coordinates", r.problems);
  return r.param;
}

const BigVector<LocalKnots>& TSpline::local_knots() const {
  parameterization();
  const auto& d = derived();
  if (!d.knots_error.empty()) throw InvalidModel(d.knots_error);
  return d.knots;
}

}  // namespace loftsman
