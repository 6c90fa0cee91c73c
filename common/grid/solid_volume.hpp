// blast::grid — the solid volume per G-node, Vs,n(0) = t ∫_solid N_n dΩ (eq. 28, step 2 of
// the paper's algorithm), computed exactly (DESIGN.md §4) from the moments ∫1, ∫u, ∫v, ∫uv
// of each piece of solid in a cell (N_n is bilinear, so these four give ∫N_n exactly):
//   * a triangle inside one cell (most of them): closed form (the 3-point edge-midpoint rule
//     is exact for degree 2), summed per cell while consecutive triangles share it. This
//     first pass is branch-free apart from the rare change of cell: a triangle across
//     lines adds zero and is listed for the second pass, which does the two cases below;
//   * across one grid line: the small triangle that the line cuts off, and the rest as the
//     whole minus it;
//   * anything else: cut into strips by the x lines, each strip into cells by the y lines
//     (Sutherland–Hodgman, fixed-size buffers), Green's theorem on each piece.
//
// Parts of triangles outside the grid are dropped: the sum over the nodes equals the
// solid area inside the grid times the thickness, to round-off.
#pragma once

#include "common/grid/grid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace blast::grid {

/// Solid volume per G-node into `out` (node_count() doubles, overwritten).
/// `x`, `y`: node coordinates of the triangle mesh; `tri`: 3 node indices per triangle, in
/// either orientation (the area is taken unsigned).
void solid_volume(const Grid& g, std::span<const double> x, std::span<const double> y,
                  std::span<const std::int32_t> tri, std::span<double> out);

/// The same, keeping its workspace (a few numbers per mesh node and one slot per triangle)
/// between calls: the solid computes the mapping every window without allocating. Nothing
/// depends on the connectivity of a previous call (nodes may be appended and triangles may
/// reference new nodes between calls).
class SolidVolumeMap {
 public:
  explicit SolidVolumeMap(const Grid& g);
  /// As solid_volume(grid, x, y, tri, out).
  void compute(std::span<const double> x, std::span<const double> y,
               std::span<const std::int32_t> tri, std::span<double> out);

 private:
  /// Fills nodes_ for the current positions.
  void locate_nodes(std::span<const double> x, std::span<const double> y);
  /// Adds the triangles whose three nodes share a cell; lists the others in cut_ and
  /// returns how many.
  std::size_t add_in_cell(std::span<const std::int32_t> tri, double* out);
  /// Adds the first `n_cut` triangles of cut_: one cut across one line, else clipping.
  void add_cut(std::span<const std::int32_t> tri, std::size_t n_cut, double* out);

  Grid grid_;
  /// A mesh node's cell (i, j) = floor of its grid coordinates clamped to [-1, n], packed
  /// as i + 2^32 j (one compare tells whether two nodes share a cell), and its local
  /// coordinates (u, v) there. One record per node: a triangle gathers each node once.
  struct NodeInCell {
    double u, v;
    std::int64_t ij;
  };
  std::vector<NodeInCell> nodes_;
  /// The triangles whose nodes are not all in one cell, found by the first pass.
  std::vector<std::int32_t> cut_;
};

/// The reference: every triangle cut into strips along x, then cells along y, Green's
/// theorem on each piece (no closed-form shortcut). Slower; for tests of the fast paths.
void solid_volume_clipped(const Grid& g, std::span<const double> x, std::span<const double> y,
                          std::span<const std::int32_t> tri, std::span<double> out);

/// ∫ N over the triangle (p0, p1, p2) for the four bilinear functions of cell (i, j), in
/// the order (i,j), (i+1,j), (i,j+1), (i+1,j+1); the triangle must lie inside the cell.
/// Unsigned area. Exposed for tests.
void cell_integrals(const Grid& g, std::int64_t i, std::int64_t j, const double p[3][2],
                    double out[4]);

}  // namespace blast::grid
