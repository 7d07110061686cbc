#include "loftsman/examples/watercraft.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "loftsman/core/errors.h"
#include "loftsman/knots/builders.h"
#include "loftsman/ops/refine.h"

namespace loftsman {
namespace {

// Particulars (metres; x forward from the transom's foot, y to port, z up from the keel).
constexpr double kLength = 3.2;
constexpr double kHalfBeam = 0.6;
constexpr double kStemHalfWidth = 0.05;
constexpr double kDeadrise = 0.42;  // bottom rise per unit of half-breadth (about 23 degrees)
constexpr double kForefoot = 0.38;  // keel rise at the stem
constexpr double kDeckAft = 0.74, kDeckFore = 0.86, kCrown = 0.05;
constexpr double kTransomRake = 0.14;  // the transom's top forward of its foot
constexpr double kStemRake = 0.45;     // the stem's foot aft of its head
constexpr double kSeatHeight = 0.22;
// The seat's outline on the deck, in the deck's knot coordinates (s along, t across), and the
// knot interval of the grid drawn round its corners.
constexpr double kSeatAft = 2, kSeatFore = 5, kSeatStarboard = 2, kSeatPort = 4;
constexpr double kSeatGrid = 0.125;

// Spans of the box's three axes: length (u), breadth (v), depth (w).
constexpr std::array<int, 3> kSpans{8, 6, 3};

double smoothstep(double a, double b, double x) {
  const double u = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// The hull point of box coordinates u (0 transom .. 1 stem), v (0 starboard .. 1 port) and w
// (0 keel .. 1 deck).
Point3 hull(double u, double v, double w) {
  const double y_side = 2 * v - 1;
  // Half-breadth at the deck: full from the transom to amidships, closing to the stem.
  const double fine = smoothstep(0.38, 1.0, u);
  const double deck_half = kStemHalfWidth + (kHalfBeam - kStemHalfWidth) *
                                                (0.9 + 0.1 * smoothstep(0.0, 0.4, u)) *
                                                (1 - fine * fine);
  const double half = deck_half * (0.8 + 0.2 * w);  // flare: narrower at the chine
  const double keel = kForefoot * std::pow(smoothstep(0.45, 1.0, u), 2.0);
  // V bottom (smoothed at the keel line), crowned deck rising forward.
  const double bottom = keel + kDeadrise * half * std::sqrt(y_side * y_side + 0.02) * (1 - fine);
  const double deck = kDeckAft + (kDeckFore - kDeckAft) * u + kCrown * (1 - y_side * y_side);
  const double z = bottom + (deck - bottom) * w;
  // Neither end is a plane of constant x, which a station there would cut along its face.
  const double x = kLength * u + kTransomRake * (1 - u) * (1 - u) * w - kStemRake * u * u * (1 - w);
  return {x, y_side * half, z};
}

// A face of the box: the box axis it is fixed on and where (0 or 1), and the axes its s and t
// run along, chosen so that ds x dt points out of the box, except the port side's: it is laid
// out as the starboard side is, so that the refinements the join makes in the two are the same
// and the hull stays symmetric (join reflects its faces). Laid out as a mirror image instead, the
// two sides' refinements differ where the rules force extra points, and so does the C2 join
// beside them: the centre of buoyancy then lies 1e-6 of the beam off the centreline.
struct BoxFace {
  const char* name;
  int fixed;
  double at;
  int s_axis, t_axis;
};
constexpr std::array<BoxFace, 6> kFaces{{{"bottom", 2, 0, 1, 0},
                                         {"deck", 2, 1, 0, 1},
                                         {"port side", 1, 1, 0, 2},
                                         {"starboard side", 1, 0, 0, 2},
                                         {"transom", 0, 0, 2, 1},
                                         {"bow", 0, 1, 1, 2}}};

std::vector<double> clamped(int spans) {
  std::vector<double> k{0, 0, 0};
  for (int i = 0; i <= spans; ++i) k.push_back(i);
  k.insert(k.end(),
           {static_cast<double>(spans), static_cast<double>(spans), static_cast<double>(spans)});
  return k;
}

// The patch of a box face: the hull sampled at the Greville abscissae of clamped uniform knots.
TSpline face_patch(const BoxFace& f) {
  TensorGrid g;
  const int ns = kSpans[static_cast<std::size_t>(f.s_axis)],
            nt = kSpans[static_cast<std::size_t>(f.t_axis)];
  g.nu = ns + 3;
  g.nv = nt + 3;
  g.u_knots = clamped(ns);
  g.v_knots = clamped(nt);
  auto greville = [](const std::vector<double>& k, int i, int n) {
    const auto j = static_cast<std::size_t>(i);
    return (k[j + 1] + k[j + 2] + k[j + 3]) / 3 / n;
  };
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      std::array<double, 3> box{};
      box[static_cast<std::size_t>(f.fixed)] = f.at;
      box[static_cast<std::size_t>(f.s_axis)] = greville(g.u_knots, i, ns);
      box[static_cast<std::size_t>(f.t_axis)] = greville(g.v_knots, j, nt);
      g.points.push_back(hull(box[0], box[1], box[2]));
    }
  return tspline_from_tensor_grid(g);
}

// The box edge a side of a face lies on: two (axis, value) pairs, sorted.
using BoxEdge = std::array<std::pair<int, double>, 2>;
BoxEdge edge_of(const BoxFace& f, DomainSide side) {
  const bool s_side = side == DomainSide::kSMin || side == DomainSide::kSMax;
  const bool at_max = side == DomainSide::kSMax || side == DomainSide::kTMax;
  BoxEdge e{std::pair{f.fixed, f.at}, std::pair{s_side ? f.s_axis : f.t_axis, at_max ? 1.0 : 0.0}};
  if (e[1] < e[0]) std::swap(e[0], e[1]);
  return e;
}

}  // namespace

WatercraftSteps make_watercraft_steps() {
  WatercraftSteps st;
  for (const BoxFace& f : kFaces) {
    st.parts.push_back(face_patch(f));
    st.part_names.push_back(f.name);
  }
  // Each edge of the box joins the two faces that share it.
  std::map<BoxEdge, std::pair<std::size_t, DomainSide>> seen;
  for (std::size_t i = 0; i < kFaces.size(); ++i)
    for (DomainSide side :
         {DomainSide::kSMin, DomainSide::kSMax, DomainSide::kTMin, DomainSide::kTMax}) {
      const BoxEdge e = edge_of(kFaces[i], side);
      auto [it, added] = seen.try_emplace(e, i, side);
      if (!added) st.joins.push_back({it->second.first, it->second.second, i, side});
    }
  // The deck carries the grid the seat's star points need round its corners (lines at 0, +-h,
  // +-2h, +-3h both ways, across the faces the corner touches and into the next), drawn in by
  // exact refinement before the join, while the deck still has a chart of its own: the joined
  // surface has none, and the faces round the seat wrap round the box's corners.
  std::vector<KnotLine> grid;
  const double reach = 1 + 3.5 * kSeatGrid;
  for (double sc : {kSeatAft, kSeatFore})
    for (double tc : {kSeatStarboard, kSeatPort})
      for (int j = -3; j <= 3; ++j) {
        grid.push_back({true, sc + j * kSeatGrid, tc - reach, tc + reach});
        grid.push_back({false, tc + j * kSeatGrid, sc - reach, sc + reach});
      }
  st.parts[1] = refine(st.parts[1], grid);
  st.joined = join(st.parts, st.joins, {}, &st.join);

  // The seat: the deck's faces inside its outline, lifted.
  ExtrudeOptions seat;
  for (std::size_t g = 0; g < st.join.face_origin.size(); ++g) {
    const auto& [part, box] = st.join.face_origin[g];
    if (part != 1 || box.s1 - box.s0 <= 0 || box.t1 - box.t0 <= 0) continue;
    if (box.s0 >= kSeatAft && box.s1 <= kSeatFore && box.t0 >= kSeatStarboard &&
        box.t1 <= kSeatPort)
      seat.faces.push_back(FaceId(g));
  }
  seat.by = Vec3{0, 0, kSeatHeight};
  st.final_surface = extrude(st.joined, seat, &st.seat);
  return st;
}

Model make_watercraft_model(const WatercraftSteps& steps) {
  Model m{
      .name = "Demo personal watercraft",
      .units = "m",
      .symmetry = SymmetryPlane::kNone,
      .metadata = {{"source", "loftsman make_watercraft_model()"},
                   {"notes",
                    "A closed personal-watercraft hull as one T-spline surface: six NURBS "
                    "patches (bottom, deck, sides, transom, bow) joined along the twelve edges "
                    "of their box (a valence-3 star point at each of its eight corners), then a "
                    "seat extruded up from the deck (eight more star points). 3.2 m long, 1.2 m "
                    "beam."}},
      .surfaces = {},
  };
  m.surfaces.push_back({"watercraft", steps.final_surface});
  return m;
}

}  // namespace loftsman
