// blast::grid — the solid volume per G-node, Vs,n(0) = t ∫_solid N_n dΩ (eq. 28, step 2 of
// the paper's algorithm), computed exactly (docs/DESIGN.md §4) from the moments ∫1, ∫u, ∫v, ∫uv
// of the solid in each cell (N_n is bilinear, so these four give ∫N_n exactly), summed per
// cell and handed to the cell's four nodes once at the end:
//   * a triangle inside one cell (most of them): closed form (the 3-point edge-midpoint rule
//     is exact for degree 2), four triangles at a time in SIMD lanes, summed in registers
//     while consecutive triangles share the cell. A triangle across lines adds zero there
//     and is listed; the list is done in batches, while its nodes are still in cache:
//   * across one grid line: the small triangle that the line cuts off, and the rest as the
//     whole minus it, also four at a time;
//   * anything else: cut into strips by the x lines, each strip into cells by the y lines
//     (Sutherland–Hodgman, fixed-size buffers), Green's theorem on each piece.
//
// Parts of triangles outside the grid are dropped (their cells are a ring outside it): the
// sum over the nodes equals the solid area inside the grid times the thickness, to round-off.
#pragma once

#include "common/grid/grid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace blast::grid {

namespace detail {
/// The moments of solid in one cell, in the cell's local coordinates (u, v), as the sums
/// (2∫1, 6∫u, 6∫v, 24∫uv) that the closed forms give before their factors; signed as the
/// pieces are oriented. The bilinear N_k (eq. 28) are combinations of ∫1, ∫u, ∫v, ∫uv.
struct Sums {
  double r1 = 0, ru = 0, rv = 0, ruv = 0;
};

/// A mesh node's cell and its local coordinates (u, v) there. The cell is that of the
/// floor of its grid coordinates clamped to [-1, n] (a ring of cells outside the grid,
/// whose sums are dropped), numbered (i + 1) + stride (j + 1) and held as a double (an
/// exact integer): one compare tells whether two nodes share a cell, also in SIMD lanes.
/// One record per node: a triangle gathers each of its nodes once.
struct NodeInCell {
  double u, v, cell;
};
}  // namespace detail

/// Solid volume per G-node into `out` (node_count() doubles, overwritten).
/// `x`, `y`: node coordinates of the triangle mesh; `tri`: 3 node indices per triangle, in
/// either orientation (the area is taken unsigned).
void solid_volume(const Grid& g, std::span<const double> x, std::span<const double> y,
                  std::span<const std::int32_t> tri, std::span<double> out);

/// The same, keeping its workspace (a few numbers per mesh node and per cell) between calls: the solid computes the mapping every window without allocating. Nothing
/// depends on the connectivity of a previous call (nodes may be appended and triangles may
/// reference new nodes between calls).
class SolidVolumeMap {
 public:
  /// The SIMD code of the passes that run in lanes: the best this CPU has (AVX2), or the
  /// SSE2 of every x86-64. Both give the same result bit for bit (a test holds this).
  enum class Lanes { best, sse2 };
  /// Threads (docs/SOLID.md, "Threads"): from this many triangles the triangle pass runs in
  /// kChunks ranges fixed by the count alone, on as many threads as there are (up to
  /// kChunks), and the nodes in as many: the result is the same at every thread count.
  /// Below it one range on one thread (waking a second costs more; bench_threads).
  static constexpr std::size_t kThreadTriangles = 8192;
  static constexpr std::size_t kChunks = 4;
  explicit SolidVolumeMap(const Grid& g, Lanes lanes = Lanes::best);
  /// As solid_volume(grid, x, y, tri, out).
  void compute(std::span<const double> x, std::span<const double> y,
               std::span<const std::int32_t> tri, std::span<double> out);

 private:
  /// Fills nodes_ for the current positions and box_ with the range of their cells.
  void locate_nodes(std::span<const double> x, std::span<const double> y);
  /// Adds every triangle to the sums of its cells, in kChunks consecutive ranges (one from
  /// kThreadTriangles on), each into its own sums, added in order (merge_chunks).
  void add_triangles(std::span<const std::int32_t> tri);
  /// Adds the `nt` triangles `tri` to `cells`: inside one cell in closed form, the others by
  /// add_cut in small batches (while their nodes are still in cache), listed in `cut`.
  void add_range(const std::int32_t* tri, std::size_t nt, detail::Sums* cells,
                 std::int32_t* cut) const;
  /// Adds the triangles `list[0..n)` that are not inside one cell (`list` is reused).
  void add_cut(const std::int32_t* tri, std::int32_t* list, std::size_t n,
               detail::Sums* cells) const;
  /// cells_ += the other chunks' sums, chunk by chunk, over the cells [first, last].
  void merge_chunks(std::size_t chunks, std::size_t first, std::size_t last);
  /// Hands the sums of the cells inside the grid to their four nodes (eq. 28).
  void cells_to_nodes(double* out) const;

  /// Triangles across lines are added in batches of this many (kept in cut_).
  static constexpr std::size_t kBatch = 64;

  Grid grid_;
  bool avx2_;                    ///< run the lanes' passes with AVX2
  std::int64_t stride_;          ///< cells per row of the numbering: nx + 2, and one spare
  std::vector<detail::NodeInCell> nodes_;
  std::vector<detail::Sums> cells_;  ///< per cell of the numbering; zeroed in box_ only
  /// The sums of chunks 1..kChunks-1 (chunk 0 adds to cells_), sized at their first use.
  std::vector<detail::Sums> chunk_cells_[kChunks - 1];
  std::int64_t box_[4] = {};     ///< i_min, i_max, j_min, j_max of the nodes' cells
  std::vector<std::int32_t> cut_;  ///< each chunk's current batch of triangles across lines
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
