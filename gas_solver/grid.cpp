#include "gas_solver/grid.hpp"

namespace blast::gas {

std::vector<double> Grid::node_volumes() const {
  std::vector<double> v(nodes());
  for (std::size_t j = 0; j <= ny; ++j)
    for (std::size_t i = 0; i <= nx; ++i) {
      const double fx = (i == 0 || i == nx) ? 0.5 : 1.0;
      const double fy = (j == 0 || j == ny) ? 0.5 : 1.0;
      v[node(i, j)] = fx * fy * a * a * thickness;
    }
  return v;
}

}  // namespace blast::gas
