// The material laws: P is the derivative of W (two code paths), and both are objective.
#include "solid_solver/material/law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::solid::material {
namespace {

template <class L>
void check_derivative(const L& law) {
  const double F[4] = {1.03, 0.02, -0.04, 0.97};
  double P[4];
  law.pk1(F, P);
  for (int k = 0; k < 4; ++k) {
    const double h = 1e-6;
    double Fp[4] = {F[0], F[1], F[2], F[3]}, Fm[4] = {F[0], F[1], F[2], F[3]};
    Fp[k] += h;
    Fm[k] -= h;
    const double dW = (law.energy(Fp) - law.energy(Fm)) / (2 * h);
    EXPECT_NEAR(P[k], dW, 1e-6 * std::abs(law.c.mu)) << L::name << " component " << k;
  }
}

template <class L>
void check_rotation(const L& law) {
  const double U[4] = {1.01, 0.003, 0.003, 0.995};
  const double c = std::cos(0.7), s = std::sin(0.7);
  const double F[4] = {c * U[0] - s * U[2], c * U[1] - s * U[3], s * U[0] + c * U[2], s * U[1] + c * U[3]};
  // 1e-10: E = (FᵀF - I)/2 cancels about two digits at strains of 1e-2, and W squares it.
  EXPECT_NEAR(law.energy(F), law.energy(U), 1e-10 * law.energy(U)) << L::name;
  const double I[4] = {1, 0, 0, 1};
  double P[4];
  law.pk1(I, P);
  for (double p : P) EXPECT_NEAR(p, 0.0, 1e-6) << L::name << ": stress-free reference";
}

TEST(Material, StressIsTheDerivativeOfTheEnergy) {
  const Lame c = lame(28e9, 0.1, Plane::strain);
  check_derivative(StVenantKirchhoff{c});
  check_derivative(NeoHookean{c});
  check_derivative(StVenantKirchhoff{lame(28e9, 0.3, Plane::stress)});
}

TEST(Material, EnergyIsObjective) {
  const Lame c = lame(28e9, 0.25, Plane::strain);
  check_rotation(StVenantKirchhoff{c});
  check_rotation(NeoHookean{c});
}

TEST(Material, PlaneStressWaveSpeed) {
  // Plane stress: c_p² = E / (rho (1 - nu²)); plane strain: E (1-nu) / ((1+nu)(1-2nu) rho).
  const double E = 28e9, nu = 0.1, rho = 4200;
  EXPECT_NEAR(p_wave_speed(lame(E, nu, Plane::stress), rho), std::sqrt(E / (rho * (1 - nu * nu))), 1e-9);
  EXPECT_NEAR(p_wave_speed(lame(E, nu, Plane::strain), rho), 2611.0, 1.0);  // docs/PHYSICS.md §2
}

TEST(Material, FactoryKnowsTheLawsByName) {
  const Lame c = lame(1e9, 0.2, Plane::strain);
  EXPECT_TRUE(std::holds_alternative<NeoHookean>(make_law("neo-hookean", c)));
  EXPECT_TRUE(std::holds_alternative<StVenantKirchhoff>(make_law("stvenant-kirchhoff", c)));
  EXPECT_THROW(make_law("mooney", c), std::invalid_argument);
}

}  // namespace
}  // namespace blast::solid::material
