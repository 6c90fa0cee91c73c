#include "common/grid/grid.hpp"

namespace blast::grid {

std::vector<double> node_volumes(const Grid& g) {
  std::vector<double> v(g.node_count());
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const double fx = (i == 0 || i == g.nx) ? 0.5 : 1.0;  // half a cell on a vertical edge
      const double fy = (j == 0 || j == g.ny) ? 0.5 : 1.0;
      v[g.node(i, j)] = fx * fy * g.a * g.a * g.thickness;
    }
  return v;
}

}  // namespace blast::grid
