// blast::grid — the solid volume per G-node, Vs,n(0) = t ∫_solid N_n dΩ (eq. 28, step 2 of
// the paper's algorithm), computed exactly (DESIGN.md §4): each triangle is clipped against
// every cell it overlaps (convex polygon clipping), and the bilinear N_n is integrated on
// each piece with the 3-point edge-midpoint rule on a fan, exact for degree 2. A triangle
// that lies inside a single cell skips the clipping.
//
// Parts of triangles outside the grid are dropped: the sum over the nodes equals the
// solid area inside the grid times the thickness, to round-off.
#pragma once

#include "common/grid/grid.hpp"

#include <cstdint>
#include <span>

namespace blast::grid {

/// Solid volume per G-node into `out` (node_count() doubles, overwritten).
/// `x`, `y`: node coordinates of the triangle mesh; `tri`: 3 node indices per triangle, in
/// either orientation (the area is taken unsigned).
void solid_volume(const Grid& g, std::span<const double> x, std::span<const double> y,
                  std::span<const std::int32_t> tri, std::span<double> out);

/// ∫ N over the triangle (p0, p1, p2) for the four bilinear functions of cell (i, j), in
/// the order (i,j), (i+1,j), (i,j+1), (i+1,j+1); the triangle must lie inside the cell.
/// Unsigned area. Exposed for tests.
void cell_integrals(const Grid& g, std::int64_t i, std::int64_t j, const double p[3][2],
                    double out[4]);

}  // namespace blast::grid
