// blast::solid::material — St. Venant–Kirchhoff: S = lambda tr(E) I + 2 mu E,
// E = (FᵀF - I)/2, P = F S; W = lambda/2 tr(E)² + mu E:E.
#pragma once

#include "solid_solver/material/elasticity.hpp"

namespace blast::solid::material {

struct StVenantKirchhoff {
  static constexpr std::string_view name = "stvenant-kirchhoff";
  Lame c;

  /// First Piola–Kirchhoff stress P(F).
  void pk1(const double F[4], double P[4]) const {
    const double E11 = 0.5 * (F[0] * F[0] + F[2] * F[2] - 1.0);
    const double E22 = 0.5 * (F[1] * F[1] + F[3] * F[3] - 1.0);
    const double E12 = 0.5 * (F[0] * F[1] + F[2] * F[3]);
    const double tr = E11 + E22;
    const double S11 = c.lambda * tr + 2 * c.mu * E11;
    const double S22 = c.lambda * tr + 2 * c.mu * E22;
    const double S12 = 2 * c.mu * E12;
    P[0] = F[0] * S11 + F[1] * S12;
    P[1] = F[0] * S12 + F[1] * S22;
    P[2] = F[2] * S11 + F[3] * S12;
    P[3] = F[2] * S12 + F[3] * S22;
  }
  /// Second Piola–Kirchhoff stress S(F) = lambda tr(E) I + 2 mu E, {S11, S22, S12}
  /// (material frame: a rigid rotation leaves it 0; fracture's stress measure).
  void pk2(const double F[4], double S[3]) const {
    const double E11 = 0.5 * (F[0] * F[0] + F[2] * F[2] - 1.0);
    const double E22 = 0.5 * (F[1] * F[1] + F[3] * F[3] - 1.0);
    const double E12 = 0.5 * (F[0] * F[1] + F[2] * F[3]);
    const double tr = E11 + E22;
    S[0] = c.lambda * tr + 2 * c.mu * E11;
    S[1] = c.lambda * tr + 2 * c.mu * E22;
    S[2] = 2 * c.mu * E12;
  }
  /// Strain energy per reference volume W(F).
  double energy(const double F[4]) const {
    const double E11 = 0.5 * (F[0] * F[0] + F[2] * F[2] - 1.0);
    const double E22 = 0.5 * (F[1] * F[1] + F[3] * F[3] - 1.0);
    const double E12 = 0.5 * (F[0] * F[1] + F[2] * F[3]);
    const double tr = E11 + E22;
    return 0.5 * c.lambda * tr * tr + c.mu * (E11 * E11 + E22 * E22 + 2 * E12 * E12);
  }
};

}  // namespace blast::solid::material
