// blast::grid — the interface grid (G-mesh, docs/DESIGN.md §4): square cells of side a,
// (nx+1)(ny+1) nodes, node (i, j) at index i + (nx+1) j, bilinear shape functions (eq. 28).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::grid {

/// Plain, trivially copyable data: it is also the grid's record in the coupling segment
/// (common/coupling/layout.hpp), so every process reads the same bits.
struct Grid {
  std::int64_t nx = 1;    ///< cells in x
  std::int64_t ny = 1;    ///< cells in y
  double x0 = 0.0;        ///< origin (lower-left corner), m
  double y0 = 0.0;
  double a = 1.0;         ///< cell size, m
  double thickness = 1.0; ///< out-of-plane thickness, m

  std::size_t node_count() const { return static_cast<std::size_t>((nx + 1) * (ny + 1)); }
  std::size_t node(std::int64_t i, std::int64_t j) const {
    return static_cast<std::size_t>(i + (nx + 1) * j);
  }
  double x_max() const { return x0 + a * static_cast<double>(nx); }
  double y_max() const { return y0 + a * static_cast<double>(ny); }
  bool contains(double x, double y) const {
    return x >= x0 && x <= x_max() && y >= y0 && y <= y_max();
  }

  /// Bilinear interpolation (eq. 28) of the nodal field `f` at (x, y); 0 outside the grid
  /// (there is no gas outside the interface grid: ambient, zero overpressure).
  double interpolate(std::span<const double> f, double x, double y) const {
    if (!contains(x, y)) return 0.0;
    const double s = (x - x0) / a, t = (y - y0) / a;
    auto i = static_cast<std::int64_t>(std::floor(s));
    auto j = static_cast<std::int64_t>(std::floor(t));
    if (i >= nx) i = nx - 1;
    if (j >= ny) j = ny - 1;
    const double u = s - static_cast<double>(i), v = t - static_cast<double>(j);
    return (1 - u) * (1 - v) * f[node(i, j)] + u * (1 - v) * f[node(i + 1, j)] +
           (1 - u) * v * f[node(i, j + 1)] + u * v * f[node(i + 1, j + 1)];
  }
};

/// V_n = t ∫ N_n dΩ over the whole grid: a² t inside, a² t/2 on an edge, a² t/4 at a corner.
std::vector<double> node_volumes(const Grid& g);

}  // namespace blast::grid
