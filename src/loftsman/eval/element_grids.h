#pragma once
/// \file element_grids.h
/// Cell grids on the elements of a Bezier mesh that agree where elements meet, through the
/// per-element API only (SurfaceLocation, BezierMesh::neighbours; no global chart). Element e is
/// cut into cells_u(e) x cells_v(e) equal cells of its patch's (u, v). Along a piece of side that
/// two elements share, the grid nodes of both and the piece's ends (element corners, T-junction
/// points) are one set of nodes, so anything computed at a node (a sign, a position) is computed
/// once and both elements see it: a cell beside an element side is the polygon of all the nodes
/// on its sides (S03 5.2: "each T-junction must map to a triangle vertex in the tessellation to
/// assure that cracks will not appear"; the same holds for the sign changes of a section).
///
/// Nodes are numbered as they are made; a node's location is in the element that made it (for a
/// node inside a shared piece of side, the element with the lower id). Corners of elements are
/// joined across elements by union-find over (element, corner).

#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <unordered_map>
#include <vector>

#include "loftsman/extract/bezier_mesh.h"

namespace loftsman {

/// The longest control-polygon row (along u) and column (along v) of a patch: bounds on the
/// length of every isoparametric curve, so cells of extent / k are at most that long.
std::array<double, 2> polygon_lengths(const BezierPatch& q);

/// The model size: the bounding-box diagonal of the patches' (Cartesian) control points, at
/// least the smallest positive double.
double model_size(const BezierMesh& mesh);

class ElementGrids {
 public:
  /// A node on a side of an element, at position x in [0, 1] along the side (SideNeighbour's
  /// numbering).
  struct SideNode {
    double x;
    int node;
  };
  /// A node of a cell's boundary, with its (u, v) in the cell's element.
  struct LoopNode {
    int node;
    double u, v;
  };

  /// `ku`, `kv`: cells per element along u and v (>= 1; every element of the mesh). `used`: the
  /// elements whose cells or sides will be asked for (others only lend their corners and grid
  /// nodes to shared sides).
  ElementGrids(const BezierMesh& mesh, std::vector<int> ku, std::vector<int> kv,
               std::span<const std::uint32_t> used);

  int cells_u(std::uint32_t e) const { return ku_[e]; }
  int cells_v(std::uint32_t e) const { return kv_[e]; }
  std::size_t n_nodes() const { return nodes_.size(); }
  const SurfaceLocation& location(int node) const { return nodes_[static_cast<std::size_t>(node)]; }

  /// Node (a, b) of element e's grid, 0 <= a <= cells_u, 0 <= b <= cells_v.
  int grid_node(std::uint32_t e, int a, int b);
  /// The boundary of cell (a, b) of element e, counter-clockwise from its (a, b) corner, with
  /// every node on the element's sides.
  void cell_loop(std::uint32_t e, int a, int b, std::vector<LoopNode>& loop);
  /// Every node on side k of element e, in order along it (the first and last are its corners).
  const std::vector<SideNode>& side_nodes(std::uint32_t e, int k);
  /// The pieces of other elements along side k of e (BezierMesh::neighbours).
  const std::vector<SideNeighbour>& pieces(std::uint32_t e, int k) { return sides(e).pieces[k]; }

 private:
  struct Sides {
    std::array<std::vector<SideNeighbour>, 4> pieces;
    // Per piece: its nodes' range [first, first + count) in piece_nodes_; first -1 until built
    // (only the owner's, the element with the lower id, is used).
    std::array<std::vector<std::array<int, 2>>, 4> piece_range;
    std::array<std::vector<SideNode>, 4> nodes;
    std::array<std::vector<int>, 4> grid;  // index into nodes of the own grid nodes
    std::vector<int> inner;                // interior grid nodes, -1 until met
    bool listed = false;
  };
  struct PieceNode {
    double x_owner, x_other;
    int node;
  };

  Sides& sides(std::uint32_t e);
  void list_sides(std::uint32_t e, Sides& sd);
  std::array<std::uint32_t, 2> end_slots(std::uint32_t e, int k, const SideNeighbour& n,
                                         bool theirs) const;
  void join_corners(std::uint32_t e);
  std::uint32_t find(std::uint32_t s);
  void unite(std::uint32_t a, std::uint32_t b);
  int corner_node(std::uint32_t slot);
  int new_node(std::uint32_t e, int k, double x);
  /// The nodes inside piece n of side k of e, in e's order along the side.
  void append_piece(std::uint32_t e, int k, const SideNeighbour& n, std::vector<SideNode>& out);

  const BezierMesh& mesh_;
  std::vector<int> ku_, kv_;
  // Elements' sides: an index per element into a deque (stable references).
  std::vector<int> sides_of_;
  std::deque<Sides> sides_;
  // Union-find over corner slots 4 e + c, and the node of each set: dense arrays when most
  // elements are used, hash maps when few are (a section crosses few of a big mesh's elements).
  bool dense_;
  std::vector<std::uint32_t> parent_dense_;
  std::vector<int> corner_dense_;
  std::unordered_map<std::uint32_t, std::uint32_t> parent_sparse_;
  std::unordered_map<std::uint32_t, int> corner_sparse_;
  std::vector<PieceNode> piece_nodes_;  // every built piece's nodes, contiguous per piece
  std::vector<SurfaceLocation> nodes_;
};

}  // namespace loftsman
