#include "loftsman/extract/nurbs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "loftsman/basis/bspline.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/sorted.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/star/star_region.h"

namespace loftsman {

bool NurbsPatch::is_rational() const {
  return std::any_of(weights.begin(), weights.end(),
                     [&](double w) { return w != weights.front(); });
}

namespace {

// The knot vector of a patch over [lo, hi]: every value of `mult` inside with its multiplicity,
// 4-fold ends.
std::vector<double> patch_knots(const std::map<double, int>& mult, double lo, double hi) {
  std::vector<double> k(4, lo);
  for (auto it = mult.upper_bound(lo); it != mult.end() && it->first < hi; ++it)
    for (int m = 0; m < std::min(it->second, 3); ++m) k.push_back(it->first);
  for (int m = 0; m < 4; ++m) k.push_back(hi);
  return k;
}

// The B-spline coefficients of N[k] on the patch knot vector U over [lo, hi]: the index of the
// first of U's basis functions involved, and the coefficients. N[k] is refined by every knot of U
// inside its support, to U's multiplicity; U's 4-fold patch ends then split the refined functions
// into those entirely inside [lo, hi], which are U's own, and those outside, which are dropped.
std::pair<int, std::vector<double>> coefficients(const std::array<double, 5>& k,
                                                 const std::vector<double>& U) {
  std::map<double, int> m;
  for (double x : k) ++m[x];
  // U is sorted: only its knots inside the support matter, found by bisection (a patch of a
  // large grid has thousands, and every function is refined by a handful).
  const auto lo = std::upper_bound(U.begin(), U.end(), k[0]);
  const auto hi = std::lower_bound(lo, U.end(), k[4]);
  for (auto it = lo; it != hi;) {
    const auto run = std::upper_bound(it, hi, *it);
    int& c = m[*it];
    c = std::max(c, static_cast<int>(run - it));
    it = run;
  }
  std::vector<double> fine;
  for (auto& [v, c] : m) fine.insert(fine.end(), static_cast<std::size_t>(c), v);
  const std::vector<double> c = refine_cubic(k, fine);
  std::vector<double> out;
  int first = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (fine[i] < U.front() || fine[i + 4] > U.back()) continue;
    if (first < 0) {
      for (auto j = std::lower_bound(U.begin(), U.end(), fine[i]);
           j != U.end() && *j == fine[i] && j + 4 < U.end(); ++j)
        if (std::equal(j, j + 5, fine.begin() + static_cast<std::ptrdiff_t>(i))) {
          first = static_cast<int>(j - U.begin());
          break;
        }
      if (first < 0)
        throw InvalidModel(
            "NURBS conversion: a blending function does not refine into the patch basis");
    }
    out.push_back(c[i]);
  }
  return {first, out};
}

// The Bernstein coefficients, on [a, b] of [0, 1], of the cubic with Bernstein coefficients c on
// [0, 1]: the blossom at (a, a, a), (a, a, b), (a, b, b), (b, b, b) (The NURBS Book, section 5.4).
template <class T>
std::array<T, 4> sub_range(const std::array<T, 4>& c, double a, double b) {
  std::array<T, 4> out;
  for (int k = 0; k < 4; ++k) {
    std::array<T, 4> q = c;
    for (int level = 0; level < 3; ++level) {
      const double x = level < 3 - k ? a : b;
      for (int i = 0; i + level < 3; ++i) q[i] = q[i] * (1 - x) + q[i + 1] * x;
    }
    out[k] = q[0];
  }
  return out;
}

// A face of a patch being grown: its map into the seed face's patch axes, its rectangle there.
struct Member {
  FaceId face;
  FrameMap to_seed;
  FaceRect rect;
};

bool near(double a, double b, double tol) {
  return std::abs(a - b) <= tol;
}
bool same_map(const FrameMap& a, const FrameMap& b, double tol) {
  return a.turns == b.turns && near(a.offset.u, b.offset.u, tol) &&
         near(a.offset.v, b.offset.v, tol);
}

// The patches of a surface without a chart (nurbs.h): rectangles of faces grown greedily from a
// seed face, a strip of faces at a time, in the seed's patch axes. A strip beyond side d of the
// rectangle is taken when its faces are in the domain and not yet taken, lie edge to edge along
// the whole side with one far side, are each met across the side with one map, and each is the
// mesh neighbour of the next, with the same map both ways: so the faces about every vertex on the
// side are four (or a T-junction's three), and no star point can come inside a patch. Nor on a
// side between its corners: the side's curve would turn there and the patch beyond it, meeting
// it from the star point on, shares only part of the side with no vertex where the part begins,
// which a CAD system cannot sew. So star points are patch corners.
class PatchGrower {
 public:
  PatchGrower(const TSpline& ts, const BezierMesh& bm) : bm_(bm), tol_(4 * bm.tolerance()) {
    const std::size_t ne = bm.n_elements();
    const std::size_t nf = ts.mesh().n_faces();
    first_.assign(nf, kNone);
    last_.assign(nf, 0);
    for (std::size_t e = 0; e < ne; ++e) {
      const FaceId f = bm.element(e).frame.face;
      if (first_[f.idx()] == kNone) first_[f.idx()] = e;
      last_[f.idx()] = e + 1;
    }
    used_.assign(nf, 0);
    // Each face's rectangle in its patch axes: the union of its elements'.
    face_rects_.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      if (first_[f] == kNone) continue;
      FaceRect& r = face_rects_[f];
      r = bm.patch_rect(first_[f]);
      for (std::size_t e = first_[f]; e < last_[f]; ++e) {
        const FaceRect& q = bm.patch_rect(e);
        r = {std::min(r.u0, q.u0), std::max(r.u1, q.u1), std::min(r.v0, q.v0),
             std::max(r.v1, q.v1)};
      }
    }
    // Each star point in the patch axes of the faces it is a corner of.
    const TMesh& m = ts.mesh();
    const FaceFrames& frames = ts.face_frames();
    stars_.resize(nf);
    for (const VertexId v : interior_star_points(m))
      m.for_each_outgoing(v, [&](HalfedgeId h) {
        const FaceId f = m.face(h);
        if (!f.is_valid() || first_[f.idx()] == kNone) return;
        stars_[f.idx()].push_back(frame_to_patch(f).apply(frames.at(h)));
      });
  }

  std::vector<NurbsPatch> patches() {
    std::vector<NurbsPatch> out;
    for (std::size_t f = 0; f < first_.size(); ++f) {
      if (first_[f] == kNone || used_[f]) continue;
      region_ = {{FaceId(f), FrameMap{}, face_rect(FaceId(f))}};
      rect_ = region_[0].rect;
      used_[f] = 1;
      for (bool grew = true; grew;) {
        grew = false;
        for (int d = 0; d < 4; ++d) grew = grow(d) || grew;
      }
      out.push_back(patch());
    }
    return out;
  }

 private:
  static constexpr std::size_t kNone = SIZE_MAX;

  // The map from face f's frame into its patch axes, from one of its elements.
  FrameMap frame_to_patch(FaceId f) const {
    const std::size_t e = first_[f.idx()];
    const ElementFrame& fr = bm_.element(e).frame;
    const FrameMap turned{turn(0, -fr.u_dir), {}};
    const FaceRect r = turned.apply(fr.local), q = bm_.patch_rect(e);
    return {turned.turns, {q.u0 - r.u0, q.v0 - r.v0}};
  }

  // True if every star point of the faces lies at a corner of rectangle r of the seed's axes.
  bool stars_at_corners(const std::vector<Member>& faces, const FaceRect& r) const {
    for (const Member& m : faces)
      for (const FaceUV& p : stars_[m.face.idx()]) {
        const FaceUV q = m.to_seed.apply(p);
        if (!((near(q.u, r.u0, tol_) || near(q.u, r.u1, tol_)) &&
              (near(q.v, r.v0, tol_) || near(q.v, r.v1, tol_))))
          return false;
      }
    return true;
  }

  const FaceRect& face_rect(FaceId f) const { return face_rects_[f.idx()]; }

  // Coordinates of side d of a rectangle: where it lies across, and its range along.
  static double across(const FaceRect& r, int d) {
    return d == 0 ? r.u1 : d == 1 ? r.v1 : d == 2 ? r.u0 : r.v0;
  }
  static double beyond(const FaceRect& r, int d) { return across(r, (d + 2) % 4); }
  static std::array<double, 2> along(const FaceRect& r, int d) {
    return d % 2 == 0 ? std::array<double, 2>{r.v0, r.v1} : std::array<double, 2>{r.u0, r.u1};
  }

  bool grow(int d) {
    std::vector<Member> strip;
    for (const Member& m : region_) {
      if (!near(across(m.rect, d), across(rect_, d), tol_)) continue;
      for (const BezierMesh::FaceAcross& a : bm_.faces_across(m.face)) {
        const FrameMap map = a.to_this.then(m.to_seed);
        const FaceRect r = map.apply(face_rect(a.face));
        if (!near(beyond(r, d), across(rect_, d), tol_)) continue;  // not beyond this side
        const auto it = std::find_if(strip.begin(), strip.end(),
                                     [&](const Member& s) { return s.face == a.face; });
        if (it != strip.end()) {
          if (!same_map(it->to_seed, map, tol_)) return false;  // met twice, turned: a star point
          continue;
        }
        if (used_[a.face.idx()]) return false;
        strip.push_back({a.face, map, r});
      }
    }
    if (strip.empty()) return false;
    std::sort(strip.begin(), strip.end(), [&](const Member& x, const Member& y) {
      return along(x.rect, d)[0] < along(y.rect, d)[0];
    });
    const double far = across(strip[0].rect, d);
    double at = along(rect_, d)[0];
    for (std::size_t k = 0; k < strip.size(); ++k) {
      const Member& s = strip[k];
      if (!near(across(s.rect, d), far, tol_) || !near(along(s.rect, d)[0], at, tol_)) return false;
      at = along(s.rect, d)[1];
      if (k + 1 < strip.size()) {
        const Member& next = strip[k + 1];
        bool neighbours = false;
        for (const BezierMesh::FaceAcross& a : bm_.faces_across(s.face))
          neighbours = neighbours || (a.face == next.face &&
                                      same_map(a.to_this.then(s.to_seed), next.to_seed, tol_));
        if (!neighbours) return false;
      }
    }
    if (!near(at, along(rect_, d)[1], tol_)) return false;
    FaceRect grown = rect_;
    (d == 0 ? grown.u1 : d == 1 ? grown.v1 : d == 2 ? grown.u0 : grown.v0) = far;
    if (!stars_at_corners(region_, grown) || !stars_at_corners(strip, grown)) return false;
    for (const Member& s : strip) {
      used_[s.face.idx()] = 1;
      region_.push_back(s);
    }
    rect_ = grown;
    return true;
  }

  // The region's patch in Bezier form over the seed's patch axes.
  NurbsPatch patch() const {
    struct Piece {
      std::size_t e;
      FaceRect rect;  // in the seed's axes
      FrameMap to_element;
    };
    std::vector<Piece> pieces;
    std::vector<double> us, vs;
    for (const Member& m : region_)
      for (std::size_t e = first_[m.face.idx()]; e < last_[m.face.idx()]; ++e) {
        const FaceRect r = m.to_seed.apply(bm_.patch_rect(e));
        pieces.push_back({e, r, m.to_seed.inverse()});
        us.insert(us.end(), {r.u0, r.u1});
        vs.insert(vs.end(), {r.v0, r.v1});
      }
    const std::vector<double> P = distinct_within(us, tol_), Q = distinct_within(vs, tol_);
    NurbsPatch np;
    for (const Member& m : region_) np.faces.emplace_back(m.face, m.to_seed);
    np.bezier_form = true;
    np.domain = {P.front(), P.back(), Q.front(), Q.back()};
    auto bezier_knots = [](const std::vector<double>& L) {
      std::vector<double> k(4, L.front());
      for (std::size_t i = 1; i + 1 < L.size(); ++i) k.insert(k.end(), 3, L[i]);
      k.insert(k.end(), 4, L.back());
      return k;
    };
    np.u_knots = bezier_knots(P);
    np.v_knots = bezier_knots(Q);
    np.nu = static_cast<int>(3 * (P.size() - 1) + 1);
    np.nv = static_cast<int>(3 * (Q.size() - 1) + 1);
    const auto nu = static_cast<std::size_t>(np.nu);
    std::vector<HPoint> hp(nu * static_cast<std::size_t>(np.nv));
    bool polynomial = true;
    for (std::size_t j = 0; j + 1 < Q.size(); ++j)
      for (std::size_t i = 0; i + 1 < P.size(); ++i) {
        const double cu = 0.5 * (P[i] + P[i + 1]), cv = 0.5 * (Q[j] + Q[j + 1]);
        const auto pc = std::find_if(pieces.begin(), pieces.end(), [&](const Piece& p) {
          return p.rect.u0 <= cu && cu <= p.rect.u1 && p.rect.v0 <= cv && cv <= p.rect.v1;
        });
        if (pc == pieces.end())
          throw InvalidModel("NURBS conversion: a cell of the patch grown from face " +
                             std::to_string(region_[0].face.idx()) + " has no Bezier element");
        const BezierElement el = bm_.element(pc->e);
        polynomial = polynomial && el.polynomial;
        const FaceRect& r = bm_.patch_rect(pc->e);
        // The cell's corners in the element's (u, v): (0, 0), (1, 0) and (0, 1) of the cell.
        auto element_uv = [&](double x, double y) {
          const FaceUV q = pc->to_element.apply(FaceUV{x, y});
          return std::array<double, 2>{(q.u - r.u0) / el.length_u, (q.v - r.v0) / el.length_v};
        };
        const auto c00 = element_uv(P[i], Q[j]), c10 = element_uv(P[i + 1], Q[j]),
                   c01 = element_uv(P[i], Q[j + 1]), c11 = element_uv(P[i + 1], Q[j + 1]);
        const double a0 = std::min({c00[0], c10[0], c01[0], c11[0]}),
                     a1 = std::max({c00[0], c10[0], c01[0], c11[0]});
        const double b0 = std::min({c00[1], c10[1], c01[1], c11[1]}),
                     b1 = std::max({c00[1], c10[1], c01[1], c11[1]});
        // The element's patch on [a0, a1] x [b0, b1], in its own orientation.
        std::array<HPoint, 16> sub;
        for (int row = 0; row < 4; ++row) {
          const std::array<HPoint, 4> c{el.patch[4 * row], el.patch[4 * row + 1],
                                        el.patch[4 * row + 2], el.patch[4 * row + 3]};
          const std::array<HPoint, 4> d = sub_range(c, a0, a1);
          for (int k = 0; k < 4; ++k) sub[4 * row + k] = d[k];
        }
        for (int col = 0; col < 4; ++col) {
          const std::array<HPoint, 4> c{sub[col], sub[4 + col], sub[8 + col], sub[12 + col]};
          const std::array<HPoint, 4> d = sub_range(c, b0, b1);
          for (int k = 0; k < 4; ++k) sub[col + 4 * k] = d[k];
        }
        // Point (x, y) of the cell's 4 x 4 lies at a grid point of the sub-patch (the map is a
        // quarter turn, a shift and a scale).
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 4; ++x) {
            const double fx = x / 3.0, fy = y / 3.0;
            const double eu = c00[0] + fx * (c10[0] - c00[0]) + fy * (c01[0] - c00[0]);
            const double ev = c00[1] + fx * (c10[1] - c00[1]) + fy * (c01[1] - c00[1]);
            const auto k = static_cast<int>(std::lround(3 * (eu - a0) / (a1 - a0)));
            const auto l = static_cast<int>(std::lround(3 * (ev - b0) / (b1 - b0)));
            hp[3 * i + static_cast<std::size_t>(x) + nu * (3 * j + static_cast<std::size_t>(y))] =
                sub[static_cast<std::size_t>(k + 4 * l)];
          }
      }
    for (const HPoint& h : hp) {
      np.weights.push_back(polynomial ? 1.0 : h.w);
      np.points.push_back(polynomial ? Point3(h.x, h.y, h.z) : (h.w != 0 ? h.project() : Point3()));
    }
    return np;
  }

  const BezierMesh& bm_;
  double tol_;
  std::vector<std::size_t> first_, last_;  // per face: its elements [first, last)
  std::vector<FaceRect> face_rects_;       // per face of the domain, in its patch axes
  std::vector<char> used_;
  std::vector<std::vector<FaceUV>> stars_;  // per face: its star-point corners, in patch axes
  std::vector<Member> region_;
  FaceRect rect_;
};

}  // namespace

std::vector<NurbsPatch> to_nurbs(const TSpline& ts) {
  return to_nurbs(ts, BezierMesh(ts));
}

std::vector<NurbsPatch> to_nurbs(const TSpline& ts, const BezierMesh& bm) {
  if (!bm.has_chart()) return PatchGrower(ts, bm).patches();
  // bm exists, so ts passed require_evaluable when it was built.
  const BigVector<LocalKnots>& knots = ts.local_knots();
  const TMesh& mesh = ts.mesh();

  // Multiplicity of every knot value: the largest any blending function has.
  std::map<double, int> ms, mt;
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (mesh.is_isolated(VertexId(v))) continue;
    std::map<double, int> a, b;
    for (double x : knots[v].s) ++a[x];
    for (double x : knots[v].t) ++b[x];
    for (auto& [x, c] : a) ms[x] = std::max(ms[x], c);
    for (auto& [x, c] : b) mt[x] = std::max(mt[x], c);
  }

  // Rectangles: the domain's bounding box when the domain is that rectangle, else a greedy cover of
  // the domain's cells by maximal rectangles (row by row, widest first, then as tall as possible).
  // Knot lines do not stop a patch: inside one, every knot line runs across it in the patch's own
  // knot vectors, which is exact.
  std::vector<ParamBox> rects;
  {
    const auto& S = bm.s_lines();
    const auto& T = bm.t_lines();
    const std::size_t ci = S.size() - 1, cj = T.size() - 1;
    std::vector<char> used(ci * cj, 0);
    auto inside = [&](std::size_t i, std::size_t j) {
      return bm.cell_element(i, j) >= 0 && !used[i + ci * j];
    };
    for (std::size_t j = 0; j < cj; ++j)
      for (std::size_t i = 0; i < ci; ++i) {
        if (!inside(i, j)) continue;
        std::size_t i1 = i + 1;
        while (i1 < ci && inside(i1, j)) ++i1;
        std::size_t j1 = j + 1;
        for (; j1 < cj; ++j1) {
          bool ok = true;
          for (std::size_t x = i; x < i1 && ok; ++x) ok = inside(x, j1);
          if (!ok) break;
        }
        for (std::size_t y = j; y < j1; ++y)
          for (std::size_t x = i; x < i1; ++x) used[x + ci * y] = 1;
        rects.push_back({S[i], S[i1], T[j], T[j1]});
      }
  }

  // A knot line where a blending function has multiplicity 4 (it is discontinuous there: a ray
  // that sees four rows at one value, beside a crease's end) cannot lie inside a cubic NURBS,
  // whose interior knots are at most triple; a rectangle that such a function reaches is cut
  // along it instead. The surface is continuous across the line (the jumps cancel), so the two
  // patches meet there.
  struct Cut {
    bool along_s;  ///< a line of constant s
    double x;
    ParamBox support;
  };
  std::vector<Cut> cuts;
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (mesh.is_isolated(VertexId(v))) continue;
    const LocalKnots& k = knots[v];
    const ParamBox support{k.s[0], k.s[4], k.t[0], k.t[4]};
    for (int axis = 0; axis < 2; ++axis) {
      const std::array<double, 5>& u = axis == 0 ? k.s : k.t;
      for (int i = 0; i + 3 < 5; ++i)
        if (u[i] == u[i + 3]) cuts.push_back({axis == 0, u[i], support});
    }
  }
  for (const Cut& c : cuts) {
    std::vector<ParamBox> next;
    for (const ParamBox& b : rects) {
      const double lo = c.along_s ? b.s0 : b.t0, hi = c.along_s ? b.s1 : b.t1;
      const bool reaches =
          c.support.s0 < b.s1 && c.support.s1 > b.s0 && c.support.t0 < b.t1 && c.support.t1 > b.t0;
      if (!reaches || !(c.x > lo && c.x < hi)) {
        next.push_back(b);
        continue;
      }
      ParamBox first = b, second = b;
      (c.along_s ? first.s1 : first.t1) = c.x;
      (c.along_s ? second.s0 : second.t0) = c.x;
      next.push_back(first);
      next.push_back(second);
    }
    rects = std::move(next);
  }

  std::vector<NurbsPatch> out;
  for (const ParamBox& r : rects) {
    NurbsPatch np;
    np.domain = r;
    np.u_knots = patch_knots(ms, r.s0, r.s1);
    np.v_knots = patch_knots(mt, r.t0, r.t1);
    np.nu = static_cast<int>(np.u_knots.size()) - 4;
    np.nv = static_cast<int>(np.v_knots.size()) - 4;
    std::vector<HPoint> hp(static_cast<std::size_t>(np.nu) * np.nv);
    for (std::size_t v = 0; v < knots.size(); ++v) {
      if (mesh.is_isolated(VertexId(v))) continue;
      const LocalKnots& k = knots[v];
      if (k.s[4] <= r.s0 || k.s[0] >= r.s1 || k.t[4] <= r.t0 || k.t[0] >= r.t1) continue;
      const auto [i0, a] = coefficients(k.s, np.u_knots);
      const auto [j0, b] = coefficients(k.t, np.v_knots);
      if (i0 < 0 || j0 < 0) continue;
      const HPoint P = ts.hpoint(VertexId(v));
      for (std::size_t j = 0; j < b.size(); ++j)
        for (std::size_t i = 0; i < a.size(); ++i)
          hp[static_cast<std::size_t>(i0 + static_cast<int>(i)) +
             static_cast<std::size_t>(np.nu) * (j0 + j)] += P * (a[i] * b[j]);
    }
    // A standard polynomial T-spline gives weights that are 1 up to the rounding of the
    // refinement sums; make them exactly 1 so that the patch is exported as polynomial.
    const bool unit_weights =
        std::all_of(ts.weights().begin(), ts.weights().end(), [](double w) { return w == 1.0; });
    const bool standard =
        unit_weights && std::all_of(hp.begin(), hp.end(), [](const HPoint& h) {
          return std::abs(h.w - 1.0) <= 64 * std::numeric_limits<double>::epsilon();
        });
    for (const HPoint& h : hp) {
      const double w = standard ? 1.0 : h.w;
      np.weights.push_back(w);
      np.points.push_back(standard ? Point3(h.x, h.y, h.z) : (h.w != 0 ? h.project() : Point3()));
    }
    out.push_back(std::move(np));
  }
  return out;
}

}  // namespace loftsman
