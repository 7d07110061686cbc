#include "loftsman/examples/demo_hull.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "loftsman/eval/evaluator.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/crease.h"
#include "loftsman/ops/refine.h"

namespace loftsman {
namespace {

// Shape of the demo hull: a 12 m motor-yacht-like half hull, starboard side (y >= 0) of the
// centre plane y = 0. x runs forward from the transom, z up from the baseline (keel bottom).
// s runs along the length (transom 0, stem 1), t girthwise (keel 0, sheer 1). Lengths in metres.
constexpr double kLength = 12.0;       // transom to stem head at the sheer
constexpr double kHalfBeam = 2.0;      // maximum half-breadth, at the sheer (beam 4 m)
constexpr double kDraft = 1.2;         // design waterline height above the baseline
constexpr double kSheerHeight = 2.0;   // sheer above the baseline at the transom
constexpr double kSheerSpring = 0.35;  // rise of the sheer from transom to stem head
constexpr double kTransomBeam = 0.9;   // transom half-breadth at the sheer / kHalfBeam
constexpr double kMaxBeamAt = 0.5;     // s of the maximum half-breadth
constexpr double kEntrance = 2.2;      // exponent of the half-breadth forward: higher is fuller
constexpr double kTransomKeel = 0.4;   // keel height above the baseline at the transom
constexpr double kKeelFlatFrom = 0.4;  // s where the aft rise of the keel ends
constexpr double kKeelFlatTo = 0.6;    // s where the forefoot starts to rise
constexpr double kForefoot = 0.6;      // keel height at the foot of the stem
constexpr double kStemRake = 1.6;      // forefoot set back aft of the stem head
constexpr double kStemCurve = 0.4;     // 0: straight raked stem; towards 1: curved aft lower down
constexpr double kRakeReach = 3.0;     // exponent in s: how far aft the stem rake is felt
constexpr double kFullnessAft = 3.0;   // section exponent aft: 2 elliptic, higher boxier
constexpr double kFullnessBow = 1.4;   // section exponent at the stem: lower is more V-shaped
constexpr double kDeadriseAft = 12.0;  // deadrise at the keel aft, degrees
constexpr double kDeadriseBow = 40.0;  // deadrise at the keel at the stem, degrees

static_assert(kDraft > kForefoot && kDraft < kSheerHeight, "the waterline must cut the stem");

double smoothstep(double a, double b, double x) {
  const double u = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

/// Half-breadth at the sheer along the length: full at kMaxBeamAt, zero at the stem.
double sheer_half_breadth(double s) {
  if (s <= kMaxBeamAt) {
    const double u = (kMaxBeamAt - s) / kMaxBeamAt;
    return kHalfBeam * (1 - (1 - kTransomBeam) * u * u);
  }
  const double u = (s - kMaxBeamAt) / (1 - kMaxBeamAt);
  return kHalfBeam * (1 - std::pow(u, kEntrance));
}

/// Keel (profile) height: rises aft to the immersed transom and forward into the forefoot.
double keel_height(double s) {
  double z = 0;
  if (s < kKeelFlatFrom) z += kTransomKeel * std::pow((kKeelFlatFrom - s) / kKeelFlatFrom, 2);
  if (s > kKeelFlatTo) z += kForefoot * std::pow((s - kKeelFlatTo) / (1 - kKeelFlatTo), 2);
  return z;
}

double sheer_height(double s) {
  return kSheerHeight + kSheerSpring * s * s;
}

/// The analytic hull the control points are placed on. Sections are superellipse quarters from
/// the keel (t = 0, y = 0) to the sheer (t = 1, vertical side), V-shaped forward and full aft,
/// with a deadrise that fades out towards the sheer.
Point3 hull_shape(double s, double t) {
  const double n = kFullnessAft + (kFullnessBow - kFullnessAft) * smoothstep(0.35, 1.0, s);
  const double theta = t * std::numbers::pi / 2;
  const double across = std::pow(std::sin(theta), 2 / n);  // 0 at the keel, 1 at the sheer
  // 1 at the keel, 0 at the sheer (exactly: cos(pi / 2) is not 0 in floating point)
  const double down = t >= 1 ? 0.0 : std::pow(std::cos(theta), 2 / n);
  const double y = sheer_half_breadth(s) * across;
  const double deadrise = (kDeadriseAft + (kDeadriseBow - kDeadriseAft) * smoothstep(0.3, 1.0, s)) *
                          std::numbers::pi / 180;
  const double zk = keel_height(s), zs = sheer_height(s);
  const double z = zk + (zs - zk) * (1 - down) + std::tan(deadrise) * y * down;
  // The stem rakes aft towards the forefoot, curving a little; the transom (s = 0) is vertical
  // at x = 0. The keel meets the stem at a forefoot knuckle: it must arrive flatter than the stem
  // leaves, or the surface would fold over at that corner.
  const double setback =
      kStemRake * std::pow(s, kRakeReach) * ((1 - kStemCurve) * down + kStemCurve * down * down);
  const double x = kLength * s - setback;
  return {x, y, z};
}

// The chine: a knuckle along t = kChineT from the transom forward to s = kChineEnd, standing out
// kChineDepth at the transom and fading to nothing at its end; the surface is C0 along it and
// round again about two faces past its end (the disappearing chine of S03 section 5).
constexpr double kChineT = 0.375;
constexpr double kChineEnd = 0.375;
constexpr double kChineDepth = 0.06;

// Deck camber: the usual beam / 50 rise at the centre line, parabolic across.
constexpr double kCamberPerBeam = 1.0 / 50;

}  // namespace

DemoSteps make_demo_steps() {
  // Index lines. Clamped ends: the first and last two lines of each direction share the boundary
  // value (boundary row plus tangency-handle row). Full lines form a coarse grid; the s-lines at
  // 0.6875, 0.8125 and 0.9375 rise from the keel and stop partway up the girth, so the forefoot
  // and the V-shaped forward sections get extra control points through T-junctions without
  // extra rows along the whole hull. Each ends in its own face, whose opposite side has no
  // T-junction, so none faces another across a face (Rule 2 holds).
  IndexLines lines;
  lines.s_knots = {0, 0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.6875, 0.75, 0.8125, 0.875, 0.9375, 1, 1};
  lines.t_knots = {0, 0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1, 1};
  const int ni = static_cast<int>(lines.s_knots.size());
  const int nj = static_cast<int>(lines.t_knots.size());
  struct Partial {
    double s;
    int top;  // t index where the line ends in a T-junction
  };
  const std::array<Partial, 3> partial = {{{0.6875, 4}, {0.8125, 5}, {0.9375, 7}}};
  for (int i = 0; i < ni; ++i) {
    int top = nj - 1;
    for (const Partial& p : partial)
      if (lines.s_knots[i] == p.s) top = p.top;
    lines.s_lines.push_back({i, 0, top});
  }
  for (int j = 0; j < nj; ++j) lines.t_lines.push_back({j, 0, ni - 1});

  std::vector<std::array<int, 2>> ij;
  TSpline ts = tspline_from_face_list(face_list_from_index_lines(lines, &ij));
  DemoSteps steps;
  // The sheer is the last t-line (the one before it, at the same t, holds the tangency handles).
  for (int i = 0; i < ni; ++i)
    for (std::size_t k = 0; k < ij.size(); ++k)
      if (ij[k][0] == i && ij[k][1] == nj - 1) steps.sheer.push_back(VertexId(k));

  // Each control point goes on the analytic hull at its Greville abscissae (the mean of the three
  // middle knots of its local knot vectors), where a spline reproduces linear functions exactly.
  const BigVector<LocalKnots>& knots = ts.local_knots();
  for (std::size_t k = 0; k < ts.n_control_points(); ++k) {
    const LocalKnots& lk = knots[k];
    const double gs = (lk.s[1] + lk.s[2] + lk.s[3]) / 3;
    const double gt = (lk.t[1] + lk.t[2] + lk.t[3]) / 3;
    Point3 p = hull_shape(gs, gt);
    // Keel row and stem column lie in the centre plane exactly, not to rounding.
    if (ij[k][1] == 0 || ij[k][0] == ni - 1) p.y = 0;
    ts.set_point(VertexId(k), p);
  }

  steps.base = ts;

  // The refined bow: a short row at s = 0.96875 between the stem and the last partial line, from
  // below the forefoot to above the waterline, inserted exactly; then its points (and any the
  // rules added) are put on the analytic hull, which the coarser net only approximated there.
  RefineReport rr;
  ts = refine(ts, {KnotLine{true, 0.96875, 0.25, 0.75}}, {.analysis_suitable = true}, &rr);
  steps.refined_exact = ts;
  std::vector<VertexId> fresh = rr.requested;
  fresh.insert(fresh.end(), rr.forced.begin(), rr.forced.end());
  fresh.insert(fresh.end(), rr.for_suitability.begin(), rr.for_suitability.end());
  {
    const BigVector<LocalKnots>& k = ts.local_knots();
    for (VertexId v : fresh) {
      const LocalKnots& lk = k[v.idx()];
      ts.set_point(
          v, hull_shape((lk.s[1] + lk.s[2] + lk.s[3]) / 3, (lk.t[1] + lk.t[2] + lk.t[3]) / 3));
    }
  }
  steps.refined = ts;

  // The disappearing chine: a hard crease along t = kChineT for s in [0, kChineEnd] (exact), then
  // the crease row pushed outward in its section plane (x unchanged, so the transom stays flat),
  // most at the transom and not at all at the chine's end.
  CreaseReport cr;
  const EdgeChain chine{false, kChineT, 0.0, kChineEnd};
  ts = crease(ts, chine, CreaseKind::kHard, &cr);
  steps.creased_exact = ts;
  {
    const DirectEvaluator ev(ts);
    const Parameterization& par = ts.parameterization();
    for (const TangencyHandle& h : tangency_handles(ts, chine)) {
      const Param p = par.param(h.on_surface);
      if (p.s >= kChineEnd || h.toward != Dir::kPlusT) continue;  // each crease point once
      const Normal3 n = ev.evaluate(p).normal;
      const double len = std::hypot(n.y, n.z);
      if (len == 0) continue;
      const double sign = n.y > 0 ? 1.0 : -1.0;  // outward: away from the centre plane
      const double depth = kChineDepth * (1 - p.s / kChineEnd);
      ts.set_point(h.on_surface,
                   ts.point(h.on_surface) + Vec3{0, sign * n.y / len, sign * n.z / len} * depth);
    }
  }
  steps.final_surface = ts;
  return steps;
}

TSpline make_demo_deck(const TSpline& hull, const std::vector<VertexId>& sheer) {
  // A cambered deck on the hull's own sheer: s-lines at the sheer row's knots, so its edge is the
  // same B-spline curve as the hull's edge (the same control points, the same knot vector: the
  // two surfaces meet exactly, watertight), and one cubic Bezier across from the sheer (t = 0) to
  // the centre line (t = 1). Across, y falls linearly and the camber rises as a parabola, both
  // exactly cubic: y rows at 1, 2/3, 1/3, 0 of the half-breadth, camber at 0, 2/3, 1, 1 of its
  // height (the degree-elevated Bernstein coefficients of 2t - t^2).
  const Parameterization& par = hull.parameterization();
  std::vector<double> s_knots;
  for (VertexId v : sheer) s_knots.push_back(par.param(v).s);
  IndexLines lines = full_grid_lines(s_knots, {0, 0, 1, 1});
  std::vector<std::array<int, 2>> ij;
  TSpline deck = tspline_from_face_list(face_list_from_index_lines(lines, &ij));
  constexpr std::array<double, 4> across = {1, 2.0 / 3, 1.0 / 3, 0};
  constexpr std::array<double, 4> camber = {0, 2.0 / 3, 1, 1};
  for (std::size_t k = 0; k < deck.n_control_points(); ++k) {
    const auto [i, j] = ij[k];
    const Point3 p = hull.point(sheer[static_cast<std::size_t>(i)]);
    const double rise = kCamberPerBeam * 2 * p.y;
    deck.set_point(VertexId(k), {p.x, p.y * across[static_cast<std::size_t>(j)],
                                 p.z + rise * camber[static_cast<std::size_t>(j)]});
    deck.set_weight(VertexId(k), hull.weight(sheer[static_cast<std::size_t>(i)]));
  }
  return deck;
}

Model make_demo_model() {
  return make_demo_model(make_demo_steps());
}

Model make_demo_model(const DemoSteps& st) {
  // Built by initialisation, not assignment: g++ 12 at -O3 raises a false -Wrestrict on
  // std::string::operator=(const char*) (GCC bug 105329).
  Model m{
      .name = "Demo motor yacht",
      .units = "m",
      .symmetry = SymmetryPlane::kXZ,
      .metadata =
          {{"source", "loftsman make_demo_model()"},
           {"notes",
            "Half hull, starboard side: 12 m long, 4 m beam, 1.2 m draft, sheer 2 m above "
            "the baseline aft. s runs from the transom (0) to the stem (1), t from the keel "
            "(0) to the sheer (1). T-junctions carry extra detail at the bow below the "
            "waterline; a short refined row sharpens the bow; a hard chine aft fades out "
            "amidships. The cambered deck is built on the hull's sheer row, so the two "
            "surfaces meet exactly."}},
      .surfaces = {},
  };
  m.surfaces.push_back({"hull", st.final_surface});
  m.surfaces.push_back({"deck", make_demo_deck(st.final_surface, st.sheer)});
  return m;
}

}  // namespace loftsman
