// blast::gas::IsothermalEos — P = R T0 rho at a fixed temperature T0 (docs/PHYSICS.md §4, G3 and
// G4). The internal energy is carried (and conserved) but does not enter the pressure; it
// is counted with c_v = 0, so U stays whatever the charges released.
#pragma once

#include "gas_solver/eos/cook.hpp"

namespace blast::gas {

class IsothermalEos {
 public:
  IsothermalEos(double gas_constant, double temperature) : R_(gas_constant), T0_(temperature) {}
  double pressure(Density_kg_m3 rho, double /*T*/) const { return R_ * rho.value * T0_; }
  EosPoint evaluate(Density_kg_m3 rho, double T) const { return evaluate_lanes(rho.value, T); }
  /// evaluate() in lanes (step 8's SIMD rows), rho in kg/m³.
  template <class L>
  [[gnu::always_inline]] EosPointOf<L> evaluate_lanes(L rho_kg_m3, L /*T*/) const {
    return {R_ * rho_kg_m3 * T0_, splat<L>(R_ * T0_), splat<L>(0.0)};
  }
  template <class L>
  [[gnu::always_inline]] L temperature(L /*U*/, L /*M*/) const {
    return splat<L>(T0_);
  }
  template <class L>
  [[gnu::always_inline]] L dT_dU(L /*M*/) const {
    return splat<L>(0.0);
  }
  double internal_energy(double /*T*/, double /*M*/) const { return 0.0; }
  double gas_constant() const { return R_; }
  double cv() const { return 0.0; }

 private:
  double R_;
  double T0_;
};

}  // namespace blast::gas
