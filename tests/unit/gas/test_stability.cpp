// Stability of the integrators (docs/PHYSICS.md §3): explicit under and over its bound, implicit far
// above it.
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/integrators/implicit.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace blast::gas {
namespace {

/// A 16x16 closed box, porosity 0.5 (and 0.05 in one corner block, floor-limited cells
/// included), Cook gas with a Gaussian bump and a checkerboard on top: the highest mode of
/// the stencil is excited from the start.
GasSolver rough_gas(std::int64_t n = 16) {
  const grid::Grid g = testing::square_grid(n, 1.0);
  Params prm;
  prm.ambient_pressure = 1e5;
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)}, std::nullopt);
  std::vector<double> vs(g.node_count());
  const std::vector<double> V = grid::node_volumes(g);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const bool tight = i < n / 4 && j < n / 4;
      vs[g.node(i, j)] = (tight ? (i + j == 0 ? 1.0 : 0.95) : 0.5) * V[g.node(i, j)];
    }
  gas.initialise(vs, 0.0);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t k = g.node(i, j);
      const double r2 = std::pow(g.x(i) - 0.6, 2) + std::pow(g.y(j) - 0.5, 2);
      const double rho = 50.0 + 700.0 * std::exp(-r2 / 0.03) * (1.0 + 0.3 * ((i + j) % 2 ? 1 : -1));
      gas.s.M[k] = rho * gas.s.Vp[k];
      gas.s.U[k] = 2.5e6 * gas.s.M[k];
    }
  gas.finish_step(0.0);
  gas.balance = Balance{};  // the balance starts from this state
  gas.balance.initial_mass = testing::sum(gas.s.M);
  gas.balance.initial_energy = testing::sum(gas.s.U);
  return gas;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

TEST(Stability, ExplicitAt09TimesItsBoundStaysBoundedAndPositiveFor10000Steps) {
  GasSolver gas = rough_gas();
  const ExplicitIntegrator ex(0.9, 1000000);
  const double p_max0 = max_of(gas.s.p);
  double p_max = 0.0, m_min = 1e300;
  for (int k = 0; k < 10000; ++k) {
    const double b = ExplicitIntegrator::bound(gas);
    ex.step(gas, 0.9 * b);
    p_max = std::max(p_max, max_of(gas.s.p));
    m_min = std::min(m_min, min_of(gas.s.M));
  }
  EXPECT_GT(m_min, 0.0);
  EXPECT_LE(p_max, 1.001 * p_max0);
  EXPECT_GT(min_of(gas.s.p), 0.0);
  EXPECT_LT(std::abs(gas.diagnostics().mass_error), 1e-12);
  EXPECT_LT(std::abs(gas.diagnostics().energy_error), 1e-12);
}

TEST(Stability, ExplicitAskedFor15TimesItsBoundRefusesOrSubSteps) {
  GasSolver gas = rough_gas();
  const ExplicitIntegrator ex(0.9, 1000000);
  const double b = ExplicitIntegrator::bound(gas);
  const std::vector<double> M0 = gas.s.M;
  try {
    ex.step(gas, 1.5 * b);
    FAIL() << "a step of 1.5x the bound was accepted";
  } catch (const StabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the stability bound"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gas.time_integration"), std::string::npos) << e.what();
  }
  EXPECT_EQ(gas.s.M, M0);  // refused before touching anything
  // advance() asked for the same interval reduces the step: sub-steps, positive, finite
  gas.counters = {};
  ExplicitIntegrator(0.9, 1000000).advance(gas, 1.5 * b);
  EXPECT_GE(gas.counters.substeps, 2);
  EXPECT_GT(min_of(gas.s.M), 0.0);
  for (double p : gas.s.p) ASSERT_TRUE(std::isfinite(p));
}

TEST(Stability, ImplicitAt100TimesTheExplicitBoundIsBoundedPositiveAndConservative) {
  GasSolver gas = rough_gas();
  ImplicitIntegrator im(ImplicitOptions{});
  const double p_max0 = max_of(gas.s.p);
  const double b = ExplicitIntegrator::bound(gas);
  for (int k = 0; k < 20; ++k) {
    im.step(gas, 100.0 * b);
    EXPECT_GT(min_of(gas.s.M), 0.0) << "step " << k;
    EXPECT_GT(min_of(gas.s.p), 0.0) << "step " << k;
    EXPECT_LE(max_of(gas.s.p), 1.001 * p_max0) << "step " << k;
  }
  EXPECT_LT(std::abs(gas.diagnostics().mass_error), 1e-13);
  EXPECT_LT(std::abs(gas.diagnostics().energy_error), 1e-13);
  EXPECT_EQ(gas.balance.clipped_mass, 0.0);
  std::cout << "[ figures ] implicit 20 steps of 100x the explicit bound " << b << " s: "
            << gas.counters.newton_iterations << " Newton, " << gas.counters.linear_iterations
            << " CG iterations; pressure range [" << min_of(gas.s.p) << ", " << max_of(gas.s.p)
            << "] Pa\n";
}

}  // namespace
}  // namespace blast::gas
