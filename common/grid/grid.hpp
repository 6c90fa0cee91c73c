// blast::grid — the interface grid (G-mesh, docs/DESIGN.md §4): square cells of side a,
// (nx+1)(ny+1) nodes, node (i, j) at x0 + a i, y0 + a j and at index i + (nx+1) j, bilinear
// shape functions (eq. 28). The one grid type of blastsim: the coupler, the gas and the solid
// all use it; the gas's padded stencil layouts are in gas_solver/padded.hpp.
#pragma once

#include <algorithm>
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

  /// How far outside its rectangle a point still counts as on the grid, in cells: the
  /// rounding of x0 + nx a and of a scene's coordinates (a probe put on the grid's edge).
  static constexpr double kEdgeTolerance = 1e-9;

  std::size_t node_count() const { return static_cast<std::size_t>((nx + 1) * (ny + 1)); }
  std::size_t cell_count() const { return static_cast<std::size_t>(nx * ny); }
  std::size_t node(std::int64_t i, std::int64_t j) const {
    return static_cast<std::size_t>(i + (nx + 1) * j);
  }
  double x(std::int64_t i) const { return x0 + a * static_cast<double>(i); }
  double y(std::int64_t j) const { return y0 + a * static_cast<double>(j); }
  double x_max() const { return x(nx); }
  double y_max() const { return y(ny); }
  bool on_boundary(std::int64_t i, std::int64_t j) const {
    return i == 0 || j == 0 || i == nx || j == ny;
  }
  /// (x, y) lies in the closed rectangle [x0, x_max] x [y0, y_max], widened by
  /// kEdgeTolerance cells.
  bool contains(double px, double py) const {
    const double tol = kEdgeTolerance * a;
    return px >= x0 - tol && px <= x_max() + tol && py >= y0 - tol && py <= y_max() + tol;
  }

  /// Bilinear interpolation (eq. 28) of the nodal field `f` (node_count() values) at (x, y).
  /// Outside the grid (!contains(x, y)) it is 0: there is no gas there, and the callers' fields
  /// are zero where there is none (the solid loads p - ambient, docs/DESIGN.md §4); a caller
  /// that needs a value checks that its point is inside first (the gas's probes are, when
  /// the scene is read). Inside, a point within the tolerance of the edge takes the value at
  /// the nearest point of the edge; bilinear fields are reproduced exactly (to rounding).
  double interpolate(std::span<const double> f, double px, double py) const {
    if (!contains(px, py)) return 0.0;
    const double s = std::clamp((px - x0) / a, 0.0, static_cast<double>(nx));
    const double t = std::clamp((py - y0) / a, 0.0, static_cast<double>(ny));
    const auto i = std::min(static_cast<std::int64_t>(s), nx - 1);  // s >= 0: cast = floor
    const auto j = std::min(static_cast<std::int64_t>(t), ny - 1);
    const double u = s - static_cast<double>(i), v = t - static_cast<double>(j);
    return (1 - u) * (1 - v) * f[node(i, j)] + u * (1 - v) * f[node(i + 1, j)] +
           (1 - u) * v * f[node(i, j + 1)] + u * v * f[node(i + 1, j + 1)];
  }
};

/// V_n = t ∫ N_n dΩ over the whole grid: a² t inside, a² t/2 on an edge, a² t/4 at a corner.
std::vector<double> node_volumes(const Grid& g);

}  // namespace blast::grid
