#include "loftsman/knots/rule1.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "loftsman/core/errors.h"
#include "loftsman/core/parallel.h"
#include "loftsman/core/tolerances.h"

namespace loftsman {
namespace {

constexpr int sign_of_local(LocalDir d) {
  return d < 2 ? 1 : -1;
}

// The outgoing halfedges of a vertex counter-clockwise with their angle from the first, in
// quarter turns: a face where the vertex is a corner spans 1, one where it lies on a side 2. On
// the boundary the fan runs from the first edge after the outside round to the outgoing boundary
// halfedge, so its angles are not taken modulo anything. Fixed storage with an angle -> halfedge
// table: the walk asks it at every vertex it passes.
class Fan {
 public:
  // A vertex with more edges has more than four quarter turns: a star point whatever its faces.
  static constexpr int kMax = 16;

  void build(const TMesh& m, VertexId v) {
    n_ = 0;
    mask_ = 0;
    const HalfedgeId h0 = m.halfedge(v);
    boundary_ = m.is_boundary(h0);
    const HalfedgeId start = boundary_ ? m.ccw_rotated(h0) : h0;
    int a = 0;
    HalfedgeId h = start;
    do {
      if (n_ == kMax) {
        star_ = true;
        return;
      }
      h_[n_] = h;
      angle_[n_] = a;
      index_[a] = static_cast<std::int8_t>(n_);
      mask_ |= std::uint64_t{1} << a;
      ++n_;
      if (m.is_boundary(h)) break;  // the outgoing boundary halfedge closes a boundary fan
      a += m.starts_at_corner(h) ? 1 : 2;
      h = m.ccw_rotated(h);
    } while (h != start);
    total_ = a;  // interior: the full turn; boundary: the angle of the last halfedge
    // As TMesh::is_star: other than four quarter turns inside, more than three on the boundary.
    star_ = boundary_ ? total_ > 3 : total_ != 4;
  }

  bool is_star() const { return star_; }

  // Where direction `a` quarter turns counter-clockwise from the reference halfedge r points.
  struct Target {
    enum Kind { kEdge, kFace, kLeave, kStar } kind;
    HalfedgeId h;  // kEdge: the halfedge straight on; kFace: the one whose face the ray enters
    EdgeId e;      // kLeave: the boundary edge the ray leaves through (invalid: none, clamped)
  };
  Target toward(HalfedgeId r, int a) const {
    const int ar = angle_of(r);
    if (star_ || ar < 0) return {Target::kStar, {}, {}};  // (r is always in the fan)
    int goal;
    if (!boundary_) {
      goal = (ar + a) % 4;
    } else {
      // At most one of the two ways round stays inside a fan of at most three quarter turns.
      const int ccw = ar + a, cw = ar + a - 4;
      const bool in_ccw = ccw <= total_, in_cw = cw >= 0;
      if (!in_ccw && !in_cw) {
        // Out of the mesh: through the boundary edge perpendicular to the ray, the outgoing
        // boundary halfedge's first (as the walk around the vertex meets it first).
        EdgeId e;
        if (ccw == total_ + 1)
          e = TMesh::edge(h_[n_ - 1]);
        else if (cw == -1)
          e = TMesh::edge(h_[0]);
        return {Target::kLeave, {}, e};
      }
      goal = in_ccw ? ccw : cw;
    }
    if (has(goal)) return {Target::kEdge, h_[index_[goal]], {}};
    // Strictly inside a sector: one of two quarter turns (a face the vertex lies on the side of),
    // which starts a quarter turn before the goal.
    const int before = boundary_ ? goal - 1 : (goal + 3) % 4;
    if (before >= 0 && has(before)) return {Target::kFace, h_[index_[before]], {}};
    return {Target::kStar, {}, {}};  // cannot happen on a consistent fan
  }

  // True if some edge is perpendicular to a ray leaving along direction `a` from r.
  bool has_perpendicular(HalfedgeId r, int a) const {
    const int ar = angle_of(r);
    if (ar < 0) return false;
    if (!boundary_) return has((ar + a + 1) % 4) || has((ar + a + 3) % 4);
    for (int q : {a + 1, a - 1, a + 3, a - 3})
      if (ar + q >= 0 && ar + q <= total_ && has(ar + q)) return true;
    return false;
  }

 private:
  bool has(int angle) const { return (mask_ >> angle) & 1u; }
  int angle_of(HalfedgeId h) const {
    for (int i = 0; i < n_; ++i)
      if (h_[i] == h) return angle_[i];
    return -1;
  }

  std::array<HalfedgeId, kMax> h_;
  std::array<int, kMax> angle_;
  std::array<std::int8_t, 2 * kMax + 1> index_;  // by angle, valid where mask_ has the bit
  std::uint64_t mask_ = 0;
  int n_ = 0, total_ = 0;
  bool boundary_ = false, star_ = false;
};

class LocalRayCaster {
 public:
  LocalRayCaster(const TMesh& m, const KnotData& k, const FaceFrames& fr) : m_(m), k_(k), fr_(fr) {}

  // The ray from from_vertex(from) in direction d of the frame of face(from).
  RayReach cast(HalfedgeId from, LocalDir d) {
    const VertexId origin = m_.from_vertex(from);
    if (origin != origin_vertex_) {
      origin_fan_.build(m_, origin);
      origin_vertex_ = origin;
    }
    RayReach out;
    n_hits_ = 0;
    along_ = 0;
    VertexId at = origin;   // the ray is at this vertex,
    HalfedgeId ref = from;  // heading `rel` quarter turns counter-clockwise from this halfedge,
    int rel = turn(d, -FaceFrames::dir(m_, from));
    FaceId face;  // or inside this face, heading `dir`, at coordinate `across`
    LocalDir dir = 0;
    double across = 0;
    const std::size_t limit = 4 * (m_.n_halfedges() + m_.n_faces()) + 16;
    for (std::size_t step = 0; n_hits_ < 2; ++step) {
      if (step > limit)
        throw InvalidModel("Rule-1 ray from vertex " + std::to_string(origin.idx()) +
                           " does not terminate: the mesh is inconsistent");
      if (at.is_valid()) {
        const Fan::Target go = fan_at(at).toward(ref, rel);
        if (go.kind == Fan::Target::kStar) {
          out.star = at;
          out.blocked = true;
          return out;
        }
        if (go.kind == Fan::Target::kLeave) {
          leave_mesh(go.e);
          break;
        }
        if (go.kind == Fan::Target::kEdge) {
          const double step = k_.interval(TMesh::edge(go.h));
          along_ += step;
          at = m_.to_vertex(go.h);
          ref = TMesh::opposite(go.h);
          rel = 2;
          const Fan& fan = fan_at(at);
          if (fan.is_star()) {
            // A star point along a spoke is a hit (it has edges across the ray); there is no
            // straight on past it, so a knot still needed continues by the spoke's interval: a
            // stand-in that no piece outside the star point's rings depends on.
            hit(along_);
            hit(along_ + step);
            out.reach = hits_;
            out.star = at;
            return out;
          }
          if (fan.has_perpendicular(ref, rel)) hit(along_);
          continue;
        }
        // Into the face on whose side `at` lies, perpendicular to that side.
        face = m_.face(go.h);
        const LocalDir side = FaceFrames::dir(m_, go.h);
        dir = turn(side, 1);
        across = along_axis(fr_.at(go.h), side);
        at = VertexId();
      }
      along_ += fr_.extent(face, dir);
      // The exit side runs in direction dir + 1; its halfedges from its first corner.
      const LocalDir exit_dir = turn(dir, 1);
      side_.clear();
      HalfedgeId first;
      m_.for_each_face_halfedge(face, [&](HalfedgeId h) {
        if (FaceFrames::dir(m_, h) == exit_dir && m_.starts_at_corner(h)) first = h;
      });
      for (HalfedgeId g = first; first.is_valid() && FaceFrames::dir(m_, g) == exit_dir &&
                                 (side_.empty() || !m_.starts_at_corner(g));
           g = m_.next(g))
        side_.push_back(g);
      auto coord = [&](HalfedgeId h) { return along_axis(fr_.at(h), exit_dir); };  // from_vertex(h)
      const double tol = fr_.tolerance;
      bool through_vertex = false;
      for (std::size_t i = 0; i + 1 < side_.size(); ++i) {
        if (std::abs(coord(side_[i + 1]) - across) <= tol) {
          at = m_.to_vertex(side_[i]);
          // A star point on the side of the face the ray crosses (not a corner of it, which the
          // star layer's preconditions rule out) stops the ray with no knots.
          if (fan_at(at).is_star()) {
            out.star = at;
            out.blocked = true;
            return out;
          }
          hit(along_);
          ref = side_[i + 1];
          rel = turn(dir, -exit_dir);
          through_vertex = true;
          break;
        }
      }
      if (through_vertex) continue;
      HalfedgeId exit;
      if (!side_.empty()) {
        const double c0 = coord(side_.front()), c1 = coord(m_.next(side_.back()));
        if (std::abs(across - c0) <= tol)
          exit = side_.front();
        else if (std::abs(across - c1) <= tol)
          exit = side_.back();
        else
          for (std::size_t i = 0; i < side_.size() && !exit.is_valid(); ++i) {
            const double a = coord(side_[i]), b = i + 1 < side_.size() ? coord(side_[i + 1]) : c1;
            if ((a < across && across < b) || (b < across && across < a)) exit = side_[i];
          }
      }
      if (!exit.is_valid())
        throw InvalidModel("Rule-1 ray from vertex " + std::to_string(origin.idx()) +
                           " cannot leave face " + std::to_string(face.idx()) +
                           ": the face is not a rectangle in knot coordinates");
      hit(along_);
      const HalfedgeId beyond = TMesh::opposite(exit);
      if (m_.is_boundary(beyond)) {
        leave_mesh(TMesh::edge(exit));
        break;
      }
      // Into the next face's frame: the crossing point is `gone` along the exit halfedge from its
      // start, which is where `beyond` ends (the start of the halfedge after it).
      const double gone = std::abs(across - coord(exit));
      const LocalDir back = FaceFrames::dir(m_, beyond);
      face = m_.face(beyond);
      dir = turn(back, 1);
      across = along_axis(fr_.at(m_.next(beyond)), back) - sign_of_local(back) * gone;
    }
    out.reach = hits_;
    return out;
  }

 private:
  void hit(double value) {
    if (n_hits_ < 2) hits_[n_hits_++] = value;
  }

  // The fan of v: the ray's origin keeps its own (its four rays start there), the rest share one.
  const Fan& fan_at(VertexId v) {
    if (v == origin_vertex_) return origin_fan_;
    if (v != fan_vertex_) {
      fan_.build(m_, v);
      fan_vertex_ = v;
    }
    return fan_;
  }

  // The ray leaves the mesh through boundary edge e: its phantom intervals follow.
  void leave_mesh(EdgeId e) {
    std::array<double, 2> ph{0.0, 0.0};
    if (e.is_valid()) ph = k_.phantom(e);
    hit(along_ + ph[0]);
    hit(along_ + ph[0] + ph[1]);
  }

  const TMesh& m_;
  const KnotData& k_;
  const FaceFrames& fr_;
  std::array<double, 2> hits_{};
  int n_hits_ = 0;
  double along_ = 0;
  Fan fan_, origin_fan_;  // scratch, reused across rays: the fans of fan_vertex_, origin_vertex_
  VertexId fan_vertex_, origin_vertex_;
  std::vector<HalfedgeId> side_;  // likewise
};

// The first outgoing halfedge of v that has a face: the anchor's frame.
HalfedgeId frame_halfedge(const TMesh& m, VertexId v) {
  HalfedgeId found;
  m.for_each_outgoing(v, [&](HalfedgeId h) {
    if (!m.is_boundary(h)) found = h;
    return !found.is_valid();
  });
  return found;
}

AnchorKnots anchor_knots(const TMesh& m, LocalRayCaster& rc, const FaceFrames& fr, VertexId v) {
  AnchorKnots a;
  const HalfedgeId h = frame_halfedge(m, v);
  if (!h.is_valid()) return a;
  std::array<std::array<double, 2>, 4> reach;
  for (LocalDir d = 0; d < 4; ++d) {
    const RayReach r = rc.cast(h, d);
    if (r.star.is_valid()) a.star = r.star;
    if (r.blocked) return a;
    reach[static_cast<std::size_t>(d)] = r.reach;
  }
  a.face = m.face(h);
  a.at = fr.at(h);
  a.s = {reach[2][1] - reach[2][0], reach[2][0], reach[0][0], reach[0][1] - reach[0][0]};
  a.t = {reach[3][1] - reach[3][0], reach[3][0], reach[1][0], reach[1][1] - reach[1][0]};
  return a;
}

}  // namespace

std::array<double, 2> AnchorKnots::reach(LocalDir d) const {
  switch (d) {
    case 0:
      return {s[2], s[2] + s[3]};
    case 1:
      return {t[2], t[2] + t[3]};
    case 2:
      return {s[1], s[1] + s[0]};
    default:
      return {t[1], t[1] + t[0]};
  }
}

RayReach cast_local_ray(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                        HalfedgeId from, LocalDir d) {
  return LocalRayCaster(mesh, knots, frames).cast(from, d);
}

BigVector<AnchorKnots> compute_anchor_knots(const TMesh& mesh, const KnotData& knots,
                                            const FaceFrames& frames) {
  // Every vertex's rays are its own: blocks of vertices run in parallel, each with its caster.
  BigVector<AnchorKnots> out(mesh.n_vertices());
  parallel_for(mesh.n_vertices(), [&](std::size_t begin, std::size_t end) {
    LocalRayCaster rc(mesh, knots, frames);
    for (std::size_t i = begin; i < end; ++i)
      out[i] = mesh.is_isolated(VertexId(i)) ? AnchorKnots{}
                                             : anchor_knots(mesh, rc, frames, VertexId(i));
  });
  return out;
}

BigVector<LocalKnots> chart_knots(const TMesh& mesh, const Parameterization& chart,
                                  const BigVector<AnchorKnots>& anchors) {
  BigVector<LocalKnots> out(mesh.n_vertices());
  parallel_for(mesh.n_vertices(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const VertexId v(i);
      if (mesh.is_isolated(v)) {
        out[i] = LocalKnots{};
        continue;
      }
      const AnchorKnots& a = anchors[i];
      if (!a.is_defined())
        throw InvalidModel("vertex " + std::to_string(i) +
                           " has no Rule-1 knot vectors: a ray from it meets star point " +
                           std::to_string(a.star.idx()));
      // Local direction k of the anchor's face runs in chart direction g0 + k.
      const int g0 = static_cast<int>(chart.dir(mesh.halfedge(a.face)));
      const Param p = chart.param(v);
      auto ray = [&](Dir g) { return a.reach(turn(static_cast<int>(g), -g0)); };
      const auto sp = ray(Dir::kPlusS), sm = ray(Dir::kMinusS), tp = ray(Dir::kPlusT),
                 tm = ray(Dir::kMinusT);
      LocalKnots& k = out[i];
      k.s = {p.s - sm[1], p.s - sm[0], p.s, p.s + sp[0], p.s + sp[1]};
      k.t = {p.t - tm[1], p.t - tm[0], p.t, p.t + tp[0], p.t + tp[1]};
      // The anchor is on a line; its knots are near it along the lines.
      const std::size_t hs = chart.line_index(p.s, Dir::kPlusS),
                        ht = chart.line_index(p.t, Dir::kPlusT);
      for (int i : {0, 1, 3, 4}) {  // the middle knots are the anchor's own, exact lines
        k.s[i] = chart.snap(k.s[i], Dir::kPlusS, hs);
        k.t[i] = chart.snap(k.t[i], Dir::kPlusT, ht);
      }
    }
  });
  return out;
}

BigVector<LocalKnots> compute_local_knots(const TMesh& mesh, const KnotData& knots,
                                          const Parameterization& p) {
  const FaceFramesResult fr = compute_face_frames(mesh, knots);
  if (!fr.ok) throw InvalidModel(fr.problems.front().message);
  return chart_knots(mesh, p, compute_anchor_knots(mesh, knots, fr.frames));
}

std::array<double, 2> cast_ray(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                               const Parameterization& p, VertexId v, Dir d) {
  const HalfedgeId h = frame_halfedge(mesh, v);
  if (!h.is_valid()) throw InvalidInput("vertex " + std::to_string(v.idx()) + " is on no face");
  const int g0 = static_cast<int>(p.dir(mesh.halfedge(mesh.face(h))));
  const RayReach r = cast_local_ray(mesh, knots, frames, h, turn(static_cast<int>(d), -g0));
  if (r.star.is_valid())
    throw InvalidModel("the ray from vertex " + std::to_string(v.idx()) + " meets star point " +
                       std::to_string(r.star.idx()));
  const int sign = sign_of(d);
  const double a = p.along(v, d);
  return {p.snap(a + sign * r.reach[0], d), p.snap(a + sign * r.reach[1], d)};
}

}  // namespace loftsman
