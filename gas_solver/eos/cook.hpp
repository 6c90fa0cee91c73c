// blast::gas::CookEos — the non-ideal detonation-gas law of eq. 33.
//
//   P = R rho T / (1 - rho alpha(rho)),  alpha = exp(-0.4 rho)   (rho in g/cm³, alpha in cm³/g)
//
// with the units of PHYSICS.md §1.6: the co-volume term takes a Density_g_cm3, the public
// functions take Density_kg_m3 and convert at this boundary only. Temperature T = U/(c_v M)
// (paper, step-8 item 2).
#pragma once

#include "gas_solver/eos/caloric.hpp"
#include "gas_solver/eos/exp.hpp"
#include "gas_solver/units.hpp"

namespace blast::gas {

/// Pressure and its partial derivatives at one state.
struct EosPoint {
  double p;        ///< Pa
  double dp_drho;  ///< Pa/(kg/m³) at fixed T (= c_e², fixed specific energy, PHYSICS.md §3)
  double dp_dT;    ///< Pa/K at fixed rho
};

class CookEos : public ConstantCvGas {
 public:
  using ConstantCvGas::ConstantCvGas;

  /// 1 - rho alpha(rho) of eq. 33; rho in g/cm³ (PHYSICS.md §1.6). Never below 0.080.
  static double covolume_denominator(Density_g_cm3 rho) {
    return 1.0 - rho.value * exp_inline(-0.4 * rho.value);
  }

  /// eq. 33, Pa.
  double pressure(Density_kg_m3 rho, double T) const {
    return R_ * rho.value * T / covolume_denominator(to_g_cm3(rho));
  }

  EosPoint evaluate(Density_kg_m3 rho, double T) const {
    const double r = to_g_cm3(rho).value;                 // g/cm³, PHYSICS.md §1.6
    const double alpha = exp_inline(-0.4 * r);             // cm³/g (inline: vectorised loops)
    const double den = 1.0 - r * alpha;
    const double f = rho.value / den;                     // kg/m³
    // d/drho [rho/(1 - rho alpha)] = (1 - 0.4 rho² alpha)/(1 - rho alpha)², rho in g/cm³
    const double df = (1.0 - 0.4 * r * r * alpha) / (den * den);
    return {R_ * f * T, R_ * df * T, R_ * f};
  }
};

}  // namespace blast::gas
