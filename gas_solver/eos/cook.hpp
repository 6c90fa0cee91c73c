// blast::gas::CookEos — the non-ideal detonation-gas law of eq. 33.
//
//   P = R rho T / (1 - rho alpha(rho)),  alpha = exp(-0.4 rho)   (rho in g/cm³, alpha in cm³/g)
//
// with the units of docs/PHYSICS.md §1.6: the co-volume term takes a Density_g_cm3, the public
// functions take Density_kg_m3 and convert at this boundary only. Temperature T = U/(c_v M)
// (paper, step-8 item 2).
#pragma once

#include "gas_solver/eos/caloric.hpp"
#include "gas_solver/eos/exp.hpp"
#include "gas_solver/units.hpp"

namespace blast::gas {

/// Pressure and its partial derivatives at one state (T: a double, or lanes of doubles,
/// gas_solver/lanes.hpp).
template <class T>
struct EosPointOf {
  T p;        ///< Pa
  T dp_drho;  ///< Pa/(kg/m³) at fixed T (= c_e², fixed specific energy, docs/PHYSICS.md §3)
  T dp_dT;    ///< Pa/K at fixed rho
};
using EosPoint = EosPointOf<double>;

class CookEos : public ConstantCvGas {
 public:
  using ConstantCvGas::ConstantCvGas;

  /// 1 - rho alpha(rho) of eq. 33; rho in g/cm³ (docs/PHYSICS.md §1.6). Never below 0.080.
  static double covolume_denominator(Density_g_cm3 rho) {
    return 1.0 - rho.value * exp_inline(-0.4 * rho.value);
  }

  /// eq. 33, Pa.
  double pressure(Density_kg_m3 rho, double T) const {
    return R_ * rho.value * T / covolume_denominator(to_g_cm3(rho));
  }

  /// eq. 33 and its partial derivatives, Pa.
  EosPoint evaluate(Density_kg_m3 rho, double T) const { return evaluate_lanes(rho.value, T); }

  /// evaluate() in lanes (step 8's SIMD rows): rho_kg_m3 in kg/m³, converted here with
  /// to_g_cm3's factor (docs/PHYSICS.md §1.6).
  template <class L>
  [[gnu::always_inline]] EosPointOf<L> evaluate_lanes(L rho_kg_m3, L T) const {
    const L r = rho_kg_m3 * kGcm3PerKgm3;  // g/cm³, docs/PHYSICS.md §1.6
    const L alpha = exp_lanes(-0.4 * r);   // cm³/g (inline: vectorised loops)
    const L den = 1.0 - r * alpha;
    const L f = rho_kg_m3 / den;  // kg/m³
    // d/drho [rho/(1 - rho alpha)] = (1 - 0.4 rho² alpha)/(1 - rho alpha)², rho in g/cm³
    const L df = (1.0 - 0.4 * r * r * alpha) / (den * den);
    return {R_ * f * T, R_ * df * T, R_ * f};
  }
};

}  // namespace blast::gas
