#include "loftsman/extract/bezier_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "loftsman/basis/bernstein.h"
#include "loftsman/core/errors.h"
#include "loftsman/core/parallel.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/validate.h"

namespace loftsman {
namespace {

std::vector<double> unique_sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// De-duplicates 1-D Bernstein rows by the knot vector normalised to the span: the row depends only
// on (k - a) / (b - a), which repeats across uniform regions.
class RowTable {
 public:
  explicit RowTable(std::vector<std::array<double, 4>>& rows) : rows_(rows) {}
  std::uint32_t get(const std::array<double, 5>& k, double a, double b) {
    std::array<double, 5> n;
    const double h = b - a;
    for (int i = 0; i < 5; ++i) n[i] = (k[i] - a) / h;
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

// The element's face and its rectangle there: chart offsets from the face's corner 0 turned into
// the face's frame, whose u axis runs in chart direction dir(halfedge(f)).
ElementFrame element_frame(const TMesh& m, const Parameterization& par, FaceId f,
                           const ParamBox& b) {
  const int g0 = static_cast<int>(par.dir(m.halfedge(f)));
  const Param c = par.param(m.corners(f)[0]);
  auto local = [&](double s, double t) {
    const double ds = s - c.s, dt = t - c.t;
    switch (g0) {
      case 0:
        return FaceUV{ds, dt};
      case 1:
        return FaceUV{dt, -ds};
      case 2:
        return FaceUV{-ds, -dt};
      default:
        return FaceUV{-dt, ds};
    }
  };
  const FaceUV a = local(b.s0, b.t0), z = local(b.s1, b.t1);
  return {f,
          {std::min(a.u, z.u), std::max(a.u, z.u), std::min(a.v, z.v), std::max(a.v, z.v)},
          turn(0, -g0)};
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
  require_evaluable(ts);
  const TMesh& m = ts.mesh();
  const Parameterization& par = ts.parameterization();
  const BigVector<LocalKnots>& knots = ts.local_knots();
  n_vertices_ = m.n_vertices();

  std::vector<double> ss, tt;
  for (const Param& p : par.vertex_param) {
    ss.push_back(p.s);
    tt.push_back(p.t);
  }
  s_lines_ = unique_sorted(std::move(ss));
  t_lines_ = unique_sorted(std::move(tt));
  const int ns = static_cast<int>(s_lines_.size()), nt = static_cast<int>(t_lines_.size());
  if (ns < 2 || nt < 2)
    throw InvalidModel("the surface has no face of positive area in parameter space");
  const int ci = ns - 1, cj = nt - 1;  // cells
  s_locate_ = SpanLocator(s_lines_);
  t_locate_ = SpanLocator(t_lines_);
  auto cell = [&](int i, int j) {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(ci) * j;
  };

  // Cells inside faces of positive area, and the face of each.
  std::vector<char> inside(static_cast<std::size_t>(ci) * cj, 0);
  std::vector<std::uint32_t> cell_face(static_cast<std::size_t>(ci) * cj, 0);
  bounds_ = par.domain;
  for (std::size_t f = 0; f < par.face_box.size(); ++f) {
    const ParamBox& b = par.face_box[f];
    if (!par.face_in_domain[f]) continue;
    const int i0 = s_locate_.index(b.s0), i1 = s_locate_.index(b.s1);
    const int j0 = t_locate_.index(b.t0), j1 = t_locate_.index(b.t1);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) {
        inside[cell(i, j)] = 1;
        cell_face[cell(i, j)] = static_cast<std::uint32_t>(f);
      }
  }
  if (bounds_.s0 > bounds_.s1)
    throw InvalidModel("the surface has no face of positive area in parameter space");

  // Knot lines: vmark[i + ns * j] covers line s_i across cell row j; hmark[i + ci * j] covers line
  // t_j across cell column i.
  std::vector<char> vmark(static_cast<std::size_t>(ns) * cj, 0),
      hmark(static_cast<std::size_t>(ci) * nt, 0);
  auto mark_v = [&](int i, double t0, double t1) {
    for (int j = t_locate_.first_at_or_above(t0); j < cj && t_lines_[j] < t1; ++j)
      vmark[i + static_cast<std::size_t>(ns) * j] = 1;
  };
  auto mark_h = [&](int j, double s0, double s1) {
    for (int i = s_locate_.first_at_or_above(s0); i < ci && s_lines_[i] < s1; ++i)
      hmark[i + static_cast<std::size_t>(ci) * j] = 1;
  };
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    const Param a = par.param(m.from_vertex(h)), b = par.param(m.to_vertex(h));
    if (is_s_dir(par.dir(h)))
      mark_h(t_locate_.index(a.t), std::min(a.s, b.s), std::max(a.s, b.s));
    else
      mark_v(s_locate_.index(a.s), std::min(a.t, b.t), std::max(a.t, b.t));
  }
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    const LocalKnots& k = knots[v];
    for (int a = 0; a < 5; ++a)
      if ((a == 0 || k.s[a] != k.s[a - 1]))
        if (int i = s_locate_.index(k.s[a]); i >= 0) mark_v(i, k.t[0], k.t[4]);
    for (int a = 0; a < 5; ++a)
      if ((a == 0 || k.t[a] != k.t[a - 1]))
        if (int j = t_locate_.index(k.t[a]); j >= 0) mark_h(j, k.s[0], k.s[4]);
  }

  // Merge cells into rectangles across unmarked sides (greedy, row by row). An L-shaped region has
  // no knot line inside, so splitting it anywhere is fine.
  cell_element_.assign(static_cast<std::size_t>(ci) * cj, -1);
  boxes_.clear();
  for (int j = 0; j < cj; ++j)
    for (int i = 0; i < ci; ++i) {
      if (!inside[cell(i, j)] || cell_element_[cell(i, j)] >= 0) continue;
      int i1 = i + 1;
      while (i1 < ci && !vmark[i1 + static_cast<std::size_t>(ns) * j] && inside[cell(i1, j)] &&
             cell_element_[cell(i1, j)] < 0)
        ++i1;
      int j1 = j + 1;
      for (; j1 < cj; ++j1) {
        bool ok = true;
        for (int x = i; x < i1 && ok; ++x)
          ok = inside[cell(x, j1)] && cell_element_[cell(x, j1)] < 0 &&
               !hmark[x + static_cast<std::size_t>(ci) * j1] &&
               (x == i || !vmark[x + static_cast<std::size_t>(ns) * j1]);
        if (!ok) break;
      }
      const auto id = static_cast<std::int32_t>(boxes_.size());
      for (int y = j; y < j1; ++y)
        for (int x = i; x < i1; ++x) cell_element_[cell(x, y)] = id;
      boxes_.push_back({s_lines_[i], s_lines_[i1], t_lines_[j], t_lines_[j1]});
    }
  // Each element's frame, from the face of its lower-left cell.
  frames_.resize(boxes_.size());
  parallel_for(boxes_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e < end; ++e) {
      const ParamBox& b = boxes_[e];
      const std::size_t c = cell(s_locate_.index(b.s0), t_locate_.index(b.t0));
      frames_[e] = element_frame(m, par, FaceId(cell_face[c]), b);
    }
  });
  patches_.resize(boxes_.size());  // left unwritten: update_all fills them in parallel
  polynomial_.resize(boxes_.size());

  // After an edit: an element can keep its operator and patch when the previous mesh has the same
  // rectangle and no function that the edit changed (knots, control point, weight, added or
  // removed) is nonzero on it, before or after. Vertex ids are stable across edits.
  std::vector<std::int32_t> reuse(boxes_.size(), -1);  // previous element, or -1: rebuild
  if (previous) {
    const BigVector<LocalKnots>& old_knots = before->local_knots();
    const std::size_t n_old = old_knots.size();
    std::vector<char> dirty_cell(static_cast<std::size_t>(ci) * cj, 0);
    auto mark_support = [&](const LocalKnots& k) {
      const int i0 = s_locate_.first_at_or_above(k.s[0]), j0 = t_locate_.first_at_or_above(k.t[0]);
      for (int j = std::max(0, j0 - 1); j < cj && t_lines_[j] < k.t[4]; ++j)
        for (int i = std::max(0, i0 - 1); i < ci && s_lines_[i] < k.s[4]; ++i)
          if (s_lines_[i + 1] > k.s[0] && t_lines_[j + 1] > k.t[0]) dirty_cell[cell(i, j)] = 1;
    };
    for (std::size_t v = 0; v < std::max(n_old, knots.size()); ++v) {
      const bool in_new = v < knots.size() && !m.is_isolated(VertexId(v));
      const bool in_old = v < n_old && !before->mesh().is_isolated(VertexId(v));
      const bool same = in_new && in_old && knots[v] == old_knots[v] &&
                        ts.point(VertexId(v)) == before->point(VertexId(v)) &&
                        ts.weight(VertexId(v)) == before->weight(VertexId(v));
      if (same || (!in_new && !in_old)) continue;
      if (in_new) mark_support(knots[v]);
      if (in_old) mark_support(old_knots[v]);
    }
    for (int j = 0; j < cj; ++j)
      for (int i = 0; i < ci; ++i) {
        const std::int32_t e = cell_element_[cell(i, j)];
        if (e < 0) continue;
        if (dirty_cell[cell(i, j)]) {
          reuse[e] = -2;  // touched: rebuild, whatever other cells say
          continue;
        }
        if (reuse[e] != -1) continue;
        const ParamBox& b = boxes_[e];
        const std::int64_t old = previous->find({0.5 * (b.s0 + b.s1), 0.5 * (b.t0 + b.t1)});
        reuse[e] =
            (old >= 0 && previous->boxes_[old].s0 == b.s0 && previous->boxes_[old].s1 == b.s1 &&
             previous->boxes_[old].t0 == b.t0 && previous->boxes_[old].t1 == b.t1)
                ? static_cast<std::int32_t>(old)
                : -2;
      }
    rows_ = previous->rows_;  // reused terms keep their row indices (dense rows are copied below)
  }

  // Terms: each function on each element of its support, as a pair of 1-D rows. Two passes over
  // the supports, counting then filling, store them straight in element order (CSR) and in
  // vertex order for the supports, with no intermediate list.
  std::vector<std::uint32_t> stamp(boxes_.size(), UINT32_MAX);
  auto for_each_element = [&](std::size_t v, auto&& visit) {
    const LocalKnots& k = knots[v];
    const int i0 = s_locate_.first_at_or_above(k.s[0]), j0 = t_locate_.first_at_or_above(k.t[0]);
    for (int j = j0; j < cj && t_lines_[j] < k.t[4]; ++j)
      for (int i = i0; i < ci && s_lines_[i] < k.s[4]; ++i) {
        const std::int32_t e = cell_element_[cell(i, j)];
        if (e < 0 || stamp[e] == v) continue;
        stamp[e] = static_cast<std::uint32_t>(v);
        visit(static_cast<std::uint32_t>(e));
      }
  };
  term_begin_.assign(boxes_.size() + 1, 0);
  support_begin_.assign(n_vertices_ + 1, 0);
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    for_each_element(v, [&](std::uint32_t e) {
      ++term_begin_[e + 1];
      ++support_begin_[v + 1];
    });
  }
  for (std::size_t e = 0; e < boxes_.size(); ++e) term_begin_[e + 1] += term_begin_[e];
  for (std::size_t v = 0; v < n_vertices_; ++v) support_begin_[v + 1] += support_begin_[v];
  term_vertex_.resize(term_begin_.back());
  term_rows_.resize(term_begin_.back());
  support_.resize(support_begin_.back());
  std::vector<std::uint32_t> fill(term_begin_.begin(), term_begin_.end() - 1);
  std::fill(stamp.begin(), stamp.end(), UINT32_MAX);
  RowTable table(rows_);  // new rows are appended after any kept from the previous mesh
  // A function meets few distinct spans in each direction: look its rows up in a short list first.
  struct SpanRow {
    double a, b;
    std::uint32_t row;
  };
  std::vector<SpanRow> srows, trows;
  auto row_for = [&](std::vector<SpanRow>& cache, const std::array<double, 5>& k, double a,
                     double b) {
    for (const SpanRow& r : cache)
      if (r.a == a && r.b == b) return r.row;
    const std::uint32_t r = table.get(k, a, b);
    cache.push_back({a, b, r});
    return r;
  };
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    const LocalKnots& k = knots[v];
    srows.clear();
    trows.clear();
    std::uint32_t sfill = support_begin_[v];
    for_each_element(v, [&](std::uint32_t e) {
      support_[sfill++] = e;
      if (reuse[e] >= 0) return;  // copied below
      const ParamBox& b = boxes_[e];
      const Rows r{row_for(srows, k.s, b.s0, b.s1), row_for(trows, k.t, b.t0, b.t1)};
      if (options_.dense_operators) {
        term_rows_[fill[e]] = {static_cast<std::uint32_t>(dense_.size()), kDense};
        dense_.push_back(kronecker(rows_[r.s], rows_[r.t]));
      } else {
        term_rows_[fill[e]] = r;
      }
      term_vertex_[fill[e]++] = static_cast<std::uint32_t>(v);
    });
  }
  n_rebuilt_ = 0;
  for (std::size_t e = 0; e < boxes_.size(); ++e) {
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
  parallel_for(boxes_.size(), [&](std::size_t begin, std::size_t end) {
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
  parallel_for(boxes_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e < end; ++e) compute_patch(e, ts);
  });
  return boxes_.size();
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

std::int64_t BezierMesh::find(Param p) const {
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
  return {boxes_.size(), term_vertex_.size(), rows_.size(), dense_.size()};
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

bool BezierMesh::is_boundary_side(std::size_t e, int k) const {
  return piece_at(neighbours(e, k), 0.5) == nullptr;
}

std::vector<SideNeighbour> BezierMesh::neighbours(std::size_t e, int k) const {
  // Beyond the side, the cells next to it, grouped into runs of one element; positions along
  // both sides from the chart coordinates of the runs' ends.
  const int ci = static_cast<int>(s_lines_.size()) - 1, cj = static_cast<int>(t_lines_.size()) - 1;
  auto at = [&](int x, int y) {
    return cell_element_[static_cast<std::size_t>(x) + static_cast<std::size_t>(ci) * y];
  };
  // Position of chart coordinate x on side k of box q: sides 0 and 1 run up, 2 and 3 down.
  auto pos = [](const ParamBox& q, int side, double x) {
    return side == 0   ? (x - q.s0) / q.width()
           : side == 1 ? (x - q.t0) / q.height()
           : side == 2 ? (q.s1 - x) / q.width()
                       : (q.t1 - x) / q.height();
  };
  const ParamBox& b = boxes_[e];
  const int i0 = s_locate_.index(b.s0), i1 = s_locate_.index(b.s1);
  const int j0 = t_locate_.index(b.t0), j1 = t_locate_.index(b.t1);
  const bool along_s = k % 2 == 0;
  const int fixed = k == 0 ? j0 - 1 : k == 1 ? i1 : k == 2 ? j1 : i0 - 1;
  const int lo = along_s ? i0 : j0, hi = along_s ? i1 : j1;
  const std::vector<double>& lines = along_s ? s_lines_ : t_lines_;
  const int other = (k + 2) % 4;
  const bool up = k < 2;  // this side runs toward larger coordinates
  std::vector<SideNeighbour> runs;
  if (fixed < 0 || fixed >= (along_s ? cj : ci)) return runs;
  for (int c = lo; c < hi;) {
    const std::int32_t n = along_s ? at(c, fixed) : at(fixed, c);
    int d = c + 1;
    while (d < hi && (along_s ? at(d, fixed) : at(fixed, d)) == n) ++d;
    if (n >= 0) {
      const ParamBox& nb = boxes_[static_cast<std::size_t>(n)];
      const double a = lines[static_cast<std::size_t>(c)], z = lines[static_cast<std::size_t>(d)];
      runs.push_back({static_cast<std::uint32_t>(n), other, pos(b, k, up ? a : z),
                      pos(b, k, up ? z : a), pos(nb, other, up ? a : z),
                      pos(nb, other, up ? z : a)});
    }
    c = d;
  }
  if (!up) std::reverse(runs.begin(), runs.end());  // in order along the side
  return runs;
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
    const double lu = boxes_[l.element].width(), lv = boxes_[l.element].height();
    const double along = side == 0   ? ru * lu
                         : side == 1 ? rv * lv
                         : side == 2 ? -ru * lu
                                     : -rv * lv;
    const double out = side == 0 ? -rv * lv : side == 1 ? ru * lu : side == 2 ? rv * lv : -ru * lu;
    // The neighbour's side runs the other way; "out" of this element is "in" to that one.
    const int k = next->side;
    const auto uv = side_point(k, std::clamp(next->theirs(x), 0.0, 1.0));
    const double mu = boxes_[next->element].width(), mv = boxes_[next->element].height();
    const double a = -along, in = out;
    du = k == 0 ? a / mu : k == 1 ? -in / mu : k == 2 ? -a / mu : in / mu;
    dv = k == 0 ? in / mv : k == 1 ? a / mv : k == 2 ? -in / mv : -a / mv;
    l = {next->element, uv[0], uv[1]};
  }
  return l;
}

}  // namespace loftsman
