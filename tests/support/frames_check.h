#pragma once
// The face-local Rule 1 against the global walk it replaced (support/global_rule1.h), on a
// surface with a global chart: the same knot vectors (knots on the chart's knot lines exactly,
// phantom knots beyond the boundary to 1e-13 of the domain) and the same surface (1e-13 of the
// model size at >= 1000 points inside the domain, each blending function evaluated directly).

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "loftsman/basis/bspline.h"
#include "support/global_rule1.h"
#include "support/meshes.h"

namespace loftsman::testing {

namespace frames_detail {

// S(s, t) = sum w P B / sum w B with the given knot vectors; nullopt where no function is nonzero.
inline std::optional<Point3> direct_point(const TSpline& ts, const BigVector<LocalKnots>& k,
                                          Param p) {
  double x = 0, y = 0, z = 0, w = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (ts.mesh().is_isolated(VertexId(i)) || !k[i].support().contains(p)) continue;
    const double b =
        cubic_basis(k[i].s, p.s, Side::kAbove).f * cubic_basis(k[i].t, p.t, Side::kAbove).f;
    if (b == 0) continue;
    const HPoint h = ts.hpoint(VertexId(i));
    x += b * h.x;
    y += b * h.y;
    z += b * h.z;
    w += b * h.w;
  }
  if (w == 0) return std::nullopt;
  return Point3{x / w, y / w, z / w};
}

}  // namespace frames_detail

/// Checks ts's knot vectors (face-local Rule 1, put in the chart) against the global walk, and
/// the surfaces they give at `samples` random points in the faces of positive area.
inline void expect_frames_match_global(const TSpline& ts, const std::string& name,
                                       int samples = 1000) {
  SCOPED_TRACE(name);
  const TMesh& m = ts.mesh();
  const Parameterization& p = ts.parameterization();
  const BigVector<LocalKnots> reference = global_rule1_knots(m, ts.knots(), p);
  const BigVector<LocalKnots>& local = ts.local_knots();
  ASSERT_EQ(local.size(), reference.size());
  const double range = std::max({p.bounds.width(), p.bounds.height(), 1.0});
  auto on_line = [](const std::vector<double>& lines, double x) {
    return std::binary_search(lines.begin(), lines.end(), x);
  };
  int mismatches = 0;
  for (std::size_t i = 0; i < local.size() && mismatches < 5; ++i) {
    if (m.is_isolated(VertexId(i))) continue;
    for (int a = 0; a < 5; ++a) {
      const double rs = reference[i].s[a], rt = reference[i].t[a];
      const bool ok_s = on_line(p.s_lines, rs) ? local[i].s[a] == rs
                                               : std::abs(local[i].s[a] - rs) <= 1e-13 * range;
      const bool ok_t = on_line(p.t_lines, rt) ? local[i].t[a] == rt
                                               : std::abs(local[i].t[a] - rt) <= 1e-13 * range;
      if (!ok_s || !ok_t) {
        ++mismatches;
        ADD_FAILURE() << "vertex " << i << " knot " << a << ": s " << local[i].s[a] << " vs " << rs
                      << ", t " << local[i].t[a] << " vs " << rt;
      }
    }
  }
  // The surface at random points of the faces of positive area.
  std::vector<ParamBox> faces;
  for (std::size_t f = 0; f < m.n_faces(); ++f)
    if (p.face_box[f].width() > 0 && p.face_box[f].height() > 0) faces.push_back(p.face_box[f]);
  ASSERT_FALSE(faces.empty());
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, faces.size() - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  const double size = max_coordinate(ts);
  int evaluated = 0;
  double worst = 0;
  for (int n = 0; n < 4 * samples && evaluated < samples; ++n) {
    const ParamBox& b = faces[pick(rng)];
    const Param q{b.s0 + unit(rng) * b.width(), b.t0 + unit(rng) * b.height()};
    const auto x = frames_detail::direct_point(ts, local, q),
               y = frames_detail::direct_point(ts, reference, q);
    ASSERT_EQ(x.has_value(), y.has_value()) << "at (" << q.s << ", " << q.t << ")";
    if (!x) continue;
    ++evaluated;
    worst = std::max(worst, distance(*x, *y));
  }
  EXPECT_GE(evaluated, samples);
  EXPECT_LE(worst, 1e-13 * size);
}

}  // namespace loftsman::testing
