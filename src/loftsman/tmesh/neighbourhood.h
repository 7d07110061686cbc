#pragma once
/// \file neighbourhood.h
/// Rings of faces round a set of faces, by shared vertices: a star point's rings and the faces
/// its rules read (star/star_region.h, knots/validate.cpp).

#include <vector>

#include "loftsman/tmesh/tmesh.h"

namespace loftsman {

/// `faces`, then every other face that shares a vertex with one of them, each once, in the order
/// met (round each face's vertices in turn).
inline std::vector<FaceId> faces_sharing_a_vertex(const TMesh& mesh,
                                                  const std::vector<FaceId>& faces) {
  std::vector<FaceId> out = faces;
  std::vector<char> seen(mesh.n_faces(), 0);
  for (FaceId f : faces) seen[f.idx()] = 1;
  for (FaceId f : faces)
    mesh.for_each_face_halfedge(f, [&](HalfedgeId h) {
      mesh.for_each_outgoing(mesh.from_vertex(h), [&](HalfedgeId e) {
        const FaceId g = mesh.face(e);
        if (g.is_valid() && !seen[g.idx()]) {
          seen[g.idx()] = 1;
          out.push_back(g);
        }
      });
    });
  return out;
}

}  // namespace loftsman
