// blast::gas — the work a gas of fixed mass does along its isentrope (its isotherm for the
// isothermal law) when its volume goes from V0 to V1: step 8's work at a large change of pore
// volume, where the mid-point work p dV has no root or a wrong one (docs/GAS.md, "Step 8 for any
// change of pore volume").
//
// The Cook law (eq. 33) and the ideal gas are of the form P = Gamma(rho) rho e with e = c_v T
// (Cook: Gamma = (R/c_v) / (1 - rho alpha(rho)), ideal: Gamma = R/c_v), so along dU = -P dV
//     d ln U = -Gamma(M/V) d ln V,   U1 = U0 exp( integral from ln V1 to ln V0 of Gamma d ln V ),
// which is > 0 and finite for every V1 > 0. The integral is a composite 3-point Gauss-Legendre
// rule over `panels` equal panels in ln V: exact for the ideal gas, error O(panels^-6) for Cook
// (Isentrope.* in tests/unit/gas/test_step8_isentrope.cpp). The isothermal law has
// P V = M R T0 and the work M R T0 ln(V1 / V0).
#pragma once

#include "gas_solver/eos/cook.hpp"
#include "gas_solver/eos/isothermal.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <type_traits>

namespace blast::gas {

/// Gamma(rho) = P / (rho e) of a law with P proportional to T (Cook, ideal), rho in kg/m³.
template <class Law>
inline double gruneisen(const Law& law, double rho) {
  return law.evaluate_lanes(rho, 1.0).p / (rho * law.cv());  // P(rho, 1 K) / (rho c_v 1 K)
}

/// The largest Gamma of the law over all densities (the mid-point work's slope bound in step 8):
/// R/c_v for the ideal gas, (R/c_v) / min(1 - rho alpha) = (R/c_v) / (1 - 2.5/e) for Cook
/// (docs/PHYSICS.md §1.6: the minimum is at 2.5 g/cm³); 0 for the isothermal law.
template <class Law>
inline double max_gruneisen(const Law& law) {
  if constexpr (std::is_same_v<Law, IsothermalEos>) {
    return 0.0;
  } else if constexpr (std::is_same_v<Law, CookEos>) {
    return law.gas_constant() / (law.cv() * CookEos::covolume_denominator(Density_g_cm3{2.5}));
  } else {
    return law.gas_constant() / law.cv();
  }
}

/// Work done by a gas of mass M and energy U0 (J) whose volume goes from V0 to V1 (m³, > 0)
/// along its isentrope (isotherm for the isothermal law): U0 - U1, J.
template <class Law>
inline double isentropic_work(const Law& law, double M, double U0, double V0, double V1,
                              int panels) {
  assert(M > 0.0 && V0 > 0.0 && V1 > 0.0 && panels >= 1);
  const double L0 = std::log(V0), L1 = std::log(V1);
  if constexpr (std::is_same_v<Law, IsothermalEos>) {
    return law.pressure(Density_kg_m3{M / V1}, 0.0) * V1 * (L1 - L0);  // M R T0 ln(V1/V0)
  } else {
    // 3-point Gauss-Legendre on [-1, 1]: nodes 0, +-sqrt(3/5), weights 8/9, 5/9
    const std::array<double, 3> x{-0.7745966692414834, 0.0, 0.7745966692414834};
    const std::array<double, 3> w{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double h = (L0 - L1) / panels;  // panel width in ln V, from ln V1 up to ln V0
    double integral = 0.0;
    for (int k = 0; k < panels; ++k) {
      const double mid = L1 + (k + 0.5) * h;
      double s = 0.0;
      for (std::size_t q = 0; q < 3; ++q) s += w[q] * gruneisen(law, M / std::exp(mid + 0.5 * h * x[q]));
      integral += 0.5 * h * s;
    }
    return U0 - U0 * std::exp(integral);  // U1 = U0 exp(integral)
  }
}

}  // namespace blast::gas
