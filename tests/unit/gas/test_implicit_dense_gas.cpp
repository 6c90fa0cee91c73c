// The implicit gas step where the Cook law's c_e² = dp/drho is small or negative
// (gas_solver/integrators/implicit.hpp, the storage coefficient; docs/GAS.md, "The implicit
// storage coefficient of dense gas"). Newton's matrix is C^-1 + h H with C^-1 = Vp / w per node;
// with w = c_e² it is indefinite where c_e² < 0 (2.73 to 8.28 g/cm³, docs/STRESS.md, "The
// explicit bound and a node's mass"), and CG on it does not give a descent direction. One node
// of a closed 6x6 box squeezed to porosity 0.05 holds gas at 2.6, 3, 4 or 9 g/cm³; implicit
// steps of 1, 10 and 100 explicit bounds must converge, keep every mass non-negative and finite,
// and conserve the box's mass to round-off.
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/integrators/implicit.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace blast::gas {
namespace {

ImplicitOptions options() {
  ImplicitOptions o;
  o.newton_tolerance = 1e-10;
  o.max_newton_iterations = 50;
  return o;
}

/// One forced implicit step of `bounds` explicit bounds; a failure message or "" if it is sound.
std::string one_step(double r, double bounds) {
  GasSolver gas = testing::box_with_dense_node(1000.0 * r, 0.05);
  const std::size_t c = gas.grid.node(3, 3);
  const double m_total = testing::sum(gas.s.M), m_dense = gas.s.M[c];
  const double h = bounds * ExplicitIntegrator::bound(gas);
  ImplicitIntegrator im(options());
  try {
    im.step(gas, h);
  } catch (const std::exception& e) {
    return e.what();
  }
  std::cout << "[ figures ] " << r << " g/cm³, " << bounds << " bounds: "
            << gas.counters.newton_iterations << " Newton, " << gas.counters.linear_iterations
            << " CG iterations, dense node keeps " << gas.s.M[c] / m_dense << " of its mass\n";
  for (const double m : gas.s.M)
    if (!std::isfinite(m) || m < 0.0) return "a mass " + std::to_string(m);
  if (!testing::near_rel(testing::sum(gas.s.M), m_total, 1e-13)) return "the box's mass moved";
  if (!(gas.s.M[c] < m_dense)) return "the dense node did not lose mass";
  return "";
}

TEST(ImplicitDenseGas, TheDenseNodeIsWhereTheCookLawsSoundSpeedIsBelowPOverRhoOrNegative) {
  for (const double r : {2.6, 3.0, 4.0, 9.0}) {
    const GasSolver gas = testing::box_with_dense_node(1000.0 * r, 0.05);
    const std::size_t c = gas.grid.node(3, 3);
    ASSERT_TRUE(testing::near_rel(gas.s.rho[c], 1000.0 * r, 1e-12));
    EXPECT_LT(gas.s.c2[c], gas.s.p[c] / gas.s.rho[c]) << r;
    EXPECT_EQ(gas.s.c2[c] < 0.0, r > 2.73 && r < 8.28) << r;
  }
}

TEST(ImplicitDenseGas, StepsOfOneToAHundredExplicitBoundsConvergeAndKeepTheMass) {
  for (const double r : {2.6, 3.0, 4.0, 9.0})
    for (const double bounds : {1.0, 10.0, 100.0})
      EXPECT_EQ(one_step(r, bounds), "") << r << " g/cm³, h = " << bounds << " explicit bounds";
}

}  // namespace
}  // namespace blast::gas
