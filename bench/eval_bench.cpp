// Evaluation (Bezier cache and direct) against OpenCASCADE's Geom_BSplineSurface on the same
// bicubic surface (points with normals, one core), extraction time of a large T-mesh, and the cost
// of a control-point move on a small and a large mesh. Ratios are printed after the runs.

#include <benchmark/benchmark.h>

#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/knots/builders.h"

using namespace loftsman;

namespace {

constexpr int kN = 32;  // control points per direction of the comparison surface

TensorGrid make_grid(int n) {
  TensorGrid g;
  g.nu = g.nv = n;
  for (int i = 0; i < n + 4; ++i) {
    const double k = std::clamp(i - 3, 0, n - 3);
    g.u_knots.push_back(k);
    g.v_knots.push_back(k);
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      g.points.push_back({1.0 * i, 1.0 * j, std::sin(0.3 * i) * std::cos(0.2 * j)});
  return g;
}

opencascade::handle<Geom_BSplineSurface> make_occt(const TensorGrid& g) {
  TColgp_Array2OfPnt poles(1, g.nu, 1, g.nv);
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const Point3& p = g.points[i + g.nu * j];
      poles(i + 1, j + 1) = gp_Pnt(p.x, p.y, p.z);
    }
  const int nk = g.nu - 2;
  TColStd_Array1OfReal knots(1, nk);
  TColStd_Array1OfInteger mults(1, nk);
  for (int i = 0; i < nk; ++i) {
    knots(i + 1) = i;
    mults(i + 1) = (i == 0 || i == nk - 1) ? 4 : 1;
  }
  return new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
}

std::vector<Param> scattered(int n, double hi) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, hi);
  std::vector<Param> ps(n);
  for (auto& p : ps) p = {u(rng), u(rng)};
  return ps;
}

std::vector<double> grid_values(int n, double hi) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = hi * i / (n - 1);
  return v;
}

struct Fixture {
  TensorGrid grid = make_grid(kN);
  TSpline ts = tspline_from_tensor_grid(grid);
  BezierMesh bm{ts};
  opencascade::handle<Geom_BSplineSurface> occt = make_occt(grid);
  std::vector<Param> params = scattered(1 << 14, kN - 3);
  std::vector<double> gv = grid_values(256, kN - 3);
};
Fixture& fx() {
  static Fixture f;
  return f;
}

PointNormal occt_point_normal(const Geom_BSplineSurface& s, double u, double v) {
  gp_Pnt p;
  gp_Vec du, dv;
  s.D1(u, v, p, du, dv);
  gp_Vec n = du.Crossed(dv);
  const double l = n.Magnitude();
  PointNormal out{{p.X(), p.Y(), p.Z()}, {}};
  if (l > 0) out.n = Normal3(n.X() / l, n.Y() / l, n.Z() / l);
  return out;
}

void BM_Scattered_Loftsman(benchmark::State& st) {
  SurfaceEvaluator ev(fx().bm);
  std::vector<PointNormal> out(fx().params.size());
  for (auto _ : st) {
    ev.point_normal(fx().params, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(out.size()));
}
void BM_Scattered_OCCT(benchmark::State& st) {
  std::vector<PointNormal> out(fx().params.size());
  for (auto _ : st) {
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = occt_point_normal(*fx().occt, fx().params[i].s, fx().params[i].t);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(out.size()));
}
// The reference path: direct evaluation from the blending functions (with curvature).
void BM_Direct_PointNormal(benchmark::State& st) {
  DirectEvaluator ev(fx().ts);
  for (auto _ : st)
    for (const Param& p : fx().params) benchmark::DoNotOptimize(ev.evaluate(p).normal);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(fx().params.size()));
}

void BM_Grid_Loftsman(benchmark::State& st) {
  SurfaceEvaluator ev(fx().bm);
  const auto& g = fx().gv;
  std::vector<PointNormal> out(g.size() * g.size());
  for (auto _ : st) {
    ev.point_normal_grid(g, g, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(out.size()));
}
void BM_Grid_OCCT(benchmark::State& st) {
  const auto& g = fx().gv;
  std::vector<PointNormal> out(g.size() * g.size());
  for (auto _ : st) {
    // Row by row, so OpenCASCADE's span cache is reused along each row.
    for (std::size_t j = 0; j < g.size(); ++j)
      for (std::size_t i = 0; i < g.size(); ++i)
        out[i + g.size() * j] = occt_point_normal(*fx().occt, g[i], g[j]);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(out.size()));
}

// A large T-mesh: an n x n clamped grid of index lines in which every fourth interior s-line
// stops at mid-height, so there are n/4 T-junctions per stopped line.
TSpline big_tmesh(int n) {
  IndexLines L;
  for (int i = 0; i < n; ++i) {
    const double k = std::clamp(i - 1, 0, n - 3);
    L.s_knots.push_back(k);
    L.t_knots.push_back(k);
  }
  for (int i = 0; i < n; ++i) {
    const bool stop = i > 2 && i < n - 3 && i % 4 == 0;
    L.s_lines.push_back({i, 0, stop ? n / 2 : n - 1});
  }
  for (int j = 0; j < n; ++j) L.t_lines.push_back({j, 0, n - 1});
  FaceList fl = face_list_from_index_lines(L);
  for (auto& p : fl.points) p.z = std::sin(0.01 * p.x) * std::cos(0.013 * p.y);
  return tspline_from_face_list(fl);
}

std::map<int, std::unique_ptr<TSpline>>& big() {
  static std::map<int, std::unique_ptr<TSpline>> m;
  return m;
}
const TSpline& big_at(int n) {
  auto& p = big()[n];
  if (!p) {
    p = std::make_unique<TSpline>(big_tmesh(n));
    p->local_knots();  // Rule-1 knot vectors, reported separately below
  }
  return *p;
}

void BM_Extract(benchmark::State& st) {
  const TSpline& ts = big_at(static_cast<int>(st.range(0)));
  // One untimed construction first: in a fresh process on a virtual machine, the first touch of
  // guest memory (about 700 MB here for 1000 x 1000) costs as much again as the extraction; an
  // editor pays it once per session, not per rebuild. docs/performance.md gives both figures.
  {
    BezierMesh warm(ts);
    benchmark::DoNotOptimize(warm.n_elements());
  }
  for (auto _ : st) {
    BezierMesh bm(ts);
    benchmark::DoNotOptimize(bm.n_elements());
  }
  st.counters["control_points"] = static_cast<double>(ts.n_control_points());
}
void BM_KnotVectors(benchmark::State& st) {
  const TSpline& base = big_at(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    TSpline fresh(base.mesh(), base.knots(), base.points(), base.weights());
    benchmark::DoNotOptimize(fresh.local_knots().size());
  }
}
void BM_MovePoint(benchmark::State& st) {
  TSpline ts = big_at(static_cast<int>(st.range(0)));
  BezierMesh bm(ts);
  const VertexId v(ts.n_control_points() / 2 + 7);
  double dz = 0;
  for (auto _ : st) {
    dz += 1e-3;
    ts.set_point(v, ts.point(v) + Vec3(0, 0, dz));
    benchmark::DoNotOptimize(bm.update_points(ts, std::span(&v, 1)));
  }
}

BENCHMARK(BM_Scattered_Loftsman)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scattered_OCCT)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Direct_PointNormal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grid_Loftsman)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grid_OCCT)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnotVectors)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Extract)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_MovePoint)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
