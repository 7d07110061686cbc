#include "loftsman/star/face_rules.h"

#include <array>
#include <cmath>
#include <string>

#include "loftsman/core/errors.h"
#include "loftsman/tmesh/neighbourhood.h"

namespace loftsman {
namespace {

constexpr int at(int i, int j) {
  return i + 4 * j;
}

// Position p (0..3, from corner k) on side k of a 4 x 4 grid (depth 0) or on the row next to it
// (depth 1).
constexpr std::array<int, 2> from_side(int k, int p, int depth) {
  switch (k) {
    case 0:
      return {p, depth};
    case 1:
      return {3 - depth, p};
    case 2:
      return {3 - p, 3 - depth};
    default:
      return {depth, 3 - p};
  }
}

std::string face_name(FaceId f) {
  return "face " + std::to_string(f.idx());
}

// The four sides of a face where each is one edge: sides[k] leaves corner k.
std::array<HalfedgeId, 4> sides_of(const TMesh& m, FaceId f) {
  std::array<HalfedgeId, 4> sides;
  int count = 0;
  bool t_junction = false;
  VertexId where;
  m.for_each_face_halfedge(f, [&](HalfedgeId h) {
    ++count;
    if (!m.starts_at_corner(h)) {
      t_junction = true;
      where = m.from_vertex(h);
    } else if (count <= 4) {
      sides[static_cast<std::size_t>(m.side_of(h))] = h;
    }
  });
  if (t_junction || count != 4)
    throw InvalidModel(face_name(f) + " has a T-junction at vertex " + std::to_string(where.idx()) +
                       " inside a star point's rings, where the surface is formed by the "
                       "star-point rules; refine so that the T-junction lies further out");
  return sides;
}

class Rules {
 public:
  Rules(const TMesh& m, const KnotData& k, const FaceFrames& fr, const LocalColumns& cols)
      : m_(m), k_(k), fr_(fr), cols_(cols) {}

  Eigen::RowVectorXd corner_row(VertexId v) const {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(cols_.size());
    const int c = cols_.find(v);
    if (c < 0) throw InvalidInput("vertex " + std::to_string(v.idx()) + " has no column");
    r[c] = 1;
    return r;
  }

  // The extent of the face across side h of its face, perpendicular to that side.
  double across_extent(HalfedgeId h) const {
    const HalfedgeId o = TMesh::opposite(h);
    if (m_.is_boundary(o))
      throw InvalidModel(face_name(m_.face(h)) +
                         " lies on the boundary inside a star point's rings: the star-point "
                         "rules need faces all round (boundary star points are not supported)");
    return fr_.extent(m_.face(o), m_.side_of(o) + 1);
  }

  // Inner point (i, j), i, j in {1, 2}, of face q.
  Eigen::RowVectorXd inner(FaceId q, int i, int j) const {
    const auto s = sides_of(m_, q);
    auto fractions = [&](double before, double own, double after) {
      const double sum = before + own + after;
      return std::array<double, 2>{before / sum, (before + own) / sum};
    };
    const auto a = fractions(across_extent(s[3]), fr_.extent(q, 0), across_extent(s[1]));
    const auto b = fractions(across_extent(s[0]), fr_.extent(q, 1), across_extent(s[2]));
    const double x = a[static_cast<std::size_t>(i - 1)], y = b[static_cast<std::size_t>(j - 1)];
    return (1 - x) * (1 - y) * corner_row(m_.from_vertex(s[0])) +
           x * (1 - y) * corner_row(m_.from_vertex(s[1])) +
           x * y * corner_row(m_.from_vertex(s[2])) +
           (1 - x) * y * corner_row(m_.from_vertex(s[3]));
  }

  // The inner point of face(e) next to from_vertex(e), a corner of it.
  Eigen::RowVectorXd inner_at_corner(HalfedgeId e) const {
    static constexpr int kI[4] = {1, 2, 2, 1}, kJ[4] = {1, 1, 2, 2};
    const int c = m_.side_of(e);
    return inner(m_.face(e), kI[c], kJ[c]);
  }

  Eigen::RowVectorXd corner_point(FaceId f, VertexId v) const {
    std::vector<HalfedgeId> fan;
    m_.for_each_outgoing(v, [&](HalfedgeId e) {
      if (m_.is_boundary(e))
        throw InvalidModel("vertex " + std::to_string(v.idx()) +
                           " is on the boundary inside a star point's rings (" + face_name(f) +
                           "): boundary star points are not supported yet");
      if (!m_.starts_at_corner(e))
        throw InvalidModel("vertex " + std::to_string(v.idx()) + " is a T-junction of " +
                           face_name(m_.face(e)) +
                           " inside a star point's rings; refine so that it lies further out");
      fan.push_back(e);
    });
    const std::size_t n = fan.size();
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(cols_.size());
    if (n == 4) {
      // The tensor product of the ratio rule: face i, between arms i and i + 1, weighs the
      // lengths of the two arms that do not bound it.
      std::array<double, 4> len;
      for (std::size_t i = 0; i < 4; ++i) len[i] = k_.interval(TMesh::edge(fan[i]));
      for (std::size_t i = 0; i < 4; ++i)
        r += len[(i + 2) % 4] * len[(i + 3) % 4] * inner_at_corner(fan[i]);
      return r / ((len[0] + len[2]) * (len[1] + len[3]));
    }
    // A star point: the uniform rule, which needs its edges equal (to the knot tolerance, as
    // knot lines are: intervals from differences of knot coordinates differ by their rounding).
    const double d0 = k_.interval(TMesh::edge(fan[0]));
    for (HalfedgeId e : fan) {
      const double d = k_.interval(TMesh::edge(e));
      if (std::abs(d - d0) > 2 * fr_.tolerance)
        throw InvalidModel("star point " + std::to_string(v.idx()) +
                           " has unequal knot intervals on its edges (" + std::to_string(d0) +
                           " and " + std::to_string(d) + "); the star-point rules need them equal");
      r += inner_at_corner(e);
    }
    return r / static_cast<double>(n);
  }

  BezierRows points(FaceId f) const {
    BezierRows b(16, cols_.size());
    const auto s = sides_of(m_, f);
    for (int j = 1; j <= 2; ++j)
      for (int i = 1; i <= 2; ++i) b.row(at(i, j)) = inner(f, i, j);
    for (int k = 0; k < 4; ++k) {
      const HalfedgeId h = s[static_cast<std::size_t>(k)], o = TMesh::opposite(h);
      const double df = fr_.extent(f, k + 1), dg = across_extent(h);
      const FaceId g = m_.face(o);
      const int kg = m_.side_of(o);
      for (int p = 1; p <= 2; ++p) {
        const auto mine = from_side(k, p, 1), theirs = from_side(kg, 3 - p, 1);
        const auto pos = from_side(k, p, 0);
        b.row(at(pos[0], pos[1])) =
            (dg * b.row(at(mine[0], mine[1])) + df * inner(g, theirs[0], theirs[1])) / (df + dg);
      }
      const auto c = from_side(k, 0, 0);
      b.row(at(c[0], c[1])) = corner_point(f, m_.from_vertex(h));
    }
    return b;
  }

 private:
  const TMesh& m_;
  const KnotData& k_;
  const FaceFrames& fr_;
  const LocalColumns& cols_;
};

}  // namespace

int LocalColumns::add(VertexId v) {
  auto [it, fresh] = column_.try_emplace(v.idx(), static_cast<int>(vertices_.size()));
  if (fresh) vertices_.push_back(v);
  return it->second;
}

int LocalColumns::find(VertexId v) const {
  const auto it = column_.find(v.idx());
  return it == column_.end() ? -1 : it->second;
}

void add_rule_columns(const TMesh& mesh, FaceId f, LocalColumns& cols) {
  for (FaceId g : faces_sharing_a_vertex(mesh, {f}))
    mesh.for_each_face_halfedge(g, [&](HalfedgeId h) { cols.add(mesh.from_vertex(h)); });
}

BezierRows face_rule_points(const TMesh& mesh, const KnotData& knots, const FaceFrames& frames,
                            FaceId f, const LocalColumns& cols) {
  return Rules(mesh, knots, frames, cols).points(f);
}

}  // namespace loftsman
