#include "loftsman/star/star_region.h"

#include <algorithm>
#include <string>

#include "loftsman/core/errors.h"
#include "loftsman/star/face_rules.h"
#include "loftsman/tmesh/neighbourhood.h"

namespace loftsman {
namespace {

// A face's Bezier points (its frame) seen with corner c at (0, 0), u along direction c of the
// frame and v along direction c + 1: local (a, b) is the face's (i, j) below.
BezierRows turn_to_corner(const BezierRows& face, int c) {
  BezierRows out(16, face.cols());
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) {
      int i = a, j = b;
      if (c == 1) i = 3 - b, j = a;
      if (c == 2) i = 3 - a, j = 3 - b;
      if (c == 3) i = b, j = 3 - a;
      out.row(a + 4 * b) = face.row(i + 4 * j);
    }
  return out;
}

// The rectangle [a0, a1] x [b0, b1] of the corner-c view above, in the face's frame.
FaceRect rect_from_corner(int c, double a0, double a1, double b0, double b1,
                          const std::array<double, 2>& size) {
  double x0 = a0, x1 = a1, y0 = b0, y1 = b1;
  if (c == 1) x0 = 1 - b1, x1 = 1 - b0, y0 = a0, y1 = a1;
  if (c == 2) x0 = 1 - a1, x1 = 1 - a0, y0 = 1 - b1, y1 = 1 - b0;
  if (c == 3) x0 = b0, x1 = b1, y0 = 1 - a1, y1 = 1 - a0;
  return {x0 * size[0], x1 * size[0], y0 * size[1], y1 * size[1]};
}

StarElement element(FaceId f, FaceRect local, const BezierRows& rows, const LocalColumns& cols) {
  StarElement e{f, local, {}, {}};
  for (int c = 0; c < rows.cols(); ++c) {
    if (rows.col(c).isZero(0)) continue;
    e.vertices.push_back(cols.vertices()[static_cast<std::size_t>(c)]);
    std::array<double, 16>& r = e.rows.emplace_back();
    for (int b = 0; b < 16; ++b) r[static_cast<std::size_t>(b)] = rows(b, c);
  }
  return e;
}

}  // namespace

std::vector<VertexId> interior_star_points(const TMesh& mesh) {
  std::vector<VertexId> out;
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const VertexId v(i);
    if (!mesh.is_isolated(v) && !mesh.is_boundary(v) && mesh.is_star(v)) out.push_back(v);
  }
  return out;
}

StarRegion star_region(const TMesh& mesh, VertexId v) {
  StarRegion r;
  r.star = v;
  mesh.for_each_outgoing(v, [&](HalfedgeId e) {
    if (mesh.is_boundary(e) || !mesh.starts_at_corner(e))
      throw InvalidModel("star point " + std::to_string(v.idx()) +
                         " lies on the side of a face or on the boundary; the star-point rules "
                         "need it to be a corner of every face around it, inside the surface");
    r.spokes.push_back(e);
    r.ring1.push_back(mesh.face(e));
  });
  const std::vector<FaceId> rings = faces_sharing_a_vertex(mesh, r.ring1);
  r.ring2.assign(rings.begin() + static_cast<std::ptrdiff_t>(r.ring1.size()), rings.end());
  return r;
}

std::vector<StarElement> star_elements(const TMesh& mesh, const KnotData& knots,
                                       const FaceFrames& frames, const StarRegion& region,
                                       const DPatchOptions& options) {
  LocalColumns cols;
  for (FaceId f : region.ring1) add_rule_columns(mesh, f, cols);
  for (FaceId f : region.ring2) add_rule_columns(mesh, f, cols);
  const std::size_t n = region.ring1.size();
  std::vector<BezierRows> sectors;
  std::vector<int> corner(n);
  for (std::size_t k = 0; k < n; ++k) {
    corner[k] = mesh.side_of(region.spokes[k]);  // the star point is this corner of the face
    sectors.push_back(
        turn_to_corner(face_rule_points(mesh, knots, frames, region.ring1[k], cols), corner[k]));
  }
  const auto pieces = d_patch(sectors, options);
  std::vector<StarElement> out;
  static constexpr double kA[4][2] = {{0, 0.5}, {0.5, 1}, {0, 0.5}, {0.5, 1}};
  static constexpr double kB[4][2] = {{0, 0.5}, {0, 0.5}, {0.5, 1}, {0.5, 1}};
  for (std::size_t k = 0; k < n; ++k) {
    const FaceId f = region.ring1[k];
    const std::array<double, 2> size{frames.extent(f, 0), frames.extent(f, 1)};
    for (int p = 0; p < 4; ++p)
      // Back in the face's frame: turning to corner 4 - c undoes turning to corner c.
      out.push_back(element(
          f, rect_from_corner(corner[k], kA[p][0], kA[p][1], kB[p][0], kB[p][1], size),
          turn_to_corner(pieces[k][static_cast<std::size_t>(p)], (4 - corner[k]) % 4), cols));
  }
  for (FaceId g : region.ring2)
    out.push_back(element(g, {0, frames.extent(g, 0), 0, frames.extent(g, 1)},
                          face_rule_points(mesh, knots, frames, g, cols), cols));
  return out;
}

}  // namespace loftsman
