// blast::solid::mesh — the triangle mesh of the rock, as structure of arrays.
//
// Nodes and triangles live in plain vectors so that node splitting (fracture, issue 5) can
// append nodes and turn interior edges into boundary edges during a run: every per-node and
// per-element array of the solver is sized from these and grows with them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

namespace blast::solid::mesh {

struct Mesh {
  std::vector<double> x, y;       ///< reference coordinates of the nodes (m)
  std::vector<std::int32_t> tri;  ///< 3 node indices per triangle, counter-clockwise

  std::size_t nodes() const { return x.size(); }
  std::size_t triangles() const { return tri.size() / 3; }
  /// Appends a node (node splitting) and returns its index.
  std::int32_t add_node(double px, double py);
  std::array<std::int32_t, 3> triangle(std::size_t e) const {
    return {tri[3 * e], tri[3 * e + 1], tri[3 * e + 2]};
  }
};

/// Where a boundary edge lies: on one side of the mesh's bounding box, on a hole wall
/// (an inner boundary: borehole, chamber), or elsewhere on the outer boundary (an arc).
/// `crack`: a crack face made by node splitting (fracture, issue 5; docs/FRACTURE.md).
enum class Side : std::uint8_t { left = 0, right, bottom, top, hole, other, crack };
inline constexpr std::size_t kSides = 7;
/// The sides that the mesh itself has (a scene's `solid.wetted` keys): all but `crack`.
inline constexpr std::size_t kMeshSides = 6;
std::string_view side_name(Side s);

/// Boundary edges (edges of exactly one triangle), structure of arrays. Edge k runs from
/// node a[k] to node b[k] with the solid on its left, so (dy, -dx) points out of the solid.
struct BoundaryEdges {
  std::vector<std::int32_t> a, b;
  std::vector<std::int32_t> triangle;  ///< the triangle the edge belongs to
  std::vector<Side> side;
  std::size_t size() const { return a.size(); }
};

struct Box {
  double xmin, ymin, xmax, ymax;
};
Box bounding_box(const Mesh& m);

/// Flips clockwise triangles; throws std::invalid_argument on a degenerate one (zero area),
/// naming the triangle and `origin` (the scene key or the file).
void make_counter_clockwise(Mesh& m, std::string_view origin);

/// The boundary edges of `m`, classified: on a side of the bounding box (within 1e-9 of
/// its size), else `hole` where `is_hole(midpoint)` holds, else `other`.
BoundaryEdges boundary_edges(const Mesh& m, const std::function<bool(double, double)>& is_hole);

/// Nodes on each side of the bounding box (within 1e-9 of its size).
std::vector<std::uint8_t> nodes_on_side(const Mesh& m, Side s);

/// A structured mesh of the rectangle [x0, x0+lx] x [y0, y0+ly], nx x ny cells each cut into
/// two triangles along alternating diagonals. For verification and tests.
Mesh structured_rectangle(double x0, double y0, double lx, double ly, int nx, int ny);

/// Renumbers nodes along a Morton (Z-order) curve of their coordinates and sorts the
/// triangles by the Morton key of their centroids, for memory locality in the kernels.
void reorder_morton(Mesh& m);

}  // namespace blast::solid::mesh
