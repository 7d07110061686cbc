#include "loftsman/ops/refine_onto.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/core/tolerances.h"

namespace loftsman {
namespace {

struct Term {
  std::array<double, 5> s, t;
  double c;
};

// Pending terms, merged by knot vectors and taken widest support first: a split's two terms have
// narrower supports than their parent, so the same term reached along different orders of knot
// insertion (lo of hi = hi of lo) is met while both are pending and is processed once. Without
// the merge the count of paths grows combinatorially when a very coarse surface is put onto a
// fine one (simplification's first rounds).
struct TermKey {
  std::array<double, 5> s, t;
  double width() const { return (s[4] - s[0]) + (t[4] - t[0]); }
  bool operator<(const TermKey& o) const {
    const double a = width(), b = o.width();
    if (a != b) return a > b;
    if (s != o.s) return s < o.s;
    return t < o.t;
  }
};

// One knot insertion into a 5-knot vector (S04 4.1): N[k] = c1 N[k'0..k'4] + c2 N[k'1..k'5].
void split(const std::array<double, 5>& k, double x, std::array<double, 5>& lo, double& c1,
           std::array<double, 5>& hi, double& c2) {
  std::array<double, 6> f;
  int n = 0;
  bool put = false;
  for (double v : k) {
    if (!put && x < v) {
      f[n++] = x;
      put = true;
    }
    f[n++] = v;
  }
  if (!put) f[n++] = x;
  std::copy(f.begin(), f.begin() + 5, lo.begin());
  std::copy(f.begin() + 1, f.end(), hi.begin());
  c1 = x < k[3] ? (x - k[0]) / (k[3] - k[0]) : 1.0;
  c2 = x > k[1] ? (k[4] - x) / (k[4] - k[1]) : 1.0;
}

// A knot of `want` (multiset, inside (k0, k4)) that `have` lacks, if any.
bool missing_knot(const std::array<double, 5>& have, const std::array<double, 5>& want, double& x) {
  for (double w : want) {
    if (!(w > have[0] && w < have[4])) continue;
    const auto nh = std::count(have.begin(), have.end(), w),
               nw = std::count(want.begin(), want.end(), w);
    if (nw > nh) {
      x = w;
      return true;
    }
  }
  return false;
}

// The fine mesh's knot values, per axis, for snapping: knot coordinates of the two meshes come from
// sums of intervals taken in different orders, so the same knot line can differ in the last bits.
struct KnotSnap {
  std::vector<double> values;
  double tol = 0;
  double operator()(double x) const {
    auto it = std::lower_bound(values.begin(), values.end(), x - tol);
    return (it != values.end() && *it <= x + tol) ? *it : x;
  }
};

std::array<KnotSnap, 2> knot_snaps(const BigVector<LocalKnots>& fk) {
  std::array<KnotSnap, 2> snap;
  for (const LocalKnots& k : fk) {
    snap[0].values.insert(snap[0].values.end(), k.s.begin(), k.s.end());
    snap[1].values.insert(snap[1].values.end(), k.t.begin(), k.t.end());
  }
  for (KnotSnap& sn : snap) {
    std::sort(sn.values.begin(), sn.values.end());
    sn.values.erase(std::unique(sn.values.begin(), sn.values.end()), sn.values.end());
    const double size = sn.values.empty() ? 0.0 : sn.values.back() - sn.values.front();
    sn.tol = tol::kKnotRelative * std::max(size, 1.0);
  }
  return snap;
}

// The pending terms: a stack (depth first, the order whose violation reports the refinement loop
// was built and tested on), or merged by TermKey when the stack would grow too large.
class WorkList {
 public:
  explicit WorkList(bool merged) : merged_(merged) {}
  void push(const Term& t) {
    if (merged_)
      map_[{t.s, t.t}] += t.c;
    else
      stack_.push_back(t);
  }
  bool empty() const { return merged_ ? map_.empty() : stack_.empty(); }
  Term pop() {
    if (!merged_) {
      const Term t = stack_.back();
      stack_.pop_back();
      return t;
    }
    const Term t{map_.begin()->first.s, map_.begin()->first.t, map_.begin()->second};
    map_.erase(map_.begin());
    return t;
  }

 private:
  bool merged_;
  std::vector<Term> stack_;
  std::map<TermKey, double> map_;
};

struct TooManyTerms {};

RefineOntoResult transfer_terms(const TSpline& coarse, const TSpline& fine, bool merged) {
  RefineOntoResult r;
  const auto& fk = fine.local_knots();
  BigVector<LocalKnots> ck = coarse.local_knots();
  const auto snap = knot_snaps(fk);
  for (LocalKnots& k : ck) {
    for (double& x : k.s) x = snap[0](x);
    for (double& x : k.t) x = snap[1](x);
  }
  std::map<std::pair<double, double>, std::vector<std::uint32_t>> at;  // anchor -> fine vertices
  for (std::size_t v = 0; v < fk.size(); ++v)
    if (!fine.mesh().is_isolated(VertexId(v)))
      at[{fk[v].s[2], fk[v].t[2]}].push_back(static_cast<std::uint32_t>(v));
  r.points.assign(fine.n_control_points(), HPoint{});
  r.copied_from.assign(fine.n_control_points(), VertexId());
  std::vector<std::uint32_t> contributions(fine.n_control_points(), 0);
  std::map<std::pair<double, double>, bool> reported;
  std::vector<Eigen::Triplet<double>> triplets;
  // Depth first, the count of paths to a term can grow combinatorially (a very coarse surface onto
  // a fine one: simplification's first rounds); past this the transfer restarts merged. Merged,
  // each coarse function meets each (s, t) pair of fine knot windows at most once, and the limit
  // guards against a loop that cannot end (knot coordinates that do not match).
  const std::size_t limit =
      merged ? 64 * (ck.size() + fk.size()) + 16 * ck.size() * (fk.size() + 2) + 1024
             : 64 * (ck.size() + fk.size()) + 1024;
  for (std::size_t a = 0; a < ck.size(); ++a) {
    if (coarse.mesh().is_isolated(VertexId(a))) continue;
    const HPoint P = coarse.hpoint(VertexId(a));
    WorkList work(merged);
    work.push({ck[a].s, ck[a].t, 1.0});
    while (!work.empty()) {
      if (++r.terms > limit) {
        if (!merged) throw TooManyTerms{};
        throw InvalidModel(
            "refine_onto: the term loop does not terminate; the meshes do not share knot "
            "coordinates");
      }
      const Term term = work.pop();
      if (term.c == 0) continue;
      auto it = at.find({term.s[2], term.t[2]});
      bool done = false;
      if (it != at.end()) {
        // Among coincident fine vertices (zero intervals): the one with the term's vectors, else
        // the first whose vectors hold a knot the term lacks (violation 1): inserting it is an
        // identity.
        for (std::uint32_t v : it->second) {
          const LocalKnots& k = fk[v];
          if (k.s == term.s && k.t == term.t) {
            r.points[v] += P * term.c;
            if (++contributions[v] == 1 && term.c == 1.0) r.copied_from[v] = VertexId(a);
            if (contributions[v] > 1) r.copied_from[v] = VertexId();
            triplets.emplace_back(static_cast<int>(v), static_cast<int>(a), term.c);
            done = true;
            break;
          }
        }
        if (!done)
          for (std::uint32_t v : it->second) {
            const LocalKnots& k = fk[v];
            double x;
            Term lo = term, hi = term;
            double c1, c2;
            if (missing_knot(term.s, k.s, x)) {
              split(term.s, x, lo.s, c1, hi.s, c2);
            } else if (missing_knot(term.t, k.t, x)) {
              split(term.t, x, lo.t, c1, hi.t, c2);
            } else {
              continue;  // no knot to add here: the term has knots this vertex lacks (violation 2)
            }
            lo.c = term.c * c1;
            hi.c = term.c * c2;
            work.push(lo);
            work.push(hi);
            done = true;
            break;
          }
      }
      if (!done) {
        const Param anchor{term.s[2], term.t[2]};
        if (!reported[{anchor.s, anchor.t}]) {
          reported[{anchor.s, anchor.t}] = true;
          r.missing.push_back(anchor);
          r.missing_terms.push_back({term.s, term.t});
          std::ostringstream os;
          os.precision(12);
          os << "the fine mesh cannot carry a part of vertex " << a
             << "'s blending function anchored at (s, t) = (" << anchor.s << ", " << anchor.t
             << "): "
             << (it == at.end() ? "it has no vertex there"
                                : "its vertex there has other knot vectors");
          r.problems.push_back(os.str());
        }
      }
    }
  }
  r.nested = r.missing.empty();
  r.matrix.resize(static_cast<int>(fine.n_control_points()),
                  static_cast<int>(coarse.n_control_points()));
  r.matrix.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
  return r;
}

}  // namespace

RefineOntoResult refine_onto(const TSpline& coarse, const TSpline& fine) {
  try {
    return transfer_terms(coarse, fine, false);
  } catch (const TooManyTerms&) {
    return transfer_terms(coarse, fine, true);
  }
}

TSpline transfer_onto(const TSpline& coarse, const TSpline& fine) {
  const RefineOntoResult r = refine_onto(coarse, fine);
  if (!r.nested) {
    std::ostringstream os;
    os << "the fine T-mesh does not contain the coarse surface (" << r.missing.size()
       << " anchor(s)):";
    for (std::size_t i = 0; i < r.problems.size() && i < 10; ++i) os << "\n  - " << r.problems[i];
    throw InvalidModel(os.str());
  }
  TSpline out = fine;
  for (std::size_t v = 0; v < r.points.size(); ++v) {
    const HPoint& h = r.points[v];
    if (fine.mesh().is_isolated(VertexId(v))) continue;
    if (r.copied_from[v].is_valid()) {
      out.set_weight(VertexId(v), coarse.weight(r.copied_from[v]));
      out.set_point(VertexId(v), coarse.point(r.copied_from[v]));
      continue;
    }
    out.set_weight(VertexId(v), h.w);
    out.set_point(VertexId(v), h.w != 0 ? h.project() : Point3());
  }
  return out;
}

}  // namespace loftsman
