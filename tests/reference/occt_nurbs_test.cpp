// S03 section 3: a T-mesh that is a full grid is a NURBS surface. The T-spline built by
// tspline_from_tensor_grid must evaluate (point, first and second derivatives, normal, curvatures)
// like OpenCASCADE's Geom_BSplineSurface made from the same poles, weights and knots.

#include <gtest/gtest.h>

#include <GeomLProp_SLProps.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

// -- building the test nets ------------------------------------------------------------------

// n + 4 knots from `start` and the consecutive spans (n - 3 of them clamped, n + 3 unclamped);
// clamped vectors get 4-fold end knots.
std::vector<double> knot_vector(const std::vector<double>& spans, double start, bool clamped) {
  std::vector<double> k;
  double x = start;
  if (clamped) k.insert(k.end(), 3, x);
  k.push_back(x);
  for (double d : spans) {
    x += d;
    k.push_back(x);
  }
  if (clamped) k.insert(k.end(), 3, x);
  return k;
}

struct NetCase {
  std::string name;
  int nu = 4, nv = 4;
  bool clamped = true;
  bool uniform = true;
  bool rational = false;
  // Interior knots (0-based positions into the final knot vectors) repeated to this multiplicity.
  int u_repeat_at = -1, u_repeat_mult = 1;
  int v_repeat_at = -1, v_repeat_mult = 1;
  unsigned seed = 1;
};

std::ostream& operator<<(std::ostream& os, const NetCase& c) {
  return os << c.name;
}

// Spans for n control points; repeated knots are made by zero spans, so the count stays n + 4.
std::vector<double> spans_for(int n, bool clamped, bool uniform, int repeat_at, int mult,
                              std::mt19937_64& rng) {
  const int count = clamped ? n - 3 : n + 3;
  std::uniform_real_distribution<double> gap(0.4, 1.6);
  std::vector<double> spans(static_cast<std::size_t>(count));
  for (double& d : spans) d = uniform ? 1.0 : gap(rng);
  // Knot index repeat_at gets multiplicity `mult`: the spans after it become 0.
  if (repeat_at >= 0) {
    const int first_span = repeat_at - (clamped ? 3 : 0);  // from knot repeat_at to repeat_at + 1
    for (int m = 1; m < mult; ++m) spans[static_cast<std::size_t>(first_span + m - 1)] = 0.0;
  }
  return spans;
}

TensorGrid make_grid(const NetCase& c) {
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), height(-1.5, 1.5), weight(0.5, 2.0);
  TensorGrid g;
  g.nu = c.nu;
  g.nv = c.nv;
  g.u_knots =
      knot_vector(spans_for(c.nu, c.clamped, c.uniform, c.u_repeat_at, c.u_repeat_mult, rng),
                  c.uniform ? 0.0 : -0.7, c.clamped);
  g.v_knots =
      knot_vector(spans_for(c.nv, c.clamped, c.uniform, c.v_repeat_at, c.v_repeat_mult, rng),
                  c.uniform ? 0.0 : 2.3, c.clamped);
  // A wavy sheet away from the origin, so that "relative to model size" is not "relative to 1".
  for (int j = 0; j < c.nv; ++j)
    for (int i = 0; i < c.nu; ++i)
      g.points.push_back({12.0 + 1.1 * i + jitter(rng), -4.0 + 0.9 * j + jitter(rng),
                          3.0 + std::sin(0.8 * i) * std::cos(0.6 * j) + height(rng)});
  if (c.rational)
    for (int k = 0; k < c.nu * c.nv; ++k) g.weights.push_back(weight(rng));
  return g;
}

// OCCT wants distinct knots with multiplicities, 1-based arrays, u as the first pole index.
void distinct_knots(const std::vector<double>& flat, TColStd_Array1OfReal*& knots,
                    TColStd_Array1OfInteger*& mults) {
  std::vector<double> k;
  std::vector<int> m;
  for (double x : flat) {
    if (!k.empty() && x == k.back()) {
      ++m.back();
    } else {
      k.push_back(x);
      m.push_back(1);
    }
  }
  knots = new TColStd_Array1OfReal(1, static_cast<int>(k.size()));
  mults = new TColStd_Array1OfInteger(1, static_cast<int>(k.size()));
  for (std::size_t i = 0; i < k.size(); ++i) {
    knots->SetValue(static_cast<int>(i) + 1, k[i]);
    mults->SetValue(static_cast<int>(i) + 1, m[i]);
  }
}

Handle(Geom_BSplineSurface) to_occt(const TensorGrid& g) {
  TColgp_Array2OfPnt poles(1, g.nu, 1, g.nv);
  TColStd_Array2OfReal weights(1, g.nu, 1, g.nv);
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const Point3& p = g.points[static_cast<std::size_t>(i + g.nu * j)];
      poles.SetValue(i + 1, j + 1, gp_Pnt(p.x, p.y, p.z));
      weights.SetValue(i + 1, j + 1,
                       g.weights.empty() ? 1.0 : g.weights[static_cast<std::size_t>(i + g.nu * j)]);
    }
  TColStd_Array1OfReal *uk = nullptr, *vk = nullptr;
  TColStd_Array1OfInteger *um = nullptr, *vm = nullptr;
  distinct_knots(g.u_knots, uk, um);
  distinct_knots(g.v_knots, vk, vm);
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, weights, *uk, *vk, *um, *vm, 3, 3);
  delete uk;
  delete vk;
  delete um;
  delete vm;
  return s;
}

double model_size(const TensorGrid& g) {
  double m = 0;
  for (const Point3& p : g.points) m = std::max(m, norm(p.as_vec()));
  return m;
}

std::string fmt_e(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

Vec3 vec(const gp_Vec& v) {
  return {v.X(), v.Y(), v.Z()};
}
Vec3 vec(const gp_Pnt& p) {
  return {p.X(), p.Y(), p.Z()};
}

// The NURBS domain [u_3, u_n] x [v_3, v_m] (0-based): where all four cubic pieces are present.
ParamBox nurbs_domain(const TensorGrid& g) {
  return {g.u_knots[3], g.u_knots[static_cast<std::size_t>(g.nu)], g.v_knots[3],
          g.v_knots[static_cast<std::size_t>(g.nv)]};
}

std::vector<Param> random_params(const ParamBox& d, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Param> out;
  for (int i = 0; i < n; ++i)
    out.push_back({d.s0 + d.width() * u(rng), d.t0 + d.height() * u(rng)});
  return out;
}

// Every knot value inside the domain, crossed with each other and with random values: points on
// knot lines, at knot-line crossings and on the domain's edges and corners.
std::vector<Param> knot_line_params(const TensorGrid& g, unsigned seed) {
  const ParamBox d = nurbs_domain(g);
  std::vector<double> us, vs;
  for (double x : g.u_knots)
    if (x >= d.s0 && x <= d.s1 && (us.empty() || x != us.back())) us.push_back(x);
  for (double x : g.v_knots)
    if (x >= d.t0 && x <= d.t1 && (vs.empty() || x != vs.back())) vs.push_back(x);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Param> out;
  for (double a : us)
    for (double b : vs) out.push_back({a, b});
  for (double a : us)
    for (int k = 0; k < 5; ++k) out.push_back({a, d.t0 + d.height() * u(rng)});
  for (double b : vs)
    for (int k = 0; k < 5; ++k) out.push_back({d.s0 + d.width() * u(rng), b});
  return out;
}

// True if the surface exists on the requested side of x in [lo, hi].
bool has_side(double x, Approach a, double lo, double hi) {
  return !(a == Approach::kFromBelow && x == lo) && !(a == Approach::kFromAbove && x == hi);
}

bool has_multiple_interior_knot(const NetCase& c) {
  return c.u_repeat_mult > 1 || c.v_repeat_mult > 1;
}

// -- the comparison ----------------------------------------------------------------------------

class OcctNurbs : public testing::TestWithParam<NetCase> {
 protected:
  void SetUp() override {
    grid_ = make_grid(GetParam());
    ts_ = tspline_from_tensor_grid(grid_);
    occt_ = to_occt(grid_);
    ev_ = std::make_unique<DirectEvaluator>(ts_);
    size_ = model_size(grid_);
  }

  TensorGrid grid_;
  TSpline ts_;
  Handle(Geom_BSplineSurface) occt_;
  std::unique_ptr<DirectEvaluator> ev_;
  double size_ = 1;
};

TEST_P(OcctNurbs, SameDomainAsOcct) {
  double u0, u1, v0, v1;
  occt_->Bounds(u0, u1, v0, v1);
  const ParamBox d = nurbs_domain(grid_);
  ASSERT_EQ(u0, d.s0);
  ASSERT_EQ(u1, d.s1);
  ASSERT_EQ(v0, d.t0);
  ASSERT_EQ(v1, d.t1);
  // Clamped or not, the T-spline's domain is the NURBS's: an unclamped boundary's outer face row
  // (a floating margin with nonzero phantom intervals) is not part of it.
  const ParamBox b = ev_->bounds();
  EXPECT_EQ(b.s0, d.s0);
  EXPECT_EQ(b.s1, d.s1);
  EXPECT_EQ(b.t0, d.t0);
  EXPECT_EQ(b.t1, d.t1);
  for (const Param& p : random_params(d, 50, 3)) EXPECT_TRUE(ev_->in_domain(p));
}

TEST_P(OcctNurbs, PointAndDerivativesAtRandomParameters) {
  const std::vector<Param> params = random_params(nurbs_domain(grid_), 1000, GetParam().seed + 100);
  struct Ref {
    Vec3 p, ds, dt, dss, dst, dtt;
  };
  std::vector<Ref> refs;
  double scale1 = 0, scale2 = 0;
  for (const Param& q : params) {
    gp_Pnt p;
    gp_Vec du, dv, duu, dvv, duv;
    occt_->D2(q.s, q.t, p, du, dv, duu, dvv, duv);
    refs.push_back({vec(p), vec(du), vec(dv), vec(duu), vec(duv), vec(dvv)});
    scale1 = std::max({scale1, norm(vec(du)), norm(vec(dv))});
    scale2 = std::max({scale2, norm(vec(duu)), norm(vec(duv)), norm(vec(dvv))});
  }
  ASSERT_GT(scale1, 0);
  ASSERT_GT(scale2, 0);
  double e0 = 0, e1 = 0, e2 = 0;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const SurfaceDerivatives d = ev_->derivatives(params[i]);
    const Ref& r = refs[i];
    e0 = std::max(e0, norm(d.p.as_vec() - r.p));
    e1 = std::max({e1, norm(d.ds - r.ds), norm(d.dt - r.dt)});
    e2 = std::max({e2, norm(d.dss - r.dss), norm(d.dst - r.dst), norm(d.dtt - r.dtt)});
    // D0 and D1 of OCCT agree with its D2 (guards the reference call itself).
    gp_Pnt p;
    gp_Vec du, dv;
    occt_->D1(params[i].s, params[i].t, p, du, dv);
    ASSERT_LE(norm(vec(p) - r.p), 1e-13 * size_);
    ASSERT_LE(norm(vec(du) - r.ds), 1e-13 * scale1);
    ASSERT_LE(norm(vec(occt_->Value(params[i].s, params[i].t)) - r.p), 1e-13 * size_);
  }
  RecordProperty("relative_error_point", fmt_e(e0 / size_));
  RecordProperty("relative_error_d1", fmt_e(e1 / scale1));
  RecordProperty("relative_error_d2", fmt_e(e2 / scale2));
  EXPECT_LE(e0, 1e-12 * size_) << "point, max error " << e0 << " model size " << size_;
  EXPECT_LE(e1, 1e-12 * scale1) << "first derivatives, max error " << e1 << " scale " << scale1;
  EXPECT_LE(e2, 1e-12 * scale2) << "second derivatives, max error " << e2 << " scale " << scale2;
}

TEST_P(OcctNurbs, PointOnKnotLinesAndDomainEdges) {
  // Position is continuous everywhere, so any one-sided choice must give OCCT's point; where
  // every knot is simple the surface is C2 and the derivatives must agree as well.
  const bool c2 = !has_multiple_interior_knot(GetParam());
  double scale1 = 0, scale2 = 0;
  const std::vector<Param> params = knot_line_params(grid_, GetParam().seed + 7);
  std::vector<std::array<Vec3, 6>> refs;
  const ParamBox b = ev_->bounds();
  for (const Param& q : params) {
    gp_Pnt p;
    gp_Vec du, dv, duu, dvv, duv;
    occt_->D2(q.s, q.t, p, du, dv, duu, dvv, duv);
    refs.push_back({vec(p), vec(du), vec(dv), vec(duu), vec(duv), vec(dvv)});
    scale1 = std::max({scale1, norm(vec(du)), norm(vec(dv))});
    scale2 = std::max({scale2, norm(vec(duu)), norm(vec(duv)), norm(vec(dvv))});
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "(s, t) = (" << params[i].s << ", " << params[i].t << ")");
    const auto& r = refs[i];
    for (Approach as : {Approach::kAuto, Approach::kFromBelow, Approach::kFromAbove})
      for (Approach at : {Approach::kAuto, Approach::kFromBelow, Approach::kFromAbove}) {
        // A one-sided limit from outside the domain does not exist (the evaluator throws there).
        if (!has_side(params[i].s, as, b.s0, b.s1) || !has_side(params[i].t, at, b.t0, b.t1))
          continue;
        const SurfaceDerivatives d = ev_->derivatives(params[i], {as, at});
        EXPECT_LE(norm(d.p.as_vec() - r[0]), 1e-12 * size_);
        if (!c2) continue;
        EXPECT_LE(norm(d.ds - r[1]), 1e-12 * scale1);
        EXPECT_LE(norm(d.dt - r[2]), 1e-12 * scale1);
        EXPECT_LE(norm(d.dss - r[3]), 1e-12 * scale2);
        EXPECT_LE(norm(d.dst - r[4]), 1e-12 * scale2);
        EXPECT_LE(norm(d.dtt - r[5]), 1e-12 * scale2);
      }
  }
}

TEST_P(OcctNurbs, NormalAndCurvaturesMatchGeomLProp) {
  const std::vector<Param> params = random_params(nurbs_domain(grid_), 1000, GetParam().seed + 200);
  int compared = 0;
  for (const Param& q : params) {
    GeomLProp_SLProps props(occt_, q.s, q.t, 2, 1e-12);
    ASSERT_TRUE(props.IsNormalDefined());
    if (!props.IsCurvatureDefined()) continue;
    const SurfacePoint sp = ev_->evaluate(q);
    ASSERT_TRUE(sp.regular);
    SCOPED_TRACE(testing::Message() << "(s, t) = (" << q.s << ", " << q.t << ")");
    const gp_Dir& n = props.Normal();
    EXPECT_LE(norm(sp.normal.as_vec() - Vec3(n.X(), n.Y(), n.Z())), 1e-12);
    const double kmax = props.MaxCurvature(), kmin = props.MinCurvature();
    const double kscale = std::max(std::abs(kmax), std::abs(kmin));
    ASSERT_GT(kscale, 0);
    EXPECT_NEAR(sp.k1, kmax, 1e-9 * kscale);
    EXPECT_NEAR(sp.k2, kmin, 1e-9 * kscale);
    EXPECT_NEAR(sp.mean, props.MeanCurvature(), 1e-9 * kscale);
    EXPECT_NEAR(sp.gaussian, props.GaussianCurvature(), 1e-9 * kscale * kscale);
    ++compared;
  }
  // GeomLProp declines only at (numerically) umbilic points; a random wavy sheet has none.
  EXPECT_EQ(compared, static_cast<int>(params.size()));
}

NetCase net(std::string name, int nu, int nv) {
  NetCase c;
  c.name = std::move(name);
  c.nu = nu;
  c.nv = nv;
  return c;
}

std::vector<NetCase> cases() {
  std::vector<NetCase> v;
  NetCase c;
  c = net("BezierUniform4x4", 4, 4);
  v.push_back(c);
  c = net("BezierRational4x4", 4, 4);
  c.rational = true;
  c.seed = 2;
  v.push_back(c);
  c = net("ClampedUniform9x7", 9, 7);
  c.seed = 3;
  v.push_back(c);
  c = net("ClampedNonuniform9x7", 9, 7);
  c.uniform = false;
  c.seed = 4;
  v.push_back(c);
  c = net("ClampedNonuniformRational9x7", 9, 7);
  c.uniform = false;
  c.rational = true;
  c.seed = 5;
  v.push_back(c);
  // Clamped 9 points: knots 0..12, interior knots at indices 4..8.
  c = net("DoubleKnotU_TripleKnotV", 9, 7);
  c.uniform = false;
  c.u_repeat_at = 5;
  c.u_repeat_mult = 2;
  c.v_repeat_at = 4;
  c.v_repeat_mult = 3;
  c.seed = 6;
  v.push_back(c);
  c = net("TripleKnotU_DoubleKnotV_Rational", 9, 7);
  c.uniform = false;
  c.rational = true;
  c.u_repeat_at = 5;
  c.u_repeat_mult = 3;
  c.v_repeat_at = 5;
  c.v_repeat_mult = 2;
  c.seed = 7;
  v.push_back(c);
  c = net("UnclampedUniform4x4", 4, 4);
  c.clamped = false;
  c.seed = 8;
  v.push_back(c);
  c = net("UnclampedUniform9x7", 9, 7);
  c.clamped = false;
  c.seed = 9;
  v.push_back(c);
  c = net("UnclampedNonuniformRational9x7", 9, 7);
  c.clamped = false;
  c.uniform = false;
  c.rational = true;
  c.seed = 10;
  v.push_back(c);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Nets, OcctNurbs, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<NetCase>& i) { return i.param.name; });

TEST(OcctNurbsSetup, CasesHaveTheIntendedKnotVectors) {
  // Guards the generators: sizes, clamping and the interior multiplicities actually built.
  for (const NetCase& c : cases()) {
    SCOPED_TRACE(c.name);
    const TensorGrid g = make_grid(c);
    ASSERT_EQ(g.u_knots.size(), static_cast<std::size_t>(c.nu + 4));
    ASSERT_EQ(g.v_knots.size(), static_cast<std::size_t>(c.nv + 4));
    ASSERT_TRUE(std::is_sorted(g.u_knots.begin(), g.u_knots.end()));
    ASSERT_TRUE(std::is_sorted(g.v_knots.begin(), g.v_knots.end()));
    auto max_interior_mult = [](const std::vector<double>& k) {
      int best = 1;
      for (std::size_t i = 4; i + 4 < k.size(); ++i) {
        int m = 1;
        while (i + m + 4 <= k.size() && k[i + m] == k[i]) ++m;
        best = std::max(best, m);
      }
      return best;
    };
    EXPECT_EQ(max_interior_mult(g.u_knots), c.u_repeat_mult);
    EXPECT_EQ(max_interior_mult(g.v_knots), c.v_repeat_mult);
    EXPECT_EQ(g.u_knots[0] == g.u_knots[3], c.clamped);
    const Handle(Geom_BSplineSurface) s = to_occt(g);
    EXPECT_EQ(s->IsURational(), c.rational);
  }
}

}  // namespace
}  // namespace loftsman
