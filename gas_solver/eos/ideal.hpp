// blast::gas::IdealEos — P = R rho T, T = U/(c_v M). For verification and for the ambient
// gas; the Cook law (eq. 33) tends to it as rho -> 0.
#pragma once

#include "gas_solver/eos/caloric.hpp"
#include "gas_solver/eos/cook.hpp"

namespace blast::gas {

class IdealEos : public ConstantCvGas {
 public:
  using ConstantCvGas::ConstantCvGas;
  double pressure(Density_kg_m3 rho, double T) const { return R_ * rho.value * T; }
  EosPoint evaluate(Density_kg_m3 rho, double T) const { return evaluate_lanes(rho.value, T); }
  /// evaluate() in lanes (step 8's SIMD rows), rho in kg/m³.
  template <class L>
  [[gnu::always_inline]] EosPointOf<L> evaluate_lanes(L rho_kg_m3, L T) const {
    return {R_ * rho_kg_m3 * T, R_ * T, R_ * rho_kg_m3};
  }
};

}  // namespace blast::gas
