#include "loftsman/ops/refine.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/knots/analysis_suitable.h"
#include "loftsman/ops/refine_onto.h"

namespace loftsman {
namespace {

void append(std::vector<VertexId>& to, const std::vector<VertexId>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Knot lines that make Rule 1 give a vertex at the term's anchor exactly the term's knot vectors
// (S04 4.2 step 3: make the mesh match the blending function): the two lines through the anchor,
// a perpendicular line through each knot of its two rays, and where the term has a repeated knot
// that the vertex's ray sees fewer times, lines at zero distance beside the one there. How many
// lines a knot already has is counted on the faces (lines_through) or, `by_rays`, on the rays of
// the vertex at the anchor: beside partial zero-distance rows each count succeeds where the
// other can stall, so refine() tries the second when the first does.
std::vector<VertexId> match_term(TopologyEdit& edit, const TSpline& fine, const LocalKnots& k,
                                 bool by_rays) {
  std::vector<VertexId> made;
  const double s2 = k.s[2], t2 = k.t[2];
  const ParamBox bounds = fine.parameterization().bounds;
  // How often the ray of the vertex at the anchor sees knot x, -1 without a vertex there. Where
  // lines lie at zero distance several vertices share the anchor: the one on the term's line is
  // the one whose other knot vector is the term's.
  auto seen = [&](bool along_s, double x) {
    int on_line = -1, any = -1;
    for (std::size_t v = 0; v < fine.n_control_points(); ++v) {
      const LocalKnots& fk = fine.local_knots()[v];
      if (fk.s[2] != s2 || fk.t[2] != t2) continue;
      const auto& hk = along_s ? fk.s : fk.t;
      const int n = static_cast<int>(std::count(hk.begin(), hk.end(), x));
      any = std::max(any, n);
      if ((along_s ? fk.t : fk.s) == (along_s ? k.t : k.s)) on_line = std::max(on_line, n);
    }
    return on_line >= 0 ? on_line : any;
  };
  append(made, edit.insert_line({true, s2, k.t[1], k.t[3]}));
  append(made, edit.insert_line({false, t2, k.s[1], k.s[3]}));
  for (int along_s = 0; along_s < 2; ++along_s) {
    const auto& knots = along_s ? k.s : k.t;
    const auto& other = along_s ? k.t : k.s;
    const double at = other[2];
    // The range that reaches into the face beyond `at` when the ray runs along an edge.
    // (The next knot value of the other ray that differs from `at`: repeated knots at zero
    // distance do not reach into a face.)
    double beyond = at;
    for (int j : {3, 4, 1, 0})
      if (beyond == at && other[j] != at) beyond = other[j];
    const double lo = std::min(at, beyond), hi = std::max(at, beyond);
    // Each knot x of the ray needs as many lines of value x crossing the anchor's row as the term
    // has copies of x (a repeated knot: lines at zero distance). The domain's boundary lines get
    // their multiplicity from the end conditions and are left alone.
    const double c = knots[2];
    for (int j : {0, 1, 2, 3, 4}) {
      const double x = knots[j];
      if (j > 0 && knots[j - 1] == x) continue;
      const bool boundary =
          along_s ? (x == bounds.s0 || x == bounds.s1) : (x == bounds.t0 || x == bounds.t1);
      const int want = static_cast<int>(std::count(knots.begin(), knots.end(), x));
      // Across the anchor's row (and the zero-height faces there, where rows lie at zero
      // distance), or, where the row runs along an edge, into the face beyond it.
      const int had = by_rays ? seen(along_s == 1, x) : edit.lines_through(along_s == 1, x, at);
      if (!by_rays || had <= 0) {
        std::vector<VertexId> m = edit.insert_line({along_s == 1, x, at, at});
        if (m.empty() && had <= 0) m = edit.insert_line({along_s == 1, x, lo, hi});
        append(made, m);
      }
      int have = by_rays ? had : edit.lines_through(along_s == 1, x, at);
      if (boundary || have <= 0) continue;
      // New lines go on the side of the existing ones that faces the anchor (for the anchor's own
      // value, the side the term's extra copies are on).
      const bool after = x < c || (x == c && std::count(knots.begin() + 3, knots.end(), c) > 0);
      const LinePlacement side = after ? LinePlacement::kAfter : LinePlacement::kBefore;
      for (; have < want; ++have) {
        std::vector<VertexId> m = edit.insert_line({along_s == 1, x, at, at, side});
        if (m.empty()) m = edit.insert_line({along_s == 1, x, lo, hi, side});
        if (m.empty()) break;
        append(made, m);
      }
    }
  }
  return made;
}

}  // namespace

std::vector<KnotLine> lines_for(const TSpline& ts, const EdgePoint& p) {
  const TMesh& m = ts.mesh();
  const HalfedgeId h = m.find_halfedge(p.a, p.b);
  if (!h.is_valid())
    throw InvalidInput("vertices " + std::to_string(p.a.idx()) + " and " +
                       std::to_string(p.b.idx()) +
                       " are not joined by an edge; pick two neighbouring control points");
  if (!(p.fraction > 0 && p.fraction < 1))
    throw InvalidInput("the point must lie inside the edge: fraction " +
                       std::to_string(p.fraction) + " is not in (0, 1)");
  const Parameterization& par = ts.parameterization();
  const Param pa = par.param(p.a), pb = par.param(p.b);
  if (pa == pb)
    throw InvalidInput(
        "edge " + std::to_string(p.a.idx()) + "-" + std::to_string(p.b.idx()) +
        " has a zero knot interval (a crease or clamped end): there is no room for a point on it");
  const bool along_t = pa.s == pb.s;
  const double x = along_t ? pa.t + p.fraction * (pb.t - pa.t) : pa.s + p.fraction * (pb.s - pa.s);
  std::vector<FaceId> faces;
  if (p.into != EdgePoint::Into::kRight && !m.is_boundary(h)) faces.push_back(m.face(h));
  if (p.into != EdgePoint::Into::kLeft && !m.is_boundary(TMesh::opposite(h)))
    faces.push_back(m.face(TMesh::opposite(h)));
  if (faces.empty())
    throw InvalidInput("there is no face on that side of the boundary edge; choose the other side");
  double lo = INFINITY, hi = -INFINITY;
  for (FaceId f : faces) {
    const ParamBox& b = par.face_box[f.idx()];
    lo = std::min(lo, along_t ? b.s0 : b.t0);
    hi = std::max(hi, along_t ? b.s1 : b.t1);
  }
  return {KnotLine{!along_t, x, lo, hi}};
}

std::vector<KnotLine> lines_for(const TSpline& ts, const FacePoint& p) {
  const Parameterization& par = ts.parameterization();
  for (std::size_t f = 0; f < par.face_box.size(); ++f) {
    const ParamBox& b = par.face_box[f];
    if (b.s0 < p.at.s && p.at.s < b.s1 && b.t0 < p.at.t && p.at.t < b.t1)
      return {KnotLine{true, p.at.s, b.t0, b.t1}, KnotLine{false, p.at.t, b.s0, b.s1}};
  }
  std::ostringstream os;
  os.precision(12);
  os << "(s, t) = (" << p.at.s << ", " << p.at.t
     << ") is not inside any face (outside the domain, or on a knot line: insert on the edge "
        "instead)";
  throw InvalidInput(os.str());
}

std::string check_refine(const TSpline& ts, const std::vector<KnotLine>& lines) {
  const ParameterizationResult& pr = ts.parameterization_result();
  if (!pr.ok)
    return "the surface has no global parameterization (star points or invalid knot intervals)";
  const ParamBox b = pr.param.bounds;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const KnotLine& l = lines[i];
    std::ostringstream os;
    os.precision(12);
    os << "knot line " << i << " (" << (l.constant_s ? "s" : "t") << " = " << l.value << "): ";
    if (!std::isfinite(l.value) || !std::isfinite(l.from) || !std::isfinite(l.to) || l.from > l.to)
      return os.str() + "needs finite values and from <= to";
    const double lo = l.constant_s ? b.s0 : b.t0, hi = l.constant_s ? b.s1 : b.t1;
    const double elo = l.constant_s ? b.t0 : b.s0, ehi = l.constant_s ? b.t1 : b.s1;
    if (l.value < lo || l.value > hi) {
      os << "lies outside the domain [" << lo << ", " << hi << "]";
      return os.str();
    }
    if (l.to < elo || l.from > ehi) {
      os << "its range [" << l.from << ", " << l.to << "] misses the domain [" << elo << ", " << ehi
         << "]";
      return os.str();
    }
  }
  return {};
}

namespace {

/// A refinement that would leave control points with no share of the surface: the requested rows
/// may be extended and tried again.
class ZeroShare : public InvalidModel {
 public:
  using InvalidModel::InvalidModel;
};

TSpline refine_attempt(const TSpline& ts, const std::vector<KnotLine>& lines,
                       const RefineOptions& options, bool by_rays, RefineReport& rep) {
  rep = {};
  rep.points_before = ts.n_control_points();
  TopologyEdit edit(ts);
  for (const KnotLine& l : lines) append(rep.requested, edit.insert_line(l));
  edit.connect_facing();
  TSpline fine = edit.build();
  RefineOntoResult r;
  for (;;) {
    if (++rep.rounds > options.max_rounds)
      throw InvalidModel("local refinement did not converge in " +
                         std::to_string(options.max_rounds) + " rounds");
    r = refine_onto(ts, fine);
    rep.terms += r.terms;
    std::vector<VertexId> made;
    if (r.nested) {
      if (!options.analysis_suitable) break;
      const AnalysisSuitability as = check_analysis_suitable(fine);
      if (as.suitable) break;
      // Extend the newer T-junction of each crossing pair by its extension (algorithms.md 5.4 2b);
      // where that adds nothing (its extension runs on edges already), the older one.
      const std::vector<TJunctionExtension> ext = t_junction_extensions(fine);
      for (int older = 0; older < 2 && made.empty(); ++older) {
        std::set<std::uint32_t> chosen;
        for (const auto& [h, v] : as.crossings)
          chosen.insert((older ? std::min(h, v) : std::max(h, v)).idx());
        for (const TJunctionExtension& e : ext)
          if (chosen.count(e.t_junction.idx()))
            append(made, edit.insert_line({!e.along_s, e.across, e.from, e.to}));
      }
      append(rep.for_suitability, made);
    } else {
      for (const LocalKnots& k : r.missing_terms) append(made, match_term(edit, fine, k, by_rays));
      append(rep.forced, made);
    }
    if (made.empty()) {
      std::ostringstream os;
      os << "local refinement is stuck: no knot line it can add makes the mesh carry the surface";
      os.precision(12);
      for (std::size_t i = 0; i < r.problems.size() && i < 5; ++i) {
        os << "\n  - " << r.problems[i] << "; wanted s = [";
        for (double x : r.missing_terms[i].s) os << x << " ";
        os << "], t = [";
        for (double x : r.missing_terms[i].t) os << x << " ";
        os << "]";
        for (std::size_t v = 0; v < fine.n_control_points(); ++v) {
          const LocalKnots& fk = fine.local_knots()[v];
          if (fk.s[2] != r.missing_terms[i].s[2] || fk.t[2] != r.missing_terms[i].t[2]) continue;
          os << "; vertex " << v << " has s = [";
          for (double x : fk.s) os << x << " ";
          os << "], t = [";
          for (double x : fk.t) os << x << " ";
          os << "]";
        }
      }
      throw InvalidModel(os.str());
    }
    edit.connect_facing();
    fine = edit.build();
  }
  std::vector<std::size_t> unused;
  for (std::size_t v = 0; v < r.points.size(); ++v)
    if (!fine.mesh().is_isolated(VertexId(v)) && !(r.points[v].w > 0)) unused.push_back(v);
  if (!unused.empty()) {
    // The surface is carried, but some new blending functions got no share of it. Measured beside
    // partial zero-interval rows: each such function is zero everywhere (rows at zero knot
    // distance meet so that all five of its knots in one direction are equal). A control point
    // with weight 0 is not a valid model, so refuse rather than return one.
    const auto zero = [&](std::size_t u) { return fine.local_knots()[u].zero_direction() != 0; };
    const auto named = std::find_if(unused.begin(), unused.end(), zero);
    const VertexId v = VertexId(named != unused.end() ? *named : unused.front());
    const LocalKnots& k = fine.local_knots()[v.idx()];
    const char d = k.zero_direction();
    std::ostringstream os;
    os.precision(12);
    os << "local refinement here would leave " << unused.size()
       << " control point(s) with no share of the surface (weight 0), e.g. vertex " << v.idx();
    if (d)
      os << ", whose blending function is zero everywhere: its five " << d << "-knots are all "
         << (d == 's' ? k.s[0] : k.t[0]) << ", where rows at zero knot distance meet";
    else
      os << ": the refined blending functions are linearly dependent there";
    throw ZeroShare(os.str());
  }
  for (std::size_t v = 0; v < r.points.size(); ++v) {
    if (fine.mesh().is_isolated(VertexId(v))) continue;
    if (r.copied_from[v].is_valid()) {  // untouched: bit for bit, so caches see no change
      fine.set_weight(VertexId(v), ts.weight(r.copied_from[v]));
      fine.set_point(VertexId(v), ts.point(r.copied_from[v]));
      continue;
    }
    fine.set_weight(VertexId(v), r.points[v].w);
    fine.set_point(VertexId(v), r.points[v].project());
  }
  rep.points_after = fine.n_control_points();
  rep.analysis_suitable = check_analysis_suitable(fine).suitable;
  return fine;
}

}  // namespace

TSpline refine(const TSpline& ts, const std::vector<KnotLine>& lines, const RefineOptions& options,
               RefineReport* report) {
  if (const std::string why = check_refine(ts, lines); !why.empty()) throw InvalidInput(why);
  RefineReport rep;
  TSpline out;
  auto attempt = [&](const std::vector<KnotLine>& request) {
    try {
      return refine_attempt(ts, request, options, false, rep);
    } catch (const InvalidModel&) {
      return refine_attempt(ts, request, options, true, rep);  // the second count
    }
  };
  // Beside partial zero-interval rows a new point can get a blending function that is zero
  // everywhere (its five knots one way equal). The rows asked for are then lengthened, each to
  // twice its length about its middle within the domain, until no such point is made or they
  // span the domain.
  const ParamBox dom = ts.parameterization().bounds;
  std::vector<KnotLine> request = lines;
  for (int round = 0;; ++round) {
    try {
      out = attempt(request);
      break;
    } catch (const ZeroShare& e) {
      bool grew = false;
      for (KnotLine& l : request) {
        const double lo = l.constant_s ? dom.t0 : dom.s0, hi = l.constant_s ? dom.t1 : dom.s1;
        const double mid = 0.5 * (l.from + l.to), half = std::max(l.to - l.from, 1e-3 * (hi - lo));
        const double from = std::max(lo, mid - half), to = std::min(hi, mid + half);
        grew = grew || from < l.from || to > l.to;
        l.from = std::min(l.from, from);
        l.to = std::max(l.to, to);
      }
      if (!grew || round == 16)
        throw InvalidModel(std::string(e.what()) +
                           (round ? "; the rows asked for were lengthened to the whole domain "
                                    "and the point remains: insert a full row there across the "
                                    "crease's end"
                                  : "; refine a little further from the crease, or insert full "
                                    "rows there"));
    }
  }
  if (request.size() == lines.size())
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (request[i].from != lines[i].from || request[i].to != lines[i].to)
        rep.lengthened.push_back(request[i]);
  if (report) *report = std::move(rep);
  return out;
}

}  // namespace loftsman
