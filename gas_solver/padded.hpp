// blast::gas — the padded layouts of the G-mesh (common/grid/grid.hpp) that the gas's stencil
// kernels use: a ring of zeros around the nodes and the elements, so that the 9-point gather
// needs no boundary branches. The coupling layout (grid::Grid::node) is the unpadded one.
#pragma once

#include "common/grid/grid.hpp"

#include <cstddef>
#include <cstdint>

namespace blast::gas {

/// Padded node layout: (nx+3) x (ny+3), node (i, j) at (i+1) + (nx+3)(j+1).
inline std::size_t padded_node_stride(const grid::Grid& g) {
  return static_cast<std::size_t>(g.nx + 3);
}
inline std::size_t padded_nodes(const grid::Grid& g) {
  return static_cast<std::size_t>((g.nx + 3) * (g.ny + 3));
}
inline std::size_t pnode(const grid::Grid& g, std::int64_t i, std::int64_t j) {
  return static_cast<std::size_t>((i + 1) + (g.nx + 3) * (j + 1));
}

/// Padded element layout: (nx+2) x (ny+2), element (i, j) (lower-left node (i, j)) at
/// (i+1) + (nx+2)(j+1); the ring holds zero coefficients.
inline std::size_t padded_element_stride(const grid::Grid& g) {
  return static_cast<std::size_t>(g.nx + 2);
}
inline std::size_t padded_elements(const grid::Grid& g) {
  return static_cast<std::size_t>((g.nx + 2) * (g.ny + 2));
}
inline std::size_t pelem(const grid::Grid& g, std::int64_t i, std::int64_t j) {
  return static_cast<std::size_t>((i + 1) + (g.nx + 2) * (j + 1));
}

}  // namespace blast::gas
