#include "solid_solver/loads/pressure.hpp"

#include "solid_solver/loads/grid_traction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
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

WettedEdges gas_boundary_mouths(std::span<const std::int32_t> a, std::span<const std::int32_t> b,
                                std::span<const std::uint8_t> wet,
                                std::span<const std::uint8_t> crack, std::size_t nodes) {
  assert(a.size() == b.size() && wet.size() == a.size() && crack.size() == a.size());
  // balance[n] = wetted edges into n - wetted edges out of n: > 0 a chain end, < 0 a start;
  // only the ends and starts on a crack count (the scene's own ends are its choice).
  std::vector<std::int32_t> balance(nodes, 0), next(nodes, -1);
  std::vector<std::uint8_t> on_crack(nodes, 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto i = static_cast<std::size_t>(a[k]), j = static_cast<std::size_t>(b[k]);
    next[i] = b[k];
    if (wet[k]) ++balance[j], --balance[i];
    if (crack[k]) on_crack[i] = on_crack[j] = 1;
  }
  WettedEdges mouths;
  for (std::size_t n = 0; n < nodes; ++n) {
    if (!on_crack[n]) continue;
    for (; balance[n] > 0; --balance[n]) {
      // Along the boundary loop to the first crack node where a wetted chain starts.
      auto cur = static_cast<std::int32_t>(n);
      bool found = false;
      for (std::size_t step = 0; step < a.size() && !found; ++step) {
        cur = next[static_cast<std::size_t>(cur)];
        if (cur < 0) break;
        const auto c = static_cast<std::size_t>(cur);
        found = on_crack[c] && balance[c] < 0;
      }
      if (!found) continue;  // a loop without such a start: nothing to close
      ++balance[static_cast<std::size_t>(cur)];
      mouths.a.push_back(static_cast<std::int32_t>(n));
      mouths.b.push_back(cur);
    }
  }
  return mouths;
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
                           fy.data(), work_);
}

void UniformPressureLoad::add(const fem::Solid& s, double t, std::span<double> fx,
                              std::span<double> fy) {
  const double p = p_(t);
  add_pressure_forces(
      edges_, s.x.data(), s.y.data(), [p](double, double) { return p; }, s.thickness(), fx.data(),
      fy.data());
}

}  // namespace blast::solid::loads
