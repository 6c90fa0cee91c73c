// Example 2 on G-mesh 3 with a permeable rock (configs/examples/example2-gmesh3-permeable.json:
// K_max 100 times Table 1's, a 2.5 us window; a sensitivity scene, docs/EXAMPLES.md): the gas
// vents through the cracked ring, and the pressure in the hole drops as it escapes. The
// histories show it: the probe 1/6 m outside the block stays at ambient until the gas arrives
// through the cracks, then rises by two orders of magnitude; gas leaves the G-mesh; the centre
// pressure falls monotonically from then on, to a small fraction of its value before the
// venting; and the scene's energy budget still closes within 2 %.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Disabled from the session that changed the gas's unburnt explosive, the crack wetting and the
// crack-mouth closure of the load (the outside probe read 1.0105 x ambient before 0.3 ms) until
// the scene's windows became adaptive with the solid first and a node at the porosity floor
// stopped loading the rock (docs/COUPLING.md section 15): then the gas reached the outside probe
// at 0.36 ms, 3.8e7 Pa there at most, 0.72 kg escaped, the centre pressure fell from 5.8e8 to
// 7.9e7 Pa, budget -1.3e-3 (release build).
TEST(Example2Venting, GasEscapesThroughTheCracksAndTheHolePressureDropsAfterIt) {
  const SceneRun run = run_scene(
      fs::path(BLAST_SOURCE_DIR) / "configs/examples/example2-gmesh3-permeable.json",
      "example2-venting", [](json& s) { s["scene"]["output"]["every"] = s["scene"]["end_time"]; });
  ASSERT_EQ(run.process.exit_code, 0);
  const Histories h = read_histories(run.results / "histories.csv");
  const std::vector<double> t = h.column("time"), centre = h.column("gas.probe_centre"),
                            outside = h.column("gas.probe_outside"),
                            escaped = h.column("gas.escaped_mass");
  ASSERT_GT(t.size(), 100u);
  const double ambient = outside.front();

  // The gas reaches the outside probe only through the cracks: ambient there until 0.3 ms.
  std::size_t arrival = t.size();  // first window with the outside probe above 2x ambient
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] <= 3e-4) {
      EXPECT_LT(outside[k], 1.01 * ambient) << "t = " << t[k];
    }
    if (arrival == t.size() && outside[k] > 2 * ambient) arrival = k;
  }
  ASSERT_LT(arrival, t.size()) << "the gas never left the block";
  const double outside_max = *std::max_element(outside.begin(), outside.end());
  std::printf("gas outside the block from t = %.4g s; outside probe max %.4g Pa; escaped %.4g kg\n",
              t[arrival], outside_max, escaped.back());
  EXPECT_GT(outside_max, 100 * ambient);
  EXPECT_GT(escaped.back(), 1e-2) << "kg through the G-mesh's open boundary by the end";

  // After the gas leaves the block the hole pressure only falls (0.5 % wiggles allowed) ...
  for (std::size_t k = arrival + 1; k < t.size(); ++k)
    EXPECT_LT(centre[k], centre[k - 1] * 1.005) << "t = " << t[k];
  // ... to a small part of what it was before the venting began.
  std::printf("centre pressure %.4g Pa at the arrival, %.4g Pa at the end\n", centre[arrival],
              centre.back());
  EXPECT_LT(centre.back(), 0.25 * centre[arrival]);

  // The energy budget of the coupler's summary (run.json) closes within 2 %.
  EXPECT_LT(std::abs(energy_budget_error(run.results)), 0.02);
}

}  // namespace
}  // namespace blast::testing
