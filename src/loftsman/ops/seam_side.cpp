#include "loftsman/ops/seam_side.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "loftsman/core/format.h"
#include "loftsman/core/tolerances.h"
#include "loftsman/knots/validate.h"

namespace loftsman::seam {
namespace {

/// The faces must cover the bounding rectangle to this, relative to its area.
constexpr double kAreaRelative = 1e-9;

}  // namespace

Frame frame_of(DomainSide side) {
  switch (side) {
    case DomainSide::kSMin:
      return {0, 1, -1};
    case DomainSide::kSMax:
      return {0, 1, 1};
    case DomainSide::kTMin:
      return {1, 0, -1};
    case DomainSide::kTMax:
      return {1, 0, 1};
  }
  return {};
}

std::string num(double x) {
  return format_g(x, 10);
}

std::string where(const Point3& p) {
  // + 0.0 prints -0 as 0.
  std::ostringstream os;
  os.precision(10);
  os << "(" << p.x + 0.0 << ", " << p.y + 0.0 << ", " << p.z + 0.0 << ")";
  return os.str();
}

double net_diagonal(const std::vector<const TSpline*>& surfaces) {
  Point3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const TSpline* ts : surfaces)
    for (const Point3& q : ts->points())
      for (std::size_t c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], q[c]);
        hi[c] = std::max(hi[c], q[c]);
      }
  return distance(lo, hi);
}

std::string find_side(const TSpline& ts, DomainSide side, const std::string& name, Side& out) {
  const TMesh& m = ts.mesh();
  const std::string what = "surface " + name;
  const std::string side_name = what + "'s side " + to_string(side);
  if (m.n_faces() == 0) return what + " has no faces";
  for (std::size_t i = 0; i < m.n_vertices(); ++i)
    if (m.is_star(VertexId(i)))
      return what + " has a star point at vertex " + std::to_string(i) + " " +
             where(ts.point(VertexId(i))) + " (valence " + std::to_string(m.valence(VertexId(i))) +
             "); merge and join take rectangular surfaces without star points: join the parts "
             "first, then extrude";
  for (const Violation& v : validate(ts))
    if (v.severity == Severity::kError) return what + " is invalid: " + v.message;
  const ParameterizationResult& pr = ts.parameterization_result();
  if (!pr.ok)
    return what + " has no global parameterization" +
           (pr.problems.empty() ? std::string() : ": " + pr.problems.front().message);
  const Parameterization& p = pr.param;
  const ParamBox b = p.bounds;
  if (!(b.width() > 0 && b.height() > 0))
    return what + " has an empty domain [" + num(b.s0) + ", " + num(b.s1) + "] x [" + num(b.t0) +
           ", " + num(b.t1) + "]";
  double area = 0;
  for (const ParamBox& fb : p.face_box) area += fb.width() * fb.height();
  const double full = b.width() * b.height();
  if (std::abs(area - full) > kAreaRelative * full)
    return what + "'s domain is not a rectangle: its faces cover " + num(area) +
           " of the rectangle [" + num(b.s0) + ", " + num(b.s1) + "] x [" + num(b.t0) + ", " +
           num(b.t1) + "] (area " + num(full) +
           "); merge joins full straight sides of rectangular domains";
  Side s;
  s.f = frame_of(side);
  s.tol = tol::kKnotRelative * std::max({b.width(), b.height(), 1.0});
  const bool at_max = s.f.outward > 0;
  s.x = s.f.across == 0 ? (at_max ? b.s1 : b.s0) : (at_max ? b.t1 : b.t0);
  s.lo = s.f.along == 0 ? b.s0 : b.t0;
  s.hi = s.f.along == 0 ? b.s1 : b.t1;
  auto on_seam = [&](VertexId v) { return std::abs(coord(p.param(v), s.f.across) - s.x) <= s.tol; };
  for (std::size_t i = 0; i < m.n_halfedges(); ++i) {
    const HalfedgeId h(i);
    if (!m.is_boundary(h) || (is_s_dir(p.dir(h)) ? 0 : 1) != s.f.along) continue;
    if (on_seam(m.from_vertex(h)) && on_seam(m.to_vertex(h))) s.edges.push_back(h);
  }
  const std::string line = std::string(axis_name(s.f.across)) + " = " + num(s.x);
  if (s.edges.empty()) return side_name + " (" + line + ") has no boundary edges";
  // Chain the seam halfedges along the boundary.
  std::unordered_map<std::uint32_t, HalfedgeId> by_from;
  std::unordered_set<std::uint32_t> ends;
  for (HalfedgeId h : s.edges) {
    by_from[m.from_vertex(h).idx()] = h;
    ends.insert(m.to_vertex(h).idx());
  }
  HalfedgeId start;
  for (HalfedgeId h : s.edges)
    if (!ends.count(m.from_vertex(h).idx())) start = h;
  if (!start.is_valid()) return side_name + " (" + line + ") is a closed loop, not a side";
  s.row.push_back(m.from_vertex(start));
  std::size_t n = 0;
  for (HalfedgeId h = start;;) {
    s.row.push_back(m.to_vertex(h));
    ++n;
    auto it = by_from.find(m.to_vertex(h).idx());
    if (it == by_from.end() || n > s.edges.size()) break;
    h = it->second;
  }
  if (n != s.edges.size())
    return side_name + " (" + line +
           ") is not one straight boundary: its boundary edges form several pieces";
  if (coord(p.param(s.row.front()), s.f.along) > coord(p.param(s.row.back()), s.f.along))
    std::reverse(s.row.begin(), s.row.end());
  const double r0 = coord(p.param(s.row.front()), s.f.along),
               r1 = coord(p.param(s.row.back()), s.f.along);
  if (std::abs(r0 - s.lo) > s.tol || std::abs(r1 - s.hi) > s.tol)
    return side_name + " (" + line + ") is not a full side: its boundary runs over [" + num(r0) +
           ", " + num(r1) + "] of [" + num(s.lo) + ", " + num(s.hi) + "]";
  for (HalfedgeId h : s.edges) {
    const EdgeId e = TMesh::edge(h);
    const std::array<double, 2> ph = ts.knots().phantom(e);
    const std::string edge =
        std::to_string(m.from_vertex(h).idx()) + "-" + std::to_string(m.to_vertex(h).idx());
    if (ph[0] != 0 || ph[1] != 0)
      return side_name + " is not clamped: its boundary edge " + edge + " has phantom intervals (" +
             num(ph[0]) + ", " + num(ph[1]) +
             "), they must be 0 so that the seam row is the boundary curve; clamp the side first "
             "(a NURBS with 4-fold end knots, or a zero-distance handle row)";
    const ParamBox fb = p.face_box[m.face(TMesh::opposite(h)).idx()];
    const double width = s.f.across == 0 ? fb.width() : fb.height();
    if (width > s.tol)
      return side_name + " is not clamped: the first knot interval in from it is " + num(width) +
             " (beside edge " + edge +
             "); it must be 0, a handle row at zero distance, so that the seam row is the boundary "
             "curve; clamp the side first (a NURBS with 4-fold end knots, or a zero-distance "
             "handle row)";
  }
  out = std::move(s);
  return {};
}

}  // namespace loftsman::seam
