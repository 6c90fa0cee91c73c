// The explicit bound keeps every node's mass non-negative (gas_solver/update.hpp, bound_speed2;
// docs/STRESS.md, "The explicit bound and a node's mass"): a step at the bound takes out of a
// node at most the mass it holds, whatever the EOS's c_e² there. The Cook law's c_e² = dp/drho
// falls below p/rho above 2.5 g/cm³ and is negative between 2.73 and 8.28 g/cm³; a node
// compressed into that band (rock sweeping over it) lost more than it held at the bound taken
// on c_e² alone (the 96² G-mesh at a 2.5 µs window, docs/STRESS.md).
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/padded.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

namespace blast::gas {
namespace {

TEST(ExplicitPositivity, TheCookLawsSoundSpeedFallsBelowPOverRhoAboveTwoAndAHalfGramsPerCc) {
  // the premise of the tests below, at the dense node itself
  for (const double r : {2.0, 3.0, 5.0, 8.0, 12.0}) {
    const GasSolver gas = testing::box_with_dense_node(1000.0 * r, 0.05);
    const std::size_t c = gas.grid.node(3, 3);
    ASSERT_TRUE(testing::near_rel(gas.s.rho[c], 1000.0 * r, 1e-12));
    const double p_over_rho = gas.s.p[c] / gas.s.rho[c];
    if (r < 2.5)
      EXPECT_GT(gas.s.c2[c], p_over_rho) << r;
    else
      EXPECT_LT(gas.s.c2[c], p_over_rho) << r;
    EXPECT_EQ(gas.s.c2[c] < 0.0, r > 2.73 && r < 8.28) << r << " g/cm³: " << gas.s.c2[c];
    EXPECT_EQ(bound_speed2(gas.s, c), std::max(gas.s.c2[c], p_over_rho));
  }
}

TEST(ExplicitPositivity, AStepAtTheBoundLeavesEveryNodeANonNegativeMassAtAnyDensity) {
  // from a gas as dilute as its neighbours to one past the Cook law's band of negative c_e²
  for (const double r : {0.1, 1.0, 2.5, 3.0, 4.0, 6.0, 8.0, 10.0, 20.0}) {
    GasSolver gas = testing::box_with_dense_node(1000.0 * r, 0.05);
    const std::size_t c = gas.grid.node(3, 3);
    const double m0 = gas.s.M[c];
    const double b = ExplicitIntegrator::bound(gas);
    ASSERT_GT(b, 0.0);
    // the outflow of the dense node at the bound, as the step takes it
    fluxes(gas.grid, gas.prm, gas.s);
    const double out = b * gas.s.q[c];
    EXPECT_GT(out, 0.0) << r;
    EXPECT_LE(out, m0 * (1.0 + 1e-12)) << r << " g/cm³: the step takes " << out / m0
                                       << " times the node's mass";
    const ExplicitIntegrator ex(1.0, 1000);
    ex.step(gas, b);
    EXPECT_GE(*std::min_element(gas.s.M.begin(), gas.s.M.end()), -1e-12 * m0) << r;
  }
}

TEST(ExplicitPositivity, TheBoundIsTheMassLimitWherePOverRhoExceedsTheSoundSpeed) {
  // at 4 g/cm³ (c_e² < 0) the dense node sets the bound, and the bound is exactly
  // Vp rho / (H_nn p) = M / (H_nn p) there: the largest step that keeps its mass
  GasSolver gas = testing::box_with_dense_node(4000.0, 0.05);
  const grid::Grid& g = gas.grid;
  const std::size_t c = g.node(3, 3);
  ASSERT_LT(gas.s.c2[c], 0.0);
  const double b = ExplicitIntegrator::bound(gas);  // element coefficients too
  double hnn = 0.0;
  for (const auto& [i, j] : {std::pair{2, 2}, std::pair{3, 2}, std::pair{2, 3}, std::pair{3, 3}})
    hnn += (4.0 / 6.0) * gas.s.coef[pelem(g, i, j)];
  EXPECT_TRUE(testing::near_rel(b, gas.s.M[c] / (hnn * gas.s.p[c]), 1e-13));
}

}  // namespace
}  // namespace blast::gas
