// blast::gas::Grid — the G-mesh as the gas sees it: square cells of side a, (nx+1)(ny+1)
// nodes, node (i, j) at index i + (nx+1) j (the coupling layout), and the padded layouts the
// stencil kernels use (a ring of zeros around nodes and elements, so that the 9-point
// gather needs no boundary branches).
#pragma once

#include <cassert>
#include <cstddef>
#include <vector>

namespace blast::gas {

struct Grid {
  std::size_t nx = 0, ny = 0;  ///< cells in x and y
  double x0 = 0.0, y0 = 0.0;   ///< origin (m)
  double a = 1.0;              ///< cell size (m)
  double thickness = 1.0;      ///< out-of-plane thickness (m)

  std::size_t nodes() const { return (nx + 1) * (ny + 1); }
  std::size_t cells() const { return nx * ny; }
  std::size_t node(std::size_t i, std::size_t j) const { return i + (nx + 1) * j; }
  double x(std::size_t i) const { return x0 + a * static_cast<double>(i); }
  double y(std::size_t j) const { return y0 + a * static_cast<double>(j); }
  bool on_boundary(std::size_t i, std::size_t j) const {
    return i == 0 || j == 0 || i == nx || j == ny;
  }

  // Padded node layout: (nx+3) x (ny+3), node (i, j) at (i+1) + (nx+3)(j+1).
  std::size_t padded_node_stride() const { return nx + 3; }
  std::size_t padded_nodes() const { return (nx + 3) * (ny + 3); }
  std::size_t pnode(std::size_t i, std::size_t j) const { return (i + 1) + (nx + 3) * (j + 1); }
  // Padded element layout: (nx+2) x (ny+2), element (i, j) (lower-left node (i, j)) at
  // (i+1) + (nx+2)(j+1); the ring holds zero coefficients.
  std::size_t padded_element_stride() const { return nx + 2; }
  std::size_t padded_elements() const { return (nx + 2) * (ny + 2); }
  std::size_t pelem(std::size_t i, std::size_t j) const { return (i + 1) + (nx + 2) * (j + 1); }

  /// V_n = ∫ N_n dΩ times the thickness: a² inside, a²/2 on an edge, a²/4 at a corner
  /// (docs/DESIGN.md §4).
  std::vector<double> node_volumes() const;
};

}  // namespace blast::gas
