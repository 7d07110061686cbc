#include "loftsman/knots/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/tmesh/neighbourhood.h"

namespace loftsman {
namespace {

std::string num(double x) {
  return format_g(x, 12);
}
std::string vname(VertexId v) {
  return "vertex " + std::to_string(v.idx());
}
std::string ename(const TMesh& m, EdgeId e) {
  HalfedgeId h = TMesh::halfedge(e, 0);
  return "edge " + std::to_string(e.idx()) + " (vertices " +
         std::to_string(m.from_vertex(h).idx()) + "-" + std::to_string(m.to_vertex(h).idx()) + ")";
}

// An edge of the evaluation domain's boundary: a side of a face in the domain (positive area, not
// on a floating boundary) whose other side is no such face.
struct DomainEdge {
  EdgeId edge;
  double lo = 0, hi = 0;  // its range along the line
};

// Whether the cubic B-spline N[k] is nonzero at x in the limit from the side `sign` (+1: from
// above, -1: from below). N is positive on the open interval (k0, k4); at k0 its limit from above
// is positive only for a 4-fold k0 (k0 = k3 < k4), at k4 its limit from below only for a 4-fold
// k4 (k0 < k1 = k4).
bool reaches(const std::array<double, 5>& k, double x, int sign) {
  if (sign > 0) return k[0] <= x && x < k[4] && (k[0] < x || k[3] == x);
  return k[0] < x && x <= k[4] && (x < k[4] || k[1] == x);
}

// The denominator W = sum_i w_i B_i on the boundary of the domain. All terms are >= 0 (weights
// > 0), so W vanishes on a piece of a boundary edge exactly when no blending function is nonzero
// there, approached from inside the domain: B_i = N[s_i](s) N[t_i](t) is nonzero on the edge
// (constant across-coordinate b, along-range (lo, hi)) iff its across knot vector reaches b from
// the inside (reaches() above) and the open along-support (k0, k4) of the other vector meets
// (lo, hi). An edge is reported when the along-supports of the functions that reach b leave a gap
// of positive length in (lo, hi). Clamped boundaries (zero first interval, zero phantoms: a 4-fold
// boundary knot) always pass, and so do floating ones (nonzero phantom intervals: the domain stops
// at the first row in, which the functions straddle). The failing case is the open boundary: zero
// phantom intervals but a positive first interval in, so the boundary knot is only 3-fold.
void check_open_boundary(const TMesh& m, const Parameterization& p,
                         const BigVector<LocalKnots>& knots, std::vector<Violation>& out) {
  auto in_domain = [&](FaceId f) { return f.is_valid() && p.face_in_domain[f.idx()] != 0; };
  // Group the domain-boundary edges by line: (constant coordinate is t, inside sign, value).
  std::map<std::tuple<bool, int, double>, std::vector<DomainEdge>> lines;
  for (std::size_t hi = 0; hi < m.n_halfedges(); ++hi) {
    const HalfedgeId h(hi);
    const FaceId f = m.face(h);
    if (!in_domain(f) || in_domain(m.face(TMesh::opposite(h)))) continue;
    const Dir d = p.dir(h);
    const double b = p.across(m.from_vertex(h), d);
    const double a0 = p.along(m.from_vertex(h), d), a1 = p.along(m.to_vertex(h), d);
    if (a0 == a1) continue;
    const ParamBox& box = p.face_box[f.idx()];
    const double lo_side = is_s_dir(d) ? box.t0 : box.s0, hi_side = is_s_dir(d) ? box.t1 : box.s1;
    const int inside = std::abs(lo_side - b) <= std::abs(hi_side - b) ? 1 : -1;
    lines[{is_s_dir(d), inside, b}].push_back({TMesh::edge(h), std::min(a0, a1), std::max(a0, a1)});
  }
  std::vector<EdgeId> open;
  std::vector<std::pair<double, double>> cover;
  for (const auto& [key, edges] : lines) {
    const auto& [const_t, inside, b] = key;
    // The functions nonzero on this line (from inside), by their along-supports.
    cover.clear();
    for (std::size_t i = 0; i < knots.size(); ++i) {
      if (m.is_isolated(VertexId(i))) continue;
      const auto& across = const_t ? knots[i].t : knots[i].s;
      const auto& along = const_t ? knots[i].s : knots[i].t;
      if (along[0] < along[4] && reaches(across, b, inside)) cover.emplace_back(along[0], along[4]);
    }
    std::sort(cover.begin(), cover.end());
    for (const DomainEdge& e : edges) {
      double reached = e.lo;  // (e.lo, reached) is covered
      for (const auto& [c0, c1] : cover) {
        if (c0 >= e.hi || reached >= e.hi) break;
        if (c0 > reached) break;  // a gap (reached, c0)
        reached = std::max(reached, c1);
      }
      if (reached < e.hi) open.push_back(e.edge);
    }
  }
  if (open.empty()) return;
  std::sort(open.begin(), open.end());
  open.erase(std::unique(open.begin(), open.end()), open.end());
  constexpr std::size_t kNamed = 12;
  std::string list;
  std::vector<VertexId> vs;
  for (std::size_t i = 0; i < open.size(); ++i) {
    const HalfedgeId h = TMesh::halfedge(open[i], 0);
    vs.push_back(m.from_vertex(h));
    vs.push_back(m.to_vertex(h));
    if (i < kNamed) list += (i ? ", " : "") + ename(m, open[i]);
  }
  if (open.size() > kNamed) list += " and " + std::to_string(open.size() - kNamed) + " more";
  std::sort(vs.begin(), vs.end());
  vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  std::string msg =
      "the boundary is open (not clamped) along " + std::to_string(open.size()) + " edge" +
      (open.size() == 1 ? "" : "s") + " of the domain: " + list +
      "; no blending function reaches it, so the denominator W = sum w_i B_i is 0 "
      "there and the surface is undefined on it. Clamp it: give the first edge in from "
      "the boundary a knot interval of 0 and keep the end-condition (phantom) intervals "
      "0 (a 4-fold boundary knot: the boundary row is interpolated), or make it "
      "floating with nonzero phantom intervals (the surface then ends at the first row in)";
  out.push_back({ViolationKind::kOpenBoundary,
                 Severity::kWarning,
                 std::move(msg),
                 std::move(vs),
                 std::move(open),
                 {}});
}

}  // namespace

bool is_valid(const std::vector<Violation>& v) {
  return std::none_of(v.begin(), v.end(),
                      [](const Violation& x) { return x.severity == Severity::kError; });
}

namespace {

// The preconditions of the star-point construction (star/face_rules.h, star/star_region.h;
// algorithms.md 7): the star point is inside the surface and a corner of every face round it,
// its edges have equal intervals, and the faces its rules read (those sharing a vertex with a
// face of its 1- or 2-ring) have one edge a side, positive intervals and faces across every
// side, with only regular vertices at the corners of its ring faces. Star points whose rings
// share a face are too close. One error per star point: the first precondition it breaks.
template <class Add>
void check_star_regions(const TMesh& m, const KnotData& k, Add& add) {
  std::vector<int> owner(m.n_faces(), -1);  // the star point whose rings hold the face
  // Equal intervals: to the knot tolerance of the largest, as knot lines are the same (intervals
  // that are differences of knot coordinates differ by their rounding).
  double largest = 0;
  for (double d : k.intervals) largest = std::max(largest, d);
  const double equal = tol::kKnotRelative * largest;
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    if (m.is_isolated(v) || !m.is_star(v)) continue;
    const std::string star = "star point " + std::to_string(i);
    auto fail = [&](const std::string& why, std::vector<VertexId> vs = {},
                    std::vector<FaceId> fs = {}) {
      vs.insert(vs.begin(), v);
      add(ViolationKind::kStarRegion, star + ": " + why, vs, {}, fs);
    };
    if (m.is_boundary(v)) {
      fail("it lies on the boundary; boundary star points are not supported yet");
      continue;
    }
    std::vector<FaceId> ring1;
    bool corners = true;
    double d0 = -1, d1 = -1;
    m.for_each_outgoing(v, [&](HalfedgeId e) {
      corners = corners && m.starts_at_corner(e);
      ring1.push_back(m.face(e));
      const double d = k.interval(TMesh::edge(e));
      if (d0 < 0) d0 = d;
      if (std::abs(d - d0) > equal) d1 = d;
    });
    if (!corners) {
      fail("it lies on the side of a face; it must be a corner of every face around it");
      continue;
    }
    if (d1 >= 0) {
      fail("its edges have unequal knot intervals (" + num(d0) + " and " + num(d1) +
           "); the star-point construction needs them equal");
      continue;
    }
    // The faces of its rings (sharing a vertex with the 1-ring) and those the rules read (sharing
    // a vertex with a ring face).
    const std::vector<FaceId> rings = faces_sharing_a_vertex(m, ring1),
                              read = faces_sharing_a_vertex(m, rings);
    std::string why;
    std::vector<VertexId> at;
    std::vector<FaceId> where;
    for (FaceId f : rings) {
      if (owner[f.idx()] >= 0 && why.empty()) {
        why = "it is too close to star point " + std::to_string(owner[f.idx()]) +
              ": their rings share face " + std::to_string(f.idx()) +
              "; refine between them so that at least four faces separate them";
        where = {f};
      }
      m.for_each_face_halfedge(f, [&](HalfedgeId h) {
        const VertexId w = m.from_vertex(h);
        if (w == v || !why.empty()) return;
        if (m.is_boundary(w)) {
          why = "its rings reach the boundary at vertex " + std::to_string(w.idx()) +
                "; it needs two rings of faces all round";
          at = {w};
        } else if (m.is_star(w)) {
          why = "it is too close to star point " + std::to_string(w.idx()) +
                "; refine between them so that at least four faces separate them";
          at = {w};
        }
      });
    }
    for (FaceId f : read) {
      if (!why.empty()) break;
      int n = 0;
      m.for_each_face_halfedge(f, [&](HalfedgeId h) {
        ++n;
        if (!why.empty()) return;
        const EdgeId e = TMesh::edge(h);
        if (!m.starts_at_corner(h)) {
          why = "face " + std::to_string(f.idx()) + " near it has a T-junction at vertex " +
                std::to_string(m.from_vertex(h).idx()) +
                "; the star-point construction needs whole faces for two rings round it and one "
                "more: refine so that the T-junction lies further out";
          at = {m.from_vertex(h)};
          where = {f};
        } else if (m.is_boundary(TMesh::opposite(h))) {
          why = "its rings come within a face of the boundary (face " + std::to_string(f.idx()) +
                "); it needs two rings of faces all round and one more";
          where = {f};
        } else if (!(k.interval(e) > 0)) {
          why = "face " + std::to_string(f.idx()) + " near it has a zero knot interval (" +
                ename(m, e) + "); creases must stay clear of a star point's rings";
          where = {f};
        }
      });
      if (why.empty() && n != 4) {
        why = "face " + std::to_string(f.idx()) + " near it has " + std::to_string(n) +
              " edges; the star-point construction needs four-sided faces there";
        where = {f};
      }
    }
    if (!why.empty()) {
      fail(why, at, where);
      continue;
    }
    for (FaceId f : rings) owner[f.idx()] = static_cast<int>(i);
  }
}

// Two points with one blending function: their knot vectors agree value for value. Two anchors
// on one row (or column) never do (equal windows of a sorted sequence are all one value, a zero
// function), so this needs index lines sharing a knot value in both directions
// (tests/support/meshes.h, coincident_anchor_lines). Not checked on a surface with star points,
// whose blending functions there are not defined yet.
template <class Add>
void check_duplicate_blending(const TMesh& m, const BigVector<LocalKnots>& knots, Add& add) {
  if (m.has_star_points()) return;
  std::map<std::pair<std::array<double, 5>, std::array<double, 5>>, VertexId> first;
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const LocalKnots& lk = knots[i];
    if (m.is_isolated(VertexId(i)) || lk.zero_direction()) continue;
    const auto [it, fresh] = first.emplace(std::pair{lk.s, lk.t}, VertexId(i));
    if (fresh) continue;
    const auto list = [](const std::array<double, 5>& k) {
      std::string out;
      for (double x : k) {
        if (!out.empty()) out += ", ";
        out += num(x);
      }
      return out;
    };
    std::string msg = vname(it->second) + " and " + vname(VertexId(i)) + ", both at (s, t) = (" +
                      num(lk.s[2]) + ", " + num(lk.t[2]) + "),";
    msg += " have the same blending function (s-knots " + list(lk.s) + "; t-knots " + list(lk.t);
    msg +=
        "): the surface sees only a weighted combination of the two points, so the blending "
        "functions are linearly dependent and a least-squares fit or an analysis on this mesh "
        "is singular. It happens only where index lines share a knot value in both directions and "
        "partial lines among them let the two points' rays skip different ones: give those lines "
        "distinct knot values, or run the partial lines on across them";
    add(ViolationKind::kDuplicateBlending, std::move(msg), {it->second, VertexId(i)},
        std::vector<EdgeId>{}, std::vector<FaceId>{}, Severity::kWarning);
  }
}

std::vector<Violation> collect_violations(const TSpline& ts) {
  std::vector<Violation> out;
  const TMesh& m = ts.mesh();
  const KnotData& k = ts.knots();
  auto add = [&](ViolationKind kind, std::string msg, std::vector<VertexId> vs = {},
                 std::vector<EdgeId> es = {}, std::vector<FaceId> fs = {},
                 Severity sev = Severity::kError) {
    out.push_back({kind, sev, std::move(msg), std::move(vs), std::move(es), std::move(fs)});
  };

  // Knot intervals.
  double scale = 0;
  for (double d : k.intervals)
    if (std::isfinite(d)) scale = std::max(scale, std::abs(d));
  bool intervals_ok = true;
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const double d = k.intervals[e];
    const EdgeId id(e);
    if (!std::isfinite(d)) {
      add(ViolationKind::kNonFiniteInterval,
          ename(m, id) + " has knot interval " + num(d) + "; give it a finite value >= 0", {},
          {id});
      intervals_ok = false;
    } else if (d < 0) {
      add(ViolationKind::kNegativeInterval,
          ename(m, id) + " has negative knot interval " + num(d) +
              "; knot intervals are lengths in parameter space and must be >= 0",
          {}, {id});
      intervals_ok = false;
    } else if (d > 0 && d < tol::kKnotRelative * scale) {
      add(ViolationKind::kTinyInterval,
          ename(m, id) + " has knot interval " + num(d) +
              ", too small to tell from 0 next to intervals up to " + num(scale) +
              "; use exactly 0 (a repeated knot) or a larger value",
          {}, {id});
      intervals_ok = false;
    }
    for (double p : k.phantoms[e])
      if (!std::isfinite(p) || p < 0) {
        add(std::isfinite(p) ? ViolationKind::kNegativeInterval : ViolationKind::kNonFiniteInterval,
            ename(m, id) + " has end-condition (phantom) interval " + num(p) +
                "; it must be finite and >= 0",
            {}, {id});
        intervals_ok = false;
      }
  }

  // Geometry.
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    const double w = ts.weights()[i];
    if (!std::isfinite(w) || w <= 0)
      add(ViolationKind::kBadWeight,
          vname(v) + " has weight " + num(w) + "; weights must be finite and > 0", {v});
    const Point3 p = ts.points()[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      add(ViolationKind::kNonFiniteCoordinate,
          vname(v) + " has a non-finite coordinate (" + num(p.x) + ", " + num(p.y) + ", " +
              num(p.z) + ")",
          {v});
  }

  // Topology.
  bool has_star = false;
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    if (m.is_isolated(v)) {
      add(ViolationKind::kIsolatedVertex, vname(v) + " is used by no face; remove it", {v});
      continue;
    }
    if (!m.is_boundary(v) && m.valence(v) < 3) {
      add(ViolationKind::kValence,
          vname(v) + " is an interior vertex with only " + std::to_string(m.valence(v)) +
              " edges; a T-mesh vertex needs at least 3 (merge the two "
              "edges, or add the missing edge)",
          {v});
    }
    if (m.is_star(v)) {
      has_star = true;
      add(ViolationKind::kStarPoint,
          vname(v) + " is a star point (valence " + std::to_string(m.valence(v)) +
              "): the surface there is a D-patch, tangent-plane "
              "continuous with curvature unbounded at the point; the surface has no global (s, t): "
              "evaluate it by face (eval --face-params)",
          {v}, {}, {}, Severity::kWarning);
    }
  }

  // Rule 1: opposite sides of every face sum equal (S03 section 4).
  for (std::size_t fi = 0; fi < m.n_faces(); ++fi) {
    const FaceId f(fi);
    double sum[4] = {0, 0, 0, 0};
    m.for_each_face_halfedge(
        f, [&](HalfedgeId h) { sum[m.side_of(h)] += k.interval(TMesh::edge(h)); });
    for (int a = 0; a < 2; ++a) {
      const double x = sum[a], y = sum[a + 2];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (std::abs(x - y) > tol::kFaceSumRelative * std::max({std::abs(x), std::abs(y), scale})) {
        auto c = m.corners(f);
        add(ViolationKind::kFaceSum,
            "face " + std::to_string(fi) + " (corners " + std::to_string(c[0].idx()) + ", " +
                std::to_string(c[1].idx()) + ", " + std::to_string(c[2].idx()) + ", " +
                std::to_string(c[3].idx()) +
                "): the knot intervals "
                "of side " +
                std::to_string(a) + " sum to " + num(x) + " but the opposite side " +
                std::to_string(a + 2) + " sums to " + num(y) +
                " (Rule 1: opposite sides must sum equal)",
            {c[0], c[1], c[2], c[3]}, {}, {f});
        intervals_ok = false;
      }
    }
  }

  if (has_star) {
    // No global parameterization to check the rest against; the star points' own preconditions.
    if (intervals_ok) check_star_regions(m, k, add);
    return out;
  }
  const ParameterizationResult& pr = ts.parameterization_result();
  if (!pr.ok) {
    if (intervals_ok) out.insert(out.end(), pr.problems.begin(), pr.problems.end());
    return out;
  }
  const Parameterization& p = pr.param;

  // Rule 2, the connection rule: T-junctions on opposite sides of a face at the same knot value
  // could be joined without breaking Rule 1, so the edge joining them must be in the mesh.
  for (std::size_t fi = 0; fi < m.n_faces(); ++fi) {
    const FaceId f(fi);
    // Most faces have no T-junction: skip them without allocating.
    bool any = false;
    m.for_each_face_halfedge(f, [&](HalfedgeId h) { any = any || !m.starts_at_corner(h); });
    if (!any) continue;
    std::vector<VertexId> tj[4];
    m.for_each_face_halfedge(f, [&](HalfedgeId h) {
      if (!m.starts_at_corner(h)) tj[m.side_of(h)].push_back(m.from_vertex(h));
    });
    for (int a = 0; a < 2; ++a) {
      const Dir along = rotate(p.dir(m.halfedge(f)), a);
      for (VertexId u : tj[a])
        for (VertexId w : tj[a + 2])
          if (p.along(u, along) == p.along(w, along))
            add(ViolationKind::kConnectionRule,
                "T-junctions " + std::to_string(u.idx()) + " and " + std::to_string(w.idx()) +
                    " face each other across face " + std::to_string(fi) +
                    " at the same knot value " + num(p.along(u, along)) +
                    "; connect them with an edge "
                    "(Rule 2), otherwise their knot vectors are ambiguous",
                {u, w}, {}, {f});
    }
  }

  // End conditions along a straight boundary: a ray that leaves the mesh at a vertex between two
  // collinear boundary edges could take either edge's phantom intervals, so they must agree.
  for (std::size_t i = 0; i < m.n_vertices(); ++i) {
    const VertexId v(i);
    if (!m.is_boundary(v)) continue;
    const HalfedgeId out_h = m.halfedge(v), in_h = m.prev(out_h);
    if (p.dir(out_h) != p.dir(in_h)) continue;
    const EdgeId a = TMesh::edge(in_h), b = TMesh::edge(out_h);
    if (k.phantom(a) != k.phantom(b))
      add(ViolationKind::kParameterization,
          vname(v) + " lies on a straight boundary between " + ename(m, a) + " and " + ename(m, b) +
              ", whose end-condition (phantom) intervals differ (" + num(k.phantom(a)[0]) + ", " +
              num(k.phantom(a)[1]) + " vs " + num(k.phantom(b)[0]) + ", " + num(k.phantom(b)[1]) +
              "); a Rule-1 ray leaving the mesh at that vertex would be ambiguous: give both the "
              "same values",
          {v}, {a, b});
  }

  try {
    const auto& knots = ts.local_knots();
    for (std::size_t i = 0; i < m.n_vertices(); ++i) {
      if (m.is_isolated(VertexId(i))) continue;
      const LocalKnots& lk = knots[i];
      const char d = lk.zero_direction();
      if (d)
        add(ViolationKind::kDegenerateBlending,
            vname(VertexId(i)) + ": all its " + std::string(1, d) + "-knots are equal (" +
                num(d == 's' ? lk.s[0] : lk.t[0]) +
                "), so its blending function is zero everywhere; give a nearby knot interval a "
                "positive value or remove the point",
            {VertexId(i)});
    }
    check_duplicate_blending(m, knots, add);
    check_open_boundary(m, p, knots, out);
  } catch (const InvalidModel& e) {
    add(ViolationKind::kParameterization, e.what());
  }

  return out;
}

}  // namespace

std::vector<Violation> validate(const TSpline& ts) {
  std::vector<Violation> out = collect_violations(ts);
  std::stable_sort(out.begin(), out.end(),
                   [](const Violation& a, const Violation& b) { return a.severity < b.severity; });
  return out;
}

void require_valid(const TSpline& ts, const std::string& what) {
  const auto v = validate(ts);
  if (is_valid(v)) return;
  std::ostringstream os;
  os << what << " is not a valid T-spline:";
  for (const auto& x : v)
    if (x.severity == Severity::kError) os << "\n  - " << to_string(x.kind) << ": " << x.message;
  throw InvalidModel(os.str());
}

void require_evaluable(const TSpline& ts) {
  const TMesh& m = ts.mesh();
  for (std::size_t i = 0; i < m.n_vertices(); ++i)
    if (m.is_star(VertexId(i)))
      throw InvalidModel("the surface has a star point at vertex " + std::to_string(i) +
                         " (valence " + std::to_string(m.valence(VertexId(i))) +
                         "); evaluation at star points is not supported yet");
  require_valid(ts);
}

}  // namespace loftsman
