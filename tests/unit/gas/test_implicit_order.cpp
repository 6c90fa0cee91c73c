// The implicit gas integrator's temporal order against an exact solution
// (gas_solver/integrators/implicit.hpp): one G-cell of porosity 1, isothermal gas (p = R T0 rho,
// linear), closed boundary. The element's mean density is the mean of its four nodes', which the
// x-mode (+1, -1, +1, -1) leaves unchanged, so its coefficient t rho_e K_max is constant and the
// mass equation M' = -H p is linear: the mode's amplitude decays as exp(-kappa t) exactly, with
// kappa = t rho0 K_max R T0 / V_n (H's eigenvalue for that mode is the coefficient itself;
// V_n = a² t / 4). Fixed steps: backward Euler, order 1. Steps set by step_tolerance: the
// estimate is (h²/2)|M''|, so h ~ sqrt(tol) and the error at T goes as tol^(1/2). TR-BDF2:
// fixed steps order 2, each step the scheme's own factor R(-kappa h) exactly; steps set by the
// tolerance: its estimate is O(h³), so h ~ tol^(1/3) and the error goes as tol^(2/3).
#include "gas_solver/integrators/implicit.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace blast::gas {
namespace {

constexpr double kRho0 = 10.0, kR = 400.0, kT0 = 2500.0, kAmp = 0.5;

struct OneCell {
  GasSolver gas;
  double kappa;
  OneCell()
      : gas(testing::square_grid(1, 1.0), params(), Eos{IsothermalEos(kR, kT0)}, std::nullopt),
        kappa(0.0) {
    const std::vector<double> vs(4, 0.0);  // no solid: porosity 1
    gas.initialise(vs, 0.0);
    for (std::size_t n = 0; n < 4; ++n) {
      const double mode = (n % 2 == 0) ? 1.0 : -1.0;  // nodes i + 2 j: +1 at i = 0, -1 at i = 1
      gas.s.M[n] = kRho0 * (1.0 + kAmp * mode) * gas.s.V[n];
    }
    gas.finish_step(0.0);  // step 8: p = R T0 M / V
    const double Vn = gas.grid.a * gas.grid.a * gas.grid.thickness / 4.0;
    kappa = gas.grid.thickness * kRho0 * gas.prm.permeability_max * kR * kT0 / Vn;
  }
  static Params params() {
    Params p;
    p.inv_lambda = 0.0;  // rigid
    p.open_boundary = false;
    return p;
  }
  /// The mode's amplitude relative to rho0, from node 0.
  double amplitude() const { return gas.s.M[0] / (gas.s.V[0] * kRho0) - 1.0; }
};

ImplicitOptions options(double step_tolerance,
                        ImplicitScheme scheme = ImplicitScheme::BackwardEuler) {
  ImplicitOptions o;
  o.scheme = scheme;
  o.step_tolerance = step_tolerance;
  o.newton_tolerance = 1e-14;
  return o;
}

/// TR-BDF2's amplification factor for y' = -y at step z (gamma = 2 - sqrt 2,
/// gas_solver/integrators/implicit.hpp):
/// the trapezoid to gamma z, then BDF2 with d = gamma / 2, w = sqrt 2 / 4.
double tr_bdf2_factor(double z) {
  const double d = 1.0 - std::sqrt(2.0) / 2.0, w = std::sqrt(2.0) / 4.0;
  const double g = (1.0 - d * z) / (1.0 + d * z);
  return (1.0 - w * z * (1.0 + g)) / (1.0 + d * z);
}

TEST(ImplicitOrder, FixedStepsConvergeAtFirstOrderToTheExactDecay) {
  std::vector<double> err;
  for (const long steps : {10L, 20L, 40L, 80L}) {
    OneCell c;
    const double T = 1.0 / c.kappa;  // one e-folding
    ImplicitIntegrator im(options(1.0));
    for (long s = 0; s < steps; ++s) im.step(c.gas, T / static_cast<double>(steps));
    err.push_back(std::abs(c.amplitude() - kAmp * std::exp(-1.0)));
    // backward Euler's own factor per step, exactly (linear problem, Newton to 1e-14)
    EXPECT_TRUE(testing::near_rel(c.amplitude(),
                                  kAmp * std::pow(1.0 + 1.0 / static_cast<double>(steps),
                                                  -static_cast<double>(steps)),
                                  1e-9));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log2(err[r] / err[r + 1]);
    std::cout << "[ figures ] implicit fixed steps: error " << err[r + 1] << ", observed order "
              << order << "\n";
    EXPECT_NEAR(order, 1.0, 0.2);
  }
}

TEST(ImplicitOrder, StepsSetByTheToleranceGiveAnErrorOfOrderOneHalfInIt) {
  std::vector<double> err;
  std::vector<long> steps;
  for (const double tol : {1.6e-3, 4e-4, 1e-4, 2.5e-5}) {
    OneCell c;
    const double T = 1.0 / c.kappa;
    ImplicitIntegrator im(options(tol));
    im.advance(c.gas, T);  // one call: the controller alone sets the steps
    err.push_back(std::abs(c.amplitude() - kAmp * std::exp(-1.0)));
    steps.push_back(c.gas.counters.substeps);
    EXPECT_NEAR(c.gas.t, T, 1e-15 * T);
    EXPECT_GT(im.rejected_steps(), 0) << "the first try, the whole interval, passes tol " << tol;
    // rejected tries leave no trace: the mass of the start, 4 rho0 V_n (the mode sums to 0)
    EXPECT_TRUE(testing::near_rel(testing::sum(c.gas.s.M), 4.0 * kRho0 * c.gas.s.V[0], 1e-14));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log(err[r] / err[r + 1]) / std::log(4.0);  // tol / 4 each
    std::cout << "[ figures ] implicit, step_tolerance / 4: " << steps[r + 1]
              << " steps, error " << err[r + 1] << ", observed order in the tolerance " << order
              << "\n";
    EXPECT_NEAR(order, 0.5, 0.1);
    EXPECT_GT(steps[r + 1], steps[r]);
  }
}

TEST(ImplicitOrder, TrBdf2FixedStepsConvergeAtSecondOrderToTheExactDecay) {
  std::vector<double> err;
  for (const long steps : {5L, 10L, 20L, 40L}) {
    OneCell c;
    const double T = 1.0 / c.kappa;
    ImplicitIntegrator im(options(1.0, ImplicitScheme::TrBdf2));
    for (long s = 0; s < steps; ++s) im.step(c.gas, T / static_cast<double>(steps));
    err.push_back(std::abs(c.amplitude() - kAmp * std::exp(-1.0)));
    const double z = 1.0 / static_cast<double>(steps);
    EXPECT_TRUE(testing::near_rel(c.amplitude(),
                                  kAmp * std::pow(tr_bdf2_factor(z), static_cast<double>(steps)),
                                  1e-9));
    EXPECT_TRUE(testing::near_rel(testing::sum(c.gas.s.M), 4.0 * kRho0 * c.gas.s.V[0], 1e-14));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log2(err[r] / err[r + 1]);
    std::cout << "[ figures ] TR-BDF2 fixed steps: error " << err[r + 1] << ", observed order "
              << order << "\n";
    EXPECT_NEAR(order, 2.0, 0.2);
  }
}

TEST(ImplicitOrder, TrBdf2StepsSetByTheToleranceGiveAnErrorOfOrderTwoThirdsInIt) {
  std::vector<double> err;
  std::vector<long> steps;
  for (const double tol : {1e-3, 1.25e-4, 1.5625e-5, 1.953125e-6}) {  // tol / 8 each
    OneCell c;
    const double T = 1.0 / c.kappa;
    ImplicitIntegrator im(options(tol, ImplicitScheme::TrBdf2));
    im.advance(c.gas, T);
    err.push_back(std::abs(c.amplitude() - kAmp * std::exp(-1.0)));
    steps.push_back(c.gas.counters.substeps);
    EXPECT_NEAR(c.gas.t, T, 1e-15 * T);
    EXPECT_TRUE(testing::near_rel(testing::sum(c.gas.s.M), 4.0 * kRho0 * c.gas.s.V[0], 1e-14));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log(err[r] / err[r + 1]) / std::log(8.0);
    std::cout << "[ figures ] TR-BDF2, step_tolerance / 8: " << steps[r + 1] << " steps, error "
              << err[r + 1] << ", observed order in the tolerance " << order << "\n";
    EXPECT_NEAR(order, 2.0 / 3.0, 0.15);
    EXPECT_GT(steps[r + 1], steps[r]);
  }
}

}  // namespace
}  // namespace blast::gas
