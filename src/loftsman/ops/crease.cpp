#include "loftsman/ops/crease.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_set>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/refine_onto.h"
#include "loftsman/ops/topology_edit.h"

namespace loftsman {
namespace {

std::string num(double x) {
  return format_g(x, 12);
}

std::string describe(const EdgeChain& c) {
  return std::string(c.constant_s ? "s = " : "t = ") + num(c.value) + " for " +
         (c.constant_s ? "t" : "s") + " in [" + num(c.from) + ", " + num(c.to) + "]";
}

// Coordinates of a parameter along the chain's line (the varying one) and across it (the constant
// one, the chain's value).
double along_line(const EdgeChain& c, const Param& p) {
  return c.constant_s ? p.t : p.s;
}
double across_line(const EdgeChain& c, const Param& p) {
  return c.constant_s ? p.s : p.t;
}

// The knot tolerance of the axis the chain's value lives on.
double knot_tol(const Parameterization& par, bool s_axis) {
  const double size = s_axis ? par.bounds.width() : par.bounds.height();
  return tol::kKnotRelative * std::max(size, 1.0);
}

// The chain with its values snapped to existing knot coordinates within the knot tolerance.
EdgeChain snapped(const Parameterization& par, EdgeChain c) {
  auto snap = [&](double x, bool s_axis) {
    const double t = knot_tol(par, s_axis);
    double best = x, dist = INFINITY;
    for (const Param& p : par.vertex_param) {
      const double v = s_axis ? p.s : p.t;
      if (std::abs(v - x) < dist) {
        dist = std::abs(v - x);
        best = v;
      }
    }
    return dist <= t ? best : x;
  };
  c.value = snap(c.value, c.constant_s);
  c.from = snap(c.from, !c.constant_s);
  c.to = snap(c.to, !c.constant_s);
  return c;
}

// The stations of the chain: its ends and the along-line coordinates of every vertex between.
std::vector<double> stations(const Parameterization& par, const EdgeChain& c) {
  std::vector<double> x{c.from, c.to};
  for (const Param& p : par.vertex_param) {
    const double a = along_line(c, p);
    if (a > c.from && a < c.to) x.push_back(a);
  }
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

bool has_vertex_at(const Parameterization& par, const EdgeChain& c, double along) {
  for (const Param& p : par.vertex_param)
    if (across_line(c, p) == c.value && along_line(c, p) == along) return true;
  return false;
}

// The first reason the chain is not a usable piece of a knot line, or empty.
std::string check_chain(const TSpline& ts, const EdgeChain& chain) {
  const ParameterizationResult& pr = ts.parameterization_result();
  if (!pr.ok)
    return "the surface has no global parameterization (star points, or knot intervals that "
           "contradict each other): creases need knot coordinates";
  if (!std::isfinite(chain.value) || !std::isfinite(chain.from) || !std::isfinite(chain.to))
    return "the chain " + describe(chain) + " needs finite values";
  const EdgeChain c = snapped(pr.param, chain);
  if (!(c.from < c.to))
    return "the chain " + describe(chain) +
           " has zero length (or from > to): a crease runs along at least one edge";
  const ParamBox b = pr.param.bounds;
  const double lo = c.constant_s ? b.s0 : b.t0, hi = c.constant_s ? b.s1 : b.t1;
  if (c.value < lo || c.value > hi)
    return "the chain " + describe(chain) + " lies outside the domain [" + num(lo) + ", " +
           num(hi) + "]";
  const ChainMultiplicity m = chain_multiplicity(ts, c);
  if (m.min == 0) {
    const std::vector<double> x = stations(pr.param, c);
    TopologyEdit edit(ts);
    for (std::size_t i = 0; i + 1 < x.size(); ++i)
      if (edit.lines_through(c.constant_s, c.value, 0.5 * (x[i] + x[i + 1])) == 0)
        return "the chain " + describe(chain) + " is not on a knot line: there is no edge along " +
               (c.constant_s ? "s = " : "t = ") + num(c.value) + " for " +
               (c.constant_s ? "t" : "s") + " in (" + num(x[i]) + ", " + num(x[i + 1]) + ")";
  }
  for (double end : {c.from, c.to})
    if (!has_vertex_at(pr.param, c, end))
      return "the chain " + describe(chain) +
             " must start and end at control points on the "
             "line: there is no vertex at " +
             (c.constant_s ? "t = " : "s = ") + num(end);
  return {};
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the lowest id represents the class
  }
};

// The zero-width faces of a crease along the chain: faces at the chain's value of zero width
// across it whose extent along it overlaps the chain, and the zero-area faces (where the crease
// crosses a clamped boundary's zero-distance rows) that touch them.
struct CreaseFaces {
  std::vector<FaceId> strips;            ///< positive length along the chain
  std::vector<FaceId> corners;           ///< zero area
  double lo = INFINITY, hi = -INFINITY;  ///< extent along the chain, with strips touching its ends
};

CreaseFaces crease_faces(const TSpline& ts, const EdgeChain& c) {
  const TMesh& m = ts.mesh();
  const Parameterization& par = ts.parameterization();
  CreaseFaces out;
  std::unordered_set<std::uint32_t> touched;
  std::vector<FaceId> zero_area;
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const ParamBox& b = par.face_box[f];
    const double w0 = c.constant_s ? b.s0 : b.t0, w1 = c.constant_s ? b.s1 : b.t1;
    if (w0 != c.value || w1 != c.value) continue;
    const double l0 = c.constant_s ? b.t0 : b.s0, l1 = c.constant_s ? b.t1 : b.s1;
    if (l1 > l0) {
      if (l0 <= c.to && l1 >= c.from) {  // touching counts: the crease would run on
        out.lo = std::min(out.lo, l0);
        out.hi = std::max(out.hi, l1);
      }
      if (l0 < c.to && l1 > c.from) {
        out.strips.push_back(FaceId(f));
        m.for_each_face_halfedge(FaceId(f),
                                 [&](HalfedgeId h) { touched.insert(m.to_vertex(h).idx()); });
      }
    } else if (l0 >= c.from && l0 <= c.to) {
      zero_area.push_back(FaceId(f));
    }
  }
  for (FaceId f : zero_area) {
    bool near = false;
    m.for_each_face_halfedge(f, [&](HalfedgeId h) { near |= touched.count(m.to_vertex(h).idx()); });
    if (near) out.corners.push_back(f);
  }
  return out;
}

// Vertices of side k of face f, corner k first.
std::vector<VertexId> side_vertices(const TMesh& m, FaceId f, int k) {
  std::vector<VertexId> out;
  for (HalfedgeId h : m.side(f, k)) out.push_back(m.from_vertex(h));
  out.push_back(m.to_vertex(m.side(f, k).back()));
  return out;
}

// The handles beside rows on the surface at the chain's value (see crease.h). Surface vertices:
// perpendicular knots k[1] = k[2] = k[3] = value; handles: a vertex at the same point with the
// same knots along the row and k[0..2] = value < k[3] (plus side) or k[1] < value = k[2..4].
std::vector<TangencyHandle> handles_along(const TSpline& ts, const EdgeChain& c) {
  const Parameterization& par = ts.parameterization();
  const BigVector<LocalKnots>& lk = ts.local_knots();
  std::map<double, std::vector<std::uint32_t>> at;  // by coordinate along the row
  for (std::size_t v = 0; v < lk.size(); ++v) {
    if (ts.mesh().is_isolated(VertexId(v))) continue;
    const Param p = par.param(VertexId(v));
    if (across_line(c, p) != c.value) continue;
    const double a = along_line(c, p);
    if (a < c.from || a > c.to) continue;
    at[a].push_back(static_cast<std::uint32_t>(v));
  }
  struct Entry {
    double along;
    std::array<double, 5> row;
    TangencyHandle h;
  };
  std::vector<Entry> found;
  const Dir plus = c.constant_s ? Dir::kPlusS : Dir::kPlusT;
  const Dir minus = c.constant_s ? Dir::kMinusS : Dir::kMinusT;
  for (const auto& [along, vs] : at) {
    for (std::uint32_t v : vs) {
      const auto& kp = c.constant_s ? lk[v].s : lk[v].t;
      const auto& ka = c.constant_s ? lk[v].t : lk[v].s;
      const double x = c.value;
      if (!(kp[1] == x && kp[2] == x && kp[3] == x)) continue;
      for (std::uint32_t u : vs) {
        if (u == v) continue;
        const auto& hp = c.constant_s ? lk[u].s : lk[u].t;
        const auto& ha = c.constant_s ? lk[u].t : lk[u].s;
        if (ha != ka) continue;
        if (hp[2] == x && hp[3] == x && hp[4] == x && hp[1] < x)
          found.push_back({along, ka, {VertexId(v), VertexId(u), hp[2] - hp[1], minus}});
        else if (hp[0] == x && hp[1] == x && hp[2] == x && hp[3] > x)
          found.push_back({along, ka, {VertexId(v), VertexId(u), hp[3] - hp[2], plus}});
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const Entry& a, const Entry& b) {
    if (a.along != b.along) return a.along < b.along;
    if (a.row != b.row) return a.row < b.row;
    return static_cast<int>(a.h.toward) > static_cast<int>(b.h.toward);  // minus side first
  });
  std::vector<TangencyHandle> out;
  for (const Entry& e : found) out.push_back(e.h);
  return out;
}

}  // namespace

EdgeChain chain_of(const TSpline& ts, std::span<const VertexId> vertices) {
  if (vertices.size() < 2)
    throw InvalidInput("a chain of edges needs at least two vertices, got " +
                       std::to_string(vertices.size()));
  const TMesh& m = ts.mesh();
  const Parameterization& par = ts.parameterization();
  EdgeChain c;
  int direction = 0;  // +1 / -1 along the line
  for (std::size_t i = 0; i + 1 < vertices.size(); ++i) {
    const VertexId a = vertices[i], b = vertices[i + 1];
    const std::string pair = "vertices " + std::to_string(a.idx()) + " and " +
                             std::to_string(b.idx()) + " (positions " + std::to_string(i) +
                             " and " + std::to_string(i + 1) + " of the chain)";
    if (!m.find_halfedge(a, b).is_valid())
      throw InvalidInput(pair +
                         " are not joined by an edge; a chain follows edges of one knot line");
    const Param pa = par.param(a), pb = par.param(b);
    if (pa == pb)
      throw InvalidInput(pair +
                         " are joined by an edge of zero knot length (across rows at zero "
                         "distance); a chain runs along a knot line");
    const bool constant_s = pa.s == pb.s;
    const double lo = constant_s ? pa.t : pa.s, hi = constant_s ? pb.t : pb.s;
    const int dir = hi > lo ? 1 : -1;
    if (i == 0) {
      c.constant_s = constant_s;
      c.value = constant_s ? pa.s : pa.t;
      c.from = c.to = lo;
      direction = dir;
    } else if (constant_s != c.constant_s || (constant_s ? pa.s : pa.t) != c.value ||
               dir != direction) {
      throw InvalidInput(pair + " do not continue the chain along " +
                         (c.constant_s ? "s = " : "t = ") + num(c.value) +
                         " (a chain is one straight knot line, without turning back)");
    }
    c.from = std::min(c.from, hi);
    c.to = std::max(c.to, hi);
    c.from = std::min(c.from, lo);
    c.to = std::max(c.to, lo);
  }
  return c;
}

ChainMultiplicity chain_multiplicity(const TSpline& ts, const EdgeChain& chain) {
  const Parameterization& par = ts.parameterization();
  const EdgeChain c = snapped(par, chain);
  TopologyEdit edit(ts);
  const std::vector<double> x = stations(par, c);
  ChainMultiplicity m{std::numeric_limits<int>::max(), 0};
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const int k = edit.lines_through(c.constant_s, c.value, 0.5 * (x[i] + x[i + 1]));
    m.min = std::min(m.min, k);
    m.max = std::max(m.max, k);
  }
  if (m.max == 0) m.min = 0;
  return m;
}

std::string check_crease(const TSpline& ts, const EdgeChain& chain, CreaseKind kind) {
  if (std::string why = check_chain(ts, chain); !why.empty()) return why;
  const std::vector<Violation> vs = validate(ts);
  for (const Violation& v : vs)
    if (v.severity == Severity::kError) return "the surface is not valid: " + v.message;
  const Parameterization& par = ts.parameterization();
  const EdgeChain c = snapped(par, chain);
  const ParamBox b = par.bounds;
  if (c.value == (c.constant_s ? b.s0 : b.t0) || c.value == (c.constant_s ? b.s1 : b.t1))
    return "the chain " + describe(chain) +
           " lies on the domain boundary, whose clamped end is a 4-fold knot already (its row "
           "is on the surface; boundary_tangency_handles gives the handles beside it)";
  const ChainMultiplicity m = chain_multiplicity(ts, c);
  if (m.min != m.max)
    return "the knot multiplicity varies along the chain " + describe(chain) + " (from " +
           std::to_string(m.min) + " to " + std::to_string(m.max) +
           ": a crease ends inside it); crease the pieces separately";
  const int add = kind == CreaseKind::kHard ? 3 - m.max : 2 - m.max;
  const char* name = kind == CreaseKind::kHard ? "hard" : "soft";
  if (m.max >= 3)
    return "the chain " + describe(chain) + " has knot multiplicity " + std::to_string(m.max) +
           " already (a hard crease); a " + name + " crease would make it " +
           std::to_string(m.max + (kind == CreaseKind::kHard ? 2 : 1)) +
           ", more than 3: a cubic needs multiplicity <= 3 for C0 (4 would disconnect it)";
  if (add <= 0)
    return "the chain " + describe(chain) +
           " is a soft crease already (a double knot); make it "
           "hard (adds one row) or uncrease it first";
  return {};
}

TSpline crease(const TSpline& ts, const EdgeChain& chain, CreaseKind kind, CreaseReport* report) {
  if (const std::string why = check_crease(ts, chain, kind); !why.empty()) throw InvalidInput(why);
  const EdgeChain c = snapped(ts.parameterization(), chain);
  CreaseReport rep;
  rep.points_before = ts.n_control_points();
  rep.multiplicity_before = chain_multiplicity(ts, c).max;
  std::vector<KnotLine> lines;
  const KnotLine base{c.constant_s, c.value, c.from, c.to, LinePlacement::kStrict};
  auto with = [&](LinePlacement p) {
    KnotLine l = base;
    l.placement = p;
    return l;
  };
  if (kind == CreaseKind::kHard && rep.multiplicity_before == 1)
    lines = {with(LinePlacement::kBefore), with(LinePlacement::kAfter)};
  else if (kind == CreaseKind::kHard)
    lines = {with(LinePlacement::kBefore)};  // a soft crease (row on the + side) made hard
  else
    lines = {with(LinePlacement::kAfter)};
  RefineReport rr;
  TSpline out = refine(ts, lines, {}, &rr);
  rep.added = std::move(rr.requested);
  rep.forced = std::move(rr.forced);
  rep.points_after = out.n_control_points();
  rep.multiplicity_after = chain_multiplicity(out, c).max;
  if (report) *report = std::move(rep);
  return out;
}

std::string check_uncrease(const TSpline& ts, const EdgeChain& chain) {
  if (std::string why = check_chain(ts, chain); !why.empty()) return why;
  const EdgeChain c = snapped(ts.parameterization(), chain);
  const CreaseFaces cf = crease_faces(ts, c);
  if (cf.strips.empty())
    return "there is no crease along " + describe(chain) +
           ": no rows at zero knot distance beside it";
  const double t = knot_tol(ts.parameterization(), !c.constant_s);
  if (cf.lo < c.from - t || cf.hi > c.to + t)
    return "the crease along " + describe(chain) + " runs on past the chain, over [" + num(cf.lo) +
           ", " + num(cf.hi) + "]; give the whole crease";
  return {};
}

TSpline uncrease(const TSpline& ts, const EdgeChain& chain, UncreaseReport* report) {
  if (const std::string why = check_uncrease(ts, chain); !why.empty()) throw InvalidInput(why);
  const EdgeChain c = snapped(ts.parameterization(), chain);
  const TMesh& m = ts.mesh();
  const Parameterization& par = ts.parameterization();
  const CreaseFaces cf = crease_faces(ts, c);
  UnionFind uf(m.n_vertices());
  std::set<std::uint32_t> collapsed_faces;
  std::unordered_set<std::uint32_t> touched;
  // Rows at zero distance are joined: across each strip the vertices at the same coordinate
  // along it (in order, where two lie at one coordinate), and along each rung (a zero-length
  // side across the chain).
  auto is_long_side = [&](Dir d) { return is_s_dir(d) != c.constant_s; };
  for (FaceId f : cf.strips) {
    collapsed_faces.insert(f.idx());
    const Dir d0 = par.dir(m.halfedge(f));
    std::vector<std::vector<VertexId>> longs;
    for (int k = 0; k < 4; ++k) {
      std::vector<VertexId> vs = side_vertices(m, f, k);
      for (VertexId v : vs) touched.insert(v.idx());
      const Dir d = rotate(d0, k);
      if (is_long_side(d)) {
        if (sign_of(d) < 0) std::reverse(vs.begin(), vs.end());
        longs.push_back(std::move(vs));
      } else {
        for (VertexId v : vs) uf.unite(vs.front().idx(), v.idx());
      }
    }
    if (longs.size() != 2) continue;
    std::map<std::pair<double, int>, VertexId> first;
    for (int pass = 0; pass < 2; ++pass) {
      std::map<double, int> seen;
      for (VertexId v : longs[pass]) {
        const double a = along_line(c, par.param(v));
        const std::pair<double, int> key{a, seen[a]++};
        if (pass == 0)
          first[key] = v;
        else if (auto it = first.find(key); it != first.end())
          uf.unite(it->second.idx(), v.idx());
      }
    }
  }
  for (FaceId f : cf.corners) {
    collapsed_faces.insert(f.idx());
    const Dir d0 = par.dir(m.halfedge(f));
    for (int k = 0; k < 4; ++k) {
      const std::vector<VertexId> vs = side_vertices(m, f, k);
      for (VertexId v : vs) touched.insert(v.idx());
      if (!is_long_side(rotate(d0, k)))
        for (VertexId v : vs) uf.unite(vs.front().idx(), v.idx());
    }
  }
  UncreaseReport rep;
  rep.points_before = ts.n_control_points();
  const std::size_t n = m.n_vertices();
  std::vector<std::uint32_t> rep_of(n);
  for (std::size_t v = 0; v < n; ++v) rep_of[v] = uf.find(static_cast<std::uint32_t>(v));
  rep.old_to_new.assign(n, VertexId());
  std::vector<std::uint32_t> new_to_old;
  for (std::size_t v = 0; v < n; ++v) {
    if (rep_of[v] != v) {
      rep.removed.push_back(VertexId(v));
      continue;
    }
    if (m.is_isolated(VertexId(v))) continue;
    rep.old_to_new[v] = VertexId(new_to_old.size());
    new_to_old.push_back(static_cast<std::uint32_t>(v));
  }
  // The vertices of the merged row, by their coordinate along it.
  std::vector<std::pair<double, std::uint32_t>> row;
  {
    std::set<std::uint32_t> reps;
    for (std::uint32_t v : touched) reps.insert(rep_of[v]);
    for (std::uint32_t v : reps) row.push_back({along_line(c, par.param(VertexId(v))), v});
    std::sort(row.begin(), row.end());
  }
  auto on_line = [&](std::uint32_t v) { return across_line(c, par.param(VertexId(v))) == c.value; };
  FaceList fl;
  fl.origin = ts.knots().origin;
  fl.origin.vertex = rep.old_to_new[rep_of[fl.origin.vertex.idx()]];
  for (std::uint32_t v : new_to_old) {
    fl.points.push_back(ts.point(VertexId(v)));
    fl.weights.push_back(ts.weight(VertexId(v)));
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> edges;  // old rep ids, a < b
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    if (collapsed_faces.count(static_cast<std::uint32_t>(f))) continue;
    std::vector<std::pair<std::uint32_t, bool>> loop;  // (rep, corner)
    m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
      const std::uint32_t v = rep_of[m.from_vertex(h).idx()];
      if (!loop.empty() && loop.back().first == v)
        loop.back().second |= m.starts_at_corner(h);
      else
        loop.push_back({v, m.starts_at_corner(h)});
    });
    while (loop.size() > 1 && loop.front().first == loop.back().first) {
      loop.front().second |= loop.back().second;
      loop.pop_back();
    }
    // Sides on the merged row take every vertex of the row between their ends.
    std::vector<std::pair<std::uint32_t, bool>> full;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      full.push_back(loop[i]);
      const std::uint32_t u = loop[i].first, w = loop[(i + 1) % loop.size()].first;
      if (!on_line(u) || !on_line(w)) continue;
      const double au = along_line(c, par.param(VertexId(u))),
                   aw = along_line(c, par.param(VertexId(w)));
      std::vector<std::uint32_t> between;
      for (const auto& [a, v] : row)
        if (v != u && v != w && a > std::min(au, aw) && a < std::max(au, aw)) between.push_back(v);
      if (aw < au) std::reverse(between.begin(), between.end());
      for (std::uint32_t v : between) full.push_back({v, false});
    }
    FaceLoop out;
    for (std::size_t i = 0; i < full.size(); ++i) {
      if (full[i].second) out.corners.push_back(static_cast<int>(out.loop.size()));
      out.loop.push_back(rep.old_to_new[full[i].first]);
    }
    if (out.corners.size() != 4)
      throw InvalidModel("uncrease: face " + std::to_string(f) + " would have " +
                         std::to_string(out.corners.size()) +
                         " corners after the rows are removed; the crease is not a set of "
                         "zero-distance rows this operation can remove");
    for (std::size_t i = 0; i < full.size(); ++i) {
      std::uint32_t a = full[i].first, b = full[(i + 1) % full.size()].first;
      const Param pa = par.param(VertexId(a)), pb = par.param(VertexId(b));
      if (a > b) std::swap(a, b);
      edges[{a, b}] = std::abs(pa.s - pb.s) + std::abs(pa.t - pb.t);
    }
    fl.faces.push_back(std::move(out));
  }
  for (const auto& [ab, value] : edges)
    fl.intervals.push_back({rep.old_to_new[ab.first], rep.old_to_new[ab.second], value});
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    if (!m.is_boundary(EdgeId(e))) continue;
    const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    std::uint32_t a = rep_of[m.from_vertex(h).idx()], b = rep_of[m.to_vertex(h).idx()];
    if (a > b) std::swap(a, b);
    if (a == b || !edges.count({a, b})) continue;
    fl.phantoms.push_back({rep.old_to_new[a], rep.old_to_new[b], ts.knots().phantom(EdgeId(e))});
  }
  TSpline coarse = tspline_from_face_list(fl);
  {
    std::ostringstream os;
    int errors = 0;
    for (const Violation& v : validate(coarse))
      if (v.severity == Severity::kError) os << "\n  - " << v.message, ++errors;
    if (errors)
      throw InvalidModel("uncrease: the mesh without the rows is not valid (" +
                         std::to_string(errors) + " error(s)):" + os.str());
  }
  // Least squares: min |M X - P| over the homogeneous coarse points X, M the exact refinement
  // matrix from the uncreased to the creased mesh (fine x coarse).
  const RefineOntoResult r = refine_onto(coarse, ts);
  if (!r.nested)
    throw InvalidModel(
        "uncrease: the creased mesh does not contain the mesh without the rows (other edits "
        "depend on them), so no refit is possible");
  const Eigen::SparseMatrix<double> M = r.matrix;
  Eigen::MatrixXd P(static_cast<int>(ts.n_control_points()), 4);
  for (std::size_t v = 0; v < ts.n_control_points(); ++v) {
    const HPoint h = ts.hpoint(VertexId(v));
    P.row(static_cast<int>(v)) << h.x, h.y, h.z, h.w;
  }
  const Eigen::SparseMatrix<double> MtM = Eigen::SparseMatrix<double>(M.transpose()) * M;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(MtM);
  if (solver.info() != Eigen::Success)
    throw InvalidModel(
        "uncrease: the least-squares refit is singular (linearly dependent "
        "blending functions)");
  const Eigen::MatrixXd X = solver.solve(Eigen::MatrixXd(M.transpose() * P));
  const Eigen::MatrixXd R = M * X - P;
  double scale = 1;
  for (std::size_t v = 0; v < ts.n_control_points(); ++v)
    scale = std::max(scale, P.row(static_cast<int>(v)).cwiseAbs().maxCoeff());
  for (int i = 0; i < R.rows(); ++i) rep.max_residual = std::max(rep.max_residual, R.row(i).norm());
  rep.exact = rep.max_residual <= 1e-10 * scale;
  for (std::size_t v = 0; v < coarse.n_control_points(); ++v) {
    const HPoint h{X(static_cast<int>(v), 0), X(static_cast<int>(v), 1), X(static_cast<int>(v), 2),
                   X(static_cast<int>(v), 3)};
    if (!(h.w > 0))
      throw InvalidModel("uncrease: the refit gives control point " + std::to_string(v) +
                         " a weight <= 0; move the rows back before removing them");
    coarse.set_weight(VertexId(v), h.w);
    coarse.set_point(VertexId(v), h.project());
  }
  // The deviation, sampled on every face of positive area of the creased surface.
  const DirectEvaluator creased_eval(ts), uncreased_eval(coarse);
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const ParamBox& b = par.face_box[f];
    if (!(b.width() > 0 && b.height() > 0) || !par.face_in_domain[f]) continue;
    for (double u : {0.05, 0.35, 0.65, 0.95})
      for (double w : {0.05, 0.35, 0.65, 0.95}) {
        const Param p{b.s0 + u * b.width(), b.t0 + w * b.height()};
        rep.max_deviation =
            std::max(rep.max_deviation, distance(creased_eval.point(p), uncreased_eval.point(p)));
      }
  }
  rep.points_after = coarse.n_control_points();
  if (report) *report = std::move(rep);
  return coarse;
}

std::string check_tangency_handles(const TSpline& ts, const EdgeChain& chain) {
  if (std::string why = check_chain(ts, chain); !why.empty()) return why;
  const Parameterization& par = ts.parameterization();
  const EdgeChain c = snapped(par, chain);
  const ParamBox b = par.bounds;
  if (c.value == (c.constant_s ? b.s0 : b.t0) || c.value == (c.constant_s ? b.s1 : b.t1))
    return "the chain " + describe(chain) +
           " lies on the domain boundary: use boundary_tangency_handles";
  const ChainMultiplicity m = chain_multiplicity(ts, c);
  if (m.min != 3 || m.max != 3)
    return "the chain " + describe(chain) + " is not a hard crease (knot multiplicity " +
           std::to_string(m.min) + (m.min != m.max ? " to " + std::to_string(m.max) : "") +
           ", a hard crease has 3): only a row on the surface has tangency handles";
  if (handles_along(ts, c).empty())
    return "no row along " + describe(chain) + " lies on the surface";
  return {};
}

std::vector<TangencyHandle> tangency_handles(const TSpline& ts, const EdgeChain& chain) {
  if (const std::string why = check_tangency_handles(ts, chain); !why.empty())
    throw InvalidInput(why);
  return handles_along(ts, snapped(ts.parameterization(), chain));
}

std::vector<TangencyHandle> boundary_tangency_handles(const TSpline& ts, DomainSide side) {
  const ParameterizationResult& pr = ts.parameterization_result();
  if (!pr.ok)
    throw InvalidInput("the surface has no global parameterization (star points): no handles");
  const ParamBox b = pr.param.bounds;
  EdgeChain c;
  c.constant_s = side == DomainSide::kSMin || side == DomainSide::kSMax;
  c.value = side == DomainSide::kSMin   ? b.s0
            : side == DomainSide::kSMax ? b.s1
            : side == DomainSide::kTMin ? b.t0
                                        : b.t1;
  c.from = c.constant_s ? b.t0 : b.s0;
  c.to = c.constant_s ? b.t1 : b.s1;
  const bool at_min = side == DomainSide::kSMin || side == DomainSide::kTMin;
  std::vector<TangencyHandle> out;
  for (const TangencyHandle& h : handles_along(ts, c))
    if ((sign_of(h.toward) > 0) == at_min) out.push_back(h);
  if (out.empty())
    throw InvalidInput("the boundary " + describe(c) +
                       " is not clamped (floating end conditions): no row lies on the surface "
                       "there, so it has no tangency handles");
  return out;
}

}  // namespace loftsman
