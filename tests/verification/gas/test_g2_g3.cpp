// G2 (conservation) and G3 (discrete eigenmode) of docs/PHYSICS.md §4.
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace blast::gas {
namespace {

using std::numbers::pi;

TEST(G2, MassAndEnergyConservedToRoundOff) {
  // a closed box with a burning charge, porous rock (Table 1 lambda), Gauss and closed-form H
  for (const HForm form : {HForm::ClosedForm, HForm::Gauss}) {
    const grid::Grid g = testing::square_grid(12, 1.0, -0.5, -0.5);
    Params prm;
    prm.h_form = form;
    prm.permeability_max = 3e-6;
    GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)},
                  Charge{Circle{{0.0, 0.0}, 0.2}, 850.0, 1725.0, 3.7e6, {0.0, 0.0}, 0.0});
    std::vector<double> vs = grid::node_volumes(g);
    for (std::size_t n = 0; n < vs.size(); ++n) vs[n] *= 0.3 + 0.4 * std::sin(0.7 * static_cast<double>(n)) * std::sin(0.7 * static_cast<double>(n));
    gas.initialise(vs, 0.0);
    ExplicitIntegrator(0.9, 1000000).advance(gas, 2e-4);
    const Diagnostics d = gas.diagnostics();
    EXPECT_GT(gas.counters.substeps, 10);
    EXPECT_EQ(gas.detonation.burnt(), gas.detonation.charge_nodes());
    EXPECT_LT(std::abs(d.mass_error), 1e-12) << "mass error";
    EXPECT_LT(std::abs(d.energy_error), 1e-12) << "energy error";
    EXPECT_GT(d.work, 0.0);  // the gas compressed the solid (eq. 34) and did work on it
  }
}

/// The linearised problem of G3: phi = 1, V_n lumped, H = t rho0 K pattern with
/// t rho0 K c² = D = 1, p = c² rho. One forward-Euler step with the solver's own kernels.
struct LinearG3 {
  grid::Grid g;
  State s;
  LinearG3(std::size_t n) : g(testing::square_grid(n, 1.0)), s(g) {
    for (std::size_t e = 0; e < s.coef.size(); ++e) s.coef[e] = 0.0;
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) s.coef[pelem(g, i, j)] = 1.0;  // D = 1
  }
  void set_mode(int k, int l) {
    for (std::int64_t j = 0; j <= g.ny; ++j)
      for (std::int64_t i = 0; i <= g.nx; ++i)
        s.M[g.node(i, j)] = s.V[g.node(i, j)] * std::cos(k * pi * g.x(i)) * std::cos(l * pi * g.y(j));
  }
  void step(double dt) {
    for (std::size_t n = 0; n < g.node_count(); ++n)
      s.p[n] = s.M[n] / s.V[n];  // p = c² rho, c = 1
    pad_pressure(g, s);
    fluxes_closed_form(g, s);  // eq. 30 corrected, per-node gather
    update_mass_energy(s, dt); // eq. 31
  }
  double amplitude() const { return s.M[0] / s.V[0]; }  // the mode is 1 at node (0, 0)
  double lambda_h(int k, int l) const {
    const double c1 = std::cos(k * pi * g.a), c2 = std::cos(l * pi * g.a);
    return (8 - 2 * c1 - 2 * c2 - 4 * c1 * c2) / (3 * g.a * g.a);
  }
};

TEST(G3, EachForwardEulerStepMultipliesTheModeByExactly1MinusDtLambda) {
  for (const auto& [k, l] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{7, 8}}) {
    LinearG3 G(8);
    G.set_mode(k, l);
    const double dt = 0.2 * G.g.a * G.g.a;
    const std::vector<double> before = G.s.M;
    G.step(dt);
    const double f = 1.0 - dt * G.lambda_h(k, l);
    double worst = 0.0, scale = 0.0;
    for (std::size_t n = 0; n < before.size(); ++n) {
      worst = std::max(worst, std::abs(G.s.M[n] - f * before[n]) / G.s.V[n]);
      scale = std::max(scale, std::abs(before[n]) / G.s.V[n]);
    }
    EXPECT_LE(worst, 1e-12 * scale) << "mode (" << k << ", " << l << ")";
  }
}

TEST(G3, ConvergesInSpaceAtSecondOrderToTheContinuousDecay) {
  const double T = 0.05, dt = 2e-7;  // tiny dt: the time error is below 1 % of the space error
  const double exact = std::exp(-2 * pi * pi * T);
  std::vector<double> err;
  for (std::size_t n : {4u, 8u, 16u, 32u}) {
    LinearG3 G(n);
    G.set_mode(1, 1);
    const auto steps = static_cast<long>(std::llround(T / dt));
    for (long s = 0; s < steps; ++s) G.step(dt);
    err.push_back(std::abs(G.amplitude() - exact));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log2(err[r] / err[r + 1]);
    std::cout << "[ figures ] G3 space: error " << err[r + 1] << ", observed order " << order << "\n";
    EXPECT_NEAR(order, 2.0, 0.2);
  }
}

TEST(G3, ConvergesInTimeAtFirstOrder) {
  // against the semi-discrete decay exp(-lambda_h T) of the same grid, so that only the time
  // error remains
  const double T = 0.05;
  std::vector<double> err;
  for (long steps : {50L, 100L, 200L, 400L}) {
    LinearG3 G(16);
    G.set_mode(1, 1);
    for (long s = 0; s < steps; ++s) G.step(T / static_cast<double>(steps));
    err.push_back(std::abs(G.amplitude() - std::exp(-G.lambda_h(1, 1) * T)));
  }
  for (std::size_t r = 0; r + 1 < err.size(); ++r) {
    const double order = std::log2(err[r] / err[r + 1]);
    std::cout << "[ figures ] G3 time: error " << err[r + 1] << ", observed order " << order << "\n";
    EXPECT_NEAR(order, 1.0, 0.2);
  }
}

}  // namespace
}  // namespace blast::gas
