#include "loftsman/ops/editor.h"

#include <cmath>

#include "loftsman/core/errors.h"

namespace loftsman {

Editor::Editor(TSpline surface)
    : surface_(std::move(surface)),
      bezier_(std::make_unique<BezierMesh>(surface_)),
      last_rebuilt_(bezier_->n_rebuilt()) {}

std::string Editor::check_move(VertexId v, const Point3& to) const {
  if (v.idx() >= surface_.n_control_points())
    return "there is no control point " + std::to_string(v.idx());
  if (!std::isfinite(to.x) || !std::isfinite(to.y) || !std::isfinite(to.z))
    return "the new position is not finite";
  return {};
}

void Editor::move(VertexId v, const Point3& to) {
  if (const std::string why = check_move(v, to); !why.empty()) throw InvalidInput(why);
  geometry(v, to, surface_.weight(v), "move control point " + std::to_string(v.idx()));
}

std::string Editor::check_set_weight(VertexId v, double w) const {
  if (v.idx() >= surface_.n_control_points())
    return "there is no control point " + std::to_string(v.idx());
  if (!(w > 0) || !std::isfinite(w)) return "a weight must be finite and > 0";
  return {};
}

void Editor::set_weight(VertexId v, double w) {
  if (const std::string why = check_set_weight(v, w); !why.empty()) throw InvalidInput(why);
  geometry(v, surface_.point(v), w, "set the weight of control point " + std::to_string(v.idx()));
}

std::string Editor::check_refine(const std::vector<KnotLine>& lines) const {
  return loftsman::check_refine(surface_, lines);
}

RefineReport Editor::refine(const std::vector<KnotLine>& lines, const RefineOptions& options) {
  RefineReport rep;
  TSpline next = loftsman::refine(surface_, lines, options, &rep);
  topology(
      std::move(next),
      "refine: " + std::to_string(rep.points_after - rep.points_before) + " control points added",
      true);
  return rep;
}

std::string Editor::check_delete(VertexId v, const DeleteOptions& options) const {
  return loftsman::check_delete(surface_, v, options);
}

DeleteReport Editor::delete_point(VertexId v, const DeleteOptions& options) {
  DeleteReport rep;
  TSpline next = loftsman::delete_point(surface_, v, options, &rep);
  topology(std::move(next), "delete control point " + std::to_string(v.idx()), false);
  return rep;
}

std::string Editor::check_crease(const EdgeChain& chain, CreaseKind kind) const {
  return loftsman::check_crease(surface_, chain, kind);
}

CreaseReport Editor::crease(const EdgeChain& chain, CreaseKind kind) {
  CreaseReport rep;
  TSpline next = loftsman::crease(surface_, chain, kind, &rep);
  topology(std::move(next), kind == CreaseKind::kHard ? "crease" : "soft crease", true);
  return rep;
}

std::string Editor::check_uncrease(const EdgeChain& chain) const {
  return loftsman::check_uncrease(surface_, chain);
}

UncreaseReport Editor::uncrease(const EdgeChain& chain) {
  UncreaseReport rep;
  TSpline next = loftsman::uncrease(surface_, chain, &rep);
  topology(std::move(next), "remove a crease", false);
  return rep;
}

std::string Editor::check_merge(DomainSide mine, const TSpline& other, DomainSide theirs,
                                const MergeOptions& options) const {
  return loftsman::check_merge(surface_, mine, other, theirs, options);
}

MergeReport Editor::merge(DomainSide mine, const TSpline& other, DomainSide theirs,
                          const MergeOptions& options) {
  MergeReport rep;
  TSpline next = loftsman::merge(surface_, mine, other, theirs, options, &rep);
  // A C0 merge keeps this surface's ids and knot coordinates; C2 opens intervals at the seam,
  // which the rebuild constructor treats as a knot edit there.
  topology(std::move(next), "merge a surface", true);
  return rep;
}

namespace {

std::vector<TSpline> with_first(const TSpline& first, const std::vector<TSpline>& others) {
  std::vector<TSpline> parts{first};
  parts.insert(parts.end(), others.begin(), others.end());
  return parts;
}

}  // namespace

std::string Editor::check_join(const std::vector<TSpline>& others,
                               const std::vector<SideJoin>& joins,
                               const JoinOptions& options) const {
  return loftsman::check_join(with_first(surface_, others), joins, options);
}

JoinReport Editor::join(const std::vector<TSpline>& others, const std::vector<SideJoin>& joins,
                        const JoinOptions& options) {
  JoinReport rep;
  TSpline next = loftsman::join(with_first(surface_, others), joins, options, &rep);
  topology(std::move(next), "join " + std::to_string(others.size() + 1) + " surfaces", false);
  return rep;
}

std::string Editor::check_extrude(const ExtrudeOptions& options) const {
  return loftsman::check_extrude(surface_, options);
}

ExtrudeReport Editor::extrude(const ExtrudeOptions& options) {
  ExtrudeReport rep;
  TSpline next = loftsman::extrude(surface_, options, &rep);
  topology(std::move(next),
           "extrude " + std::to_string(options.faces.size()) +
               (options.faces.size() == 1 ? " face" : " faces"),
           true);
  return rep;
}

void Editor::replace(TSpline edited, const std::string& what, bool ids_stable) {
  topology(std::move(edited), what, ids_stable);
}

void Editor::geometry(VertexId v, const Point3& p, double w, std::string what) {
  Step step{std::move(what), {v}, {p}, {w}, {}, true};
  cross(step);
  undo_.push_back(std::move(step));
  redo_.clear();
}

void Editor::topology(TSpline next, std::string what, bool ids_stable) {
  Step step{std::move(what), {}, {}, {}, std::move(next), ids_stable};
  cross(step);
  undo_.push_back(std::move(step));
  redo_.clear();
}

void Editor::cross(Step& step) {
  if (!step.moved.empty()) {
    for (std::size_t i = 0; i < step.moved.size(); ++i) {
      const VertexId v = step.moved[i];
      const Point3 p = surface_.point(v);
      const double w = surface_.weight(v);
      surface_.set_point(v, step.points[i]);
      surface_.set_weight(v, step.weights[i]);
      step.points[i] = p;
      step.weights[i] = w;
    }
    last_rebuilt_ = bezier_->update_points(surface_, step.moved);
    return;
  }
  // Build the new cache first: if the surface is refused, this editor is left as it was.
  std::unique_ptr<BezierMesh> bm =
      step.ids_stable ? std::make_unique<BezierMesh>(step.other, *bezier_, surface_)
                      : std::make_unique<BezierMesh>(step.other);
  last_rebuilt_ = bm->n_rebuilt();
  std::swap(surface_, step.other);
  bezier_ = std::move(bm);
}

void Editor::undo() {
  if (undo_.empty()) throw InvalidInput("there is nothing to undo");
  cross(undo_.back());
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
}

void Editor::redo() {
  if (redo_.empty()) throw InvalidInput("there is nothing to redo");
  cross(redo_.back());
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
}

}  // namespace loftsman
