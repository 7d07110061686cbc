#include "loftsman/ops/join.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "loftsman/core/errors.h"
#include "loftsman/core/sorted.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/refine.h"
#include "loftsman/ops/seam_side.h"

namespace loftsman {
namespace {

using seam::coord;
using seam::find_side;
using seam::kWeightRelative;
using seam::num;
using seam::seam_param;
using seam::Side;
using seam::weight_of;
using seam::where;

/// Samples along each seam curve when comparing them.
constexpr int kSamples = 128;

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = i;
  }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

int side_index(DomainSide s) {
  return static_cast<int>(s);
}

/// Corner c of a part: bit 0 set at s max, bit 1 at t max.
std::array<int, 2> corner_sides(int c) {
  return {c & 1 ? side_index(DomainSide::kSMax) : side_index(DomainSide::kSMin),
          c & 2 ? side_index(DomainSide::kTMax) : side_index(DomainSide::kTMin)};
}

/// The corners at the ends of a side, the one at the smaller along coordinate first.
std::array<int, 2> side_ends(DomainSide s) {
  switch (s) {
    case DomainSide::kSMin:
      return {0, 2};
    case DomainSide::kSMax:
      return {1, 3};
    case DomainSide::kTMin:
      return {0, 1};
    case DomainSide::kTMax:
      return {2, 3};
  }
  return {0, 0};
}

std::uint64_t key(std::size_t a, std::size_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

/// The same surface with its s intervals scaled by ks and its t intervals by kt.
TSpline scaled(const TSpline& ts, double ks, double kt) {
  if (ks == 1 && kt == 1) return ts;
  const Parameterization& p = ts.parameterization();
  KnotData k = ts.knots();
  for (std::size_t e = 0; e < k.intervals.size(); ++e) {
    const bool s = is_s_dir(p.dir(TMesh::halfedge(EdgeId(e), 0)));
    k.intervals[e] *= s ? ks : kt;
    for (double& x : k.phantoms[e]) x *= s ? kt : ks;
  }
  k.origin.value = {k.origin.value.s * ks, k.origin.value.t * kt};
  return TSpline(ts.mesh(), std::move(k), ts.points(), ts.weights());
}

struct Outcome {
  std::string reason;
  TSpline result;
  JoinReport report;
};

/// A part's corner in the result's words.
struct CornerRef {
  std::size_t part;
  int corner;
};

Outcome attempt(const std::vector<TSpline>& parts0, const std::vector<SideJoin>& joins,
                const JoinOptions& opt, bool full) {
  Outcome out;
  JoinReport& rep = out.report;
  auto refuse = [&](const std::string& why) {
    out.reason = "cannot join the surfaces: " + why;
    return std::move(out);
  };
  auto join_name = [&](std::size_t j) {
    const SideJoin& J = joins[j];
    return "join " + std::to_string(j + 1) + " (part " + std::to_string(J.a + 1) + "'s " +
           to_string(J.side_a) + " with part " + std::to_string(J.b + 1) + "'s " +
           to_string(J.side_b) + ")";
  };
  const std::size_t n = parts0.size();
  if (n == 0) return refuse("no surfaces given");
  if (joins.empty()) return refuse("no joins given: name the sides to join");
  if (!(opt.gap_tolerance >= 0) || !std::isfinite(opt.gap_tolerance))
    return refuse("the gap tolerance must be finite and >= 0, got " + num(opt.gap_tolerance));

  // Each side in at most one join, and every part joined to the others.
  std::vector<std::array<int, 4>> join_of(n, {-1, -1, -1, -1});
  UnionFind connected(n);
  for (std::size_t j = 0; j < joins.size(); ++j) {
    const SideJoin& J = joins[j];
    if (J.a >= n || J.b >= n)
      return refuse(join_name(j) + " names a part past the " + std::to_string(n) + " given");
    if (J.a == J.b)
      return refuse(join_name(j) +
                    " joins a part to itself: the surface would wrap round (a tube), which a "
                    "T-spline here cannot hold yet; split the part in two and join the halves "
                    "along both seams");
    for (auto [p, s] : {std::pair{J.a, J.side_a}, std::pair{J.b, J.side_b}}) {
      int& slot = join_of[p][side_index(s)];
      if (slot >= 0)
        return refuse("part " + std::to_string(p + 1) + "'s side " + to_string(s) +
                      " is in two joins (" + join_name(static_cast<std::size_t>(slot)) + " and " +
                      join_name(j) + "); a side joins one other side");
      slot = static_cast<int>(j);
    }
    connected.unite(J.a, J.b);
  }
  for (std::size_t p = 1; p < n; ++p)
    if (connected.find(p) != connected.find(0))
      return refuse("part " + std::to_string(p + 1) +
                    " is not joined to part 1, directly or through others: the result must be "
                    "one surface");
  for (const TSpline& ts : parts0) rep.points_in += ts.n_control_points();

  // 1. Preconditions, and the sides' knot lengths.
  auto part_name = [](std::size_t p) { return "part " + std::to_string(p + 1); };
  std::vector<std::array<Side, 4>> sides(n);
  auto find_sides = [&](const std::vector<TSpline>& parts) -> std::string {
    for (std::size_t p = 0; p < n; ++p)
      for (int s = 0; s < 4; ++s)
        if (join_of[p][s] >= 0)
          if (std::string why =
                  find_side(parts[p], static_cast<DomainSide>(s), part_name(p), sides[p][s]);
              !why.empty())
            return why;
    return {};
  };
  if (std::string why = find_sides(parts0); !why.empty()) return refuse(why);

  // Scale the axes that joins link to one knot length, the longest of theirs.
  UnionFind axes(2 * n);
  std::vector<double> length(2 * n, 0.0);
  for (std::size_t p = 0; p < n; ++p) {
    const ParamBox b = parts0[p].parameterization().bounds;
    length[2 * p] = b.width();
    length[2 * p + 1] = b.height();
  }
  for (const SideJoin& J : joins)
    axes.unite(2 * J.a + sides[J.a][side_index(J.side_a)].f.along,
               2 * J.b + sides[J.b][side_index(J.side_b)].f.along);
  std::vector<double> target(2 * n, 0.0);
  for (std::size_t x = 0; x < 2 * n; ++x)
    target[axes.find(x)] = std::max(target[axes.find(x)], length[x]);
  std::vector<TSpline> parts(n);
  rep.scale.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    rep.scale[p] = {target[axes.find(2 * p)] / length[2 * p],
                    target[axes.find(2 * p + 1)] / length[2 * p + 1]};
    parts[p] = scaled(parts0[p], rep.scale[p][0], rep.scale[p][1]);
  }
  if (std::string why = find_sides(parts); !why.empty()) return refuse(why);

  // The model size and the gap allowed.
  {
    std::vector<const TSpline*> nets;
    for (const TSpline& ts : parts) nets.push_back(&ts);
    rep.model_size = seam::net_diagonal(nets);
  }
  const double size = rep.model_size > 0 ? rep.model_size : 1.0;
  const double gap_limit = opt.gap_tolerance * size;

  // 2. Which way each seam runs: the way its curves meet.
  std::vector<char> reversed(joins.size(), 0);
  try {
    std::vector<DirectEvaluator> ev;
    ev.reserve(n);
    for (const TSpline& ts : parts) ev.emplace_back(ts);
    for (std::size_t j = 0; j < joins.size(); ++j) {
      const SideJoin& J = joins[j];
      const Side &A = sides[J.a][side_index(J.side_a)], &B = sides[J.b][side_index(J.side_b)];
      double gap[2] = {0, 0};
      Point3 at[2];
      for (int i = 0; i <= kSamples; ++i) {
        const double f = static_cast<double>(i) / kSamples;
        const Point3 pa = ev[J.a].point(seam_param(A, A.lo + f * (A.hi - A.lo)));
        for (int r = 0; r < 2; ++r) {
          const double g = r ? 1 - f : f;
          const double d = distance(pa, ev[J.b].point(seam_param(B, B.lo + g * (B.hi - B.lo))));
          if (!(d <= gap[r])) {  // NaN counts as the worst
            gap[r] = d;
            at[r] = pa;
          }
        }
      }
      const int r = gap[1] < gap[0] ? 1 : 0;
      reversed[j] = static_cast<char>(r);
      if (!(gap[r] <= gap_limit))
        return refuse(join_name(j) + ": the seam curves do not meet, either way round: they are " +
                      "up to " + num(gap[r]) + " apart, at " + where(at[r]) + " (" +
                      num(gap[r] / size) + " of the model size " + num(size) + ", tolerance " +
                      num(opt.gap_tolerance) +
                      "); check the sides, or pass a larger gap tolerance to close the gap by "
                      "averaging the seam rows");
    }
  } catch (const Error& e) {
    return refuse(std::string("the seam curves cannot be evaluated: ") + e.what());
  }

  // 3. The corners: matched through the seams, grouped round the points of the result.
  UnionFind corners(4 * n);
  for (std::size_t j = 0; j < joins.size(); ++j) {
    const SideJoin& J = joins[j];
    const std::array<int, 2> ea = side_ends(J.side_a), eb = side_ends(J.side_b);
    corners.unite(4 * J.a + ea[0], 4 * J.b + eb[reversed[j] ? 1 : 0]);
    corners.unite(4 * J.a + ea[1], 4 * J.b + eb[reversed[j] ? 0 : 1]);
  }
  std::unordered_map<std::size_t, std::vector<CornerRef>> groups;
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 4; ++c) {
      const std::array<int, 2> cs = corner_sides(c);
      if (join_of[p][cs[0]] >= 0 || join_of[p][cs[1]] >= 0)
        groups[corners.find(4 * p + c)].push_back({p, c});
    }
  auto corner_point = [&](const CornerRef& r) {
    const std::array<int, 2> cs = corner_sides(r.corner);
    const Side& S = sides[r.part][join_of[r.part][cs[0]] >= 0 ? cs[0] : cs[1]];
    const bool lo_end =
        side_ends(static_cast<DomainSide>(join_of[r.part][cs[0]] >= 0 ? cs[0] : cs[1]))[0] ==
        r.corner;
    return parts[r.part].point(lo_end ? S.row.front() : S.row.back());
  };
  std::vector<std::vector<CornerRef>> stars;
  for (const auto& [root, members] : groups) {
    bool closed = true;
    for (const CornerRef& r : members)
      for (int s : corner_sides(r.corner)) closed = closed && join_of[r.part][s] >= 0;
    const std::size_t k = members.size();
    const std::string at = where(corner_point(members.front()));
    if (!closed && k >= 3)
      return refuse("the corner at " + at + " has " + std::to_string(k) +
                    " parts round it on the result's boundary (a concave corner or a boundary "
                    "star point), which join does not make; join a part into the gap so that "
                    "the corner lies inside, or leave one out");
    if (closed && k < 3)
      return refuse("the corner at " + at + " is closed with only " + std::to_string(k) +
                    " part(s) round it (a point of valence " + std::to_string(k) +
                    "); a point inside a surface needs three or more faces round it");
    if (closed && k != 4) stars.push_back(members);
  }
  // Deterministic order (the hash map's is not).
  for (auto& g : stars)
    std::sort(g.begin(), g.end(), [](const CornerRef& x, const CornerRef& y) {
      return x.part != y.part ? x.part < y.part : x.corner < y.corner;
    });
  std::sort(stars.begin(), stars.end(), [](const auto& x, const auto& y) {
    return x.front().part != y.front().part ? x.front().part < y.front().part
                                            : x.front().corner < y.front().corner;
  });

  // The spacing h round star corners: an eighth of the nearest knot line of any part there.
  auto corner_param = [&](const CornerRef& r) {
    const ParamBox b = parts[r.part].parameterization().bounds;
    return Param{r.corner & 1 ? b.s1 : b.s0, r.corner & 2 ? b.t1 : b.t0};
  };
  double h = 0;
  if (!stars.empty()) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& g : stars)
      for (const CornerRef& r : g) {
        const Parameterization& p = parts[r.part].parameterization();
        const Param c = corner_param(r);
        const double tol = std::max(p.s_tolerance, p.t_tolerance);
        for (const Param& q : p.vertex_param)
          for (const double d : {std::abs(q.s - c.s), std::abs(q.t - c.t)})
            if (d > tol) nearest = std::min(nearest, d);
      }
    if (!std::isfinite(nearest)) return refuse("a part at a star corner has no knot lines");
    h = nearest / 8;
  }
  rep.spacing = h;

  // Round each star corner, in each part there: knot lines at h, 2h, 3h from it both ways,
  // running across the corner's first face and 3.5 h into the next.
  std::vector<std::vector<KnotLine>> lines(n);
  for (const auto& g : stars)
    for (const CornerRef& r : g) {
      const Parameterization& p = parts[r.part].parameterization();
      const ParamBox dom = p.bounds;
      const Param c = corner_param(r);
      const double ss = r.corner & 1 ? -1 : 1, st = r.corner & 2 ? -1 : 1;
      const Param inside{c.s + ss * 0.5 * h, c.t + st * 0.5 * h};
      double reach_s = 0, reach_t = 0;
      for (const ParamBox& b : p.face_box)
        if (b.contains(inside)) {
          reach_s = std::max(std::abs(b.s0 - c.s), std::abs(b.s1 - c.s));
          reach_t = std::max(std::abs(b.t0 - c.t), std::abs(b.t1 - c.t));
        }
      const double ds = std::min(reach_s + 3.5 * h, dom.width()),
                   dt = std::min(reach_t + 3.5 * h, dom.height());
      const double t_end = c.t + st * dt, s_end = c.s + ss * ds;
      for (int j = 1; j <= 3; ++j) {
        lines[r.part].push_back(
            {true, c.s + ss * j * h, std::min(c.t, t_end), std::max(c.t, t_end)});
        lines[r.part].push_back(
            {false, c.t + st * j * h, std::min(c.s, s_end), std::max(c.s, s_end)});
      }
    }
  auto refine_parts = [&](const char* what) -> std::string {
    for (std::size_t p = 0; p < n; ++p) {
      if (lines[p].empty()) continue;
      try {
        parts[p] = refine(parts[p], lines[p]);
      } catch (const Error& e) {
        return std::string(what) + " of " + part_name(p) + " failed: " + e.what();
      }
      lines[p].clear();
    }
    return find_sides(parts);
  };
  if (std::string why = refine_parts("the refinement round the star corners"); !why.empty())
    return refuse(why);

  // 4. Match the seam knots on each side (in fractions of the seam, which have one length).
  auto fractions = [&](std::size_t p, const Side& S, bool rev) {
    std::vector<double> f;
    const Parameterization& q = parts[p].parameterization();
    for (VertexId v : S.row) {
      const double x = (coord(q.param(v), S.f.along) - S.lo) / (S.hi - S.lo);
      f.push_back(rev ? 1 - x : x);
    }
    std::sort(f.begin(), f.end());
    return f;
  };
  auto contains = [](const std::vector<double>& sorted, double x, double tol) {
    auto it = std::lower_bound(sorted.begin(), sorted.end(), x - tol);
    return it != sorted.end() && *it <= x + tol;
  };
  // A refinement's forced points may reach a part's other seams, so repeat until every seam's
  // two sides agree.
  constexpr int kMatchRounds = 16;
  for (int round = 0;; ++round) {
    bool more = false;
    for (std::size_t j = 0; j < joins.size(); ++j) {
      const SideJoin& J = joins[j];
      const Side &A = sides[J.a][side_index(J.side_a)], &B = sides[J.b][side_index(J.side_b)];
      const double tol = std::max(A.tol, B.tol) / (A.hi - A.lo);
      const std::vector<double> fa = distinct_within(fractions(J.a, A, false), tol),
                                fb = distinct_within(fractions(J.b, B, reversed[j]), tol);
      for (double f : fb)
        if (!contains(fa, f, tol)) {
          lines[J.a].push_back({A.f.along == 0, A.lo + f * (A.hi - A.lo), A.x, A.x});
          more = true;
        }
      for (double f : fa)
        if (!contains(fb, f, tol)) {
          const double v = B.lo + (reversed[j] ? 1 - f : f) * (B.hi - B.lo);
          lines[J.b].push_back({B.f.along == 0, v, B.x, B.x});
          more = true;
        }
    }
    if (!more) break;
    if (round == kMatchRounds)
      return refuse("matching the seam knots did not settle in " + std::to_string(kMatchRounds) +
                    " rounds of refinement");
    if (std::string why = refine_parts("matching the seam knots by refinement"); !why.empty())
      return refuse(why);
  }
  // Pair the seam rows point for point.
  std::vector<std::vector<std::pair<VertexId, VertexId>>> pairs(joins.size());
  for (std::size_t j = 0; j < joins.size(); ++j) {
    const SideJoin& J = joins[j];
    const Side &A = sides[J.a][side_index(J.side_a)], &B = sides[J.b][side_index(J.side_b)];
    std::vector<VertexId> rb = B.row;
    if (reversed[j]) std::reverse(rb.begin(), rb.end());
    const double tol = std::max(A.tol, B.tol) / (A.hi - A.lo);
    const Parameterization &qa = parts[J.a].parameterization(), &qb = parts[J.b].parameterization();
    auto fa = [&](VertexId v) { return (coord(qa.param(v), A.f.along) - A.lo) / (A.hi - A.lo); };
    auto fb = [&](VertexId v) {
      const double x = (coord(qb.param(v), B.f.along) - B.lo) / (B.hi - B.lo);
      return reversed[j] ? 1 - x : x;
    };
    bool paired = A.row.size() == rb.size();
    for (std::size_t i = 0; paired && i < rb.size(); ++i)
      paired = std::abs(fa(A.row[i]) - fb(rb[i])) <= tol;
    if (!paired)
      return refuse(join_name(j) + ": the seam rows cannot be paired point for point after " +
                    "matching their knots (" + std::to_string(A.row.size()) + " and " +
                    std::to_string(rb.size()) +
                    " points): the seams need the same knot multiplicities");
    for (std::size_t i = 0; i < rb.size(); ++i) pairs[j].push_back({A.row[i], rb[i]});
  }

  // Weights: proportional seam rows; each part's scaled by one ratio, found through the joins.
  std::vector<double> ratio(n, 0.0);
  ratio[0] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t j = 0; j < joins.size(); ++j) {
      const SideJoin& J = joins[j];
      for (const auto& [va, vb] : pairs[j]) {
        const double wa = weight_of(parts[J.a], va), wb = weight_of(parts[J.b], vb);
        if (ratio[J.a] > 0 && ratio[J.b] == 0) {
          ratio[J.b] = ratio[J.a] * wa / wb;
          grew = true;
        } else if (ratio[J.b] > 0 && ratio[J.a] == 0) {
          ratio[J.a] = ratio[J.b] * wb / wa;
          grew = true;
        }
        if (ratio[J.a] > 0 && ratio[J.b] > 0) {
          const double xa = ratio[J.a] * wa, xb = ratio[J.b] * wb;
          if (!(std::abs(xa - xb) <= kWeightRelative * std::max(std::abs(xa), std::abs(xb))))
            return refuse(join_name(j) + ": the seam rows' weights are not proportional (" +
                          num(wa) + " against " + num(wb) + " at " + where(parts[J.a].point(va)) +
                          "), so the rational seam curves differ");
        }
      }
    }
  }

  // 5. One vertex per point of the result: the seam rows identified.
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p) offset[p + 1] = offset[p] + parts[p].n_control_points();
  UnionFind same(offset[n]);
  for (std::size_t j = 0; j < joins.size(); ++j) {
    const SideJoin& J = joins[j];
    for (const auto& [va, vb] : pairs[j]) {
      const double g = distance(parts[J.a].point(va), parts[J.b].point(vb));
      if (g > rep.max_seam_gap) rep.max_seam_gap = g;
      if (!(g <= gap_limit))
        return refuse(join_name(j) + ": the seam rows do not meet: matching control points are " +
                      num(g) + " apart at " + where(parts[J.a].point(va)) + " (" + num(g / size) +
                      " of the model size, tolerance " + num(opt.gap_tolerance) + ")");
      same.unite(offset[J.a] + va.idx(), offset[J.b] + vb.idx());
    }
  }
  std::vector<std::size_t> id_of(offset[n], 0);
  FaceList fl;
  {
    std::unordered_map<std::size_t, std::size_t> id;
    std::vector<double> count;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t v = 0; v < parts[p].n_control_points(); ++v) {
        const std::size_t g = offset[p] + v;
        auto [it, added] = id.try_emplace(same.find(g), fl.points.size());
        if (added) {
          fl.points.push_back(Point3{0, 0, 0});
          fl.weights.push_back(0);
          count.push_back(0);
        }
        const std::size_t k = it->second;
        id_of[g] = k;
        const Point3 q = parts[p].point(VertexId(v));
        fl.points[k] = Point3{fl.points[k].x + q.x, fl.points[k].y + q.y, fl.points[k].z + q.z};
        fl.weights[k] += ratio[p] * weight_of(parts[p], VertexId(v));
        count[k] += 1;
      }
    for (std::size_t k = 0; k < fl.points.size(); ++k) {
      fl.points[k] =
          Point3{fl.points[k].x / count[k], fl.points[k].y / count[k], fl.points[k].z / count[k]};
      fl.weights[k] /= count[k];
    }
  }
  auto vid = [&](std::size_t p, VertexId v) {
    return VertexId(static_cast<std::uint32_t>(id_of[offset[p] + v.idx()]));
  };

  // 6. Orientation: each seam edge traversed both ways by the faces beside it.
  std::vector<int> flip(n, -1);
  flip[0] = 0;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t j = 0; j < joins.size(); ++j) {
      const SideJoin& J = joins[j];
      const auto& pr = pairs[j];
      const HalfedgeId ha = parts[J.a].mesh().find_halfedge(pr[0].first, pr[1].first),
                       hb = parts[J.b].mesh().find_halfedge(pr[0].second, pr[1].second);
      if (!ha.is_valid() || !hb.is_valid())
        return refuse("internal: " + join_name(j) + "'s seam rows are not edges");
      const int raw = (parts[J.a].mesh().face(ha).is_valid() ? 1 : 0) ^
                      (parts[J.b].mesh().face(hb).is_valid() ? 1 : 0) ^ 1;
      if (flip[J.a] >= 0 && flip[J.b] < 0) {
        flip[J.b] = flip[J.a] ^ raw;
        grew = true;
      } else if (flip[J.b] >= 0 && flip[J.a] < 0) {
        flip[J.a] = flip[J.b] ^ raw;
        grew = true;
      } else if (flip[J.a] >= 0 && flip[J.b] >= 0 && (flip[J.a] ^ flip[J.b]) != raw) {
        return refuse(join_name(j) +
                      " cannot be oriented with the others: the surface would be one-sided "
                      "(a Moebius band); reverse one seam by joining the other side pair");
      }
    }
  }
  rep.reflected.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) rep.reflected[p] = static_cast<char>(flip[p] == 1);

  // 7. Faces, knot intervals (the seam strips opened to e) and phantoms.
  for (std::size_t p = 0; p < n; ++p) {
    const TMesh& m = parts[p].mesh();
    for (std::size_t f = 0; f < m.n_faces(); ++f) {
      FaceLoop l;
      m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId e) {
        if (m.starts_at_corner(e)) l.corners.push_back(static_cast<int>(l.loop.size()));
        l.loop.push_back(vid(p, m.from_vertex(e)));
      });
      if (flip[p] == 1) {
        const int k = static_cast<int>(l.loop.size());
        std::reverse(l.loop.begin(), l.loop.end());
        for (int& c : l.corners) c = k - 1 - c;
        std::sort(l.corners.begin(), l.corners.end());
      }
      fl.faces.push_back(std::move(l));
    }
  }
  double e_open = h;
  if (stars.empty()) {
    e_open = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < n; ++p)
      for (int s = 0; s < 4; ++s) {
        if (join_of[p][s] < 0) continue;
        const Side& S = sides[p][s];
        for (const Param& q : parts[p].parameterization().vertex_param) {
          const double x = std::abs(coord(q, S.f.across) - S.x);
          if (x > S.tol) e_open = std::min(e_open, x);
        }
      }
  }
  rep.opened = e_open;
  std::unordered_map<std::uint64_t, double> interval_of;
  for (std::size_t p = 0; p < n; ++p) {
    const TMesh& m = parts[p].mesh();
    const Parameterization& q = parts[p].parameterization();
    std::vector<std::array<char, 4>> on_row(m.n_vertices(), {0, 0, 0, 0});
    for (int s = 0; s < 4; ++s)
      if (join_of[p][s] >= 0)
        for (VertexId v : sides[p][s].row) on_row[v.idx()][s] = 1;
    for (std::size_t e = 0; e < m.n_edges(); ++e) {
      const HalfedgeId he = TMesh::halfedge(EdgeId(e), 0);
      const VertexId u = m.from_vertex(he), w = m.to_vertex(he);
      const int axis = is_s_dir(q.dir(he)) ? 0 : 1;
      double d = parts[p].knots().interval(EdgeId(e));
      bool seam_edge = false;
      for (int s = 0; s < 4; ++s) {
        if (join_of[p][s] < 0) continue;
        const Side& S = sides[p][s];
        if (on_row[u.idx()][s] && on_row[w.idx()][s]) seam_edge = true;
        if (axis == S.f.across && d == 0 &&
            std::abs(coord(q.param(u), S.f.across) - S.x) <= S.tol &&
            std::abs(coord(q.param(w), S.f.across) - S.x) <= S.tol) {
          if (!on_row[u.idx()][s] && !on_row[w.idx()][s])
            return refuse(part_name(p) + "'s side " + to_string(static_cast<DomainSide>(s)) +
                          " has more than two rows at zero distance (a seam row and its handle "
                          "row); a join opens exactly one zero interval at each seam");
          d = e_open;
        }
      }
      const VertexId a = vid(p, u), b = vid(p, w);
      auto [it, added] = interval_of.try_emplace(key(a.idx(), b.idx()), d);
      if (!added) {
        if (std::abs(it->second - d) > 1e-9 * std::max({it->second, d, 1e-300}))
          return refuse("internal: the edge at " + where(fl.points[a.idx()]) +
                        " has knot intervals " + num(it->second) + " and " + num(d) +
                        " in the two parts beside it");
        continue;
      }
      fl.intervals.push_back({a, b, d});
      if (m.is_boundary(EdgeId(e)) && !seam_edge)
        fl.phantoms.push_back({a, b, parts[p].knots().phantom(EdgeId(e))});
    }
  }
  fl.origin = {vid(0, parts[0].knots().origin.vertex), parts[0].knots().origin.value};

  try {
    out.result = tspline_from_face_list(fl);
  } catch (const Error& e) {
    return refuse(std::string("the joined mesh could not be built: ") + e.what());
  }
  for (const Violation& v : validate(out.result))
    if (v.severity == Severity::kError)
      return refuse("the joined surface would break a rule: " + v.message);
  try {
    const BezierMesh check(out.result);
  } catch (const Error& e) {
    return refuse(std::string("the joined surface would break a rule: ") + e.what());
  }

  std::size_t refined_total = 0;
  for (const TSpline& ts : parts) refined_total += ts.n_control_points();
  rep.refined = refined_total - rep.points_in;
  rep.points_after = out.result.n_control_points();
  const TMesh& rm = out.result.mesh();
  for (std::size_t v = 0; v < rm.n_vertices(); ++v)
    if (rm.is_star(VertexId(v))) rep.star_points.push_back(VertexId(v));
  rep.vertex_of.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t v = 0; v < parts0[p].n_control_points(); ++v)
      rep.vertex_of[p].push_back(vid(p, VertexId(v)));
  for (std::size_t p = 0; p < n; ++p) {
    const Parameterization& q = parts[p].parameterization();
    const double ks = rep.scale[p][0], kt = rep.scale[p][1];
    for (const ParamBox& b : q.face_box)
      rep.face_origin.push_back({p, ParamBox{b.s0 / ks, b.s1 / ks, b.t0 / kt, b.t1 / kt}});
  }
  if (full) {
    try {
      const std::vector<NurbsPatch> patches = to_nurbs(out.result);
      rep.nurbs_patches = patches.size();
      for (const NurbsPatch& patch : patches) rep.nurbs_points += patch.n_control_points();
    } catch (const Error&) {
      rep.nurbs_patches = rep.nurbs_points = 0;
    }
  }
  return out;
}

}  // namespace

std::string check_join(const std::vector<TSpline>& parts, const std::vector<SideJoin>& joins,
                       const JoinOptions& options) {
  return attempt(parts, joins, options, false).reason;
}

TSpline join(const std::vector<TSpline>& parts, const std::vector<SideJoin>& joins,
             const JoinOptions& options, JoinReport* report) {
  Outcome o = attempt(parts, joins, options, report != nullptr);
  if (!o.reason.empty()) throw InvalidInput(o.reason);
  if (report) *report = std::move(o.report);
  return std::move(o.result);
}

}  // namespace loftsman
