#include "common/grid/grid.hpp"

namespace blast::grid {

std::vector<double> node_volumes(const Grid& g) {
  std::vector<double> v(g.node_count(), 0.0);
  const double quarter = 0.25 * g.a * g.a * g.thickness;  // each cell gives a²/4 to each corner
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      v[g.node(i, j)] += quarter;
      v[g.node(i + 1, j)] += quarter;
      v[g.node(i, j + 1)] += quarter;
      v[g.node(i + 1, j + 1)] += quarter;
    }
  return v;
}

}  // namespace blast::grid
