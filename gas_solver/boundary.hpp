// blast::gas — the outer boundary of the G-mesh (gas.boundary).
//
//  * "closed": no flux (the natural condition of eq. 22 with q_g = 0); nothing to do.
//  * "open": the boundary nodes are held at the ambient state (pressure p_a, temperature
//    T_a); whatever mass and energy the flux brought there has left the domain and is
//    counted as escaped.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/eos/eos.hpp"
#include "gas_solver/params.hpp"
#include "gas_solver/state.hpp"

#include <vector>

namespace blast::gas {

class OpenBoundary {
 public:
  OpenBoundary() = default;
  OpenBoundary(const grid::Grid& g, const Params& prm, const Eos& eos);

  struct Escaped {
    double mass = 0.0;
    double energy = 0.0;
  };
  /// Resets the boundary nodes to the ambient state; returns what left.
  Escaped apply(const Params& prm, State& s) const;
  /// The ambient mass and energy of node n at its pore volume at p_a.
  double ambient_mass(const Params& prm, const State& s, std::size_t n) const;
  const std::vector<std::size_t>& nodes() const { return nodes_; }

 private:
  std::vector<std::size_t> nodes_;
  double rho_a_ = 0.0;  ///< ambient density, kg/m³
  double u_a_ = 0.0;    ///< ambient specific internal energy, J/kg
};

}  // namespace blast::gas
