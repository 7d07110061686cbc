#include "loftsman/ops/topology_edit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/core/tolerances.h"

namespace loftsman {
namespace {

double along(const Param& p, bool s_axis) {
  return s_axis ? p.s : p.t;
}

std::string pair_name(VertexId a, VertexId b) {
  return std::to_string(a.idx()) + "-" + std::to_string(b.idx());
}

}  // namespace

std::uint64_t TopologyEdit::key(VertexId a, VertexId b) {
  const std::uint64_t lo = std::min(a.idx(), b.idx()), hi = std::max(a.idx(), b.idx());
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

TopologyEdit::TopologyEdit(const TSpline& ts)
    : params_(ts.parameterization().vertex_param.begin(), ts.parameterization().vertex_param.end()),
      points_(ts.points()),
      weights_(ts.weights()),
      removed_(ts.n_control_points(), 0),
      origin_(ts.knots().origin) {
  const TMesh& m = ts.mesh();
  const Parameterization& p = ts.parameterization();
  faces_.reserve(m.n_faces());
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    Face face;
    face.d0 = p.dir(m.halfedge(FaceId(f)));
    int c = 0;
    m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
      if (m.starts_at_corner(h)) face.corners[c++] = static_cast<int>(face.loop.size());
      face.loop.push_back(m.from_vertex(h));
      face_of_[directed(m.from_vertex(h), m.to_vertex(h))] = static_cast<std::uint32_t>(f);
    });
    faces_.push_back(std::move(face));
  }
  edges_.reserve(m.n_edges());
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    edges_[key(m.from_vertex(h), m.to_vertex(h))] = {ts.knots().interval(EdgeId(e)),
                                                     ts.knots().phantom(EdgeId(e))};
  }
}

ParamBox TopologyEdit::box(std::size_t f) const {
  const Face& face = faces_[f];
  ParamBox b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (int c : face.corners) {
    const Param q = params_[face.loop[c].idx()];
    b.s0 = std::min(b.s0, q.s);
    b.s1 = std::max(b.s1, q.s);
    b.t0 = std::min(b.t0, q.t);
    b.t1 = std::max(b.t1, q.t);
  }
  return b;
}

std::vector<VertexId> TopologyEdit::side(const Face& f, int k) const {
  const int n = static_cast<int>(f.loop.size());
  std::vector<VertexId> out;
  const int end = f.corners[(k + 1) % 4];
  for (int i = f.corners[k];; i = (i + 1) % n) {
    out.push_back(f.loop[i]);
    if (i == end) break;
  }
  return out;
}

void TopologyEdit::insert_in_loop(std::size_t f, VertexId a, VertexId b, VertexId v) {
  Face& face = faces_[f];
  const int n = static_cast<int>(face.loop.size());
  for (int i = 0; i < n; ++i)
    if (face.loop[i] == a && face.loop[(i + 1) % n] == b) {
      face.loop.insert(face.loop.begin() + i + 1, v);
      for (int& c : face.corners)
        if (c > i) ++c;
      face_of_.erase(directed(a, b));
      face_of_[directed(a, v)] = static_cast<std::uint32_t>(f);
      face_of_[directed(v, b)] = static_cast<std::uint32_t>(f);
      return;
    }
}

VertexId TopologyEdit::split_edge(VertexId a, VertexId b, double from_a) {
  auto it = edges_.find(key(a, b));
  if (it == edges_.end())
    throw InvalidInput("vertices " + pair_name(a, b) + " are not joined by an edge");
  const EdgeData e = it->second;
  if (!(from_a >= 0 && from_a <= e.interval))
    throw InvalidInput("a split of edge " + pair_name(a, b) + " (knot interval " +
                       std::to_string(e.interval) + ") must be within it, got " +
                       std::to_string(from_a) + " from vertex " + std::to_string(a.idx()));
  const VertexId v(params_.size());
  const Param pa = params_[a.idx()], pb = params_[b.idx()];
  Param pv = pa;
  if (pa.s != pb.s) pv.s = pa.s + (pb.s > pa.s ? from_a : -from_a);
  if (pa.t != pb.t) pv.t = pa.t + (pb.t > pa.t ? from_a : -from_a);
  params_.push_back(pv);
  removed_.push_back(0);
  const double u = e.interval > 0 ? from_a / e.interval : 0.0;
  const double wa = weights_.empty() ? 1.0 : weights_[a.idx()],
               wb = weights_.empty() ? 1.0 : weights_[b.idx()];
  points_.push_back(points_[a.idx()] + u * (points_[b.idx()] - points_[a.idx()]));
  if (!weights_.empty()) weights_.push_back(wa + u * (wb - wa));
  edges_.erase(it);
  edges_[key(a, v)] = {from_a, e.phantom};
  edges_[key(v, b)] = {e.interval - from_a, e.phantom};
  for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    auto f = face_of_.find(directed(x, y));
    if (f != face_of_.end()) insert_in_loop(f->second, x, y, v);
  }
  return v;
}

void TopologyEdit::split_face(std::size_t f, VertexId a, VertexId b) {
  Face face = faces_[f];
  const int n = static_cast<int>(face.loop.size());
  auto locate = [&](VertexId v, int& pos, int& k) {
    pos = static_cast<int>(std::find(face.loop.begin(), face.loop.end(), v) - face.loop.begin());
    if (pos == n) return false;
    for (k = 0; k < 4; ++k) {
      const int c0 = face.corners[k], c1 = face.corners[(k + 1) % 4];
      const bool inside = c0 < c1 ? (pos > c0 && pos < c1) : (pos > c0 || pos < c1);
      if (inside) return true;
    }
    return false;  // a corner
  };
  int pa, pb, ka, kb;
  if (!locate(a, pa, ka) || !locate(b, pb, kb) || kb != (ka + 2) % 4)
    throw InvalidInput("vertices " + pair_name(a, b) + " are not on opposite sides of face " +
                       std::to_string(f) +
                       " away from its corners; a new edge must cross the face from side to side");
  if (edges_.count(key(a, b)))
    throw InvalidInput("vertices " + pair_name(a, b) + " are joined already");
  auto part = [&](int from, int to, int k_from) {
    Face out;
    out.d0 = rotate(face.d0, k_from);
    int c = 0;
    out.corners[c++] = 0;
    for (int i = from;; i = (i + 1) % n) {
      if (i != from && i != to &&
          std::find(face.corners.begin(), face.corners.end(), i) != face.corners.end())
        out.corners[c++] = static_cast<int>(out.loop.size());
      out.loop.push_back(face.loop[i]);
      if (i == to) break;
    }
    out.corners[c] = static_cast<int>(out.loop.size()) - 1;
    return out;
  };
  Face f1 = part(pa, pb, ka), f2 = part(pb, pa, kb);
  const Dir side_dir = rotate(face.d0, ka);
  const Param qa = params_[a.idx()], qb = params_[b.idx()];
  const double interval = is_s_dir(side_dir) ? std::abs(qb.t - qa.t) : std::abs(qb.s - qa.s);
  edges_[key(a, b)] = {interval, {0.0, 0.0}};
  const std::uint32_t i2 = static_cast<std::uint32_t>(faces_.size());
  for (std::size_t i = 0; i + 1 < f2.loop.size(); ++i)
    face_of_[directed(f2.loop[i], f2.loop[i + 1])] = i2;
  face_of_[directed(a, b)] = i2;
  face_of_[directed(b, a)] = static_cast<std::uint32_t>(f);
  faces_[f] = std::move(f1);
  faces_.push_back(std::move(f2));
}

VertexId TopologyEdit::vertex_on_side(std::size_t f, int k, double c, LinePlacement placement,
                                      std::size_t n_old, std::vector<VertexId>& made) {
  std::vector<VertexId> vs = side(faces_[f], k);
  const Dir d = rotate(faces_[f].d0, k);
  const bool s_axis = is_s_dir(d);
  if (sign_of(d) < 0) std::reverse(vs.begin(), vs.end());  // increasing coordinate
  auto coord = [&](VertexId v) { return along(params_[v.idx()], s_axis); };
  auto is_new = [&](VertexId v) { return v.idx() >= n_old; };
  int first = -1, last = -1;
  for (int i = 0; i < static_cast<int>(vs.size()); ++i)
    if (coord(vs[i]) == c) {
      if (is_new(vs[i])) return vs[i];
      if (first < 0) first = i;
      last = i;
    }
  auto make = [&](VertexId u, VertexId w) {
    const VertexId v = split_edge(u, w, std::abs(c - coord(u)));
    (s_axis ? params_[v.idx()].s : params_[v.idx()].t) = c;
    made.push_back(v);
    return v;
  };
  switch (placement) {
    case LinePlacement::kStrict:
      if (first >= 0) return vs[first];
      for (std::size_t i = 0; i + 1 < vs.size(); ++i)
        if (coord(vs[i]) < c && coord(vs[i + 1]) > c) return make(vs[i], vs[i + 1]);
      break;
    case LinePlacement::kAfter:
      if (last >= 0 && last + 1 < static_cast<int>(vs.size())) return make(vs[last], vs[last + 1]);
      break;
    case LinePlacement::kBefore:
      if (first > 0) return make(vs[first - 1], vs[first]);
      break;
  }
  throw InvalidInput("internal: no place for a knot line at " + std::to_string(c) + " on face " +
                     std::to_string(f));
}

std::vector<VertexId> TopologyEdit::insert_line(const KnotLine& line) {
  if (!(line.from <= line.to) || !std::isfinite(line.value) || !std::isfinite(line.from) ||
      !std::isfinite(line.to))
    throw InvalidInput("a knot line needs finite values and from <= to");
  const std::size_t n_old = params_.size();  // ids from here on are made by this insertion
  std::vector<VertexId> made;
  const std::size_t nf = faces_.size();
  // Values within the knot tolerance of an existing knot line are that line (interval sums of
  // different meshes can differ in the last bits).
  const double c = snap(line.value, line.constant_s);
  KnotLine l = line;
  l.from = snap(line.from, !line.constant_s);
  l.to = snap(line.to, !line.constant_s);
  // Sides the new edge joins: for s = c it runs from the +s side to the -s side of a face.
  const Dir from_side = line.constant_s ? Dir::kPlusS : Dir::kMinusT;
  const Dir to_side = line.constant_s ? Dir::kMinusS : Dir::kPlusT;
  for (std::size_t f = 0; f < nf; ++f) {
    const ParamBox b = box(f);
    const double lo = line.constant_s ? b.s0 : b.t0, hi = line.constant_s ? b.s1 : b.t1;
    const double elo = line.constant_s ? b.t0 : b.s0, ehi = line.constant_s ? b.t1 : b.s1;
    const bool meets = (elo < l.to && ehi > l.from) || (elo == ehi && l.from <= elo && elo <= l.to);
    if (!meets) continue;
    bool across = false;
    switch (line.placement) {
      case LinePlacement::kStrict:
        across = lo < c && c < hi;
        break;
      case LinePlacement::kAfter:
        across = lo == c && hi > c;
        break;
      case LinePlacement::kBefore:
        across = hi == c && lo < c;
        break;
    }
    if (!across) continue;
    const int k1 = (static_cast<int>(from_side) - static_cast<int>(faces_[f].d0) + 4) % 4;
    const int k2 = (static_cast<int>(to_side) - static_cast<int>(faces_[f].d0) + 4) % 4;
    const VertexId va = vertex_on_side(f, k1, c, line.placement, n_old, made);
    const VertexId vb = vertex_on_side(f, k2, c, line.placement, n_old, made);
    split_face(f, va, vb);
  }
  return made;
}

std::size_t TopologyEdit::connect_facing() {
  std::size_t added = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    for (bool again = true; again;) {
      again = false;
      for (int k = 0; k < 2 && !again; ++k) {
        const Dir d = rotate(faces_[f].d0, k);
        const bool s_axis = is_s_dir(d);
        std::vector<VertexId> a = side(faces_[f], k), b = side(faces_[f], k + 2);
        // Interior vertices of the two sides, both in increasing coordinate.
        a = {a.begin() + 1, a.end() - 1};
        b = {b.begin() + 1, b.end() - 1};
        if (sign_of(d) < 0) std::reverse(a.begin(), a.end());
        if (sign_of(d) > 0) std::reverse(b.begin(), b.end());
        for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
          const double ca = along(params_[a[i].idx()], s_axis),
                       cb = along(params_[b[j].idx()], s_axis);
          if (ca < cb) {
            ++i;
          } else if (cb < ca) {
            ++j;
          } else {
            split_face(f, a[i], b[j]);
            ++added;
            again = true;  // face f is now one half; look at it again
            break;
          }
        }
      }
    }
  }
  return added;
}

double TopologyEdit::snap(double x, bool s_axis) const {
  double lo = INFINITY, hi = -INFINITY, best = x, dist = INFINITY;
  for (const Param& p : params_) {
    const double v = along(p, s_axis);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (std::abs(v - x) < dist) {
      dist = std::abs(v - x);
      best = v;
    }
  }
  return dist <= tol::kKnotRelative * std::max(hi - lo, 1.0) ? best : x;
}

int TopologyEdit::lines_through(bool constant_s, double c, double at) const {
  bool exists = false;
  int above = 0, below = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const ParamBox b = box(f);
    const double lo = constant_s ? b.s0 : b.t0, hi = constant_s ? b.s1 : b.t1;
    const double elo = constant_s ? b.t0 : b.s0, ehi = constant_s ? b.t1 : b.s1;
    if ((lo != c && hi != c) || at < elo || at > ehi) continue;
    exists = true;
    if (lo == hi) {
      above += elo <= at && at < ehi;
      below += elo < at && at <= ehi;
    }
  }
  return exists ? 1 + std::max(above, below) : 0;
}

TSpline TopologyEdit::build(std::vector<VertexId>* old_to_new) const {
  std::vector<VertexId> map(params_.size());
  std::size_t n = 0;
  for (std::size_t v = 0; v < params_.size(); ++v)
    if (!removed_[v]) map[v] = VertexId(n++);
  auto id = [&](VertexId v) { return map[v.idx()]; };
  FaceList fl;
  fl.points.reserve(n);
  fl.weights.reserve(n);
  for (std::size_t v = 0; v < params_.size(); ++v)
    if (!removed_[v]) {
      fl.points.push_back(points_[v]);
      fl.weights.push_back(weights_[v]);
    }
  fl.origin = origin_;
  if (removed_[origin_.vertex.idx()]) {
    const std::size_t keep =
        static_cast<std::size_t>(std::find(removed_.begin(), removed_.end(), 0) - removed_.begin());
    fl.origin = {VertexId(keep), params_[keep]};
  }
  fl.origin.vertex = id(fl.origin.vertex);
  fl.faces.reserve(faces_.size());
  for (const Face& face : faces_) {
    // Side 0 of every face runs in +s, as the parameterization expects of face 0.
    const int k = (4 - static_cast<int>(face.d0)) % 4;
    const int nl = static_cast<int>(face.loop.size());
    const int start = face.corners[k];
    FaceLoop out;
    out.loop.reserve(nl);
    for (int i = 0; i < nl; ++i) out.loop.push_back(id(face.loop[(start + i) % nl]));
    for (int i = 0; i < 4; ++i)
      out.corners.push_back((face.corners[(k + i) % 4] - start + nl) % nl);
    fl.faces.push_back(std::move(out));
  }
  fl.intervals.reserve(edges_.size());
  for (const auto& [k, e] : edges_) {
    const VertexId a(static_cast<std::size_t>(k >> 32)),
        b(static_cast<std::size_t>(k & 0xffffffffu));
    fl.intervals.push_back({id(a), id(b), e.interval});
    const bool boundary = !face_of_.count(directed(a, b)) || !face_of_.count(directed(b, a));
    if (boundary) fl.phantoms.push_back({id(a), id(b), e.phantom});
  }
  if (old_to_new) *old_to_new = std::move(map);
  return tspline_from_face_list(fl);
}

std::vector<VertexId> TopologyEdit::neighbours(VertexId v) const {
  std::vector<VertexId> out;
  for (const auto& [k, e] : edges_) {
    const VertexId a(static_cast<std::size_t>(k >> 32)),
        b(static_cast<std::size_t>(k & 0xffffffffu));
    if (a == v) out.push_back(b);
    if (b == v) out.push_back(a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

bool is_corner_of(const std::vector<VertexId>& loop, const std::array<int, 4>& corners,
                  VertexId v) {
  for (int c : corners)
    if (loop[c] == v) return true;
  return false;
}

}  // namespace

std::string TopologyEdit::check_remove_edge(VertexId a, VertexId b) const {
  if (!edges_.count(key(a, b))) return "vertices " + pair_name(a, b) + " are not joined by an edge";
  auto f1 = face_of_.find(directed(a, b)), f2 = face_of_.find(directed(b, a));
  if (f1 == face_of_.end() || f2 == face_of_.end())
    return "edge " + pair_name(a, b) + " is on the boundary; removing it would open the surface";
  for (auto f : {f1->second, f2->second})
    for (VertexId v : {a, b})
      if (!is_corner_of(faces_[f].loop, faces_[f].corners, v))
        return "removing edge " + pair_name(a, b) +
               " would leave a face that is not a rectangle (vertex " + std::to_string(v.idx()) +
               " is not a corner of face " + std::to_string(f) + ")";
  return {};
}

void TopologyEdit::remove_edge(VertexId a, VertexId b) {
  if (const std::string why = check_remove_edge(a, b); !why.empty()) throw InvalidInput(why);
  const std::uint32_t i1 = face_of_.at(directed(a, b)), i2 = face_of_.at(directed(b, a));
  const Face f1 = faces_[i1], f2 = faces_[i2];
  // f1 runs ... a, b ...; f2 runs ... b, a .... The merged loop: f1 from b round to a, then f2
  // from after a round to before b.
  auto rotated = [](const Face& f, VertexId first) {
    const int n = static_cast<int>(f.loop.size());
    const int s0 =
        static_cast<int>(std::find(f.loop.begin(), f.loop.end(), first) - f.loop.begin());
    std::vector<VertexId> out;
    for (int i = 0; i < n; ++i) out.push_back(f.loop[(s0 + i) % n]);
    return out;
  };
  const std::vector<VertexId> l1 = rotated(f1, b), l2 = rotated(f2, a);
  Face m;
  m.loop = l1;                                                // b ... a
  m.loop.insert(m.loop.end(), l2.begin() + 1, l2.end() - 1);  // after a ... before b
  // Corners: those of both faces except a and b (each a corner of both, straight once merged).
  std::vector<VertexId> corners;
  for (const Face* f : {&f1, &f2})
    for (int c : f->corners)
      if (f->loop[c] != a && f->loop[c] != b) corners.push_back(f->loop[c]);
  int c = 0;
  for (int i = 0; i < static_cast<int>(m.loop.size()); ++i)
    if (std::find(corners.begin(), corners.end(), m.loop[i]) != corners.end()) m.corners[c++] = i;
  // The direction of side 0: the first corner of the merged loop is a corner of f1 (the loop
  // starts in f1), whose side from there runs as it did in f1.
  const VertexId first = m.loop[m.corners[0]];
  for (int k = 0; k < 4; ++k)
    if (f1.loop[f1.corners[k]] == first) m.d0 = rotate(f1.d0, k);
  edges_.erase(key(a, b));
  face_of_.erase(directed(a, b));
  face_of_.erase(directed(b, a));
  faces_[i1] = std::move(m);
  const int n = static_cast<int>(faces_[i1].loop.size());
  for (int i = 0; i < n; ++i)
    face_of_[directed(faces_[i1].loop[i], faces_[i1].loop[(i + 1) % n])] = i1;
  // Close the gap of f2: the last face takes its index.
  const std::uint32_t last = static_cast<std::uint32_t>(faces_.size() - 1);
  if (i2 != last) {
    faces_[i2] = std::move(faces_[last]);
    const int nl = static_cast<int>(faces_[i2].loop.size());
    for (int i = 0; i < nl; ++i)
      face_of_[directed(faces_[i2].loop[i], faces_[i2].loop[(i + 1) % nl])] = i2;
  }
  faces_.pop_back();
}

bool TopologyEdit::is_dissolvable(VertexId v) const {
  if (removed_[v.idx()]) return false;
  const std::vector<VertexId> nb = neighbours(v);
  if (nb.size() != 2) return false;
  const Param p = params_[v.idx()], a = params_[nb[0].idx()], b = params_[nb[1].idx()];
  const bool same_s = a.s == p.s && b.s == p.s, same_t = a.t == p.t && b.t == p.t;
  if (!same_s && !same_t) return false;
  for (VertexId x : nb)
    for (auto d : {directed(v, x), directed(x, v)}) {
      auto f = face_of_.find(d);
      if (f != face_of_.end() && is_corner_of(faces_[f->second].loop, faces_[f->second].corners, v))
        return false;
    }
  return true;
}

void TopologyEdit::dissolve(VertexId v) {
  if (!is_dissolvable(v))
    throw InvalidInput(
        "vertex " + std::to_string(v.idx()) +
        " cannot be dissolved: it needs exactly two edges along one knot line and no face corner");
  const std::vector<VertexId> nb = neighbours(v);
  const VertexId u = nb[0], w = nb[1];
  const EdgeData e1 = edges_.at(key(u, v)), e2 = edges_.at(key(v, w));
  for (auto [x, y] : {std::pair{u, w}, std::pair{w, u}}) {
    auto f = face_of_.find(directed(x, v));
    if (f == face_of_.end()) continue;
    Face& face = faces_[f->second];
    const int pos =
        static_cast<int>(std::find(face.loop.begin(), face.loop.end(), v) - face.loop.begin());
    face.loop.erase(face.loop.begin() + pos);
    for (int& c : face.corners)
      if (c > pos) --c;
    face_of_[directed(x, y)] = f->second;
    face_of_.erase(directed(x, v));
    face_of_.erase(directed(v, y));
  }
  edges_.erase(key(u, v));
  edges_.erase(key(v, w));
  edges_[key(u, w)] = {e1.interval + e2.interval, e1.phantom};
  removed_[v.idx()] = 1;
}

}  // namespace loftsman
