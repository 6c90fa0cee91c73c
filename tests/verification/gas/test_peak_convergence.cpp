// The largest G-node pressure of the gas-only Example 2 (configs/examples/gas-only-example2.json:
// the 0.33 m square hole of ANFO in a rigid impermeable 1 x 1 m block, 2 x 2 m of G-mesh) at
// 0.2 ms, over every sub-step, under G-mesh refinement (issue 14; docs/GAS.md, "The peak pressure
// under refinement"). Before the unburnt explosive held its pore volume, the products flowed into
// the pores of explosive not yet burnt and the burn added its 850 kg/m³ on top: the peak grew
// 2.1 / 2.7 / 5.8 / 14.8 GPa on 12 / 24 / 48 / 96 cells at the hole's corners, the last nodes to
// burn. Now no node exceeds the constant-volume explosion pressure at its own fill.
// 192 cells (about 4 s more in a Dev -O2 build) is the disabled test below:
//   build/dev/bin/test_gas_verification --gtest_also_run_disabled_tests
//     --gtest_filter='GasPeak.DISABLED_*'
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/scene.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace blast::gas {
namespace {

struct PeakRun {
  double peak;      ///< the largest nodal pressure over every sub-step (Pa)
  double centre;    ///< the centre node's pressure at the end (Pa)
  double mass_error, energy_error;
  long substeps;
};

PeakRun run(std::int64_t cells, double end_time) {
  const grid::Grid g = testing::square_grid(cells, 2.0, -1.0, -1.0);
  Params prm;
  prm.inv_lambda = 0.0;      // the scene's gas.solid_compressibility = 0
  prm.open_boundary = true;  // open air outside the block
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)},
                Charge{Rectangle{{0.0, 0.0}, {0.33, 0.33}}, 850.0, 1725.0, 3.7e6, {0.0, 0.0}, 0.0});
  const auto vs = prescribed_solid_volume({{"type", "block-with-hole"}, {"centre", {0.0, 0.0}},
                                           {"size", {1.0, 1.0}}, {"hole_shape", "square"},
                                           {"hole_size", 0.33}}, g);
  gas.initialise(vs, 0.0);
  gas.s.peak_pressure = 0.0;
  gas.counters = {};
  ExplicitIntegrator(0.9, 100000000).advance(gas, end_time);
  const Diagnostics d = gas.diagnostics();
  return {gas.s.peak_pressure, gas.s.p[g.node(cells / 2, cells / 2)], d.mass_error,
          d.energy_error, gas.counters.substeps};
}

/// The constant-volume explosion pressure of ANFO at its own density: eq. 33 at 0.85 g/cm³ and
/// T = Q_e / c_v (docs/PHYSICS.md §1.6), independently of the solver's EOS code.
double p_cv() {
  return 360.0 * 850.0 * (3.7e6 / 1440.0) / (1.0 - 0.85 * std::exp(-0.4 * 0.85));
}

std::vector<PeakRun> sweep(const std::vector<std::int64_t>& cells) {
  std::vector<PeakRun> out;
  for (const std::int64_t c : cells) {
    out.push_back(run(c, 2e-4));
    const PeakRun& r = out.back();
    std::cout << "[ figures ] " << c << " cells: peak " << r.peak << " Pa (" << r.peak / p_cv()
              << " p_cv), centre " << r.centre << " Pa, " << r.substeps
              << " sub-steps, balances " << r.mass_error << " / " << r.energy_error << "\n";
  }
  return out;
}

void check(const std::vector<PeakRun>& runs) {
  for (const PeakRun& r : runs) {
    // the bound: p_cv at the node's own fill, which the ambient gas of the floor's pore volume
    // (gas.porosity_floor x V at 0.1 MPa) raises by about 1e-5
    EXPECT_LE(r.peak, p_cv() * (1.0 + 1e-4)) << "above the constant-volume explosion pressure";
    EXPECT_GT(r.peak, p_cv());
    EXPECT_LT(std::abs(r.mass_error), 1e-12);
    EXPECT_LT(std::abs(r.energy_error), 1e-12);
  }
}

TEST(GasPeak, LargestNodePressureAt02msConvergesUnderRefinement) {
  const std::vector<PeakRun> runs = sweep({24, 48, 96});
  check(runs);
  // converged from the first grid: the peaks differ by less than 1e-5 (no order to measure; the
  // 14.8 GPa of 96 cells before the fix was 7.4 p_cv)
  for (std::size_t k = 1; k < runs.size(); ++k)
    EXPECT_LT(std::abs(runs[k].peak / runs[0].peak - 1.0), 1e-5);
}

TEST(GasPeak, DISABLED_LargestNodePressureAt192Cells) { check(sweep({24, 48, 96, 192})); }

}  // namespace
}  // namespace blast::gas
