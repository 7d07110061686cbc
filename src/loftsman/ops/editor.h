#pragma once
/// \file editor.h
/// The one gateway for edits (docs/architecture.md): every change to a surface goes through an
/// Editor, which checks it first (each operation has a check_ twin that returns the reason it
/// would refuse, empty when it would not), applies it, keeps the Bezier cache current (the moved
/// points' supports for geometry edits, the elements an edit touched for topology edits, a full
/// extraction only when vertex ids were renumbered) and records it for undo and redo.

#include <memory>
#include <string>
#include <vector>

#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/ops/crease.h"
#include "loftsman/ops/delete.h"
#include "loftsman/ops/extrude.h"
#include "loftsman/ops/join.h"
#include "loftsman/ops/merge.h"
#include "loftsman/ops/refine.h"

namespace loftsman {

class Editor {
 public:
  /// \throw InvalidModel if the surface cannot be extracted (invalid, or star points whose
  /// construction's preconditions fail).
  explicit Editor(TSpline surface);

  const TSpline& surface() const { return surface_; }
  /// Always the Bezier mesh of surface().
  const BezierMesh& bezier() const { return *bezier_; }

  // -- geometry ------------------------------------------------------------------------------
  std::string check_move(VertexId v, const Point3& to) const;
  void move(VertexId v, const Point3& to);
  std::string check_set_weight(VertexId v, double w) const;
  void set_weight(VertexId v, double w);

  // -- topology ------------------------------------------------------------------------------
  std::string check_refine(const std::vector<KnotLine>& lines) const;
  RefineReport refine(const std::vector<KnotLine>& lines, const RefineOptions& options = {});
  std::string check_delete(VertexId v, const DeleteOptions& options = {}) const;
  DeleteReport delete_point(VertexId v, const DeleteOptions& options = {});
  std::string check_crease(const EdgeChain& chain, CreaseKind kind) const;
  CreaseReport crease(const EdgeChain& chain, CreaseKind kind);
  std::string check_uncrease(const EdgeChain& chain) const;
  UncreaseReport uncrease(const EdgeChain& chain);
  /// Joins `other` to this surface along `mine` / `theirs`; this surface's vertex ids stay.
  std::string check_merge(DomainSide mine, const TSpline& other, DomainSide theirs,
                          const MergeOptions& options = {}) const;
  MergeReport merge(DomainSide mine, const TSpline& other, DomainSide theirs,
                    const MergeOptions& options = {});

  /// Joins this surface (part 0 of `joins`) and `others` (parts 1, 2, ...) along full sides into
  /// one, with star points where three, five or more meet at a corner (ops/join.h). Vertex ids
  /// are renumbered.
  std::string check_join(const std::vector<TSpline>& others, const std::vector<SideJoin>& joins,
                         const JoinOptions& options = {}) const;
  JoinReport join(const std::vector<TSpline>& others, const std::vector<SideJoin>& joins,
                  const JoinOptions& options = {});

  std::string check_extrude(const ExtrudeOptions& options) const;
  ExtrudeReport extrude(const ExtrudeOptions& options);

  /// Any other edit made by a free function of ops/: `edited` replaces the surface. `ids_stable`
  /// says old vertex ids keep their meaning (new ones appended), so the cache is rebuilt only where
  /// the edit reached. \throw InvalidModel if `edited` cannot be extracted; nothing changes then.
  void replace(TSpline edited, const std::string& what, bool ids_stable);

  // -- history -------------------------------------------------------------------------------
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  /// What undo / redo would revert or repeat ("move vertex 12", "refine: 3 knot lines", ...).
  std::string undo_name() const { return undo_.empty() ? std::string() : undo_.back().what; }
  std::string redo_name() const { return redo_.empty() ? std::string() : redo_.back().what; }
  /// \throw InvalidInput if there is nothing to undo / redo.
  void undo();
  void redo();
  /// How many Bezier elements the last change recomputed (a measure that edits stay local).
  std::size_t last_rebuilt() const { return last_rebuilt_; }

 private:
  /// A geometry step keeps the values of the points it changed (cheap on big models); a topology
  /// step keeps the whole surface on its other side.
  struct Step {
    std::string what;
    std::vector<VertexId> moved;
    std::vector<Point3> points;   ///< of `moved`, on the other side of the step
    std::vector<double> weights;  ///< of `moved`, on the other side of the step
    TSpline other;                ///< topology steps: the surface on the other side
    bool ids_stable = true;       ///< vertex ids keep their meaning across it
  };
  void geometry(VertexId v, const Point3& p, double w, std::string what);
  void topology(TSpline next, std::string what, bool ids_stable);
  /// Crosses `step` (either way): installs its other side and leaves this side in it.
  void cross(Step& step);

  TSpline surface_;
  std::unique_ptr<BezierMesh> bezier_;
  std::vector<Step> undo_, redo_;
  std::size_t last_rebuilt_ = 0;
};

}  // namespace loftsman
