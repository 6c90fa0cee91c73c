#include "solid_solver/loads/pressure.hpp"

#include "solid_solver/loads/grid_traction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace blast::solid::loads {

WettedEdges wetted_edges(const mesh::BoundaryEdges& edges,
                         const std::array<bool, mesh::kSides>& wet) {
  WettedEdges w;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (wet[static_cast<std::size_t>(edges.side[k])]) {
      w.a.push_back(edges.a[k]);
      w.b.push_back(edges.b[k]);
    }
  return w;
}

void check_gas_pressure(const grid::Grid& g, std::span<const double> p, double ambient, double t) {
  // Policy: the field is an absolute pressure, so it must be finite and >= 0. A gas may
  // round a vacuum to a tiny negative value: up to 1e-9 of the ambient (at least 1e-9 Pa) is
  // accepted as round-off (the load then carries it as it is); beyond that it is refused,
  // as the other participant's fault, not the solid's time step.
  const double tolerance = 1e-9 * std::max(ambient, 1.0);
  for (std::size_t n = 0; n < p.size(); ++n)
    if (!std::isfinite(p[n]) || p[n] < -tolerance)
      throw std::runtime_error(fmt::format(
          "the field \"pressure\" at G-node ({}, {}) is {} Pa at t = {:.6e} s: an absolute "
          "pressure must be finite and >= 0 (tolerance -{:.1e} Pa). The other participant (the "
          "gas) wrote it: the solid did not compute it; check the gas participant's log",
          n % static_cast<std::size_t>(g.nx + 1), n / static_cast<std::size_t>(g.nx + 1), p[n], t,
          tolerance));
}

void GridPressureLoad::add(const fem::Solid& s, double t, std::span<double> fx,
                           std::span<double> fy) {
  nodal_(t, p_);
  check_gas_pressure(grid_, p_, ambient_, t);
  for (double& v : p_) v -= ambient_;  // gauge: the ambient is in equilibrium on the boundary
  // Exactly integrated along each edge: the work-conjugate of the mapping (grid_traction.hpp).
  add_grid_pressure_forces(edges_, s.x.data(), s.y.data(), grid_, p_, s.thickness(), fx.data(),
                           fy.data());
}

void UniformPressureLoad::add(const fem::Solid& s, double t, std::span<double> fx,
                              std::span<double> fy) {
  const double p = p_(t);
  add_pressure_forces(
      edges_, s.x.data(), s.y.data(), [p](double, double) { return p; }, s.thickness(), fx.data(),
      fy.data());
}

}  // namespace blast::solid::loads
