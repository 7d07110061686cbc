#pragma once
// The Bezier elements as they were cut before each face was cut in its own frame: from the global
// chart's grid of knot-line cells (every vertex's s and t), merged greedily row by row across cell
// sides that no T-mesh edge or blending-function knot line covers. Kept as the reference the
// per-face cutting (extract/bezier_mesh.cpp) is tested against on every chart-having mesh: the
// same elements (their chart boxes, exactly) with the same functions on each.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "loftsman/extract/bezier_mesh.h"

namespace loftsman::testing {

struct ChartCut {
  std::vector<ParamBox> boxes;
  std::vector<std::vector<std::uint32_t>> functions;  // sorted vertex ids per element
};

inline ChartCut chart_cut(const TSpline& ts) {
  const TMesh& m = ts.mesh();
  const Parameterization& par = ts.parameterization();
  const BigVector<LocalKnots>& knots = ts.local_knots();
  const std::vector<double>& S = par.s_lines;
  const std::vector<double>& T = par.t_lines;
  const int ns = static_cast<int>(S.size()), nt = static_cast<int>(T.size());
  const int ci = ns - 1, cj = nt - 1;
  auto index = [](const std::vector<double>& l, double x) {
    auto it = std::lower_bound(l.begin(), l.end(), x);
    return it != l.end() && *it == x ? static_cast<int>(it - l.begin()) : -1;
  };
  auto first_at_or_above = [](const std::vector<double>& l, double x) {
    return static_cast<int>(std::lower_bound(l.begin(), l.end(), x) - l.begin());
  };
  auto cell = [&](int i, int j) { return static_cast<std::size_t>(i + ci * j); };
  std::vector<char> inside(static_cast<std::size_t>(ci) * cj, 0);
  for (std::size_t f = 0; f < par.face_box.size(); ++f) {
    if (!par.face_in_domain[f]) continue;
    const ParamBox& b = par.face_box[f];
    for (int j = index(T, b.t0); j < index(T, b.t1); ++j)
      for (int i = index(S, b.s0); i < index(S, b.s1); ++i) inside[cell(i, j)] = 1;
  }
  std::vector<char> vmark(static_cast<std::size_t>(ns) * cj, 0),
      hmark(static_cast<std::size_t>(ci) * nt, 0);
  auto mark_v = [&](int i, double t0, double t1) {
    for (int j = first_at_or_above(T, t0); j < cj && T[j] < t1; ++j) vmark[i + ns * j] = 1;
  };
  auto mark_h = [&](int j, double s0, double s1) {
    for (int i = first_at_or_above(S, s0); i < ci && S[i] < s1; ++i) hmark[i + ci * j] = 1;
  };
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
    const Param a = par.param(m.from_vertex(h)), b = par.param(m.to_vertex(h));
    if (is_s_dir(par.dir(h)))
      mark_h(index(T, a.t), std::min(a.s, b.s), std::max(a.s, b.s));
    else
      mark_v(index(S, a.s), std::min(a.t, b.t), std::max(a.t, b.t));
  }
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    const LocalKnots& k = knots[v];
    for (int a = 0; a < 5; ++a) {
      if (int i = index(S, k.s[a]); i >= 0) mark_v(i, k.t[0], k.t[4]);
      if (int j = index(T, k.t[a]); j >= 0) mark_h(j, k.s[0], k.s[4]);
    }
  }
  ChartCut out;
  std::vector<int> element(static_cast<std::size_t>(ci) * cj, -1);
  for (int j = 0; j < cj; ++j)
    for (int i = 0; i < ci; ++i) {
      if (!inside[cell(i, j)] || element[cell(i, j)] >= 0) continue;
      int i1 = i + 1;
      while (i1 < ci && !vmark[i1 + ns * j] && inside[cell(i1, j)] && element[cell(i1, j)] < 0)
        ++i1;
      int j1 = j + 1;
      for (; j1 < cj; ++j1) {
        bool ok = true;
        for (int x = i; x < i1 && ok; ++x)
          ok = inside[cell(x, j1)] && element[cell(x, j1)] < 0 && !hmark[x + ci * j1] &&
               (x == i || !vmark[x + ns * j1]);
        if (!ok) break;
      }
      for (int y = j; y < j1; ++y)
        for (int x = i; x < i1; ++x) element[cell(x, y)] = static_cast<int>(out.boxes.size());
      out.boxes.push_back({S[i], S[i1], T[j], T[j1]});
    }
  out.functions.resize(out.boxes.size());
  for (std::size_t v = 0; v < knots.size(); ++v) {
    if (m.is_isolated(VertexId(v))) continue;
    const LocalKnots& k = knots[v];
    for (int j = first_at_or_above(T, k.t[0]); j < cj && T[j] < k.t[4]; ++j)
      for (int i = first_at_or_above(S, k.s[0]); i < ci && S[i] < k.s[4]; ++i) {
        const int e = element[cell(i, j)];
        if (e < 0) continue;
        auto& fs = out.functions[static_cast<std::size_t>(e)];
        if (fs.empty() || fs.back() != v) fs.push_back(static_cast<std::uint32_t>(v));
      }
  }
  for (auto& fs : out.functions) {
    std::sort(fs.begin(), fs.end());
    fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
  }
  return out;
}

/// The per-face cut of ts equals the chart cut: the same elements (chart boxes, exactly) with the
/// same functions, whether the faces of each support are found through the chart's cells or by
/// walking the faces (ExtractOptions::walk_faces, the path of surfaces without a chart); the two
/// number the elements alike (face by face) and give the same patches.
inline void expect_elements_match_chart_cut(const TSpline& ts, const std::string& name) {
  SCOPED_TRACE(name);
  const ChartCut ref = chart_cut(ts);
  auto lower_left_first = [](const ParamBox& a, const ParamBox& b) {
    return a.t0 != b.t0 ? a.t0 < b.t0 : a.s0 < b.s0;
  };
  std::vector<std::size_t> ref_order(ref.boxes.size());
  for (std::size_t e = 0; e < ref_order.size(); ++e) ref_order[e] = e;
  std::sort(ref_order.begin(), ref_order.end(), [&](std::size_t a, std::size_t b) {
    return lower_left_first(ref.boxes[a], ref.boxes[b]);
  });
  const BezierMesh indexed(ts), walked(ts, {.walk_faces = true});
  for (const BezierMesh* bm : {&indexed, &walked}) {
    const char* how = bm == &walked ? "walked" : "indexed";
    ASSERT_EQ(bm->n_elements(), ref.boxes.size()) << how;
    std::vector<std::size_t> order(bm->n_elements());
    for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return lower_left_first(bm->boxes()[a], bm->boxes()[b]);
    });
    int mismatches = 0;
    for (std::size_t x = 0; x < order.size() && mismatches < 5; ++x) {
      const std::size_t e = order[x], r = ref_order[x];
      std::vector<std::uint32_t> fs(bm->functions(e).begin(), bm->functions(e).end());
      std::sort(fs.begin(), fs.end());
      if (bm->boxes()[e] == ref.boxes[r] && fs == ref.functions[r]) continue;
      ++mismatches;
      const ParamBox& a = bm->boxes()[e];
      const ParamBox& b = ref.boxes[r];
      ADD_FAILURE() << how << " element " << e << ": [" << a.s0 << ", " << a.s1 << "] x [" << a.t0
                    << ", " << a.t1 << "] with " << fs.size() << " functions, the chart cut ["
                    << b.s0 << ", " << b.s1 << "] x [" << b.t0 << ", " << b.t1 << "] with "
                    << ref.functions[r].size();
    }
  }
  for (std::size_t e = 0; e < indexed.n_elements(); ++e)
    ASSERT_EQ(indexed.boxes()[e], walked.boxes()[e]) << "element " << e << " numbered apart";
  double size = 1;
  for (const Point3& p : ts.points())
    size = std::max({size, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  double worst = 0;
  for (std::size_t e = 0; e < indexed.n_elements(); ++e)
    for (int k = 0; k < 16; ++k)
      worst = std::max(worst, distance(indexed.element(e).patch[k].project(),
                                       walked.element(e).patch[k].project()));
  EXPECT_LE(worst, 1e-13 * size);
}

}  // namespace loftsman::testing
