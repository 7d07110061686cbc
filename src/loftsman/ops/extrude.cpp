#include "loftsman/ops/extrude.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "loftsman/core/errors.h"
#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"
#include "loftsman/ops/refine.h"

namespace loftsman {
namespace {

std::string fname(FaceId f) {
  return "face " + std::to_string(f.idx());
}
std::string vname(VertexId v) {
  return "vertex " + std::to_string(v.idx());
}

// The selection round vertex v: the quarter turns its faces make there (a corner 1, a side 2)
// and how many separate fans of them there are.
struct Fan {
  int turns = 0;
  int runs = 0;
};

Fan fan_at(const TMesh& m, VertexId v, const std::vector<char>& selected) {
  Fan fan;
  std::vector<char> in;
  m.for_each_outgoing(v, [&](HalfedgeId h) {
    const FaceId f = m.face(h);
    const bool s = f.is_valid() && selected[f.idx()] != 0;
    if (s) fan.turns += m.starts_at_corner(h) ? 1 : 2;
    in.push_back(s ? 1 : 0);
  });
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i] && !in[(i + in.size() - 1) % in.size()]) ++fan.runs;
  return fan;
}

// The vertices of the selected faces, each once.
std::vector<VertexId> vertices_of(const TMesh& m, const std::vector<char>& selected) {
  std::vector<char> seen(m.n_vertices(), 0);
  std::vector<VertexId> out;
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    if (!selected[f]) continue;
    m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
      const VertexId v = m.from_vertex(h);
      if (!seen[v.idx()]) out.push_back(v);
      seen[v.idx()] = 1;
    });
  }
  return out;
}

// Row intervals of the ring: h next to both outlines (the star points' edges), doubling towards
// the middle up to the outline's typical interval, the rest in equal rows; at least four rows, so
// that the star points below and above are four faces apart.
std::vector<double> ring_rows(double h, double height, double typical) {
  if (!(height > 4 * h)) return {h, h, h, h};
  std::vector<double> lo{h};
  double sum = h;
  while (2 * lo.back() <= typical && 2 * (sum + 2 * lo.back()) + 2 * lo.back() <= height) {
    lo.push_back(2 * lo.back());
    sum += lo.back();
  }
  const double rest = height - 2 * sum;
  std::size_t m = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(rest / std::max(typical, lo.back()))));
  if (2 * lo.size() + m < 4) m = 4 - 2 * lo.size();
  std::vector<double> rows = lo;
  rows.insert(rows.end(), m, rest / static_cast<double>(m));
  rows.insert(rows.end(), lo.rbegin(), lo.rend());
  return rows;
}

struct Plan {
  std::string why;
  TSpline result;
  ExtrudeReport report;
};

// Checks the request on the surface as given: the reason it cannot be extruded, or empty. Fills
// `selected` and the outline's corners.
std::string check_request(const TSpline& ts, const ExtrudeOptions& o, std::vector<char>& selected,
                          std::vector<VertexId>& corners) {
  const TMesh& m = ts.mesh();
  if (o.faces.empty()) return "give at least one face to extrude";
  if (o.by) {
    const Vec3& d = *o.by;
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z))
      return "the displacement is not finite";
    if (norm(d) == 0) return "the displacement is zero";
  } else if (!std::isfinite(o.distance) || o.distance == 0) {
    return "the distance must be a finite number other than 0 (negative goes against the "
           "normal)";
  }
  for (const Violation& v : validate(ts))
    if (v.severity == Severity::kError) return "the surface is not valid: " + v.message;
  const FaceFrames& frames = ts.face_frames();
  selected.assign(m.n_faces(), 0);
  for (FaceId f : o.faces) {
    if (f.idx() >= m.n_faces())
      return "there is no " + fname(f) + " (the surface has " + std::to_string(m.n_faces()) +
             " faces)";
    if (selected[f.idx()]) return fname(f) + " is given twice";
    if (frames.size[f.idx()][0] <= frames.tolerance ||
        frames.size[f.idx()][1] <= frames.tolerance || has_floating_side(m, ts.knots(), f))
      return fname(f) + " is not part of the surface (zero area, or on a floating boundary)";
    selected[f.idx()] = 1;
  }
  // Touching the outline: a selected face's vertex on the boundary or on a face along it (the
  // zero-width strip of a clamped boundary, or the first row of faces).
  std::vector<char> by_outline(m.n_vertices(), 0);
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    bool along = false;
    m.for_each_face_halfedge(
        FaceId(f), [&](HalfedgeId h) { along = along || m.is_boundary(TMesh::opposite(h)); });
    if (along)
      m.for_each_face_halfedge(FaceId(f),
                               [&](HalfedgeId h) { by_outline[m.from_vertex(h).idx()] = 1; });
  }
  for (VertexId v : vertices_of(m, selected)) {
    if (m.is_boundary(v) || by_outline[v.idx()])
      return "the selection touches the surface's outline at " + vname(v) +
             ": extrude faces that lie inside the surface, at least one face from its edge";
    const Fan fan = fan_at(m, v, selected);
    if (fan.runs > 1)
      return "the selected faces meet only at a corner at " + vname(v) +
             ": the lifted surface would pinch there; select the faces between them too, or "
             "extrude them one at a time";
    if (fan.turns == 1 || fan.turns == 3) corners.push_back(v);
  }
  return {};
}

// Rings of faces round the selection that the refinement without a global chart works in: the
// corner grids reach two rings, the points the refinement moves two more, their knot vectors two
// more, and three to spare.
constexpr int kPartRings = 9;

// A corner of the selection and how far the faces it touches reach from it: along -s, +s, -t,
// +t (the distance to the farthest far side on that side).
struct Corner {
  VertexId v;
  std::array<double, 4> reach{};
};

// The spacing h round the corners: an eighth of the nearest knot line of a face a corner
// touches, so that each corner's grid of h (lines at up to 3h from it) lies inside those faces
// with room to spare.
std::string corner_spacing(const TSpline& ts, std::vector<Corner>& corners, double& h) {
  const TMesh& m = ts.mesh();
  const Parameterization& p = ts.parameterization();
  const double tol = std::max(p.s_tolerance, p.t_tolerance);
  double nearest = std::numeric_limits<double>::infinity();
  for (Corner& c : corners) {
    const Param pc = p.param(c.v);
    std::string why;
    m.for_each_outgoing(c.v, [&](HalfedgeId e) {
      const FaceId f = m.face(e);
      const ParamBox& b = p.face_box[f.idx()];
      if (b.s1 - b.s0 <= tol || b.t1 - b.t0 <= tol) {
        why = "the selection's corner at " + vname(c.v) + " touches " + fname(f) +
              ", which has zero width (a crease or chine row): star points need whole faces "
              "round them, so move the selection off the crease";
        return false;
      }
      const std::array<double, 4> d{pc.s - b.s0, b.s1 - pc.s, pc.t - b.t0, b.t1 - pc.t};
      for (int k = 0; k < 4; ++k) {
        if (d[k] > tol) nearest = std::min(nearest, d[k]);
        c.reach[k] = std::max(c.reach[k], d[k]);
      }
      return true;
    });
    if (!why.empty()) return why;
  }
  h = nearest / 8;
  return {};
}

// The knot lines of each corner's grid: the lines at 0, +-h, +-2h and +-3h from it both ways.
// Each runs across the faces the corner touches and on into the next faces beyond them. Lines
// ending any nearer would leave blending functions of the vertices beyond, whose rays pass the
// lines' ends, reaching into the star point's rings, where the star layer assumes a tensor grid.
std::vector<KnotLine> corner_lines(const Parameterization& p, const std::vector<Corner>& corners,
                                   double h, ExtrudeOptions::Grid grid) {
  std::vector<KnotLine> lines;
  const ParamBox& dom = p.domain;
  for (const Corner& c : corners) {
    const Param pc = p.param(c.v);
    // Into the next faces (by h / 2 past the far sides of the corner's own), or, for a test of
    // the star layer's check, only across the corner's own faces.
    const double on = grid == ExtrudeOptions::Grid::kIntoNextFaces ? 1 : 0;
    const double s0 = std::max(dom.s0, pc.s - on * c.reach[0] - 3.5 * h),
                 s1 = std::min(dom.s1, pc.s + on * c.reach[1] + 3.5 * h),
                 t0 = std::max(dom.t0, pc.t - on * c.reach[2] - 3.5 * h),
                 t1 = std::min(dom.t1, pc.t + on * c.reach[3] + 3.5 * h);
    for (int j = -3; j <= 3; ++j) {
      lines.push_back({true, pc.s + j * h, t0, t1});
      lines.push_back({false, pc.t + j * h, s0, s1});
    }
  }
  return lines;
}

// On a surface with a chart: refines exactly round the corners (old ids stay, the chart's
// coordinates too) and finds the selection on the refined surface (the faces inside a selected
// face).
std::string refine_round_corners(const TSpline& ts, const ExtrudeOptions& o,
                                 const std::vector<VertexId>& corner_ids, TSpline& fine,
                                 std::vector<char>& selected, double& h) {
  std::vector<Corner> corners;
  for (VertexId v : corner_ids) corners.push_back({v, {}});
  if (std::string why = corner_spacing(ts, corners, h); !why.empty()) return why;
  try {
    fine = refine(ts, corner_lines(ts.parameterization(), corners, h, o.grid));
  } catch (const Error& e) {
    return std::string("the refinement round the selection's corners failed: ") + e.what();
  }
  const Parameterization& p0 = ts.parameterization();
  const Parameterization& p = fine.parameterization();
  std::vector<ParamBox> boxes;
  for (FaceId f : o.faces) boxes.push_back(p0.face_box[f.idx()]);
  selected.assign(fine.mesh().n_faces(), 0);
  for (std::size_t g = 0; g < fine.mesh().n_faces(); ++g) {
    const ParamBox& b = p.face_box[g];
    const Param mid{0.5 * (b.s0 + b.s1), 0.5 * (b.t0 + b.t1)};
    for (const ParamBox& box : boxes)
      if (box.contains(mid)) {
        selected[g] = 1;
        break;
      }
  }
  return {};
}

// On a surface without a chart (it has star points) there is no refinement yet: the corners
// must already be what the construction needs, all their edges of one interval h (as on the top
// of an earlier extrusion, which carries the grid its corners were refined to). The rest of the
// preconditions are checked on the result.
std::string corners_ready(const TSpline& ts, const std::vector<VertexId>& corners, double& h) {
  const TMesh& m = ts.mesh();
  h = -1;
  for (VertexId c : corners) {
    std::string why;
    m.for_each_outgoing(c, [&](HalfedgeId e) {
      const double d = ts.knots().interval(TMesh::edge(e));
      if (h < 0) h = d;
      if (std::abs(d - h) <= tol::kKnotRelative * std::max(d, h)) return true;
      why =
          "the surface has star points, so there is no global (s, t) chart to refine round "
          "the selection's corners in, and they are not ready for star points as they are: " +
          vname(c) + " has edges of knot intervals " + format_g(h, 6) + " and " + format_g(d, 6) +
          "; extrude before the first star point, or select faces whose corners share one "
          "interval on all their edges (such as the whole top of an earlier extrusion)";
      return false;
    });
    if (!why.empty()) return why;
  }
  if (!(h > 0)) return "the selection's corners have zero knot intervals on their edges";
  return {};
}

// The faces round a selection as a T-spline of their own, which has a chart where the surface has
// none (it has star points elsewhere): the faces within `rings` rings of the selection's vertices.
struct Part {
  TSpline ts;
  std::vector<VertexId> to_full;  ///< part vertex -> surface vertex
  std::vector<FaceId> faces;      ///< part face -> surface face
  std::vector<int> of_face;       ///< surface face -> part face, or -1
};

std::string part_round(const TSpline& ts, const std::vector<char>& selected, int rings,
                       Part& part) {
  const TMesh& m = ts.mesh();
  std::vector<char> near(m.n_vertices(), 0), in(m.n_faces(), 0);
  for (VertexId v : vertices_of(m, selected)) near[v.idx()] = 1;
  // Faces round a star point are left out (the part must have a chart); the growth goes round
  // them, so the part stops short of the star points instead of enclosing one.
  std::vector<char> starred(m.n_faces(), 0);
  for (std::size_t f = 0; f < m.n_faces(); ++f)
    m.for_each_face_halfedge(
        FaceId(f), [&](HalfedgeId h) { starred[f] = starred[f] || m.is_star(m.from_vertex(h)); });
  for (std::size_t f = 0; f < m.n_faces(); ++f)
    if (selected[f] && starred[f])
      return "the selection touches a star point, and its corners are not ready for new ones as "
             "they are: refining round them needs a chart, which a star point breaks; select "
             "faces away from the star points, or the whole top of an earlier extrusion";
  for (int r = 0; r < rings; ++r) {
    for (std::size_t f = 0; f < m.n_faces(); ++f)
      m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
        if (near[m.from_vertex(h).idx()] && !starred[f]) in[f] = 1;
      });
    for (std::size_t f = 0; f < m.n_faces(); ++f)
      if (in[f])
        m.for_each_face_halfedge(FaceId(f),
                                 [&](HalfedgeId h) { near[m.from_vertex(h).idx()] = 2; });
  }
  FaceList list;
  std::vector<int> id(m.n_vertices(), -1);
  part.of_face.assign(m.n_faces(), -1);
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    if (!in[f]) continue;
    FaceLoop loop;
    m.for_each_face_halfedge(FaceId(f), [&](HalfedgeId h) {
      const VertexId v = m.from_vertex(h);
      if (id[v.idx()] < 0) {
        id[v.idx()] = static_cast<int>(part.to_full.size());
        part.to_full.push_back(v);
        list.points.push_back(ts.point(v));
        list.weights.push_back(ts.weight(v));
      }
      if (m.starts_at_corner(h)) loop.corners.push_back(static_cast<int>(loop.loop.size()));
      loop.loop.push_back(VertexId(static_cast<std::uint32_t>(id[v.idx()])));
    });
    part.of_face[f] = static_cast<int>(part.faces.size());
    part.faces.push_back(FaceId(f));
    list.faces.push_back(std::move(loop));
  }
  std::vector<char> seen(m.n_edges(), 0);
  for (FaceId f : part.faces)
    m.for_each_face_halfedge(f, [&](HalfedgeId h) {
      const EdgeId e = TMesh::edge(h);
      if (seen[e.idx()]) return;
      seen[e.idx()] = 1;
      const VertexId a(static_cast<std::uint32_t>(id[m.from_vertex(h).idx()])),
          b(static_cast<std::uint32_t>(id[m.to_vertex(h).idx()]));
      list.intervals.push_back({a, b, ts.knots().interval(e)});
      if (m.is_boundary(e)) list.phantoms.push_back({a, b, ts.knots().phantom(e)});
    });
  try {
    part.ts = tspline_from_face_list(list);
  } catch (const Error& e) {
    return std::string("the faces round the selection do not form a T-mesh of their own: ") +
           e.what();
  }
  const ParameterizationResult& pr = part.ts.parameterization_result();
  if (!pr.ok)
    return "the faces round the selection (" + std::to_string(part.faces.size()) + " within " +
           std::to_string(rings) +
           " rings, star points' faces left out) do not unfold into one (s, t) chart, so the "
           "corners cannot be refined: " +
           (pr.problems.empty() ? std::string("no reason given") : pr.problems.front().message);
  return {};
}

// The surface with the part replaced by its refinement `fine_part`: the part's vertices keep the
// surface's ids (with the refined points), its new ones are appended, the faces outside the part
// come first as they were, then the part's. \throw nothing: returns the reason if the refinement
// changed the part's outline (so it does not fit back).
std::string graft(const TSpline& ts, const Part& part, const TSpline& fine_part, TSpline& out) {
  const TMesh& m = ts.mesh();
  const TMesh& pm = fine_part.mesh();
  const std::size_t n_full = ts.n_control_points(), n_part = part.to_full.size();
  auto full = [&](VertexId v) {
    return v.idx() < n_part ? part.to_full[v.idx()]
                            : VertexId(static_cast<std::uint32_t>(n_full + v.idx() - n_part));
  };
  FaceList list;
  list.points = ts.points();
  list.weights = ts.weights();
  list.origin = ts.knots().origin;
  for (std::size_t v = 0; v < fine_part.n_control_points(); ++v) {
    const VertexId pv(static_cast<std::uint32_t>(v));
    if (v < n_part) {
      list.points[full(pv).idx()] = fine_part.point(pv);
      list.weights[full(pv).idx()] = fine_part.weight(pv);
    } else {
      list.points.push_back(fine_part.point(pv));
      list.weights.push_back(fine_part.weight(pv));
    }
  }
  auto loop_of = [&](const TMesh& mesh, FaceId f, auto&& map) {
    FaceLoop loop;
    mesh.for_each_face_halfedge(f, [&](HalfedgeId h) {
      if (mesh.starts_at_corner(h)) loop.corners.push_back(static_cast<int>(loop.loop.size()));
      loop.loop.push_back(map(mesh.from_vertex(h)));
    });
    return loop;
  };
  for (std::size_t f = 0; f < m.n_faces(); ++f)
    if (part.of_face[f] < 0)
      list.faces.push_back(loop_of(m, FaceId(f), [](VertexId v) { return v; }));
  for (std::size_t g = 0; g < pm.n_faces(); ++g) list.faces.push_back(loop_of(pm, FaceId(g), full));
  for (std::size_t i = 0; i < m.n_edges(); ++i) {
    const EdgeId e(i);
    const HalfedgeId h = TMesh::halfedge(e, 0);
    const FaceId f0 = m.face(h), f1 = m.face(TMesh::opposite(h));
    if (f0.is_valid() && f1.is_valid() && part.of_face[f0.idx()] >= 0 &&
        part.of_face[f1.idx()] >= 0)
      continue;  // inside the part: its refined edges follow
    list.intervals.push_back({m.from_vertex(h), m.to_vertex(h), ts.knots().interval(e)});
    if (m.is_boundary(e))
      list.phantoms.push_back({m.from_vertex(h), m.to_vertex(h), ts.knots().phantom(e)});
  }
  for (std::size_t i = 0; i < pm.n_edges(); ++i) {
    const HalfedgeId h = TMesh::halfedge(EdgeId(i), 0);
    const VertexId a = full(pm.from_vertex(h)), b = full(pm.to_vertex(h));
    if (pm.is_boundary(EdgeId(i))) {
      if (!m.find_halfedge(a, b).is_valid())
        return "the refinement round the corners reached the edge of the faces it was given (" +
               std::to_string(part.faces.size()) +
               " round the selection); select faces further from the star points";
      continue;  // an edge of the part's outline: as it was
    }
    list.intervals.push_back({a, b, fine_part.knots().interval(EdgeId(i))});
  }
  try {
    out = tspline_from_face_list(list);
  } catch (const Error& e) {
    return std::string("the refined faces do not fit back into the surface: ") + e.what();
  }
  return {};
}

// The largest distance between two surfaces that should be one, at four points of every face of
// `a`: the faces outside the part are `b`'s first ones, the part's are found in the refined part's
// chart. Relative to the largest control-point coordinate.
double graft_deviation(const TSpline& a, const Part& part, const TSpline& fine_part,
                       const TSpline& b) {
  const BezierMesh ma(a), mb(b);
  const SurfaceEvaluator ea(ma), eb(mb);
  const TMesh& m = a.mesh();
  const Parameterization& pp = part.ts.parameterization();
  const Parameterization& fp = fine_part.parameterization();
  const TMesh& pm = part.ts.mesh();
  const TMesh& fm = fine_part.mesh();
  std::size_t outside = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) outside += part.of_face[f] < 0;
  double worst = 0, size = 1;
  for (const Point3& p : a.points())
    size = std::max({size, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  auto axis = [](Dir d) {
    return Param{is_s_dir(d) ? 1.0 * sign_of(d) : 0.0, is_s_dir(d) ? 0.0 : 1.0 * sign_of(d)};
  };
  std::size_t next_outside = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto sz = a.face_frames().size[f];
    for (double u : {0.3, 0.7})
      for (double v : {0.3, 0.7}) {
        const auto la = ma.locate_in_face(FaceId(f), {u * sz[0], v * sz[1]});
        if (!la) continue;
        std::optional<SurfaceLocation> lb;
        const int pf = part.of_face[f];
        if (pf < 0) {
          lb = mb.locate_in_face(FaceId(static_cast<std::uint32_t>(next_outside)),
                                 {u * sz[0], v * sz[1]});
        } else {
          const HalfedgeId h0 = pm.halfedge(FaceId(static_cast<std::uint32_t>(pf)));
          const Param c = pp.param(pm.from_vertex(h0)), d0 = axis(pp.dir(h0)),
                      d1 = axis(rotate(pp.dir(h0), 1));
          const Param q{c.s + u * sz[0] * d0.s + v * sz[1] * d1.s,
                        c.t + u * sz[0] * d0.t + v * sz[1] * d1.t};
          for (std::size_t g = 0; g < fm.n_faces() && !lb; ++g) {
            const ParamBox& box = fp.face_box[g];
            if (!box.contains(q) || box.s1 - box.s0 <= 0 || box.t1 - box.t0 <= 0) continue;
            const HalfedgeId hg = fm.halfedge(FaceId(static_cast<std::uint32_t>(g)));
            const Param cg = fp.param(fm.from_vertex(hg)), e0 = axis(fp.dir(hg)),
                        e1 = axis(rotate(fp.dir(hg), 1));
            const FaceUV local{(q.s - cg.s) * e0.s + (q.t - cg.t) * e0.t,
                               (q.s - cg.s) * e1.s + (q.t - cg.t) * e1.t};
            lb = mb.locate_in_face(FaceId(static_cast<std::uint32_t>(outside + g)), local);
          }
        }
        if (!lb) return std::numeric_limits<double>::infinity();
        worst = std::max(worst, distance(ea.point(*la), eb.point(*lb)));
      }
    if (part.of_face[f] < 0) ++next_outside;
  }
  return worst / size;
}

// The extrusion of `selected` on `fine` (the surface made ready round the corners, h the interval
// next to them), or the reason it cannot be done.
Plan build(const TSpline& ts, const ExtrudeOptions& o, const std::vector<char>& picked,
           const TSpline& fine, const std::vector<char>& selected, double h) {
  Plan out;
  const TMesh& m = fine.mesh();

  // 2. The outline: halfedges of selected faces with an unselected face across, one leaving
  // each outline vertex (the selection does not pinch).
  std::vector<HalfedgeId> outline;
  std::vector<char> on_outline(m.n_vertices(), 0);
  for (std::size_t g = 0; g < m.n_faces(); ++g) {
    if (!selected[g]) continue;
    m.for_each_face_halfedge(FaceId(g), [&](HalfedgeId e) {
      const FaceId across = m.face(TMesh::opposite(e));
      if (across.is_valid() && selected[across.idx()]) return;
      outline.push_back(e);
      on_outline[m.from_vertex(e).idx()] = 1;
    });
  }
  const std::vector<VertexId> lifted_old = vertices_of(m, selected);

  // 3. Where each lifted control point goes.
  std::vector<Vec3> offset(m.n_vertices(), Vec3{});
  if (o.by) {
    for (VertexId v : lifted_old) offset[v.idx()] = *o.by;
  } else {
    const BezierMesh bm(fine);
    const SurfaceEvaluator ev(bm);
    const FaceFrames& frames = fine.face_frames();
    for (VertexId v : lifted_old) {
      // At the vertex, from the first face round it.
      HalfedgeId e = m.halfedge(v);
      if (m.is_boundary(e)) e = m.ccw_rotated(e);
      const std::optional<SurfaceLocation> l = bm.locate_in_face(m.face(e), frames.at(e));
      const SurfacePoint sp = l ? ev.evaluate(*l) : SurfacePoint{};
      if (!l || !sp.regular) {
        out.why = "the surface has no normal at " + vname(v) +
                  "; give the displacement with --by instead";
        return out;
      }
      offset[v.idx()] = sp.normal.as_vec() * o.distance;
    }
  }

  // 4. The ring's rows: parameter height in proportion to the outline's, as a length.
  double length = 0, knots = 0, lift = 0;
  for (HalfedgeId e : outline) {
    length += distance(fine.point(m.from_vertex(e)), fine.point(m.to_vertex(e)));
    knots += fine.knots().interval(TMesh::edge(e));
    lift += norm(offset[m.from_vertex(e).idx()]);
  }
  const double per_length = length > 0 ? knots / length : 1;
  // The middle rows about as long as the outline's edges were before the refinement.
  double before = 0;
  std::size_t n_before = 0;
  for (FaceId f : o.faces)
    ts.mesh().for_each_face_halfedge(f, [&](HalfedgeId e) {
      const FaceId across = ts.mesh().face(TMesh::opposite(e));
      if (across.is_valid() && picked[across.idx()]) return;
      before += ts.knots().interval(TMesh::edge(e));
      ++n_before;
    });
  const std::vector<double> rows =
      ring_rows(h, lift / static_cast<double>(outline.size()) * per_length,
                before / static_cast<double>(n_before));
  const std::size_t k = rows.size();
  std::vector<double> height(k + 1, 0.0);
  for (std::size_t r = 0; r < k; ++r) height[r + 1] = height[r] + rows[r];

  // 5. The new control points: rows 1..k of every outline vertex (row k is its lifted copy).
  FaceList list;
  list.points = fine.points();
  list.weights = fine.weights();
  list.origin = fine.knots().origin;
  std::vector<std::vector<VertexId>> row(m.n_vertices());
  for (std::size_t r = 1; r <= k; ++r)
    for (HalfedgeId e : outline) {
      const VertexId v = m.from_vertex(e);
      if (row[v.idx()].empty()) row[v.idx()].push_back(v);
      row[v.idx()].push_back(VertexId(list.points.size()));
      list.points.push_back(fine.point(v) + offset[v.idx()] * (height[r] / height[k]));
      list.weights.push_back(fine.weight(v));
    }
  auto top = [&](VertexId v) { return on_outline[v.idx()] ? row[v.idx()][k] : v; };
  for (VertexId v : lifted_old)
    if (!on_outline[v.idx()]) list.points[v.idx()] = fine.point(v) + offset[v.idx()];

  // 6. Faces: the unselected ones as they were, the selected ones on the lifted copy, the ring.
  for (std::size_t g = 0; g < m.n_faces(); ++g) {
    FaceLoop loop;
    m.for_each_face_halfedge(FaceId(g), [&](HalfedgeId e) {
      if (m.starts_at_corner(e)) loop.corners.push_back(static_cast<int>(loop.loop.size()));
      const VertexId v = m.from_vertex(e);
      loop.loop.push_back(selected[g] ? top(v) : v);
    });
    list.faces.push_back(std::move(loop));
  }
  for (HalfedgeId e : outline) {
    const auto &a = row[m.from_vertex(e).idx()], &b = row[m.to_vertex(e).idx()];
    for (std::size_t r = 0; r < k; ++r)
      list.faces.push_back({{a[r], b[r], b[r + 1], a[r + 1]}, {}});
  }

  // 7. Knot intervals: the old edges (lifted with their faces), the outline's copies, the
  // ring's rows.
  for (std::size_t i = 0; i < m.n_edges(); ++i) {
    const EdgeId ed(i);
    const HalfedgeId e = TMesh::halfedge(ed, 0);
    const VertexId a = m.from_vertex(e), b = m.to_vertex(e);
    const double d = fine.knots().interval(ed);
    const FaceId f0 = m.face(e), f1 = m.face(TMesh::opposite(e));
    const bool s0 = f0.is_valid() && selected[f0.idx()], s1 = f1.is_valid() && selected[f1.idx()];
    if (s0 && s1) {
      list.intervals.push_back({top(a), top(b), d});
    } else {
      list.intervals.push_back({a, b, d});
      if (s0 != s1)
        for (std::size_t r = 1; r <= k; ++r)
          list.intervals.push_back({row[a.idx()][r], row[b.idx()][r], d});
    }
    if (m.is_boundary(ed)) list.phantoms.push_back({a, b, fine.knots().phantom(ed)});
  }
  for (HalfedgeId e : outline) {
    const auto& a = row[m.from_vertex(e).idx()];
    for (std::size_t r = 0; r < k; ++r) list.intervals.push_back({a[r], a[r + 1], rows[r]});
  }

  try {
    out.result = tspline_from_face_list(list);
  } catch (const Error& e) {
    out.why = std::string("the extruded mesh could not be built: ") + e.what();
    return out;
  }
  for (const Violation& v : validate(out.result))
    if (v.severity == Severity::kError) {
      out.why = "the extruded surface would break a rule, so nothing was changed: " + v.message;
      return out;
    }
  try {
    const BezierMesh check(out.result);
  } catch (const Error& e) {
    out.why =
        std::string("the extruded surface would break a rule, so nothing was changed: ") + e.what();
    return out;
  }

  ExtrudeReport& rep = out.report;
  rep.points_before = ts.n_control_points();
  rep.points_after = out.result.n_control_points();
  rep.refined = fine.n_control_points() - ts.n_control_points();
  for (std::size_t g = 0; g < m.n_faces(); ++g)
    if (selected[g]) rep.lifted_faces.push_back(FaceId(g));
  rep.spacing = h;
  rep.rows = rows;
  rep.ring_faces = outline.size() * k;
  for (VertexId v : lifted_old) rep.lifted.push_back(top(v));
  std::sort(rep.lifted.begin(), rep.lifted.end());
  const TMesh& rm = out.result.mesh();
  for (std::size_t v = 0; v < rm.n_vertices(); ++v)
    if (rm.is_star(VertexId(v))) rep.star_points.push_back(VertexId(v));
  return out;
}

Plan plan(const TSpline& ts, const ExtrudeOptions& o) {
  Plan out;
  std::vector<char> picked;
  std::vector<VertexId> corner_ids;
  out.why = check_request(ts, o, picked, corner_ids);
  if (!out.why.empty()) return out;
  // The corners made ready for star points, and the selection on the result.
  TSpline fine;
  std::vector<char> selected;
  double h = 0;
  // Corners that are ready as they are (a grid of one spacing round them, as on the whole top of
  // an earlier extrusion or a mesh drawn for it) need no refinement.
  if (corners_ready(ts, corner_ids, h).empty()) {
    Plan as_is = build(ts, o, picked, ts, picked, h);
    if (as_is.why.empty()) return as_is;
  }
  if (ts.parameterization_result().ok) {
    out.why = refine_round_corners(ts, o, corner_ids, fine, selected, h);
    if (!out.why.empty()) return out;
    return build(ts, o, picked, fine, selected, h);
  }
  // No chart: refine in a chart made of the faces round the selection and put them back.
  Part part;
  out.why = part_round(ts, picked, kPartRings, part);
  if (!out.why.empty()) return out;
  ExtrudeOptions local = o;
  for (FaceId& f : local.faces) f = FaceId(static_cast<std::uint32_t>(part.of_face[f.idx()]));
  std::vector<int> of_vertex(ts.n_control_points(), -1);
  for (std::size_t v = 0; v < part.to_full.size(); ++v)
    of_vertex[part.to_full[v].idx()] = static_cast<int>(v);
  std::vector<VertexId> local_corners;
  for (VertexId c : corner_ids)
    local_corners.push_back(VertexId(static_cast<std::uint32_t>(of_vertex[c.idx()])));
  TSpline fine_part;
  std::vector<char> part_selected;
  out.why = refine_round_corners(part.ts, local, local_corners, fine_part, part_selected, h);
  if (!out.why.empty()) return out;
  out.why = graft(ts, part, fine_part, fine);
  if (!out.why.empty()) return out;
  // The part's own blending functions differ from the surface's near its edge; the refinement
  // must stay clear of that, which the two surfaces' agreement shows.
  const double dev = graft_deviation(ts, part, fine_part, fine);
  if (!(dev <= 1e-11)) {
    out.why = "the refinement round the corners would change the surface (by " + format_g(dev, 3) +
              " of its size): the faces round the selection are too few or too close to star "
              "points; select faces further from them";
    return out;
  }
  const std::size_t outside = ts.mesh().n_faces() - part.faces.size();
  selected.assign(fine.mesh().n_faces(), 0);
  for (std::size_t g = 0; g < part_selected.size(); ++g) selected[outside + g] = part_selected[g];
  return build(ts, o, picked, fine, selected, h);
}

}  // namespace

std::string check_extrude(const TSpline& ts, const ExtrudeOptions& options) {
  return plan(ts, options).why;
}

TSpline extrude(const TSpline& ts, const ExtrudeOptions& options, ExtrudeReport* report) {
  Plan pl = plan(ts, options);
  if (!pl.why.empty()) throw InvalidInput(pl.why);
  if (report) *report = std::move(pl.report);
  return std::move(pl.result);
}

}  // namespace loftsman
