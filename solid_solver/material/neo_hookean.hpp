// blast::solid::material — compressible neo-Hookean:
// W = mu/2 (F:F - 2) - mu ln J + lambda/2 (ln J)², P = mu F + (lambda ln J - mu) F⁻ᵀ.
// In plane strain (F33 = 1) this is the exact 3D law. In plane stress it uses the reduced
// lambda* of elasticity.hpp: exact at small strain, an approximation at large strain
// (documented in docs/SOLID.md).
#pragma once

#include "solid_solver/material/elasticity.hpp"

#include <cmath>

namespace blast::solid::material {

struct NeoHookean {
  static constexpr std::string_view name = "neo-hookean";
  Lame c;

  void pk1(const double F[4], double P[4]) const {
    const double J = F[0] * F[3] - F[1] * F[2];
    const double k = (c.lambda * std::log(J) - c.mu) / J;  // J <= 0 (inverted): NaN, reported
    P[0] = c.mu * F[0] + k * F[3];
    P[1] = c.mu * F[1] - k * F[2];
    P[2] = c.mu * F[2] - k * F[1];
    P[3] = c.mu * F[3] + k * F[0];
  }
  /// Second Piola–Kirchhoff stress S = mu (I - C⁻¹) + lambda ln J C⁻¹, {S11, S22, S12}.
  void pk2(const double F[4], double S[3]) const {
    const double C11 = F[0] * F[0] + F[2] * F[2], C22 = F[1] * F[1] + F[3] * F[3];
    const double C12 = F[0] * F[1] + F[2] * F[3];
    const double J = F[0] * F[3] - F[1] * F[2];
    const double k = (c.lambda * std::log(J) - c.mu) / (J * J);  // (lambda ln J - mu) / det C
    S[0] = c.mu + k * C22;
    S[1] = c.mu + k * C11;
    S[2] = -k * C12;
  }
  double energy(const double F[4]) const {
    const double J = F[0] * F[3] - F[1] * F[2];
    const double lj = std::log(J);
    return 0.5 * c.mu * (F[0] * F[0] + F[1] * F[1] + F[2] * F[2] + F[3] * F[3] - 2.0) - c.mu * lj +
           0.5 * c.lambda * lj * lj;
  }
};

}  // namespace blast::solid::material
