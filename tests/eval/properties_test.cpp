// Properties of DirectEvaluator that hold for every valid T-spline (S03 eq. 1-4) or every
// standard one (S03 section 5.1), on a tensor grid and on T-meshes with T-junctions:
// partition of unity, rational partition of unity, affine invariance, derivatives against
// central finite differences, batched == single evaluation bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// -- meshes ------------------------------------------------------------------------------------

// T-junctions in both directions, analysis-suitable (no horizontal extension meets a vertical
// one): a partial s-line at s = 7 for t in [1, 2], and the t-line t = 5 interrupted between
// s = 2 and s = 4. The rays of those two T-junctions cross the face between them and stop at the
// other one, a vertex whose stem ends on the ray line.
IndexLines two_direction_mesh() {
  IndexLines l;
  l.s_knots = {0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9};
  l.t_knots = {0, 0, 1, 2, 3, 4, 5, 6, 6};
  for (int i = 0; i < 12; ++i)
    if (i != 8) l.s_lines.push_back({i, 0, 8});
  l.s_lines.push_back({8, 2, 3});
  for (int j = 0; j < 9; ++j)
    if (j != 6) l.t_lines.push_back({j, 0, 11});
  l.t_lines.push_back({6, 0, 3});
  l.t_lines.push_back({6, 5, 11});
  return l;
}

struct MeshCase {
  std::string name;
  IndexLines lines;
  int t_junctions = 0;  // expected count: guards that the mesh is the one described
};

std::vector<MeshCase> mesh_cases() {
  return {
      {"TensorGrid",
       full_grid_lines({0, 0, 0.7, 1.5, 2.1, 3.4, 4.0, 4.0}, {-1, -1, 0.2, 1.1, 2.5, 2.5}), 0},
      {"TensorGridDoubleKnot", full_grid_lines({0, 0, 1, 2, 2, 3, 4, 4}, {0, 0, 1, 2, 3, 3}), 0},
      {"TensorGridTripleKnot", full_grid_lines({0, 0, 1, 2, 3, 4, 4}, {0, 0, 1, 2, 2, 2, 3, 4, 4}),
       0},
      {"PartialLine", testing::partial_line_mesh(), 2},
      {"TwoDirections", two_direction_mesh(), 4},
  };
}

std::ostream& operator<<(std::ostream& os, const MeshCase& c) {
  return os << c.name;
}

// The T-spline of the index lines with generic geometry: every control point moved off its knot
// position and lifted, and optionally random weights in [0.5, 2].
TSpline make_tspline(const IndexLines& lines, unsigned seed, bool rational) {
  FaceList fl = face_list_from_index_lines(lines);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15), lift(-1.0, 1.0), weight(0.5, 2.0);
  for (Point3& p : fl.points)
    p = {5.0 + 1.3 * p.x + jitter(rng), -2.0 + 0.8 * p.y + jitter(rng),
         1.0 + std::sin(p.x) * std::cos(0.7 * p.y) + 0.5 * lift(rng)};
  if (rational) {
    fl.weights.clear();
    for (std::size_t i = 0; i < fl.points.size(); ++i) fl.weights.push_back(weight(rng));
  }
  return tspline_from_face_list(fl);
}

double model_size(const TSpline& ts) {
  double m = 0;
  for (const Point3& p : ts.points()) m = std::max(m, norm(p.as_vec()));
  return m;
}

std::vector<double> distinct(const std::vector<double>& v) {
  std::vector<double> d;
  for (double x : v)
    if (d.empty() || x != d.back()) d.push_back(x);
  return d;
}

double min_span(const std::vector<double>& v) {
  const std::vector<double> d = distinct(v);
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < d.size(); ++i) m = std::min(m, d[i] - d[i - 1]);
  return m;
}

// Random points strictly inside the knot cells (every knot of every blending function is an index
// line value, so these are away from all knot lines, including face extensions), `margin` being
// the fraction of the cell kept clear on each side.
std::vector<Param> cell_interior_params(const IndexLines& l, int per_cell, double margin,
                                        unsigned seed) {
  const std::vector<double> s = distinct(l.s_knots), t = distinct(l.t_knots);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(margin, 1.0 - margin);
  std::vector<Param> out;
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    for (std::size_t j = 0; j + 1 < t.size(); ++j)
      for (int k = 0; k < per_cell; ++k)
        out.push_back({s[i] + (s[i + 1] - s[i]) * u(rng), t[j] + (t[j + 1] - t[j]) * u(rng)});
  return out;
}

// Points on knot lines, at their crossings and on the domain boundary.
std::vector<Param> knot_line_params(const IndexLines& l, unsigned seed) {
  const std::vector<double> s = distinct(l.s_knots), t = distinct(l.t_knots);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> us(s.front(), s.back()), ut(t.front(), t.back());
  std::vector<Param> out;
  for (double a : s)
    for (double b : t) out.push_back({a, b});
  for (double a : s)
    for (int k = 0; k < 6; ++k) out.push_back({a, ut(rng)});
  for (double b : t)
    for (int k = 0; k < 6; ++k) out.push_back({us(rng), b});
  return out;
}

std::vector<Param> all_params(const IndexLines& l, unsigned seed) {
  std::vector<Param> p = cell_interior_params(l, 12, 0.0, seed);
  const std::vector<Param> k = knot_line_params(l, seed + 1);
  p.insert(p.end(), k.begin(), k.end());
  return p;
}

bool has_side(const Param& p, const EvalOptions& o, const ParamBox& b) {
  return !(o.s_side == Approach::kFromBelow && p.s == b.s0) &&
         !(o.s_side == Approach::kFromAbove && p.s == b.s1) &&
         !(o.t_side == Approach::kFromBelow && p.t == b.t0) &&
         !(o.t_side == Approach::kFromAbove && p.t == b.t1);
}

std::vector<EvalOptions> all_sides() {
  std::vector<EvalOptions> o;
  for (Approach a : {Approach::kAuto, Approach::kFromBelow, Approach::kFromAbove})
    for (Approach b : {Approach::kAuto, Approach::kFromBelow, Approach::kFromAbove})
      o.push_back({a, b});
  return o;
}

class Properties : public ::testing::TestWithParam<MeshCase> {};

TEST_P(Properties, MeshIsTheOneDescribed) {
  const TSpline ts = make_tspline(GetParam().lines, 1, false);
  int tj = 0;
  for (std::size_t v = 0; v < ts.mesh().n_vertices(); ++v)
    tj += ts.mesh().is_t_junction(VertexId(v)) ? 1 : 0;
  EXPECT_EQ(tj, GetParam().t_junctions);
  const DirectEvaluator ev(ts);
  const std::vector<double> s = distinct(GetParam().lines.s_knots),
                            t = distinct(GetParam().lines.t_knots);
  EXPECT_EQ(ev.bounds().s0, s.front());
  EXPECT_EQ(ev.bounds().s1, s.back());
  EXPECT_EQ(ev.bounds().t0, t.front());
  EXPECT_EQ(ev.bounds().t1, t.back());
}

TEST_P(Properties, PartitionOfUnity) {
  // Standard T-splines (tensor grids; analysis-suitable T-meshes): sum_A B_A == 1, and the sums of
  // the derivatives vanish, which with unit weights are the w-parts of the homogeneous jet.
  const IndexLines& l = GetParam().lines;
  const TSpline ts = make_tspline(l, 2, false);
  const DirectEvaluator ev(ts);
  const double h = std::min(min_span(l.s_knots), min_span(l.t_knots));
  int n = 0;
  for (const Param& p : all_params(l, 3)) {
    SCOPED_TRACE(::testing::Message() << "(s, t) = (" << p.s << ", " << p.t << ")");
    EXPECT_NEAR(ev.basis_sum(p), 1.0, 1e-14);
    for (const EvalOptions& o : all_sides()) {
      if (!has_side(p, o, ev.bounds())) continue;
      double sum = 0;
      for (const auto& [v, b] : ev.basis_at(p, o)) {
        EXPECT_GT(b, 0.0);  // only nonzero functions are reported; B_A >= 0
        sum += b;
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
      const HomogeneousJet j = ev.homogeneous(p, o);
      EXPECT_NEAR(j.d[0].w, 1.0, 1e-14);
      EXPECT_NEAR(j.d[1].w, 0.0, 1e-13 / h);
      EXPECT_NEAR(j.d[2].w, 0.0, 1e-13 / h);
      EXPECT_NEAR(j.d[3].w, 0.0, 1e-13 / (h * h));
      EXPECT_NEAR(j.d[4].w, 0.0, 1e-13 / (h * h));
      EXPECT_NEAR(j.d[5].w, 0.0, 1e-13 / (h * h));
      ++n;
    }
  }
  EXPECT_GT(n, 1000);
}

TEST_P(Properties, RationalBasisSumsToOneAndGivesThePoint) {
  // R_A = w_A B_A / W with W the evaluator's denominator: sum_A R_A == 1 on any mesh, and the
  // point is sum_A R_A P_A.
  const IndexLines& l = GetParam().lines;
  const TSpline ts = make_tspline(l, 4, true);
  const DirectEvaluator ev(ts);
  const double size = model_size(ts);
  for (const Param& p : all_params(l, 5)) {
    SCOPED_TRACE(::testing::Message() << "(s, t) = (" << p.s << ", " << p.t << ")");
    for (const EvalOptions& o : all_sides()) {
      if (!has_side(p, o, ev.bounds())) continue;
      const double W = ev.homogeneous(p, o).d[0].w;
      ASSERT_GT(W, 0.0);
      double sum = 0;
      Vec3 q;
      for (const auto& [v, b] : ev.basis_at(p, o)) {
        const double r = ts.weight(v) * b / W;
        sum += r;
        q += r * ts.point(v).as_vec();
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
      EXPECT_LE(norm(q - ev.point(p, o).as_vec()), 1e-13 * size);
    }
  }
}

// x -> A x + b with a well-conditioned random A.
struct Affine {
  double a[3][3];
  Vec3 b;
  Vec3 linear(const Vec3& v) const {
    return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
            a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
            a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
  }
  Point3 operator()(const Point3& p) const { return Point3() + linear(p.as_vec()) + b; }
  double norm_bound() const {  // Frobenius norm >= operator norm
    double s = 0;
    for (auto& r : a)
      for (double x : r) s += x * x;
    return std::sqrt(s);
  }
};

Affine random_affine(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Affine f;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) f.a[i][k] = (i == k ? 1.5 : 0.0) + 0.5 * u(rng);
  f.b = {20 * u(rng), 20 * u(rng), 20 * u(rng)};
  return f;
}

TEST_P(Properties, AffineInvariance) {
  const IndexLines& l = GetParam().lines;
  for (bool rational : {false, true}) {
    SCOPED_TRACE(rational ? "rational" : "polynomial");
    const TSpline ts = make_tspline(l, 6, rational);
    const Affine f = random_affine(7);
    TSpline moved = ts;
    for (std::size_t v = 0; v < ts.n_control_points(); ++v)
      moved.set_point(VertexId(v), f(ts.point(VertexId(v))));
    const DirectEvaluator ev(ts), ev_moved(moved);
    const double size = model_size(moved);
    const std::vector<Param> params = all_params(l, 8);
    double scale1 = 0, scale2 = 0;
    std::vector<SurfaceDerivatives> d0;
    for (const Param& p : params) {
      d0.push_back(ev.derivatives(p));
      scale1 = std::max({scale1, norm(d0.back().ds), norm(d0.back().dt)});
      scale2 = std::max({scale2, norm(d0.back().dss), norm(d0.back().dst), norm(d0.back().dtt)});
    }
    scale1 *= f.norm_bound();
    scale2 *= f.norm_bound();
    for (std::size_t i = 0; i < params.size(); ++i) {
      const SurfaceDerivatives& d = d0[i];
      const SurfaceDerivatives e = ev_moved.derivatives(params[i]);
      EXPECT_LE(distance(e.p, f(d.p)), 1e-12 * size);
      EXPECT_LE(norm(e.ds - f.linear(d.ds)), 1e-12 * scale1);
      EXPECT_LE(norm(e.dt - f.linear(d.dt)), 1e-12 * scale1);
      EXPECT_LE(norm(e.dss - f.linear(d.dss)), 1e-12 * scale2);
      EXPECT_LE(norm(e.dst - f.linear(d.dst)), 1e-12 * scale2);
      EXPECT_LE(norm(e.dtt - f.linear(d.dtt)), 1e-12 * scale2);
    }
  }
}

// Central difference of a vector function of one parameter.
template <class F>
Vec3 central(F&& f, double h) {
  return (f(h) - f(-h)) / (2 * h);
}

// |exact - FD(h)| against a tolerance derived from the h^2 error law: the truncation error of
// FD(h) is (FD(2h) - FD(h)) / 3 to leading order (we allow 3 times that), plus rounding
// 64 eps S / h where S bounds the rounding scale of the differenced function.
void expect_matches_fd(const Vec3& exact, const Vec3& fd_h, const Vec3& fd_2h, double S, double h,
                       double magnitude, const char* what) {
  const double tol = norm(fd_2h - fd_h) + 64 * kEps * S / h;
  EXPECT_LE(norm(exact - fd_h), tol) << what;
  // The check must be sharp enough to see a wrong derivative: far below its magnitude.
  EXPECT_LT(tol, 1e-6 * magnitude) << what << ": finite differences too inaccurate to test";
}

TEST_P(Properties, DerivativesMatchCentralFiniteDifferences) {
  const IndexLines& l = GetParam().lines;
  const TSpline ts = make_tspline(l, 9, true);
  const DirectEvaluator ev(ts);
  const ParamBox b = ev.bounds();
  const double hs = 1e-5 * b.width(), ht = 1e-5 * b.height();
  const double size = model_size(ts);
  // Rounding of a first derivative scales like size / span (sums of P_A B_A'), of a point like
  // size.
  const double S0 = size, S1 = size / std::min(min_span(l.s_knots), min_span(l.t_knots));
  // The stencils (up to 2h ~ 2e-5 of the domain) stay inside the cells with this margin.
  const std::vector<Param> params = cell_interior_params(l, 4, 0.1, 10);
  double mag1 = 0, mag2 = 0;
  for (const Param& p : params) {
    const SurfaceDerivatives d = ev.derivatives(p);
    mag1 = std::max({mag1, norm(d.ds), norm(d.dt)});
    mag2 = std::max({mag2, norm(d.dss), norm(d.dst), norm(d.dtt)});
  }
  for (const Param& p : params) {
    SCOPED_TRACE(::testing::Message() << "(s, t) = (" << p.s << ", " << p.t << ")");
    const SurfaceDerivatives d = ev.derivatives(p);
    auto P_s = [&](double e) { return ev.point({p.s + e, p.t}).as_vec(); };
    auto P_t = [&](double e) { return ev.point({p.s, p.t + e}).as_vec(); };
    auto Ds_s = [&](double e) { return ev.derivatives({p.s + e, p.t}).ds; };
    auto Ds_t = [&](double e) { return ev.derivatives({p.s, p.t + e}).ds; };
    auto Dt_s = [&](double e) { return ev.derivatives({p.s + e, p.t}).dt; };
    auto Dt_t = [&](double e) { return ev.derivatives({p.s, p.t + e}).dt; };
    expect_matches_fd(d.ds, central(P_s, hs), central(P_s, 2 * hs), S0, hs, mag1, "ds");
    expect_matches_fd(d.dt, central(P_t, ht), central(P_t, 2 * ht), S0, ht, mag1, "dt");
    expect_matches_fd(d.dss, central(Ds_s, hs), central(Ds_s, 2 * hs), S1, hs, mag2, "dss");
    expect_matches_fd(d.dst, central(Ds_t, ht), central(Ds_t, 2 * ht), S1, ht, mag2, "dst from ds");
    expect_matches_fd(d.dst, central(Dt_s, hs), central(Dt_s, 2 * hs), S1, hs, mag2, "dst from dt");
    expect_matches_fd(d.dtt, central(Dt_t, ht), central(Dt_t, 2 * ht), S1, ht, mag2, "dtt");
  }
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}
bool same_bits(const SurfacePoint& a, const SurfacePoint& b) {
  return same_bits(a.p.as_vec(), b.p.as_vec()) && same_bits(a.ds, b.ds) && same_bits(a.dt, b.dt) &&
         same_bits(a.dss, b.dss) && same_bits(a.dst, b.dst) && same_bits(a.dtt, b.dtt) &&
         same_bits(a.normal.as_vec(), b.normal.as_vec()) && same_bits(a.k1, b.k1) &&
         same_bits(a.k2, b.k2) && same_bits(a.gaussian, b.gaussian) && same_bits(a.mean, b.mean) &&
         a.regular == b.regular;
}

TEST_P(Properties, BatchedEvaluationEqualsSingleBitForBit) {
  const IndexLines& l = GetParam().lines;
  const TSpline ts = make_tspline(l, 11, true);
  const DirectEvaluator ev(ts);
  const std::vector<Param> params = all_params(l, 12);
  std::vector<SurfacePoint> out(params.size());
  ev.evaluate(params, out);
  for (std::size_t i = 0; i < params.size(); ++i)
    EXPECT_TRUE(same_bits(out[i], ev.evaluate(params[i])))
        << "parameter " << i << " (" << params[i].s << ", " << params[i].t << ")";
  std::vector<SurfacePoint> too_small(params.size() - 1);
  EXPECT_THROW(ev.evaluate(params, too_small), InvalidInput);
}

TEST_P(Properties, OutsideTheDomainThrows) {
  const TSpline ts = make_tspline(GetParam().lines, 13, false);
  const DirectEvaluator ev(ts);
  const ParamBox b = ev.bounds();
  const double ds = 1e-9 * b.width(), dt = 1e-9 * b.height();
  for (Param p : {Param{b.s0 - ds, b.t0}, Param{b.s1 + ds, b.t1}, Param{b.s0, b.t0 - dt},
                  Param{b.s1, b.t1 + dt}, Param{b.s0 - 1, 0.5 * (b.t0 + b.t1)}}) {
    EXPECT_FALSE(ev.in_domain(p));
    EXPECT_THROW(ev.point(p), InvalidInput);
    EXPECT_THROW(ev.evaluate(p), InvalidInput);
  }
  for (Param p : {Param{b.s0, b.t0}, Param{b.s1, b.t1}, Param{b.s0, b.t1}, Param{b.s1, b.t0}}) {
    EXPECT_TRUE(ev.in_domain(p));
    EXPECT_NO_THROW(ev.point(p));
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, Properties, ::testing::ValuesIn(mesh_cases()),
                         [](const ::testing::TestParamInfo<MeshCase>& i) { return i.param.name; });

}  // namespace
}  // namespace loftsman
