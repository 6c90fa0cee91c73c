// Example 2 on G-mesh 3 with crack flow (configs/examples/example2-gmesh3-crack-flow.json:
// Table 1's K_max for the intact rock, the open cracks' cubic-law permeability from the solid,
// docs/CRACK-FLOW.md), the whole 1 ms. Done-when 2 of docs/CRACK-FLOW.md §6:
//   * more than 1 % of the gas mass leaves the block by 1 ms through the cracks: the mass in
//     the G-nodes outside the block (gas.h5) grows by that much over the ambient air it held
//     at the start, counting what left the G-mesh (gas.escaped_mass);
//   * the centre pressure falls monotonically after the first escape (the probe 1/6 m outside
//     the block's right face above twice the ambient);
//   * the scene's energy budget closes within 2 %.
#include "common/io/h5_file.hpp"
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The gas mass in the G-nodes outside the 1 x 1 m block centred at the origin (kg), in the
/// output step `group` of gas.h5.
double mass_outside_block(const io::H5File& gas, const std::string& group, const json& grid) {
  const std::vector<double> m = gas.read_doubles(group + "/mass");
  const auto n = grid["cells"][0].get<std::int64_t>();
  const double a = grid["cell_size"].get<double>(), x0 = grid["origin"][0].get<double>(),
               y0 = grid["origin"][1].get<double>();
  double out = 0.0;
  for (std::int64_t j = 0; j <= n; ++j)
    for (std::int64_t i = 0; i <= n; ++i) {
      const double x = x0 + a * static_cast<double>(i), y = y0 + a * static_cast<double>(j);
      if (std::max(std::abs(x), std::abs(y)) > 0.5 + 0.5 * a)  // no rock in the node's cells
        out += m[static_cast<std::size_t>(i + (n + 1) * j)];
    }
  return out;
}

// The scene's window is 2.5 us: at Example 2's 10 us the interface-work mismatch was 7.1 % and
// the budget 2.19 %, the coupling window's error (issue 13); at 2.5 us 2.8 % and 0.83 % for the
// same wall time. With the crack line element: 6.3 % of the gas leaves the block, the first
// escape at 0.58 ms, the budget 0.82 % (docs/CRACK-FLOW.md §6).
TEST(Example2CrackFlow, GasLeavesTheBlockThroughTheCracksAndTheHolePressureFallsAfterIt) {
  const SceneRun run = run_scene(
      fs::path(BLAST_SOURCE_DIR) / "configs/examples/example2-gmesh3-crack-flow.json",
      "example2-crack-flow",
      [](json& s) { s["scene"]["output"]["every"] = s["scene"]["end_time"]; },
      std::chrono::seconds(600));
  ASSERT_EQ(run.process.exit_code, 0);
  const Histories h = read_histories(run.results / "histories.csv");
  const std::vector<double> t = h.column("time"), centre = h.column("gas.probe_centre"),
                            outside = h.column("gas.probe_outside"),
                            escaped = h.column("gas.escaped_mass"),
                            released = h.column("gas.released_mass");
  ASSERT_GT(t.size(), 90u);
  ASSERT_NEAR(t.back(), 1e-3, 1e-9);

  // The first escape: the outside probe above twice the ambient.
  const double ambient = outside.front();
  std::size_t arrival = t.size();
  for (std::size_t k = 0; k < t.size() && arrival == t.size(); ++k)
    if (outside[k] > 2 * ambient) arrival = k;
  ASSERT_LT(arrival, t.size()) << "the gas never left the block";

  // More than 1 % of the gas mass has left the block through the cracks by 1 ms.
  const io::H5File gas = io::H5File::open_read(run.results / "gas.h5");
  const auto steps = gas.steps();
  ASSERT_EQ(steps.size(), 2u);
  const double left = mass_outside_block(gas, steps.back().group, run.scene["grid"]) -
                      mass_outside_block(gas, steps.front().group, run.scene["grid"]) +
                      escaped.back();
  std::printf(
      "first escape at t = %.4g s; %.4g kg of %.4g kg released (%.3g %%) left the block by "
      "%.4g s\n",
      t[arrival], left, released.back(), 100 * left / released.back(), t.back());
  EXPECT_GT(left, 0.01 * released.back());

  // From the first escape on the centre pressure only falls (0.5 % wiggles allowed).
  for (std::size_t k = arrival + 1; k < t.size(); ++k)
    EXPECT_LT(centre[k], centre[k - 1] * 1.005) << "t = " << t[k];
  for (const double at : {3e-4, 6e-4, 1e-3})
    for (std::size_t k = 0; k < t.size(); ++k)
      if (std::abs(t[k] - at) < 1e-9) std::printf("centre pressure at %.2g s: %.4g Pa\n", at, centre[k]);

  // The energy budget of the coupler's summary (run.json) closes within 2 %.
  EXPECT_LT(std::abs(energy_budget_error(run.results)), 0.02);
}

}  // namespace
}  // namespace blast::testing
