#pragma once
// The Rule-1 walk over the global (s, t) chart: the implementation of rule1.cpp before knot vectors
// were derived in face-local frames. Kept, unchanged but for its name, as the reference the local
// frames are tested against on every chart-having mesh (tests/knots/face_frames_test.cpp,
// tests/io/frames_corpus_test.cpp).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/knots/rule1.h"

namespace loftsman::testing {

class GlobalRayCaster {
 public:
  GlobalRayCaster(const TMesh& m, const KnotData& k, const Parameterization& p)
      : m_(m), k_(k), p_(p) {}

  std::array<double, 2> cast(VertexId v, Dir d) {
    d_ = d;
    sign_ = sign_of(d);
    across_ = p_.across(v, d);
    n_hits_ = 0;
    VertexId at = v;      // the ray is at this vertex, on the vertex's own row
    HalfedgeId crossing;  // or it has just crossed into the face on the left of this halfedge
    const std::size_t limit = 4 * (m_.n_halfedges() + m_.n_faces()) + 16;
    for (std::size_t step = 0; n_hits_ < 2; ++step) {
      if (step > limit)
        throw InvalidModel("Rule-1 ray from vertex " + std::to_string(v.idx()) + " in direction " +
                           to_string(d) + " does not terminate: the mesh is inconsistent");
      if (at.is_valid()) {
        if (HalfedgeId h = out_along(at, d_); h.is_valid()) {
          at = m_.to_vertex(h);
          if (has_perpendicular_edge(at)) hit(p_.along(at, d_));
          continue;
        }
        const HalfedgeId sector = sector_toward(at);
        if (!sector.is_valid() || m_.is_boundary(sector)) {
          leave_mesh(boundary_edge_at(at), p_.along(at, d_));
          break;
        }
        crossing = sector;
        at = VertexId();
      }
      // Cross face(crossing) to the side opposite the entry: the side running in rot(d, +1).
      const FaceId f = m_.face(crossing);
      const auto [vertex_exit, edge_exit] = exit_of(f, v);
      if (vertex_exit.is_valid()) {
        hit(p_.along(vertex_exit, d_));
        at = vertex_exit;
        continue;
      }
      const VertexId on_side = m_.from_vertex(edge_exit);
      hit(p_.along(on_side, d_));
      const HalfedgeId beyond = TMesh::opposite(edge_exit);
      if (m_.is_boundary(beyond)) {
        leave_mesh(TMesh::edge(edge_exit), p_.along(on_side, d_));
        break;
      }
      crossing = beyond;
    }
    return hits_;
  }

 private:
  void hit(double value) {
    if (n_hits_ < 2) hits_[n_hits_++] = value;
  }

  // The ray leaves the mesh through boundary edge e at knot value a: phantom intervals follow.
  void leave_mesh(EdgeId e, double a) {
    std::array<double, 2> ph{0.0, 0.0};
    if (e.is_valid()) ph = k_.phantom(e);
    hit(a + sign_ * ph[0]);
    hit(a + sign_ * (ph[0] + ph[1]));
  }

  HalfedgeId out_along(VertexId u, Dir d) const {
    HalfedgeId found;
    m_.for_each_outgoing(u, [&](HalfedgeId h) {
      if (p_.dir(h) == d) found = h;
      return !found.is_valid();
    });
    return found;
  }

  bool has_perpendicular_edge(VertexId u) const {
    bool found = false;
    m_.for_each_outgoing(u, [&](HalfedgeId h) {
      found = is_s_dir(p_.dir(h)) != is_s_dir(d_);
      return !found;
    });
    return found;
  }

  // The outgoing halfedge whose left sector (up to the next edge counter-clockwise) contains the
  // ray's direction strictly; invalid if none (cannot happen on a consistent mesh).
  HalfedgeId sector_toward(VertexId u) const {
    HalfedgeId found;
    m_.for_each_outgoing(u, [&](HalfedgeId h) {
      const int a = static_cast<int>(p_.dir(h));
      const int b = static_cast<int>(p_.dir(m_.ccw_rotated(h)));
      int span = (b - a + 4) % 4;
      if (span == 0) span = 4;
      const int off = (static_cast<int>(d_) - a + 4) % 4;
      if (off > 0 && off < span) found = h;
      return !found.is_valid();
    });
    return found;
  }

  // A boundary edge at u perpendicular to the ray: the one the ray leaves through.
  EdgeId boundary_edge_at(VertexId u) const {
    EdgeId found;
    m_.for_each_outgoing(u, [&](HalfedgeId h) {
      if (m_.is_boundary(TMesh::edge(h)) && is_s_dir(p_.dir(h)) != is_s_dir(d_))
        found = TMesh::edge(h);
      return !found.is_valid();
    });
    return found;
  }

  // Where the ray leaves face f: a non-corner vertex on the exit side at the ray's knot value, or
  // else the halfedge of the exit side it crosses. Never a corner: a ray inside a face that
  // reached a corner would be running along the face's side, which is another row.
  std::pair<VertexId, HalfedgeId> exit_of(FaceId f, VertexId origin) const {
    const Dir side_dir = rotate(d_, 1);
    // The exit side's halfedges, from its first corner (faces start at corner 0, so the side
    // may wrap around the loop's start).
    ordered_.clear();
    HalfedgeId first;
    m_.for_each_face_halfedge(f, [&](HalfedgeId h) {
      if (p_.dir(h) == side_dir && m_.starts_at_corner(h)) first = h;
    });
    if (first.is_valid())
      for (HalfedgeId g = first;
           p_.dir(g) == side_dir && (ordered_.empty() || !m_.starts_at_corner(g)); g = m_.next(g))
        ordered_.push_back(g);
    const auto& ordered = ordered_;
    for (std::size_t i = 0; i + 1 < ordered.size(); ++i) {
      VertexId y = m_.to_vertex(ordered[i]);
      if (p_.across(y, d_) == across_) return {y, HalfedgeId()};
    }
    if (!ordered.empty()) {
      const double first = p_.across(m_.from_vertex(ordered.front()), d_);
      const double last = p_.across(m_.to_vertex(ordered.back()), d_);
      if (across_ == first) return {VertexId(), ordered.front()};
      if (across_ == last) return {VertexId(), ordered.back()};
      for (HalfedgeId h : ordered) {
        const double a = p_.across(m_.from_vertex(h), d_), b = p_.across(m_.to_vertex(h), d_);
        if ((a < across_ && across_ < b) || (b < across_ && across_ < a)) return {VertexId(), h};
      }
    }
    throw InvalidModel("Rule-1 ray from vertex " + std::to_string(origin.idx()) +
                       " cannot leave face " + std::to_string(f.idx()) +
                       ": the face is not a rectangle in knot coordinates");
  }

  const TMesh& m_;
  const KnotData& k_;
  const Parameterization& p_;
  Dir d_ = Dir::kPlusS;
  int sign_ = 1;
  double across_ = 0;
  std::array<double, 2> hits_{};
  int n_hits_ = 0;
  mutable std::vector<HalfedgeId> ordered_;  // scratch, reused across rays
};

/// Rule-1 knot vectors of every vertex by the global walk.
inline BigVector<LocalKnots> global_rule1_knots(const TMesh& mesh, const KnotData& knots,
                                                const Parameterization& p) {
  BigVector<LocalKnots> out(mesh.n_vertices());
  GlobalRayCaster rc(mesh, knots, p);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    VertexId v(i);
    if (mesh.is_isolated(v)) continue;
    const Param a = p.param(v);
    const auto sp = rc.cast(v, Dir::kPlusS), sm = rc.cast(v, Dir::kMinusS);
    const auto tp = rc.cast(v, Dir::kPlusT), tm = rc.cast(v, Dir::kMinusT);
    out[i].s = {sm[1], sm[0], a.s, sp[0], sp[1]};
    out[i].t = {tm[1], tm[0], a.t, tp[0], tp[1]};
  }
  return out;
}

}  // namespace loftsman::testing
