#include "loftsman/extract/bezier_mesh.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/parallel.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/validate.h"
#include "loftsman/star/star_region.h"

namespace loftsman {
namespace {

// De-duplicates 1-D Bernstein rows by the knot vector normalised to the span: the row depends only
// on (k - a) / (b - a), which repeats across uniform regions.
class RowTable {
 public:
  explicit RowTable(std::vector<std::array<double, 4>>& rows) : rows_(rows) {}
  // The row of the knots n, normalised to the span [0, 1].
  std::uint32_t get(const std::array<double, 5>& n) {
    Key key;
    std::memcpy(key.bits.data(), n.data(), sizeof(n));
    auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(rows_.size()));
    if (inserted) rows_.push_back(bezier_row(n, 0.0, 1.0));
    return it->second;
  }

 private:
  struct Key {
    std::array<std::uint64_t, 5> bits;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (auto b : k.bits) h = (h ^ b) * 1099511628211ull ^ (b >> 29);
      return static_cast<std::size_t>(h);
    }
  };
  std::vector<std::array<double, 4>>& rows_;
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

// The dense operator row of a function whose 1-D rows on the element are rs and rt.
std::array<double, 16> kronecker(const std::array<double, 4>& rs, const std::array<double, 4>& rt) {
  std::array<double, 16> c;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) c[i + 4 * j] = rs[i] * rt[j];
  return c;
}

// The first of the sorted lines at or above x - tol.
std::size_t first_line(std::span<const double> lines, double x, double tol) {
  return static_cast<std::size_t>(std::lower_bound(lines.begin(), lines.end(), x - tol) -
                                  lines.begin());
}
// x replaced by the line within tol of it, if there is one.
double snap_to_line(std::span<const double> lines, double x, double tol) {
  const std::size_t i = first_line(lines, x, tol);
  return i < lines.size() && lines[i] <= x + tol ? lines[i] : x;
}

// A knot line a function puts inside a face: p = at (axis 0) or q = at (axis 1), from lo to hi
// along it, in the face's patch axes.
struct Segment {
  std::uint32_t face, axis;
  double at, lo, hi;
};

// One face cut into rectangles of cells (S&S 2010 "Bezier cache": the T-mesh lines and every
// blending function's knot lines bound the elements): its lines along p and q (its sides and the
// segments' values, each group of values closer than tol one line, as the lowest of them), and
// its cells merged greedily, row by row, across every cell side no segment covers. An L-shaped
// region has no knot line inside, so splitting it anywhere is fine.
struct FaceCut {
  std::vector<double> p, q;
  std::vector<std::uint32_t> cells;  // local element of cell (i, j), i + (p.size() - 1) j
  std::vector<FaceRect> rects;
  std::vector<char> vmark, hmark;
};
void cut_face(const FaceRect& r, std::span<const Segment> segments, double tol, FaceCut& out) {
  auto lines = [&](std::uint32_t axis, double lo, double hi, std::vector<double>& l) {
    l.clear();
    for (const Segment& g : segments)
      if (g.axis == axis) l.push_back(g.at);
    std::sort(l.begin(), l.end());
    std::size_t n = 0;
    double last = lo;
    for (double x : l)
      if (x - last > tol && hi - x > tol) l[n++] = last = x;
    l.resize(n);
    l.insert(l.begin(), lo);
    l.push_back(hi);
  };
  lines(0, r.u0, r.u1, out.p);
  lines(1, r.v0, r.v1, out.q);
  const std::size_t np = out.p.size(), nq = out.q.size(), ci = np - 1, cj = nq - 1;
  // vmark[i + np j] covers line p_i across cell row j; hmark[i + ci j] line q_j across column i.
  out.vmark.assign(np * cj, 0);
  out.hmark.assign(ci * nq, 0);
  for (const Segment& g : segments) {
    if (g.axis == 0) {
      const std::size_t i = first_line(out.p, g.at, tol);
      for (std::size_t j = first_line(out.q, g.lo, tol); j < cj && out.q[j + 1] <= g.hi + tol; ++j)
        out.vmark[i + np * j] = 1;
    } else {
      const std::size_t j = first_line(out.q, g.at, tol);
      for (std::size_t i = first_line(out.p, g.lo, tol); i < ci && out.p[i + 1] <= g.hi + tol; ++i)
        out.hmark[i + ci * j] = 1;
    }
  }
  out.cells.assign(ci * cj, UINT32_MAX);
  out.rects.clear();
  auto cell = [&](std::size_t i, std::size_t j) { return i + ci * j; };
  for (std::size_t j = 0; j < cj; ++j)
    for (std::size_t i = 0; i < ci; ++i) {
      if (out.cells[cell(i, j)] != UINT32_MAX) continue;
      std::size_t i1 = i + 1;
      while (i1 < ci && !out.vmark[i1 + np * j] && out.cells[cell(i1, j)] == UINT32_MAX) ++i1;
      std::size_t j1 = j + 1;
      for (; j1 < cj; ++j1) {
        bool ok = true;
        for (std::size_t x = i; x < i1 && ok; ++x)
          ok = out.cells[cell(x, j1)] == UINT32_MAX && !out.hmark[x + ci * j1] &&
               (x == i || !out.vmark[x + np * j1]);
        if (!ok) break;
      }
      const auto id = static_cast<std::uint32_t>(out.rects.size());
      for (std::size_t y = j; y < j1; ++y)
        for (std::size_t x = i; x < i1; ++x) out.cells[cell(x, y)] = id;
      out.rects.push_back({out.p[i], out.p[i1], out.q[j], out.q[j1]});
    }
}

// A function's 1-D rows on the elements of its support, in one direction, looked up by the
// element's span (and the knots, unless they are the same on every element: the chart's) in a
// short list before the hash table: one function meets few distinct spans.
class RowCache {
 public:
  RowCache(RowTable& table, bool same_knots) : table_(table), same_knots_(same_knots) {}
  void clear() { rows_.clear(); }
  std::uint32_t get(const std::array<double, 5>& k, double a, double b) {
    for (const Entry& e : rows_)
      if (e.a == a && e.b == b && (same_knots_ || e.k == k)) return e.row;
    std::array<double, 5> n;
    const double h = b - a;
    for (int i = 0; i < 5; ++i) n[i] = (k[i] - a) / h;
    const std::uint32_t row = table_.get(n);
    rows_.push_back({k, a, b, row});
    return row;
  }

 private:
  struct Entry {
    std::array<double, 5> k;
    double a, b;
    std::uint32_t row;
  };
  RowTable& table_;
  bool same_knots_;
  std::vector<Entry> rows_;
};

// True if the function is zero everywhere: all five knots equal in a direction (rows at zero knot
// distance meeting).
bool is_zero_function(const AnchorKnots& a) {
  return a.s[0] + a.s[1] + a.s[2] + a.s[3] == 0 || a.t[0] + a.t[1] + a.t[2] + a.t[3] == 0;
}
}  // namespace

SpanLocator::SpanLocator(const std::vector<double>& lines) : lines_(lines) {
  n_spans_ = std::max(1, static_cast<int>(lines.size()) - 1);
  n_buckets_ = std::max(1, 2 * n_spans_);
  lo_ = lines.front();
  const double w = lines.back() - lines.front();
  inv_width_ = w > 0 ? n_buckets_ / w : 0.0;
  first_.resize(static_cast<std::size_t>(n_buckets_));
  int i = 0;
  for (int b = 0; b < n_buckets_; ++b) {
    const double x = lo_ + b / inv_width_;  // the bucket's lower end
    while (i + 1 < n_spans_ && lines[static_cast<std::size_t>(i) + 1] <= x) ++i;
    first_[static_cast<std::size_t>(b)] = i;
  }
}

BezierMesh::BezierMesh(const TSpline& ts, const ExtractOptions& options) : options_(options) {
  build(ts, nullptr, nullptr);
}

BezierMesh::BezierMesh(const TSpline& edited, const BezierMesh& previous, const TSpline& before) {
  if (before.n_control_points() != previous.n_vertices_)
    throw InvalidInput(
        "rebuild: the previous Bezier mesh was not built from the given 'before' surface");
  options_ = previous.options_;
  build(edited, &previous, &before);
}

void BezierMesh::build(const TSpline& ts, const BezierMesh* previous, const TSpline* before) {
  require_valid(ts);
  const TMesh& m = ts.mesh();
  const FaceFrames& frames = ts.face_frames();
  const BigVector<AnchorKnots>& anchors = ts.anchor_knots();
  const ParameterizationResult& chart = ts.parameterization_result();
  has_chart_ = chart.ok && !options_.face_axes;
  // With a chart its cells index the faces each support covers and the elements on them; without
  // one (or for tests, ExtractOptions::walk_faces) the faces are found by walking the T-mesh.
  const bool walk = !has_chart_ || options_.walk_faces;
  n_vertices_ = m.n_vertices();
  tolerance_ = frames.tolerance;
  const double tol = tolerance_;
  const std::size_t nf = m.n_faces();
  // Star points: the faces of their 1- and 2-rings take their patches from the star layer
  // (star/star_region.h), as dense rows; elsewhere the functions are extracted as usual.
  std::vector<char> star_face(nf, 0);  // 1: in a 1-ring (cut at its middle lines), 2: a 2-ring
  std::vector<char> star_centre(n_vertices_, 0);
  std::vector<VertexId> ring_star(nf);  // the star point whose rings hold the face
  std::vector<StarElement> star_elements_list;
  // (require_valid refused star points on the boundary, too close or with broken rings; a chart
  // means there are none.)
  for (VertexId c : chart.ok ? std::vector<VertexId>{} : interior_star_points(m)) {
    const StarRegion region = star_region(m, c);
    for (FaceId f : region.ring1) star_face[f.idx()] = 1;
    for (FaceId f : region.ring2) star_face[f.idx()] = 2;
    auto els = star_elements(m, ts.knots(), frames, region);
    star_elements_list.insert(star_elements_list.end(), els.begin(), els.end());
    star_centre[c.idx()] = 1;
    for (FaceId f : region.ring1) ring_star[f.idx()] = c;
    for (FaceId f : region.ring2) ring_star[f.idx()] = c;
  }
  // The control points the star layer writes each ring face over; any other function reaching
  // into a ring face (a ring too close to where rows of the T-mesh end: those rows' blending
  // functions span the star point's grid without being part of it) breaks the construction.
  std::vector<std::vector<std::uint32_t>> ring_vertices(star_elements_list.empty() ? 0 : nf);
  for (const StarElement& se : star_elements_list)
    for (VertexId v : se.vertices) ring_vertices[se.face.idx()].push_back(v.idx());
  for (auto& vs : ring_vertices) {
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  }
  constexpr std::uint64_t kNoIntruder = std::numeric_limits<std::uint64_t>::max();
  std::atomic<std::uint64_t> intruder{kNoIntruder};  // (vertex << 32) | face, the first found
  for (std::size_t v = 0; v < anchors.size(); ++v)
    if (!m.is_isolated(VertexId(v)) && !anchors[v].is_defined() && !star_centre[v])
      throw InvalidModel(
          "vertex " + std::to_string(v) + " has no knot vectors: a ray meets star point " +
          std::to_string(anchors[v].star.idx()) + " off a corner of the face it crosses");
  // Functions with knot vectors; a star point's own lies in its rings alone.
  auto is_function = [&](std::size_t v) {
    return !m.is_isolated(VertexId(v)) && !star_centre[v] && !is_zero_function(anchors[v]);
  };
  const BigVector<LocalKnots>* chart_knots = has_chart_ ? &ts.local_knots() : nullptr;

  // Faces of the domain: positive area and no side on a floating boundary (a boundary edge with
  // nonzero phantom intervals: fewer than a full set of functions overlap there, as outside
  // [u_3, u_n] of an unclamped NURBS). Each face's patch axes: its frame turned so that u runs
  // along the chart's +s and shifted to its corner's chart (s, t) where there is a chart, else
  // its frame itself.
  std::vector<char> in_domain(nf, 0);
  face_u_dir_.assign(nf, 0);
  face_origin_.assign(nf, FaceUV{});
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& size = frames.size[f];
    in_domain[f] = size[0] > 0 && size[1] > 0 && !has_floating_side(m, ts.knots(), FaceId(f));
    if (has_chart_) {
      const Parameterization& par = chart.param;
      face_u_dir_[f] =
          static_cast<std::int8_t>(turn(0, -static_cast<int>(par.dir(m.halfedge(FaceId(f))))));
      const Param c = par.param(m.corners(FaceId(f))[0]);
      face_origin_[f] = {c.s, c.t};
    }
  }
  // A face's rectangle in its patch axes: the chart's box of it where the chart's cells index the
  // faces, else its frame's extents carried over.
  auto face_rect = [&](std::size_t f) {
    if (!walk) {
      const ParamBox& b = chart.param.face_box[f];
      return FaceRect{b.s0, b.s1, b.t0, b.t1};
    }
    return to_patch(FaceId(f)).apply(FaceRect{0, frames.size[f][0], 0, frames.size[f][1]});
  };
  // The faces of the domain across each face's sides, with the map from their frames into its
  // own. Rows of faces of zero width across the side (zero knot intervals) are crossed: the
  // elements beyond them are the neighbours.
  auto faces_across = [&](std::size_t f, std::vector<Across>& out) {
    out.clear();
    if (!in_domain[f]) return;
    // Through halfedge h (of a face whose frame maps into f's by to_f) into the face beyond.
    auto cross = [&](auto&& self, HalfedgeId h, const FrameMap& to_f, std::int8_t side,
                     int depth) -> void {
      const HalfedgeId o = TMesh::opposite(h);
      const FaceId g = m.face(o);
      if (!g.is_valid() || depth > 64) return;
      const FrameMap g_to_f = frame_across(m, frames, o).then(to_f);
      if (in_domain[g.idx()]) {
        for (const Across& a : out)
          if (a.face == g.idx() && a.side == side) return;  // one map a face
        out.push_back({static_cast<std::uint32_t>(g.idx()), side,
                       static_cast<std::int8_t>(g_to_f.turns), g_to_f.offset});
        return;
      }
      const int entry = m.side_of(o);
      if (frames.size[g.idx()][(entry + 1) % 2] != 0) return;  // not a zero-width row
      m.for_each_face_halfedge(g, [&](HalfedgeId x) {
        if (m.side_of(x) == (entry + 2) % 4) self(self, x, g_to_f, side, depth + 1);
      });
    };
    m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
      cross(cross, h, FrameMap{}, static_cast<std::int8_t>(m.side_of(h)), 0);
    });
  };
  // The table is big: it is counted, then filled in place (a growing copy costs more), on a
  // thread of its own while the rest goes on (much of it on one core), joined before the patches.
  std::future<void> across_done = std::async(std::launch::async, [&] {
    std::vector<Across> out;
    across_begin_.assign(nf + 1, 0);
    for (std::size_t f = 0; f < nf; ++f) {
      faces_across(f, out);
      across_begin_[f + 1] = across_begin_[f] + static_cast<std::uint32_t>(out.size());
    }
    across_.resize(across_begin_[nf]);
    for (std::size_t f = 0; f < nf; ++f) {
      faces_across(f, out);
      std::copy(out.begin(), out.end(), across_.begin() + across_begin_[f]);
    }
  });

  // The chart's grid of cells (every vertex's s and t) and the face of each cell of the domain.
  boxes_.clear();
  cell_element_.clear();
  s_lines_.clear();
  t_lines_.clear();
  bounds_ = kNoBox;
  std::vector<std::uint32_t> cell_face;
  if (has_chart_) {
    const Parameterization& par = chart.param;
    if (par.s_lines.size() < 2 || par.t_lines.size() < 2)
      throw InvalidModel("the surface has no face of positive area in parameter space");
    s_lines_ = par.s_lines;
    t_lines_ = par.t_lines;
    s_locate_ = SpanLocator(s_lines_);
    t_locate_ = SpanLocator(t_lines_);
    bounds_ = par.domain;
  }
  const std::size_t ci = has_chart_ ? s_lines_.size() - 1 : 0;
  const std::size_t cj = has_chart_ ? t_lines_.size() - 1 : 0;
  auto chart_cells = [&](const LocalKnots& k, auto&& visit) {
    const auto i0 = static_cast<std::size_t>(s_locate_.first_at_or_above(k.s[0]));
    const auto j0 = static_cast<std::size_t>(t_locate_.first_at_or_above(k.t[0]));
    for (std::size_t j = j0; j < cj && t_lines_[j] < k.t[4]; ++j)
      for (std::size_t i = i0; i < ci && s_lines_[i] < k.s[4]; ++i) visit(i + ci * j);
  };
  if (!walk) {
    const Parameterization& par = chart.param;
    cell_face.assign(ci * cj, UINT32_MAX);
    for (std::size_t f = 0; f < nf; ++f) {
      if (!in_domain[f]) continue;
      const ParamBox& b = par.face_box[f];
      for (int j = t_locate_.index(b.t0); j < t_locate_.index(b.t1); ++j)
        for (int i = s_locate_.index(b.s0); i < s_locate_.index(b.s1); ++i)
          cell_face[static_cast<std::size_t>(i) + ci * static_cast<std::size_t>(j)] =
              static_cast<std::uint32_t>(f);
    }
  }

  // The loops over supports run in parallel over blocks of vertices, each with its own scratch.
  struct Scratch {
    std::optional<SupportWalker> walker;
    std::vector<std::uint32_t> stamp;  // the vertex that last met each element
  };
  auto scratch = [&] {
    Scratch sc;
    if (walk) sc.walker.emplace(m, frames);
    return sc;
  };
  auto in_blocks = [&](auto&& block) {
    parallel_for(
        anchors.size(),
        [&](std::size_t begin, std::size_t end) {
          Scratch sc = scratch();
          block(sc, begin, end);
        },
        2048);
  };
  // visit(face, knots) for every face of the domain that function v's support overlaps, found by
  // walking the faces (support_walk.h), with its knots in the face's patch axes.
  auto walk_faces = [&](Scratch& sc, std::size_t v, auto&& visit) {
    const AnchorKnots& a = anchors[v];
    // Through a star point's rings only where they touch the anchor: the way out from it, not
    // round the star point (support_walk.h).
    auto enter = [&](FaceId g, const FrameMap& to_g) {
      if (!star_face[g.idx()]) return true;
      bool touches = false;
      m.for_each_face_halfedge(
          g, [&](HalfedgeId h) { touches = touches || m.from_vertex(h) == VertexId(v); });
      // A function the star layer does not write over a ring face must not reach into it.
      if (!touches &&
          !std::binary_search(ring_vertices[g.idx()].begin(), ring_vertices[g.idx()].end(),
                              static_cast<std::uint32_t>(v)) &&
          face_meet(map_knots(a, to_g).support(), frames.size[g.idx()], frames.tolerance) ==
              FaceMeet::kArea) {
        std::uint64_t none = kNoIntruder;
        intruder.compare_exchange_strong(none, (static_cast<std::uint64_t>(v) << 32) | g.idx());
      }
      return touches;
    };
    sc.walker->for_each_face(
        a,
        [&](FaceId g, const FrameMap& to_g) {
          if (in_domain[g.idx()] && !star_face[g.idx()])
            visit(g, map_knots(a, to_g.then(to_patch(g))));
        },
        enter);
  };

  // Every function's knot lines inside the faces its support covers, gathered per face (the cut
  // does not depend on their order). Through the chart's cells: a knot line crosses a face where
  // the cells on both sides of it (or, off the chart's lines, the cell it runs through) are the
  // face's, row by row of the support.
  // Per chart line, the number of cells' sides along it inside a face: most lines run along
  // T-mesh edges all the way, and a knot on one of them crosses no face.
  std::vector<std::uint32_t> s_inside, t_inside;
  if (!walk) {
    s_inside.assign(ci + 1, 0);
    t_inside.assign(cj + 1, 0);
    for (std::size_t j = 0; j < cj; ++j)
      for (std::size_t i = 1; i < ci; ++i) {
        const std::uint32_t g = cell_face[i + ci * j];
        s_inside[i] += g != UINT32_MAX && g == cell_face[i - 1 + ci * j];
      }
    for (std::size_t j = 1; j < cj; ++j)
      for (std::size_t i = 0; i < ci; ++i) {
        const std::uint32_t g = cell_face[i + ci * j];
        t_inside[j] += g != UINT32_MAX && g == cell_face[i + ci * (j - 1)];
      }
  }
  auto chart_segments = [&](const LocalKnots& k, std::vector<Segment>& out) {
    auto lines = [&](const std::array<double, 5>& along, const std::array<double, 5>& across,
                     const SpanLocator& at, const SpanLocator& rows_at,
                     const std::vector<double>& lines, const std::vector<double>& rows,
                     const std::vector<std::uint32_t>& inside, std::uint32_t axis) {
      const std::size_t n = lines.size() - 1, n_rows = rows.size() - 1;
      auto face = [&](std::size_t i, std::size_t j) {
        return axis == 0 ? cell_face[i + ci * j] : cell_face[j + ci * i];
      };
      for (int a = 0; a < 5; ++a) {
        if (a > 0 && along[a] == along[a - 1]) continue;
        const double x = along[a];
        const int i = at.index(x);
        if (i >= 0 && inside[static_cast<std::size_t>(i)] == 0) continue;
        const int c = i >= 0 ? i : at.span(x);
        if (i >= 0 ? (i == 0 || static_cast<std::size_t>(i) >= n)
                   : (x <= lines[static_cast<std::size_t>(c)] ||
                      x >= lines[static_cast<std::size_t>(c) + 1]))
          continue;
        const std::size_t first = out.size();  // rows of one face join into one segment
        for (auto j = static_cast<std::size_t>(rows_at.first_at_or_above(across[0]));
             j < n_rows && rows[j] < across[4]; ++j) {
          const std::uint32_t g = face(static_cast<std::size_t>(c), j);
          if (g == UINT32_MAX || (i >= 0 && face(static_cast<std::size_t>(i) - 1, j) != g))
            continue;
          const double lo = std::max(rows[j], across[0]), hi = std::min(rows[j + 1], across[4]);
          if (out.size() > first && out.back().face == g && out.back().hi == lo)
            out.back().hi = hi;
          else
            out.push_back({g, axis, x, lo, hi});
        }
      }
    };
    lines(k.s, k.t, s_locate_, t_locate_, s_lines_, t_lines_, s_inside, 0);
    lines(k.t, k.s, t_locate_, s_locate_, t_lines_, s_lines_, t_inside, 1);
  };
  std::vector<std::vector<Segment>> parts;
  {
    std::mutex lock;
    std::vector<std::pair<std::size_t, std::vector<Segment>>> blocks;
    in_blocks([&](Scratch& sc, std::size_t begin, std::size_t end) {
      std::vector<Segment> out;
      for (std::size_t v = begin; v < end; ++v) {
        if (!is_function(v)) continue;
        if (!walk) {
          chart_segments((*chart_knots)[v], out);
          continue;
        }
        walk_faces(sc, v, [&](FaceId g, const FrameKnots& k) {
          const FaceRect r = face_rect(g.idx());
          const auto f = static_cast<std::uint32_t>(g.idx());
          for (int i = 0; i < 5; ++i) {
            if ((i == 0 || k.u[i] != k.u[i - 1]) && k.u[i] > r.u0 + tol && k.u[i] < r.u1 - tol)
              out.push_back({f, 0, k.u[i], std::max(k.v[0], r.v0), std::min(k.v[4], r.v1)});
            if ((i == 0 || k.v[i] != k.v[i - 1]) && k.v[i] > r.v0 + tol && k.v[i] < r.v1 - tol)
              out.push_back({f, 1, k.v[i], std::max(k.u[0], r.u0), std::min(k.u[4], r.u1)});
          }
        });
      }
      std::lock_guard guard(lock);
      blocks.emplace_back(begin, std::move(out));
    });
    std::sort(blocks.begin(), blocks.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& b : blocks) parts.push_back(std::move(b.second));
    if (const std::uint64_t x = intruder.load(); x != kNoIntruder) {
      const auto v = static_cast<std::uint32_t>(x >> 32), g = static_cast<std::uint32_t>(x);
      throw InvalidModel(
          std::string("star point ")
              .append(std::to_string(ring_star[g].idx()))
              .append(": the blending function of vertex ")
              .append(std::to_string(v))
              .append(" reaches into its rings (face ")
              .append(std::to_string(g))
              .append(") from outside them, past the end of a row of control points near it; "
                      "the star-point construction needs every function there to be one of its "
                      "grid's: refine so that the rows round the star point run further out"));
    }
    // The D-patch splits every 1-ring face at its middle lines.
    std::vector<Segment> halves;
    for (std::size_t f = 0; f < nf; ++f) {
      if (star_face[f] != 1) continue;
      const FaceRect r = face_rect(f);
      const auto g = static_cast<std::uint32_t>(f);
      halves.push_back({g, 0, 0.5 * (r.u0 + r.u1), r.v0, r.v1});
      halves.push_back({g, 1, 0.5 * (r.v0 + r.v1), r.u0, r.u1});
    }
    parts.push_back(std::move(halves));
  }
  std::vector<std::uint32_t> seg_begin(nf + 1, 0);
  for (const auto& part : parts)
    for (const Segment& g : part) ++seg_begin[g.face + 1];
  for (std::size_t f = 0; f < nf; ++f) seg_begin[f + 1] += seg_begin[f];
  std::vector<Segment> segments(seg_begin.back());
  {
    std::vector<std::uint32_t> fill(seg_begin.begin(), seg_begin.end() - 1);
    for (const auto& part : parts)
      for (const Segment& g : part) segments[fill[g.face]++] = g;
    parts = {};
  }

  // Each face of the domain cut into its elements, in its patch axes; elements are numbered face
  // by face.
  face_lines_begin_.assign(2 * nf + 1, 0);
  face_cells_begin_.assign(nf + 1, 0);
  face_lines_.clear();
  face_cells_.clear();
  face_lines_.reserve(4 * nf);
  face_cells_.reserve(nf);
  rects_.clear();
  frames_.clear();
  rects_.reserve(nf);
  frames_.reserve(nf);
  FaceCut cut;
  for (std::size_t f = 0; f < nf; ++f) {
    face_lines_begin_[2 * f] = static_cast<std::uint32_t>(face_lines_.size());
    if (in_domain[f]) {
      cut_face(
          face_rect(f),
          std::span<const Segment>(segments.data() + seg_begin[f], seg_begin[f + 1] - seg_begin[f]),
          tol, cut);
      face_lines_.insert(face_lines_.end(), cut.p.begin(), cut.p.end());
      face_lines_begin_[2 * f + 1] = static_cast<std::uint32_t>(face_lines_.size());
      face_lines_.insert(face_lines_.end(), cut.q.begin(), cut.q.end());
      const auto base = static_cast<std::uint32_t>(rects_.size());
      for (std::uint32_t c : cut.cells) face_cells_.push_back(base + c);
      const FrameMap back = to_patch(FaceId(f)).inverse();
      for (const FaceRect& r : cut.rects) {
        rects_.push_back(r);
        frames_.push_back({FaceId(f), back.apply(r), face_u_dir_[f]});
      }
    } else {
      face_lines_begin_[2 * f + 1] = face_lines_begin_[2 * f];
    }
    face_cells_begin_[f + 1] = static_cast<std::uint32_t>(face_cells_.size());
  }
  face_lines_begin_[2 * nf] = static_cast<std::uint32_t>(face_lines_.size());
  segments = {};
  const std::size_t ne = rects_.size();
  if (ne == 0) throw InvalidModel("the surface has no face of positive area in parameter space");

  // The chart layer: each element's box in (s, t) (its rectangle itself where the chart's cells
  // index the faces; after a walk, snapped onto the chart's knot lines) and the element of each
  // chart cell.
  if (has_chart_) {
    const Parameterization& par = chart.param;
    boxes_.resize(ne);
    cell_element_.assign(ci * cj, -1);
    std::atomic<bool> off_lines = false;
    parallel_for(ne, [&](std::size_t begin, std::size_t end) {
      for (std::size_t e = begin; e < end; ++e) {
        const FaceRect& r = rects_[e];
        ParamBox& b = boxes_[e];
        b = walk ? ParamBox{par.snap(r.u0, Dir::kPlusS), par.snap(r.u1, Dir::kPlusS),
                            par.snap(r.v0, Dir::kPlusT), par.snap(r.v1, Dir::kPlusT)}
                 : ParamBox{r.u0, r.u1, r.v0, r.v1};
        const int i0 = s_locate_.index(b.s0), i1 = s_locate_.index(b.s1);
        const int j0 = t_locate_.index(b.t0), j1 = t_locate_.index(b.t1);
        if (i0 < 0 || i1 < 0 || j0 < 0 || j1 < 0) {
          off_lines = true;
          continue;
        }
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i)
            cell_element_[static_cast<std::size_t>(i) + ci * static_cast<std::size_t>(j)] =
                static_cast<std::int32_t>(e);
      }
    });
    if (off_lines)
      throw InvalidModel("internal: an element does not end on the chart's knot lines");
  }
  // The star layer's elements among the cut ones, and their terms per control point.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> star_terms(
      star_elements_list.empty() ? 0 : n_vertices_);  // (element, index into star_rows)
  std::vector<std::array<double, 16>> star_rows;
  for (const StarElement& se : star_elements_list) {
    const FaceGrid G = grid(se.face);
    const double cu = 0.5 * (se.local.u0 + se.local.u1), cv = 0.5 * (se.local.v0 + se.local.v1);
    const auto i =
        static_cast<std::size_t>(std::upper_bound(G.p.begin(), G.p.end(), cu) - G.p.begin()) - 1;
    const auto j =
        static_cast<std::size_t>(std::upper_bound(G.q.begin(), G.q.end(), cv) - G.q.begin()) - 1;
    const std::uint32_t e = G.at(i, j);
    const FaceRect& r = rects_[e];
    if (std::abs(r.u0 - se.local.u0) > tol || std::abs(r.u1 - se.local.u1) > tol ||
        std::abs(r.v0 - se.local.v0) > tol || std::abs(r.v1 - se.local.v1) > tol)
      throw InvalidModel("internal: a star-point element is not an element of face " +
                         std::to_string(se.face.idx()));
    for (std::size_t a = 0; a < se.vertices.size(); ++a) {
      star_terms[se.vertices[a].idx()].push_back({e, static_cast<std::uint32_t>(star_rows.size())});
      star_rows.push_back(se.rows[a]);
    }
  }
  auto n_star_terms = [&](std::size_t v) {
    return star_terms.empty() ? std::size_t{0} : star_terms[v].size();
  };

  patches_.resize(ne);  // left unwritten: compute_patch fills them in parallel
  polynomial_.resize(ne);

  // visit(element, knots) for the elements of function v's support, with its knots in their
  // face's patch axes: from the chart's cells, or per face of the walk (knots within the
  // tolerance of a face line snapped onto it, so spans compare exactly).
  auto for_each_element = [&](Scratch& sc, std::size_t v, auto&& visit) {
    if (sc.stamp.empty()) sc.stamp.assign(ne, UINT32_MAX);
    std::vector<std::uint32_t>& stamp = sc.stamp;
    if (!walk) {
      const LocalKnots& k = (*chart_knots)[v];
      const FrameKnots fk{k.s, k.t};
      chart_cells(k, [&](std::size_t c) {
        const std::int32_t e = cell_element_[c];
        if (e < 0 || stamp[static_cast<std::size_t>(e)] == v) return;
        stamp[static_cast<std::size_t>(e)] = static_cast<std::uint32_t>(v);
        visit(static_cast<std::uint32_t>(e), fk);
      });
      return;
    }
    walk_faces(sc, v, [&](FaceId g, FrameKnots k) {
      const FaceGrid G = grid(g);
      for (double& x : k.u) x = snap_to_line(G.p, x, tol);
      for (double& x : k.v) x = snap_to_line(G.q, x, tol);
      const std::size_t i0 = first_line(G.p, k.u[0], tol), j0 = first_line(G.q, k.v[0], tol);
      for (std::size_t j = j0; j + 1 < G.q.size() && G.q[j + 1] <= k.v[4] + tol; ++j)
        for (std::size_t i = i0; i + 1 < G.p.size() && G.p[i + 1] <= k.u[4] + tol; ++i) {
          const std::uint32_t e = G.at(i, j);
          if (stamp[e] == v) continue;
          stamp[e] = static_cast<std::uint32_t>(v);
          visit(e, k);
        }
    });
  };
  // After an edit: an element can keep its operator and patch when the previous mesh has the same
  // box and no function that the edit changed (knots, control point, weight, added or removed) is
  // nonzero on it, before or after. Vertex ids are stable across edits. (Matched through the
  // charts; without one on either side, everything is rebuilt.)
  std::vector<std::int32_t> reuse(ne, -1);  // previous element, or -1: rebuild
  rows_.clear();
  dense_.clear();
  if (previous && has_chart_ && previous->has_chart_) {
    const BigVector<LocalKnots>& old_knots = before->local_knots();
    const std::size_t n_old = old_knots.size();
    std::vector<char> dirty(ne, 0), dirty_old(previous->n_elements(), 0);
    Scratch sc = scratch();
    for (std::size_t v = 0; v < std::max(n_old, anchors.size()); ++v) {
      const bool in_new = v < anchors.size() && is_function(v);
      const bool in_old = v < n_old && !before->mesh().is_isolated(VertexId(v));
      // (In the chart: face ids, and so the anchors' frames, may change in an edit.)
      const bool same = in_new && in_old && (*chart_knots)[v] == old_knots[v] &&
                        ts.point(VertexId(v)) == before->point(VertexId(v)) &&
                        ts.weight(VertexId(v)) == before->weight(VertexId(v));
      if (same || (!in_new && !in_old)) continue;
      if (in_new)
        for_each_element(sc, v, [&](std::uint32_t e, const FrameKnots&) { dirty[e] = 1; });
      if (in_old && v < previous->n_vertices_)
        for (std::uint32_t o : previous->support(VertexId(v))) dirty_old[o] = 1;
    }
    for (std::size_t e = 0; e < ne; ++e) {
      if (dirty[e]) {
        reuse[e] = -2;
        continue;
      }
      const ParamBox& b = boxes_[e];
      const std::int64_t old = previous->find({0.5 * (b.s0 + b.s1), 0.5 * (b.t0 + b.t1)});
      const bool match = old >= 0 && !dirty_old[static_cast<std::size_t>(old)] &&
                         previous->boxes_[static_cast<std::size_t>(old)] == b;
      reuse[e] = match ? static_cast<std::int32_t>(old) : -2;
    }
    rows_ = previous->rows_;  // reused terms keep their row indices (dense rows are copied below)
  }

  // Terms: each function on each element of its support, as a pair of 1-D rows, stored in
  // element order (CSR) and, for the supports, in vertex order. The supports are counted and
  // listed in parallel; the terms are then dealt out to their elements in vertex order.
  support_begin_.assign(n_vertices_ + 1, 0);
  in_blocks([&](Scratch& sc, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      if (is_function(v))
        for_each_element(sc, v, [&](std::uint32_t, const FrameKnots&) { ++support_begin_[v + 1]; });
      support_begin_[v + 1] += static_cast<std::uint32_t>(n_star_terms(v));
    }
  });
  for (std::size_t v = 0; v < n_vertices_; ++v) support_begin_[v + 1] += support_begin_[v];
  support_.resize(support_begin_.back());
  in_blocks([&](Scratch& sc, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      std::uint32_t at = support_begin_[v];
      if (is_function(v))
        for_each_element(sc, v, [&](std::uint32_t e, const FrameKnots&) { support_[at++] = e; });
      for (std::size_t k = 0; k < n_star_terms(v); ++k) support_[at++] = star_terms[v][k].first;
    }
  });
  term_begin_.assign(ne + 1, 0);
  for (std::uint32_t e : support_) ++term_begin_[e + 1];
  for (std::size_t e = 0; e < ne; ++e) term_begin_[e + 1] += term_begin_[e];
  term_vertex_.resize(term_begin_.back());
  term_rows_.resize(term_begin_.back());
  std::vector<std::uint32_t> fill(term_begin_.begin(), term_begin_.end() - 1);
  RowTable table(rows_);  // new rows are appended after any kept from the previous mesh
  RowCache u_rows(table, !walk), v_rows(table, !walk);
  auto add_term = [&](std::size_t v, std::uint32_t e, const FrameKnots& k) {
    std::uint32_t& slot = fill[e];
    term_vertex_[slot] = static_cast<std::uint32_t>(v);
    if (reuse[e] >= 0) {  // copied below
      ++slot;
      return;
    }
    const FaceRect& r = rects_[e];
    const Rows rows{u_rows.get(k.u, r.u0, r.u1), v_rows.get(k.v, r.v0, r.v1)};
    if (options_.dense_operators) {
      term_rows_[slot] = {static_cast<std::uint32_t>(dense_.size()), kDense};
      dense_.push_back(kronecker(rows_[rows.s], rows_[rows.t]));
    } else {
      term_rows_[slot] = rows;
    }
    ++slot;
  };
  Scratch sc = scratch();
  for (std::size_t v = 0; v < anchors.size(); ++v) {
    for (std::size_t k = 0; k < n_star_terms(v); ++k) {
      const auto [e, row] = star_terms[v][k];
      std::uint32_t& slot = fill[e];
      term_vertex_[slot] = static_cast<std::uint32_t>(v);
      term_rows_[slot++] = {static_cast<std::uint32_t>(dense_.size()), kDense};
      dense_.push_back(star_rows[row]);
    }
    if (!is_function(v)) continue;
    u_rows.clear();
    v_rows.clear();
    if (!walk) {  // the knots are the chart's on every element
      const LocalKnots& k = (*chart_knots)[v];
      const FrameKnots fk{k.s, k.t};
      for (std::uint32_t e : support(VertexId(v))) add_term(v, e, fk);
    } else {
      for_each_element(sc, v, [&](std::uint32_t e, const FrameKnots& k) { add_term(v, e, k); });
    }
  }
  across_done.get();
  n_rebuilt_ = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    if (reuse[e] < 0) {
      ++n_rebuilt_;
      continue;
    }
    const std::size_t o = static_cast<std::size_t>(reuse[e]);
    const std::uint32_t ob = previous->term_begin_[o], oe = previous->term_begin_[o + 1];
    if (oe - ob != term_begin_[e + 1] - term_begin_[e])
      throw InvalidModel(
          "rebuild: element functions differ although no changed function touches it");
    std::copy(previous->term_vertex_.begin() + ob, previous->term_vertex_.begin() + oe,
              term_vertex_.begin() + term_begin_[e]);
    std::copy(previous->term_rows_.begin() + ob, previous->term_rows_.begin() + oe,
              term_rows_.begin() + term_begin_[e]);
    // Dense rows: only those the kept terms use, so the pool does not grow with every edit.
    for (std::uint32_t k = term_begin_[e]; k < term_begin_[e + 1]; ++k) {
      if (term_rows_[k].t != kDense) continue;
      dense_.push_back(previous->dense_[term_rows_[k].s]);
      term_rows_[k].s = static_cast<std::uint32_t>(dense_.size() - 1);
    }
  }
  parallel_for(ne, [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e < end; ++e) {
      if (reuse[e] >= 0) {
        patches_[e] = previous->patches_[static_cast<std::size_t>(reuse[e])];
        polynomial_[e] = previous->polynomial_[static_cast<std::size_t>(reuse[e])];
      } else {
        compute_patch(e, ts);
      }
    }
  });
}

FrameMap BezierMesh::to_patch(FaceId f) const {
  return {turn(0, -face_u_dir_[f.idx()]), face_origin_[f.idx()]};
}

std::optional<SurfaceLocation> BezierMesh::locate_in_face(FaceId f, FaceUV p) const {
  if (!f.is_valid() || f.idx() >= face_u_dir_.size()) return std::nullopt;
  const FaceGrid g = grid(f);
  if (g.p.size() < 2 || g.q.size() < 2) return std::nullopt;  // not a face of the domain
  const FaceUV a = to_patch(f).apply(p);
  // The cell of x among the lines, within the tolerance of the ends.
  auto cell = [&](std::span<const double> lines, double x) -> std::optional<std::size_t> {
    if (!(x >= lines.front() - tolerance_ && x <= lines.back() + tolerance_)) return std::nullopt;
    const auto i =
        static_cast<std::size_t>(std::upper_bound(lines.begin(), lines.end(), x) - lines.begin());
    return std::clamp<std::size_t>(i, 1, lines.size() - 1) - 1;
  };
  const auto i = cell(g.p, a.u), j = cell(g.q, a.v);
  if (!i || !j) return std::nullopt;
  const std::uint32_t e = g.at(*i, *j);
  const FaceRect& r = rects_[e];
  return SurfaceLocation(e, std::clamp((a.u - r.u0) / (r.u1 - r.u0), 0.0, 1.0),
                         std::clamp((a.v - r.v0) / (r.v1 - r.v0), 0.0, 1.0));
}

std::vector<BezierMesh::FaceAcross> BezierMesh::faces_across(FaceId f) const {
  std::vector<FaceAcross> out;
  const FrameMap into = to_patch(f);
  for (std::uint32_t k = across_begin_[f.idx()]; k < across_begin_[f.idx() + 1]; ++k) {
    const Across& a = across_[k];
    const FaceId g(a.face);
    out.push_back({g, to_patch(g).inverse().then(FrameMap{a.turns, a.offset}).then(into)});
  }
  return out;
}

BezierMesh::FaceGrid BezierMesh::grid(FaceId f) const {
  const std::uint32_t* b = face_lines_begin_.data() + 2 * f.idx();
  return {{face_lines_.data() + b[0], b[1] - b[0]},
          {face_lines_.data() + b[1], b[2] - b[1]},
          face_cells_.data() + face_cells_begin_[f.idx()]};
}

void BezierMesh::compute_patch(std::size_t e, const TSpline& ts) {
  BezierPatch& q = patches_[e];
  q.fill(HPoint{});
  bool unit_weights = true;
  for (std::uint32_t k = term_begin_[e]; k < term_begin_[e + 1]; ++k) {
    const VertexId v(term_vertex_[k]);
    unit_weights = unit_weights && ts.weight(v) == 1.0;
    const HPoint P = ts.hpoint(v);
    if (term_rows_[k].t == kDense) {
      const auto& c = dense_[term_rows_[k].s];
      for (int b = 0; b < 16; ++b)
        if (c[b] != 0) q[b] += P * c[b];
      continue;
    }
    const auto& rs = rows_[term_rows_[k].s];
    const auto& rt = rows_[term_rows_[k].t];
    for (int j = 0; j < 4; ++j) {
      if (rt[j] == 0) continue;
      for (int i = 0; i < 4; ++i) {
        const double c = rs[i] * rt[j];
        if (c != 0) q[i + 4 * j] += P * c;
      }
    }
  }
  // A standard T-spline with unit weights has Bezier weights 1 up to the rounding of the operator
  // sums: make them exactly 1, so the patch is evaluated (and exported) as a polynomial.
  bool poly = unit_weights;
  for (const HPoint& h : q)
    poly = poly && std::abs(h.w - 1.0) <= 64 * std::numeric_limits<double>::epsilon();
  if (poly)
    for (HPoint& h : q) h.w = 1.0;
  polynomial_[e] = poly ? 1 : 0;
}

std::size_t BezierMesh::update_all(const TSpline& ts) {
  parallel_for(rects_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e < end; ++e) compute_patch(e, ts);
  });
  return rects_.size();
}

std::size_t BezierMesh::update_points(const TSpline& ts, std::span<const VertexId> moved) {
  if (ts.n_control_points() != n_vertices_)
    throw InvalidInput("update_points: the surface has " + std::to_string(ts.n_control_points()) +
                       " control points but the Bezier mesh was built for " +
                       std::to_string(n_vertices_));
  std::vector<std::uint32_t> dirty;
  for (VertexId v : moved) {
    if (!v.is_valid() || v.idx() >= n_vertices_)
      throw InvalidInput("update_points: no vertex " + std::to_string(v.idx()));
    auto sup = support(v);
    dirty.insert(dirty.end(), sup.begin(), sup.end());
  }
  std::sort(dirty.begin(), dirty.end());
  dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  for (std::uint32_t e : dirty) compute_patch(e, ts);
  return dirty.size();
}

void BezierMesh::no_chart(const char* what) {
  throw InvalidInput(std::string(what) +
                     ": the surface has no global (s, t) chart (it has star points); name its "
                     "points by element instead");
}

std::int64_t BezierMesh::find(Param p) const {
  if (!has_chart_) return -1;
  if (!bounds_.contains(p)) {  // on the edge to rounding, or outside
    p = bounds_.snap_in(p, tol::kKnotRelative);
    if (!bounds_.contains(p)) return -1;
  }
  const int ci = static_cast<int>(s_lines_.size()) - 1;
  const int i = s_locate_.span(p.s), j = t_locate_.span(p.t);
  auto at = [&](int x, int y) {
    return cell_element_[static_cast<std::size_t>(x) + static_cast<std::size_t>(ci) * y];
  };
  std::int32_t e = at(i, j);
  // On a line with nothing above (upper edge of an L-shaped domain), take the cell below.
  if (e < 0 && i > 0 && p.s == s_lines_[i]) e = at(i - 1, j);
  if (e < 0 && j > 0 && p.t == t_lines_[j]) e = at(i, j - 1);
  if (e < 0 && i > 0 && j > 0 && p.s == s_lines_[i] && p.t == t_lines_[j]) e = at(i - 1, j - 1);
  return e;
}

std::span<const std::uint32_t> BezierMesh::functions(std::size_t e) const {
  return {term_vertex_.data() + term_begin_[e], term_begin_[e + 1] - term_begin_[e]};
}

std::span<const std::uint32_t> BezierMesh::support(VertexId v) const {
  return {support_.data() + support_begin_[v.idx()],
          support_begin_[v.idx() + 1] - support_begin_[v.idx()]};
}

std::vector<std::array<double, 16>> BezierMesh::operator_rows(std::size_t e) const {
  std::vector<std::array<double, 16>> out;
  for (std::uint32_t k = term_begin_[e]; k < term_begin_[e + 1]; ++k) {
    const Rows& r = term_rows_[k];
    out.push_back(r.t == kDense ? dense_[r.s] : kronecker(rows_[r.s], rows_[r.t]));
  }
  return out;
}

ExtractStats BezierMesh::stats() const {
  return {rects_.size(), term_vertex_.size(), rows_.size(), dense_.size()};
}

OperatorKind BezierMesh::operator_kind(std::size_t e) const {
  const std::uint32_t k = term_begin_[e];
  return k < term_begin_[e + 1] && term_rows_[k].t == kDense ? OperatorKind::kDense
                                                             : OperatorKind::kRows;
}

std::optional<SurfaceLocation> BezierMesh::locate(Param p) const {
  if (!bounds_.contains(p)) p = bounds_.snap_in(p, tol::kKnotRelative);
  const std::int64_t e = find(p);
  if (e < 0) return std::nullopt;
  const ParamBox& b = boxes_[static_cast<std::size_t>(e)];
  return SurfaceLocation{static_cast<std::uint32_t>(e), (p.s - b.s0) / b.width(),
                         (p.t - b.t0) / b.height()};
}

std::vector<BezierMesh::Run> BezierMesh::runs_beside(FaceId f, bool across_p, double c, int sign,
                                                     double lo, double hi) const {
  const double tol = tolerance_;
  const FaceGrid g = grid(f);
  std::vector<Run> runs;
  if (g.p.empty()) return runs;
  const std::span<const double> lines = across_p ? g.p : g.q, along = across_p ? g.q : g.p;
  const std::size_t li = first_line(lines, c, tol);
  if (li >= lines.size() || lines[li] > c + tol) return runs;
  if (sign > 0 ? li + 1 >= lines.size() : li == 0) return runs;
  const std::size_t fixed = sign > 0 ? li : li - 1;
  // Ends found through another face's frame are lines of this one to rounding.
  lo = snap_to_line(along, lo, tol);
  hi = snap_to_line(along, hi, tol);
  std::size_t x = first_line(along, lo, -tol);  // first line above lo + tol
  x = x > 0 ? x - 1 : 0;
  for (; x + 1 < along.size() && along[x] < hi - tol; ++x) {
    const std::uint32_t e = across_p ? g.at(fixed, x) : g.at(x, fixed);
    const double a = std::max(along[x], lo), z = std::min(along[x + 1], hi);
    if (!runs.empty() && runs.back().element == e)
      runs.back().to = z;
    else
      runs.push_back({e, a, z});
  }
  return runs;
}

bool BezierMesh::is_boundary_side(std::size_t e, int k) const {
  return piece_at(neighbours(e, k), 0.5) == nullptr;
}

std::vector<SideNeighbour> BezierMesh::neighbours(std::size_t e, int k) const {
  // Side k of the element as a piece of a line of its face's patch axes: p = c for sides 1 and 3,
  // q = c for 0 and 2; sides 0 and 1 run toward larger coordinates. Beyond it lie either more
  // cells of the face or, on the face's side, the faces across (through the frame transitions).
  const double tol = tolerance_;
  const FaceId f = frames_[e].face;
  const FaceRect& r = rects_[e];
  const bool across_p = k % 2 == 1;
  const double c = k == 0 ? r.v0 : k == 1 ? r.u1 : k == 2 ? r.v1 : r.u0;
  const int sign = k == 1 || k == 2 ? 1 : -1;
  const double lo = across_p ? r.v0 : r.u0, hi = across_p ? r.v1 : r.u1;
  // Position along side k of rectangle q of coordinate x along the side's line.
  auto pos = [](const FaceRect& q, int side, double x) {
    return side == 0   ? (x - q.u0) / (q.u1 - q.u0)
           : side == 1 ? (x - q.v0) / (q.v1 - q.v0)
           : side == 2 ? (q.u1 - x) / (q.u1 - q.u0)
                       : (q.v1 - x) / (q.v1 - q.v0);
  };
  std::vector<SideNeighbour> out;
  // A neighbour n beside us from x0 to x1 (our line's coordinates), y0 to y1 on its own line.
  auto add = [&](std::uint32_t n, int their_side, double x0, double x1, double y0, double y1) {
    const FaceRect& q = rects_[n];
    SideNeighbour s{n,
                    their_side,
                    std::clamp(pos(r, k, x0), 0.0, 1.0),
                    std::clamp(pos(r, k, x1), 0.0, 1.0),
                    std::clamp(pos(q, their_side, y0), 0.0, 1.0),
                    std::clamp(pos(q, their_side, y1), 0.0, 1.0)};
    if (s.from > s.to) {
      std::swap(s.from, s.to);
      std::swap(s.their_from, s.their_to);
    }
    if (s.to - s.from > 0) out.push_back(s);
  };
  const FaceGrid g = grid(f);
  const bool on_face_side = across_p ? (sign > 0 ? c >= g.p.back() - tol : c <= g.p.front() + tol)
                                     : (sign > 0 ? c >= g.q.back() - tol : c <= g.q.front() + tol);
  if (!on_face_side) {
    for (const Run& run : runs_beside(f, across_p, c, sign, lo, hi))
      add(run.element, (k + 2) % 4, run.from, run.to, run.from, run.to);
  } else {
    // The face's side beyond: outward direction in patch axes, then in the face's frame.
    const LocalDir out_patch = k == 0 ? 3 : k == 1 ? 0 : k == 2 ? 1 : 2;
    const int face_side = turn(turn(out_patch, frames_[e].u_dir), 1);
    for (std::uint32_t a = across_begin_[f.idx()]; a < across_begin_[f.idx() + 1]; ++a) {
      const Across& x = across_[a];
      if (x.side != face_side) continue;
      const FaceId h(x.face);
      // Our patch axes to theirs, and their face's rectangle in ours.
      const FrameMap their_to_ours{x.turns, x.offset};
      const FrameMap to_them =
          to_patch(f).inverse().then(their_to_ours.inverse()).then(to_patch(h));
      const FaceGrid hg = grid(h);
      const FaceRect theirs =
          to_them.inverse().apply(FaceRect{hg.p.front(), hg.p.back(), hg.q.front(), hg.q.back()});
      double a0 = std::max(lo, across_p ? theirs.v0 : theirs.u0);
      double a1 = std::min(hi, across_p ? theirs.v1 : theirs.u1);
      if (a1 - a0 <= tol) continue;
      if (a0 - lo <= tol) a0 = lo;  // the ends of our side, to rounding
      if (hi - a1 <= tol) a1 = hi;
      auto point = [&](double t) { return across_p ? FaceUV{c, t} : FaceUV{t, c}; };
      const FaceUV pa = to_them.apply(point(a0)), pz = to_them.apply(point(a1));
      // Their line, and the side of it their cells lie on.
      const bool their_across_p = std::abs(pa.u - pz.u) <= tol;
      const double tc = their_across_p ? 0.5 * (pa.u + pz.u) : 0.5 * (pa.v + pz.v);
      const double fa = their_across_p ? pa.v : pa.u, fz = their_across_p ? pz.v : pz.u;
      const double face_lo = their_across_p ? hg.p.front() : hg.q.front();
      const int their_sign = std::abs(tc - face_lo) <= tol ? 1 : -1;
      const int their_side = their_across_p ? (their_sign > 0 ? 3 : 1) : (their_sign > 0 ? 0 : 2);
      auto ours = [&](double y) { return y == fz ? a1 : a0 + (y - fa) * (a1 - a0) / (fz - fa); };
      for (const Run& run :
           runs_beside(h, their_across_p, tc, their_sign, std::min(fa, fz), std::max(fa, fz)))
        add(run.element, their_side, ours(run.from), ours(run.to), run.from, run.to);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const SideNeighbour& a, const SideNeighbour& b) { return a.from < b.from; });
  // Pieces found through different faces' frames meet to rounding: make them meet exactly.
  for (std::size_t i = 1; i < out.size(); ++i)
    if (std::abs(out[i].from - out[i - 1].to) <= 1e-12) out[i].from = out[i - 1].to;
  return out;
}

SurfaceLocation BezierMesh::walk(const SurfaceLocation& start, double du, double dv,
                                 bool* stopped) const {
  if (stopped) *stopped = false;
  SurfaceLocation l = start;
  // Each hop crosses one side; a step longer than a few elements is not what Newton asks for.
  for (int hop = 0; hop < 256; ++hop) {
    const double u1 = l.u + du, v1 = l.v + dv;
    if (u1 >= 0 && u1 <= 1 && v1 >= 0 && v1 <= 1) return {l.element, u1, v1};
    // The side the step leaves through first, and the fraction of the step up to it.
    double tau = 1;
    int side = -1;
    auto exit = [&](double t, int k) {
      if (t < tau || side < 0) {
        tau = t;
        side = k;
      }
    };
    if (u1 > 1) exit((1 - l.u) / du, 1);
    if (u1 < 0) exit(-l.u / du, 3);
    if (v1 > 1) exit((1 - l.v) / dv, 2);
    if (v1 < 0) exit(-l.v / dv, 0);
    tau = std::clamp(tau, 0.0, 1.0);
    double u = std::clamp(l.u + tau * du, 0.0, 1.0), v = std::clamp(l.v + tau * dv, 0.0, 1.0);
    if (side == 0) v = 0;
    if (side == 1) u = 1;
    if (side == 2) v = 1;
    if (side == 3) u = 0;
    const double ru = (1 - tau) * du, rv = (1 - tau) * dv;
    const double x = side == 0 ? u : side == 1 ? v : side == 2 ? 1 - u : 1 - v;
    const std::vector<SideNeighbour> nb = neighbours(l.element, side);
    const SideNeighbour* next = piece_at(nb, x);
    l = {l.element, u, v};
    if (!next) {  // the domain boundary: keep only the part of the step along it
      if (stopped) *stopped = true;
      du = side % 2 == 0 ? ru : 0;
      dv = side % 2 == 0 ? 0 : rv;
      if (du == 0 && dv == 0) return l;
      continue;
    }
    // The rest of the step along this side and out through it, in knot lengths.
    const FaceRect& lr = rects_[l.element];
    const double lu = lr.u1 - lr.u0, lv = lr.v1 - lr.v0;
    const double along = side == 0   ? ru * lu
                         : side == 1 ? rv * lv
                         : side == 2 ? -ru * lu
                                     : -rv * lv;
    const double out = side == 0 ? -rv * lv : side == 1 ? ru * lu : side == 2 ? rv * lv : -ru * lu;
    // The neighbour's side runs the other way; "out" of this element is "in" to that one.
    const int k = next->side;
    const auto uv = side_point(k, std::clamp(next->theirs(x), 0.0, 1.0));
    const FaceRect& nr = rects_[next->element];
    const double mu = nr.u1 - nr.u0, mv = nr.v1 - nr.v0;
    const double a = -along, in = out;
    du = k == 0 ? a / mu : k == 1 ? -in / mu : k == 2 ? -a / mu : in / mu;
    dv = k == 0 ? in / mv : k == 1 ? a / mv : k == 2 ? -in / mv : -a / mv;
    l = {next->element, uv[0], uv[1]};
  }
  return l;
}

}  // namespace loftsman
