#include "loftsman/knots/parameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "loftsman/core/parallel.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/face_frames.h"

namespace loftsman {
namespace {

std::string vname(VertexId v) {
  return "vertex " + std::to_string(v.idx());
}

// Merges values that agree to `tol` into one (the smallest of the run), so that knot lines reached
// along different paths compare equal exactly, and returns the distinct values in order. Intervals
// below tol are rejected by validate(). A value belongs to the run of the last line at or below it
// (runs are chains of gaps <= tol, and the next run starts more than tol above the last value).
std::vector<double> snap(BigVector<double>& values, double tol) {
  BigVector<double> sorted(values);
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> lines;
  for (std::size_t k = 0; k < sorted.size(); ++k)
    if (k == 0 || sorted[k] - sorted[k - 1] > tol) lines.push_back(sorted[k]);
  parallel_for(values.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      values[i] = *(std::upper_bound(lines.begin(), lines.end(), values[i]) - 1);
  });
  return lines;
}

}  // namespace

ParameterizationResult compute_parameterization(const TMesh& mesh, const KnotData& knots) {
  ParameterizationResult r;
  Parameterization& p = r.param;
  auto problem = [&](std::string msg, std::vector<VertexId> vs = {}, std::vector<FaceId> fs = {}) {
    r.problems.push_back({ViolationKind::kParameterization,
                          Severity::kError,
                          std::move(msg),
                          std::move(vs),
                          {},
                          std::move(fs)});
  };
  if (mesh.n_faces() == 0) {
    problem("the surface has no faces");
    return r;
  }
  // Directions: face 0's side 0 runs in +s; propagate across edges (opposite halfedges run in
  // opposite directions). A conflict means no global parameterization (star point, twisted mesh).
  const std::size_t nf = mesh.n_faces();
  BigVector<int> base(nf, -1);  // direction of side 0 of each face
  base[0] = 0;
  BigVector<FaceId> queue;  // breadth-first: every face enters once, so no pops are needed
  queue.reserve(nf);
  queue.push_back(FaceId(0u));
  bool conflict = false;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const FaceId f = queue[head];
    mesh.for_each_face_halfedge(f, [&](HalfedgeId h) {
      HalfedgeId o = TMesh::opposite(h);
      FaceId g = mesh.face(o);
      if (!g.is_valid()) return;
      const int dh = (base[f.idx()] + mesh.side_of(h)) % 4;
      const int want = ((dh + 2) % 4 - mesh.side_of(o) + 8) % 4;
      if (base[g.idx()] < 0) {
        base[g.idx()] = want;
        queue.push_back(g);
      } else if (base[g.idx()] != want && !conflict) {
        conflict = true;
        problem("faces " + std::to_string(f.idx()) + " and " + std::to_string(g.idx()) +
                    " disagree on the parameter directions of their shared edge (" +
                    vname(mesh.from_vertex(h)) + " to " + vname(mesh.to_vertex(h)) +
                    "): the mesh has a star point or wraps around, which has no global (s, t) "
                    "parameterization yet",
                {mesh.from_vertex(h), mesh.to_vertex(h)}, {f, g});
      }
    });
  }
  if (queue.size() != nf) {
    // Faces the walk from face 0 never reached: the mesh is in pieces, which comes first.
    r.problems.assign(1, Violation{ViolationKind::kDisconnected,
                                   Severity::kError,
                                   "the surface has " + std::to_string(mesh.n_components()) +
                                       " separate pieces; store each piece as its own surface",
                                   {},
                                   {},
                                   {}});
    return r;
  }
  if (conflict) return r;

  p.halfedge_dir.assign(mesh.n_halfedges(), Dir::kPlusS);
  for (std::size_t i = 0; i < mesh.n_halfedges(); ++i) {
    HalfedgeId h(i);
    if (!mesh.is_boundary(h)) {
      p.halfedge_dir[i] = static_cast<Dir>((base[mesh.face(h).idx()] + mesh.side_of(h)) % 4);
    }
  }
  for (std::size_t i = 0; i < mesh.n_halfedges(); ++i) {
    HalfedgeId h(i);
    if (mesh.is_boundary(h))
      p.halfedge_dir[i] = rotate(p.halfedge_dir[TMesh::opposite(h).idx()], 2);
  }

  // Around each vertex the outgoing directions must turn counter-clockwise without repeats.
  for (std::size_t vi = 0; vi < mesh.n_vertices(); ++vi) {
    VertexId v(vi);
    unsigned seen = 0;
    bool bad = false;
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      unsigned bit = 1u << static_cast<int>(p.dir(h));
      if (seen & bit) bad = true;
      seen |= bit;
    });
    if (bad) {
      problem(vname(v) +
                  " has two edges leaving in the same parameter direction: its faces "
                  "overlap in the parameter plane (a star point, or corners marked on the "
                  "wrong vertices)",
              {v});
    }
  }
  if (!r.problems.empty()) return r;

  // Coordinates: breadth-first from the origin along edges.
  if (!knots.origin.vertex.is_valid() || knots.origin.vertex.idx() >= mesh.n_vertices() ||
      mesh.is_isolated(knots.origin.vertex)) {
    problem("the knot origin vertex " + std::to_string(knots.origin.vertex.idx()) +
            " is not a vertex of the mesh");
    return r;
  }
  const std::size_t nv = mesh.n_vertices();
  BigVector<double> s(nv, 0.0), t(nv, 0.0);
  BigVector<char> seen(nv, 0);
  BigVector<VertexId> vq;
  vq.reserve(nv);
  vq.push_back(knots.origin.vertex);
  s[knots.origin.vertex.idx()] = knots.origin.value.s;
  t[knots.origin.vertex.idx()] = knots.origin.value.t;
  seen[knots.origin.vertex.idx()] = 1;
  for (std::size_t head = 0; head < vq.size(); ++head) {
    const VertexId v = vq[head];
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      VertexId w = mesh.to_vertex(h);
      if (seen[w.idx()]) return;
      const double d = knots.interval(TMesh::edge(h));
      const Dir dir = p.dir(h);
      s[w.idx()] = s[v.idx()] + (is_s_dir(dir) ? sign_of(dir) * d : 0.0);
      t[w.idx()] = t[v.idx()] + (is_s_dir(dir) ? 0.0 : sign_of(dir) * d);
      seen[w.idx()] = 1;
      vq.push_back(w);
    });
  }
  auto range = [](const BigVector<double>& x) {
    auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    return std::max(*hi - *lo, 1.0);
  };
  {
    // The two axes are independent: t on a second thread.
    auto t_lines = async_if_big(nv, [&] { return snap(t, tol::kKnotRelative * range(t)); });
    p.s_lines = snap(s, tol::kKnotRelative * range(s));
    p.t_lines = t_lines.get();
  }

  // Every edge must agree with its endpoints' coordinates (Rule 1 around every cycle).
  const double tol_s = 1e3 * tol::kKnotRelative * range(s),
               tol_t = 1e3 * tol::kKnotRelative * range(t);
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    const Dir dir = p.dir(h);
    const double d = knots.interval(EdgeId(e));
    const double ds = s[b.idx()] - s[a.idx()], dt = t[b.idx()] - t[a.idx()];
    const bool along_s = is_s_dir(dir);
    const double moved = along_s ? ds * sign_of(dir) : dt * sign_of(dir);
    const double across = along_s ? dt : ds;
    if (std::abs(moved - d) > (along_s ? tol_s : tol_t) ||
        std::abs(across) > (along_s ? tol_t : tol_s)) {
      problem(
          "the knot intervals do not add up around a loop of faces (a hole, or a mesh that "
          "wraps around): the edge from " +
              vname(a) + " to " + vname(b) + " has interval " + std::to_string(d) +
              ", but the paths around the loop put its ends " + std::to_string(moved) +
              " apart; make the intervals on the two sides of the loop sum equal",
          {a, b});
      break;
    }
  }
  if (!r.problems.empty()) return r;

  p.vertex_param.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) p.vertex_param[i] = {s[i], t[i]};
  // Knot values summed from an anchor round relative to their own size, which on a chart far from
  // its origin (knots near 1e4 spanning 1.5) is more than the knot tolerance of the span.
  auto magnitude = [](const BigVector<double>& x) {
    auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    return std::max(std::abs(*lo), std::abs(*hi));
  };
  p.s_tolerance = std::max(tol::kKnotRelative * range(s),
                           64 * std::numeric_limits<double>::epsilon() * magnitude(s));
  p.t_tolerance = std::max(tol::kKnotRelative * range(t),
                           64 * std::numeric_limits<double>::epsilon() * magnitude(t));

  p.bounds = {*std::min_element(s.begin(), s.end()), *std::max_element(s.begin(), s.end()),
              *std::min_element(t.begin(), t.end()), *std::max_element(t.begin(), t.end())};
  // A face's box from its corners 0 and 2, which are opposite (the sides run straight).
  p.face_box.resize(nf);
  parallel_for(nf, [&](std::size_t begin, std::size_t end) {
    for (std::size_t f = begin; f < end; ++f) {
      const auto c = mesh.corners(FaceId(f));
      const std::size_t a = c[0].idx(), b = c[2].idx();
      p.face_box[f] = {std::min(s[a], s[b]), std::max(s[a], s[b]), std::min(t[a], t[b]),
                       std::max(t[a], t[b])};
    }
  });
  p.face_in_domain.assign(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const ParamBox& b = p.face_box[f];
    const bool in = b.width() > 0 && b.height() > 0 && !has_floating_side(mesh, knots, FaceId(f));
    p.face_in_domain[f] = in ? 1 : 0;
    if (!in) continue;
    p.domain = p.domain.s0 > p.domain.s1
                   ? b
                   : ParamBox{std::min(p.domain.s0, b.s0), std::max(p.domain.s1, b.s1),
                              std::min(p.domain.t0, b.t0), std::max(p.domain.t1, b.t1)};
  }
  r.ok = true;
  return r;
}

namespace {

// The nearest of the sorted v to x if within tol, else x.
double nearest_within(const std::vector<double>& v, double x, double tol) {
  auto it = std::lower_bound(v.begin(), v.end(), x);
  double best = x, dist = tol;
  if (it != v.end() && std::abs(*it - x) <= dist) {
    best = *it;
    dist = std::abs(*it - x);
  }
  if (it != v.begin() && std::abs(*(it - 1) - x) <= dist) best = *(it - 1);
  return best;
}

}  // namespace

double Parameterization::snap(double x, Dir d) const {
  const std::vector<double>& v = is_s_dir(d) ? s_lines : t_lines;
  return nearest_within(v, x, is_s_dir(d) ? s_tolerance : t_tolerance);
}

double Parameterization::snap(double x, Dir d, std::size_t hint) const {
  const std::vector<double>& v = is_s_dir(d) ? s_lines : t_lines;
  const double tol = is_s_dir(d) ? s_tolerance : t_tolerance;
  const std::size_t n = v.size();
  if (n == 0) return x;
  // A few lines from the hint (a ray's knots are usually the next line or two), else the
  // general search.
  std::size_t i = std::min(hint, n - 1);
  for (int step = 0; v[i] > x; ++step) {
    if (i == 0 || step == 8) return snap(x, d);
    --i;
  }
  for (int step = 0; i + 1 < n && v[i + 1] <= x; ++step) {
    if (step == 8) return snap(x, d);
    ++i;
  }
  // v[i] <= x < v[i + 1]: the nearer of the two, if within the tolerance.
  const double below = x - v[i], above = i + 1 < n ? v[i + 1] - x : tol + 1;
  if (below <= above) return below <= tol ? v[i] : x;
  return above <= tol ? v[i + 1] : x;
}

std::size_t Parameterization::line_index(double x, Dir d) const {
  const std::vector<double>& v = is_s_dir(d) ? s_lines : t_lines;
  return static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), x) - v.begin());
}

const char* to_string(DomainSide side) {
  switch (side) {
    case DomainSide::kSMin:
      return "s_min";
    case DomainSide::kSMax:
      return "s_max";
    case DomainSide::kTMin:
      return "t_min";
    case DomainSide::kTMax:
      return "t_max";
  }
  return "?";
}

}  // namespace loftsman
