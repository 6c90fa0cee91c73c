// Example 2 of the paper on G-mesh 3 (docs/PHYSICS.md §1.3): 24x24 cells over 2x2 m, a = 1/12 m,
// the 0.33 m square hole in a rigid impermeable 1x1 m block, filled with ANFO (Table 1), Cook
// EOS with R = 360 and c_v = 1440 J/(kg K) (docs/PHYSICS.md §2). Once the charge has burnt and the
// gas has equilibrated in the hole, the pressure is the constant-volume explosion pressure.
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/scene.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

namespace blast::gas {
namespace {

TEST(Example2, ChargeOnGMesh3ReachesTheConstantVolumeExplosionPressure) {
  const grid::Grid g = testing::square_grid(24, 2.0, -1.0, -1.0);
  Params prm;
  prm.inv_lambda = 0.0;       // rigid rock
  prm.open_boundary = true;   // the outside of the block is open air
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)},
                Charge{Rectangle{{0.0, 0.0}, {0.33, 0.33}}, 850.0, 1725.0, 3.7e6, {0.0, 0.0}, 0.0});
  const auto vs = prescribed_solid_volume({{"type", "block-with-hole"}, {"centre", {0.0, 0.0}},
                                           {"size", {1.0, 1.0}}, {"hole_shape", "square"},
                                           {"hole_size", 0.33}}, g);
  gas.initialise(vs, 0.0);
  ExplicitIntegrator(0.9, 1000000).advance(gas, 3e-3);
  // independently of the solver's EOS code: eq. 33 at 0.85 g/cm³, T = Q_e / c_v
  const double T = 3.7e6 / 1440.0;
  const double p_cv = 360.0 * 850.0 * T / (1.0 - 0.85 * std::exp(-0.4 * 0.85));
  const Diagnostics d = gas.diagnostics();
  // the nine nodes in the hole (docs/PHYSICS.md §1.3): 0 and +-1/12 in each direction
  for (std::int64_t j = 11; j <= 13; ++j)
    for (std::int64_t i = 11; i <= 13; ++i)
      EXPECT_TRUE(testing::near_rel(gas.s.p[g.node(i, j)], p_cv, 0.01)) << "node " << i << "," << j;
  std::cout << "[ figures ] Example 2, mesh 3: centre p = " << gas.s.p[g.node(12, 12)]
            << " Pa, constant-volume p = " << p_cv << " Pa, peak " << d.peak_pressure
            << " Pa, charge " << gas.detonation.total_mass() << " kg, escaped "
            << d.escaped_mass << " kg, sub-steps " << gas.counters.substeps << "\n";
  // the solver's hole pressure is the paper's ~2 GPa, and the published peak is the hole's
  EXPECT_NEAR(gas.s.p[g.node(12, 12)], 2.0e9, 0.05e9);
  EXPECT_TRUE(testing::near_rel(d.peak_pressure, p_cv, 0.01));
  EXPECT_LT(std::abs(d.mass_error), 1e-12);
  EXPECT_LT(std::abs(d.energy_error), 1e-12);
  EXPECT_LT(std::abs(d.escaped_mass), 1e-9 * gas.detonation.total_mass());  // impermeable rock
  EXPECT_TRUE(testing::near_rel(gas.detonation.total_mass(), 850.0 * 0.33 * 0.33, 1e-13));
}

}  // namespace
}  // namespace blast::gas
