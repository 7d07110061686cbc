#include "loftsman/ops/merge.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/sorted.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/refine.h"
#include "loftsman/ops/seam_side.h"

namespace loftsman {
namespace {

using seam::axis_name;
using seam::coord;
using seam::find_side;
using seam::kWeightRelative;
using seam::num;
using seam::seam_param;
using seam::Side;
using seam::weight_of;
using seam::where;

std::uint64_t key(VertexId a, VertexId b) {
  const std::uint64_t lo = std::min(a.idx(), b.idx()), hi = std::max(a.idx(), b.idx());
  return (lo << 32) | hi;
}

struct Outcome {
  std::string reason;
  TSpline result;
  MergeReport report;
};

bool contains(const std::vector<double>& sorted, double x, double tol) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), x - tol);
  return it != sorted.end() && *it <= x + tol;
}

/// The merge, or the reason it is refused. `full` also fills the NURBS count of the report.
Outcome attempt(const TSpline& a0, DomainSide sa, const TSpline& b0, DomainSide sb,
                const MergeOptions& opt, bool full) {
  Outcome out;
  MergeReport& rep = out.report;
  auto refuse = [&](const std::string& why) {
    out.reason = "cannot merge a's side " + std::string(to_string(sa)) + " with b's side " +
                 to_string(sb) + ": " + why;
    return std::move(out);
  };
  if (!(opt.gap_tolerance >= 0) || !std::isfinite(opt.gap_tolerance))
    return refuse("the gap tolerance must be finite and >= 0, got " + num(opt.gap_tolerance));
  rep.points_a = a0.n_control_points();
  rep.points_b = b0.n_control_points();

  // 1. Preconditions.
  Side A, B;
  if (std::string why = find_side(a0, sa, "a", A); !why.empty()) return refuse(why);
  if (std::string why = find_side(b0, sb, "b", B); !why.empty()) return refuse(why);

  // 2. b's knot coordinates on a's plane.
  const double k = (A.hi - A.lo) / (B.hi - B.lo);
  const double sigma = opt.reverse_seam ? -1.0 : 1.0;
  ParamMap mb;
  mb.m = {{{0.0, 0.0}, {0.0, 0.0}}};
  mb.m[A.f.along][B.f.along] = sigma * k;
  mb.m[A.f.across][B.f.across] = -static_cast<double>(A.f.outward * B.f.outward);
  {
    Param p0, target;
    (B.f.along == 0 ? p0.s : p0.t) = B.lo;
    (B.f.across == 0 ? p0.s : p0.t) = B.x;
    (A.f.along == 0 ? target.s : target.t) = sigma > 0 ? A.lo : A.hi;
    (A.f.across == 0 ? target.s : target.t) = A.x;
    const Param img = mb(p0);
    mb.offset = {target.s - img.s, target.t - img.t};
  }
  const bool reflect = mb.m[0][0] * mb.m[1][1] - mb.m[0][1] * mb.m[1][0] < 0;
  rep.seam_scale = k;
  const double tol = std::max(A.tol, k * B.tol);
  auto along_a = [&](const TSpline& ts, VertexId v) {
    return coord(ts.parameterization().param(v), A.f.along);
  };
  auto along_b = [&](const TSpline& ts, VertexId v) {
    return coord(mb(ts.parameterization().param(v)), A.f.along);
  };

  // The seam curves must meet (checked on the curves before refinement), unless a corner of one
  // seam lies inside the other: the join would wrap that boundary around its corner, a point of
  // valence other than 4.
  rep.model_size = seam::net_diagonal({&a0, &b0});
  const double size = rep.model_size > 0 ? rep.model_size : 1.0;
  const double gap_limit = opt.gap_tolerance * size;
  auto b_along = [&](double v) {  // a's along value -> b's
    return sigma > 0 ? B.lo + (v - A.lo) / k : B.lo + (A.hi - v) / k;
  };
  try {
    const DirectEvaluator ea(a0), eb(b0);
    double curve_gap = 0;
    Point3 at;
    constexpr int kSamples = 128;
    for (int i = 0; i <= kSamples; ++i) {
      const double v = A.lo + (A.hi - A.lo) * i / kSamples;
      const Point3 pa = ea.point(seam_param(A, v)), pb = eb.point(seam_param(B, b_along(v)));
      if (distance(pa, pb) > curve_gap) {
        curve_gap = distance(pa, pb);
        at = pa;
      }
    }
    if (curve_gap > gap_limit) {
      const double corner_tol = std::max(gap_limit, 1e-9 * size);
      // A corner (end of the seam row, interpolated) of X's seam on an interior seam knot of Y.
      auto corner_on = [&](const TSpline& x, const DirectEvaluator& ex, const Side& X,
                           const TSpline& y, const DirectEvaluator& ey,
                           const Side& Y) -> std::string {
        for (VertexId c : {X.row.front(), X.row.back()}) {
          const Point3 pc =
              ex.point(seam_param(X, coord(x.parameterization().param(c), X.f.along)));
          for (VertexId v : Y.row) {
            const double u = coord(y.parameterization().param(v), Y.f.along);
            if (u - Y.lo <= Y.tol || Y.hi - u <= Y.tol) continue;
            const Point3 pv = ey.point(seam_param(Y, u));
            if (distance(pc, pv) > corner_tol) continue;
            const int valence = x.mesh().quarter_turns(c) + y.mesh().quarter_turns(v);
            return "joining these patches would make a star point at " + where(pv) + " (valence " +
                   std::to_string(valence) +
                   "): a corner of one seam lies inside the other, so the join would wrap one "
                   "boundary "
                   "round a corner; seams are full sides: to make star points where three or "
                   "more surfaces meet, join them with ops/join.h (loftsman merge --join)";
          }
        }
        return {};
      };
      if (std::string why = corner_on(b0, eb, B, a0, ea, A); !why.empty()) return refuse(why);
      if (std::string why = corner_on(a0, ea, A, b0, eb, B); !why.empty()) return refuse(why);
      return refuse("the seams do not meet: the seam curves are up to " + num(curve_gap) +
                    " apart, at " + where(at) + " on a (" + num(curve_gap / size) +
                    " of the model size " + num(size) + ", tolerance " + num(opt.gap_tolerance) +
                    "); check the sides and reverse_seam, or pass a larger gap_tolerance to "
                    "close the gap by averaging the seam rows");
    }
  } catch (const Error& e) {
    return refuse(std::string("the seam curves cannot be evaluated: ") + e.what());
  }

  // 3. Match the seam knots by exact refinement on each side.
  std::vector<double> va, vb;
  for (VertexId v : A.row) va.push_back(along_a(a0, v));
  for (VertexId v : B.row) vb.push_back(along_b(b0, v));
  va = distinct_within(va, tol);
  vb = distinct_within(vb, tol);
  std::vector<KnotLine> lines_a, lines_b;
  for (double v : vb)
    if (!contains(va, v, tol)) lines_a.push_back(KnotLine{A.f.along == 0, v, A.x, A.x});
  for (double v : va)
    if (!contains(vb, v, tol)) {
      lines_b.push_back(KnotLine{B.f.along == 0, b_along(v), B.x, B.x});
    }
  TSpline a = a0, b = b0;
  try {
    if (!lines_a.empty()) a = refine(a0, lines_a);
    if (!lines_b.empty()) b = refine(b0, lines_b);
  } catch (const Error& e) {
    return refuse(std::string("matching the seam knots by refinement failed: ") + e.what());
  }
  if (std::string why = find_side(a, sa, "a (refined)", A); !why.empty()) return refuse(why);
  if (std::string why = find_side(b, sb, "b (refined)", B); !why.empty()) return refuse(why);

  // Pair the seam rows (b's row in increasing knot value on a's plane).
  if (sigma < 0) std::reverse(B.row.begin(), B.row.end());
  bool paired = A.row.size() == B.row.size();
  for (std::size_t i = 0; paired && i < A.row.size(); ++i)
    paired = std::abs(along_a(a, A.row[i]) - along_b(b, B.row[i])) <= tol;
  if (!paired) {
    std::vector<double> ua, ub;
    for (VertexId v : A.row) ua.push_back(along_a(a, v));
    for (VertexId v : B.row) ub.push_back(along_b(b, v));
    for (double v : distinct_within(ua, tol)) {
      auto count = [&](const std::vector<double>& xs) {
        return std::count_if(xs.begin(), xs.end(),
                             [&](double x) { return std::abs(x - v) <= tol; });
      };
      const auto na = count(ua), nb = count(ub);
      if (na != nb)
        return refuse("the seam knot " + std::string(axis_name(A.f.along)) + " = " + num(v) +
                      " (in a's knot coordinates) has " + std::to_string(na) +
                      " seam point(s) on a and " + std::to_string(nb) +
                      " on b: the seam rows need the same knot multiplicities (e.g. both seam ends "
                      "clamped, or both floating)");
    }
    return refuse("the seam rows cannot be paired after matching their knots (" +
                  std::to_string(A.row.size()) + " and " + std::to_string(B.row.size()) +
                  " points)");
  }

  // Weights: proportional seam rows; scale b's weights by the ratio (b is unchanged).
  const double ratio = weight_of(a, A.row.front()) / weight_of(b, B.row.front());
  for (std::size_t i = 0; i < A.row.size(); ++i) {
    const double wa = weight_of(a, A.row[i]), wb = ratio * weight_of(b, B.row[i]);
    if (std::abs(wa - wb) > kWeightRelative * std::max(std::abs(wa), std::abs(wb)))
      return refuse("the seam rows' weights are not proportional (seam point " + std::to_string(i) +
                    ": weight " + num(wa) + " on a, " + num(weight_of(b, B.row[i])) +
                    " on b, ratio " + num(ratio) +
                    " at the first point), so the rational seam curves differ");
  }

  // Gap of the control rows (the curves were compared before the refinement).
  std::size_t worst = 0;
  for (std::size_t i = 0; i < A.row.size(); ++i) {
    const double g = distance(a.point(A.row[i]), b.point(B.row[i]));
    if (g > rep.max_seam_gap) {
      rep.max_seam_gap = g;
      worst = i;
    }
  }
  if (rep.max_seam_gap > gap_limit)
    return refuse(
        "the seam rows do not meet: the largest gap between matching seam control "
        "points is " +
        num(rep.max_seam_gap) + " at " + where(a.point(A.row[worst])) + " (" +
        num(rep.max_seam_gap / size) + " of the model size " + num(size) + ", tolerance " +
        num(opt.gap_tolerance) +
        "); check the sides and reverse_seam, or pass a larger gap_tolerance to close "
        "the gap by averaging the seam rows");

  // 4. One face list: a's vertices keep their ids, b's non-seam vertices follow.
  const std::size_t na = a.n_control_points(), nb = b.n_control_points();
  std::vector<VertexId> bmap(nb);
  std::vector<char> b_on_seam(nb, 0);
  for (std::size_t i = 0; i < B.row.size(); ++i) {
    bmap[B.row[i].idx()] = A.row[i];
    b_on_seam[B.row[i].idx()] = 1;
  }
  FaceList fl;
  fl.points = a.points();
  fl.weights.resize(na);
  for (std::size_t i = 0; i < na; ++i) fl.weights[i] = weight_of(a, VertexId(i));
  for (std::size_t i = 0; i < nb; ++i) {
    if (b_on_seam[i]) continue;
    bmap[i] = VertexId(fl.points.size());
    fl.points.push_back(b.point(VertexId(i)));
    fl.weights.push_back(ratio * weight_of(b, VertexId(i)));
  }
  for (std::size_t i = 0; i < A.row.size(); ++i) {
    const Point3 pa = a.point(A.row[i]), pb = b.point(B.row[i]);
    fl.points[A.row[i].idx()] = pa + 0.5 * (pb - pa);
    fl.weights[A.row[i].idx()] = 0.5 * (weight_of(a, A.row[i]) + ratio * weight_of(b, B.row[i]));
  }
  auto loops = [](const TMesh& m, FaceId f) {
    FaceLoop l;
    m.for_each_face_halfedge(f, [&](HalfedgeId h) {
      if (m.starts_at_corner(h)) l.corners.push_back(static_cast<int>(l.loop.size()));
      l.loop.push_back(m.from_vertex(h));
    });
    return l;
  };
  for (std::size_t f = 0; f < a.mesh().n_faces(); ++f)
    fl.faces.push_back(loops(a.mesh(), FaceId(f)));
  for (std::size_t f = 0; f < b.mesh().n_faces(); ++f) {
    FaceLoop l = loops(b.mesh(), FaceId(f));
    for (VertexId& v : l.loop) v = bmap[v.idx()];
    if (reflect) {
      const int n = static_cast<int>(l.loop.size());
      std::reverse(l.loop.begin(), l.loop.end());
      for (int& c : l.corners) c = n - 1 - c;
      std::sort(l.corners.begin(), l.corners.end());
    }
    fl.faces.push_back(std::move(l));
  }

  // Knot intervals; C2 opens the zero intervals between the seam row and each handle row.
  const bool c2 = opt.continuity == Continuity::kC2;
  std::unordered_set<std::uint64_t> seam_keys;
  for (HalfedgeId h : A.edges)
    seam_keys.insert(key(a.mesh().from_vertex(h), a.mesh().to_vertex(h)));
  std::vector<char> a_on_seam(na, 0);
  for (VertexId v : A.row) a_on_seam[v.idx()] = 1;
  // The first nonzero knot interval in from the seam.
  auto first_bay = [](const TSpline& ts, const Side& S) {
    double d = INFINITY;
    for (const Param& q : ts.parameterization().vertex_param) {
      const double x = std::abs(coord(q, S.f.across) - S.x);
      if (x > S.tol) d = std::min(d, x);
    }
    return d;
  };
  const double e_a = c2 ? first_bay(a, A) : 0.0, e_b = c2 ? first_bay(b, B) : 0.0;
  // Adds the edges of one side; returns a reason if C2 cannot open its strip.
  auto add_edges = [&](const TSpline& ts, const Side& S, bool is_b, double open) -> std::string {
    const TMesh& m = ts.mesh();
    const Parameterization& p = ts.parameterization();
    for (std::size_t e = 0; e < m.n_edges(); ++e) {
      const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
      VertexId u = m.from_vertex(h), w = m.to_vertex(h);
      const int axis = is_s_dir(p.dir(h)) ? 0 : 1;
      double interval = ts.knots().interval(EdgeId(e));
      std::array<double, 2> ph = ts.knots().phantom(EdgeId(e));
      const bool seam_u = is_b ? b_on_seam[u.idx()] : a_on_seam[u.idx()];
      const bool seam_w = is_b ? b_on_seam[w.idx()] : a_on_seam[w.idx()];
      if (is_b) {
        if (axis == S.f.along) {
          interval *= k;
        } else {
          ph = {ph[0] * k, ph[1] * k};
        }
        u = bmap[u.idx()];
        w = bmap[w.idx()];
        if (seam_u && seam_w) {
          if (!seam_keys.count(key(u, w)))
            return "internal: b's seam edge " + std::to_string(u.idx()) + "-" +
                   std::to_string(w.idx()) + " has no partner on a's seam";
          continue;  // a's seam edge, added with a's interval
        }
      }
      if (c2 && axis == S.f.across && interval == 0 &&
          std::abs(coord(p.param(m.from_vertex(h)), S.f.across) - S.x) <= S.tol &&
          std::abs(coord(p.param(m.to_vertex(h)), S.f.across) - S.x) <= S.tol) {
        if (!seam_u && !seam_w)
          return std::string(
                     "a C2 merge needs exactly two rows (the seam row and its handle row) "
                     "at zero distance at the seam, but ") +
                 (is_b ? "b" : "a") + " has more there";
        interval = open;
      }
      fl.intervals.push_back({u, w, interval});
      const bool seam_edge = !is_b && seam_keys.count(key(u, w));
      if (m.is_boundary(EdgeId(e)) && !seam_edge) fl.phantoms.push_back({u, w, ph});
    }
    return {};
  };
  if (std::string why = add_edges(a, A, false, e_a); !why.empty()) return refuse(why);
  if (std::string why = add_edges(b, B, true, e_b); !why.empty()) return refuse(why);
  fl.origin = a.knots().origin;
  if (c2 &&
      std::abs(coord(a.parameterization().param(fl.origin.vertex), A.f.across) - A.x) <= A.tol) {
    // Keep a's coordinates: the origin must not be on the seam, which moves out by e_a.
    std::size_t far = 0;
    double dist = -1;
    for (std::size_t i = 0; i < na; ++i) {
      const double d = std::abs(coord(a.parameterization().param(VertexId(i)), A.f.across) - A.x);
      if (d > dist) {
        dist = d;
        far = i;
      }
    }
    fl.origin = {VertexId(far), a.parameterization().param(VertexId(far))};
  }
  if (c2) (A.f.across == 0 ? mb.offset.s : mb.offset.t) += A.f.outward * (e_a + e_b);

  TSpline result;
  try {
    result = tspline_from_face_list(fl);
  } catch (const Error& e) {
    return refuse(std::string("internal: the merged face list is not a T-mesh: ") + e.what());
  }
  // 6. Star points (a guard: two full straight sides of rectangles always give a rectangle).
  for (std::size_t i = 0; i < result.n_control_points(); ++i)
    if (result.mesh().is_star(VertexId(i)))
      return refuse("joining these patches would make a star point at " +
                    where(result.point(VertexId(i))) + " (valence " +
                    std::to_string(result.mesh().valence(VertexId(i))) +
                    "); to make star points where three or more surfaces meet, join them with "
                    "ops/join.h (loftsman merge --join)");
  for (const Violation& v : validate(result))
    if (v.severity == Severity::kError)
      return refuse("internal: the merged surface is invalid: " + v.message);

  rep.points_after = result.n_control_points();
  rep.seam_points = A.row.size();
  rep.seam = A.row;
  for (std::size_t i = a0.n_control_points(); i < na; ++i) rep.added_a.push_back(VertexId(i));
  for (std::size_t i = b0.n_control_points(); i < nb; ++i) rep.added_b.push_back(bmap[i]);
  rep.map_a = ParamMap{};
  rep.map_b = mb;
  if (full) {
    try {
      for (const NurbsPatch& patch : to_nurbs(result)) rep.nurbs_points += patch.n_control_points();
    } catch (const Error&) {
      rep.nurbs_points = 0;
    }
  }
  out.result = std::move(result);
  return out;
}

}  // namespace

std::string check_merge(const TSpline& a, DomainSide sa, const TSpline& b, DomainSide sb,
                        const MergeOptions& options) {
  return attempt(a, sa, b, sb, options, false).reason;
}

TSpline merge(const TSpline& a, DomainSide sa, const TSpline& b, DomainSide sb,
              const MergeOptions& options, MergeReport* report) {
  Outcome o = attempt(a, sa, b, sb, options, report != nullptr);
  if (!o.reason.empty()) throw InvalidInput(o.reason);
  if (report) *report = std::move(o.report);
  return std::move(o.result);
}

std::string check_merge(const TensorGrid& a, DomainSide sa, const TensorGrid& b, DomainSide sb,
                        const MergeOptions& options) {
  TSpline ta, tb;
  try {
    ta = tspline_from_tensor_grid(a);
    tb = tspline_from_tensor_grid(b);
  } catch (const Error& e) {
    return std::string("cannot merge: a NURBS input is malformed: ") + e.what();
  }
  return check_merge(ta, sa, tb, sb, options);
}

TSpline merge(const TensorGrid& a, DomainSide sa, const TensorGrid& b, DomainSide sb,
              const MergeOptions& options, MergeReport* report) {
  return merge(tspline_from_tensor_grid(a), sa, tspline_from_tensor_grid(b), sb, options, report);
}

}  // namespace loftsman
