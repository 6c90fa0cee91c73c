// The bench of three holes fired in sequence (configs/examples/bench-three-holes.json,
// docs/EXAMPLES.md "A bench of three holes fired in sequence", docs/CHARGES.md) to 0.7 ms,
// after the last hole has fired: each hole's probe (at its initiation point) stays at ambient
// until the hole's own initiation time and rises above 100 times ambient within two coupling
// windows of it, so the holes fire in the scene's order at its delays; every charge burns
// completely; and the scene's energy budget closes within 2 %.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The first time at which `p` exceeds `level` (inf if never).
double rise_time(const std::vector<double>& t, const std::vector<double>& p, double level) {
  for (std::size_t k = 0; k < t.size(); ++k)
    if (p[k] > level) return t[k];
  return INFINITY;
}

TEST(BenchThreeHoles, TheHolesFireInOrderAtTheirDelaysAndTheBudgetCloses) {
  const fs::path file = fs::path(BLAST_SOURCE_DIR) / "configs/examples/bench-three-holes.json";
  json scene;
  std::ifstream(file) >> scene;
  const SceneRun run = run_scene(file, "bench-three-holes-short", [](json& s) {
    s["scene"]["end_time"] = 7e-4;
    s["scene"]["output"]["every"] = 7e-4;
  });
  ASSERT_EQ(run.process.exit_code, 0);
  const Histories h = read_histories(run.results / "histories.csv");
  const std::vector<double> t = h.column("time");
  const double window = scene.at("coupling").at("window").get<double>();
  const json& charges = scene.at("gas").at("charges");
  ASSERT_EQ(charges.size(), 3u);
  const double ambient = 101325.0;  // gas.ambient_pressure's default (gas_solver/params.hpp)
  double previous = -INFINITY;
  for (std::size_t k = 0; k < charges.size(); ++k) {
    const std::string probe = "gas.probe_hole" + std::to_string(k + 1);
    const double t0 = charges[k].at("initiation_time").get<double>();
    const double rise = rise_time(t, h.column(probe), 100.0 * ambient);
    std::printf("hole %zu: initiated at %.4g s, probe above 100 x ambient at %.4g s\n", k + 1, t0,
                rise);
    // (the coupler's clock may land a round-off before t0 on the window that releases it)
    EXPECT_GE(rise, t0 - 1e-6 * window) << probe << " rose before its charge's initiation time";
    EXPECT_LE(rise, t0 + 2.0 * window + 1e-12) << probe;
    EXPECT_GT(rise, previous) << "hole " << k + 1 << " fired before hole " << k;
    previous = rise;
  }
  const std::vector<double> burnt = h.column("gas.burnt_nodes");
  const std::vector<double> released = h.column("gas.released_mass");
  EXPECT_GT(burnt.back(), 0.0);
  // every charge burnt: the released mass is the three holes' explosive
  double explosive = 0.0;
  for (const json& c : charges)
    explosive += c.at("density").get<double>() * std::numbers::pi *
                 std::pow(c.at("region").at("radius").get<double>(), 2);  // thickness 1 m
  EXPECT_NEAR(released.back(), explosive, 1e-6 * explosive);

  EXPECT_LT(std::abs(energy_budget_error(run.results)), 0.02);
}

}  // namespace
}  // namespace blast::testing
