#include "loftsman/examples/catamaran.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

// Particulars (metres; x forward, y to port, z up from the keel).
constexpr double kAft = -86.0, kFore = 4.3;          // demihull transom and stem
constexpr double kDeckAft = -88.0, kDeckFore = 6.0;  // the wet deck's ends
constexpr double kHullIn = 10.25, kHullOut = 13.0;   // demihull sides, |y|
constexpr double kDeckEdge = 15.0;                   // the wet deck's outboard edge, |y|
constexpr double kWetDeck = 3.7;                     // wet deck above the keel
constexpr double kDeadrise = 0.25;                   // bottom rise per unit of half-width
constexpr double kBowLength = 18.0;                  // the bow's fine entrance, from the stem aft
constexpr double kForefoot = 2.6;                    // keel height at the stem
constexpr double kTransomRake = 1.0;                 // keel forward of the wet deck at the transom
constexpr double kRakeReach = 4.0;                   // length over which the rake fades out
constexpr int kLengthSpans = 16, kHullSpans = 4, kTunnelSpans = 4;

// Clamped cubic knots through the given lines, and the Greville abscissae of their points.
std::vector<double> clamped(const std::vector<double>& lines) {
  std::vector<double> k{lines.front(), lines.front(), lines.front()};
  k.insert(k.end(), lines.begin(), lines.end());
  k.insert(k.end(), {lines.back(), lines.back(), lines.back()});
  return k;
}
std::vector<double> greville(const std::vector<double>& k) {
  std::vector<double> g;
  for (std::size_t i = 0; i + 4 < k.size(); ++i) g.push_back((k[i + 1] + k[i + 2] + k[i + 3]) / 3);
  return g;
}
std::vector<double> spans(double a, double b, int n) {
  std::vector<double> out;
  for (int i = 1; i <= n; ++i) out.push_back(a + (b - a) * i / n);
  return out;
}

double smoothstep(double a, double b, double x) {
  const double u = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// Moves a control point of the box-sectioned demihull (below the wet deck, within a demihull's
// width) into the hull: V bottom, bilges drawn in, and a fine bow whose keel rises to the stem.
Point3 shaped(const Point3& p) {
  const double side = p.y < 0 ? -1.0 : 1.0, y = std::abs(p.y);
  const double centre = 0.5 * (kHullIn + kHullOut), half = 0.5 * (kHullOut - kHullIn);
  if (p.z >= kWetDeck - 1e-9 || y < kHullIn - 1e-9 || y > kHullOut + 1e-9) return p;
  const double eta = (y - centre) / half;            // -1 inboard, +1 outboard
  const double depth = (kWetDeck - p.z) / kWetDeck;  // 0 at the wet deck, 1 at the keel
  const double bow =
      smoothstep(kFore - kBowLength, kFore, p.x);  // 0 aft of the entrance, 1 at the stem
  // Width: the bilge drawn in towards the keel, the whole section narrowed towards the stem.
  const double width = (1 - 0.35 * depth * depth) * (1 - 0.85 * bow);
  // Keel: a V bottom rising with the deadrise, the forefoot rising to the stem.
  const double keel = kForefoot * bow * bow;
  const double z = kWetDeck - depth * (kWetDeck - keel) +
                   (depth > 0.999 ? kDeadrise * half * std::abs(eta) : 0.0);
  // A raked transom: the bottom set forward of the wet deck, fading out over kRakeReach (so the
  // transom is not a plane of constant x, which station 0 would cut along its whole face).
  const double rake = kTransomRake * depth * std::max(0.0, 1 - (p.x - kAft) / kRakeReach);
  return {p.x + rake, side * (centre + eta * half * width), z};
}

}  // namespace

// Knot lines from a to b in n equal spans, with three more at kGrid on each side of every line
// in `edges` (the demihulls' outlines): the grid the star points at the outlines' corners need,
// drawn into the wet deck along its whole length and breadth, so the extrusion refines nothing
// and the hull's sections are alike from end to end.
constexpr double kGrid = 0.12;
std::vector<double> lines(const std::vector<double>& base, const std::vector<double>& edges) {
  std::vector<double> out = base;
  for (double e : edges)
    for (int j = -3; j <= 3; ++j)
      if (j != 0) out.push_back(e + j * kGrid);
  std::sort(out.begin(), out.end());
  std::vector<double> kept;  // drop base lines that crowd a grid line
  for (double x : out)
    if (kept.empty() || x - kept.back() > 0.5 * kGrid)
      kept.push_back(x);
    else if (std::find(edges.begin(), edges.end(), x) != edges.end())
      kept.back() = x;
  return kept;
}

CatamaranSteps make_catamaran_steps() {
  // The wet deck: knot lines at the demihulls' ends and sides, x = s and y = t.
  std::vector<double> bx{kDeckAft, kAft};
  for (double x : spans(kAft, kFore, kLengthSpans)) bx.push_back(x);
  bx.push_back(kDeckFore);
  std::vector<double> by{-kDeckEdge, -kHullOut};
  for (double y : spans(-kHullOut, -kHullIn, kHullSpans)) by.push_back(y);
  for (double y : spans(-kHullIn, kHullIn, kTunnelSpans)) by.push_back(y);
  for (double y : spans(kHullIn, kHullOut, kHullSpans)) by.push_back(y);
  by.push_back(kDeckEdge);
  const std::vector<double> xs = lines(bx, {kAft, kFore});
  const std::vector<double> ys = lines(by, {-kHullOut, -kHullIn, kHullIn, kHullOut});
  TensorGrid g;
  g.u_knots = clamped(xs);
  g.v_knots = clamped(ys);
  const std::vector<double> gx = greville(g.u_knots), gy = greville(g.v_knots);
  g.nu = static_cast<int>(gx.size());
  g.nv = static_cast<int>(gy.size());
  for (double y : gy)
    for (double x : gx) g.points.push_back({x, y, kWetDeck});
  CatamaranSteps st;
  st.sheet = tspline_from_tensor_grid(g);

  // The demihulls: the faces over them, extruded down to the keel in one edit.
  const Parameterization& p = st.sheet.parameterization();
  ExtrudeOptions o;
  for (std::size_t f = 0; f < st.sheet.mesh().n_faces(); ++f) {
    const ParamBox& b = p.face_box[f];
    const double mid_y = std::abs(0.5 * (b.t0 + b.t1)), mid_x = 0.5 * (b.s0 + b.s1);
    if (p.face_in_domain[f] && mid_x > kAft && mid_x < kFore && mid_y > kHullIn && mid_y < kHullOut)
      o.faces.push_back(FaceId(f));
  }
  o.by = Vec3{0, 0, -kWetDeck};
  st.extruded = extrude(st.sheet, o, &st.extrusion);
  st.final_surface = st.extruded;
  for (std::size_t v = 0; v < st.final_surface.n_control_points(); ++v)
    st.final_surface.set_point(VertexId(v), shaped(st.final_surface.point(VertexId(v))));
  return st;
}

Model make_catamaran_model() {
  return make_catamaran_model(make_catamaran_steps());
}

Model make_catamaran_model(const CatamaranSteps& steps) {
  Model m{
      .name = "Demo catamaran",
      .units = "m",
      .symmetry = SymmetryPlane::kNone,
      .metadata = {{"source", "loftsman make_catamaran_model()"},
                   {"notes",
                    "Two demihulls and the wet deck as one T-spline surface: a sheet for the wet "
                    "deck, the demihulls extruded down from it in one edit (16 star points where "
                    "their outlines turn), their control points then moved into V-bottomed "
                    "sections with a fine bow. Particulars after the Catamaran offsets in "
                    "shared/data/offsets: 90 m long, demihulls 2.75 m wide about y = +-11.6 m, "
                    "wet deck 3.7 m above the keel."}},
      .surfaces = {},
  };
  m.surfaces.push_back({"catamaran", steps.final_surface});
  return m;
}

}  // namespace loftsman
