// Example 2 on the paper's three G-meshes (docs/PHYSICS.md §1.3, paper §5.2): G-mesh 1 has no gas
// node in the hole, so no charge is released and the rock sees no load at all; G-mesh 2 has
// one node in the hole (4, 4); G-mesh 3 has nine. Short runs of the shipped scenes
// (configs/examples/example2-gmesh*.json) on a coarse rock mesh.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The shipped scene of G-mesh `gmesh`, to 6e-5 s on a coarse rock mesh (the pressure reaches
/// G-mesh 3's wall nodes at 5e-5 s; its solid, first in the window, feels it in the next one).
SceneRun run_example(int gmesh) {
  const std::string name = "example2-gmesh" + std::to_string(gmesh);
  return run_scene(fs::path(BLAST_SOURCE_DIR) / "configs/examples" / (name + ".json"), name,
                   [](json& s) {
                     s["scene"]["end_time"] = 6e-5;
                     s["scene"]["output"]["every"] = 6e-5;
                     s["solid"]["mesh"]["element_size"] = 0.04;
                   });
}

/// G-nodes strictly inside the 0.33 m hole centred at the origin.
int nodes_in_hole(const json& scene) {
  const json& g = scene["grid"];
  const double a = g["cell_size"].get<double>(), h = 0.5 * 0.33;
  int count = 0;
  for (int j = 0; j <= g["cells"][1].get<int>(); ++j)
    for (int i = 0; i <= g["cells"][0].get<int>(); ++i) {
      const double x = g["origin"][0].get<double>() + i * a;
      const double y = g["origin"][1].get<double>() + j * a;
      count += std::abs(x) < h && std::abs(y) < h;
    }
  return count;
}

TEST(Example2GMeshes, GMesh1HasNoNodeInTheHoleSoTheRockSeesNoPressure) {
  const SceneRun run = run_example(1);
  const Histories r = read_histories(run.results / "histories.csv");
  ASSERT_FALSE(r.rows.empty());
  EXPECT_EQ(nodes_in_hole(run.scene), 0);
  EXPECT_EQ(r.last("gas.released_mass"), 0.0);
  EXPECT_EQ(r.last("gas.burnt_nodes"), 0.0);
  EXPECT_NEAR(r.max_abs("gas.peak_pressure"), 101325.0, 1e-6 * 101325.0);
  // The gas pressure is the ambient everywhere, which the rock is in equilibrium with: no
  // load, no motion, no work (to the round-off of p - p_ambient: a real blast is ~1e8 J).
  EXPECT_LT(r.max_abs("solid.external_work"), 1e-9);
  EXPECT_LT(r.max_abs("solid.kinetic_energy"), 1e-9);
}

TEST(Example2GMeshes, GMesh2HasOneNodeInTheHoleAndGMesh3Nine) {
  const SceneRun run2 = run_example(2), run3 = run_example(3);
  const Histories r2 = read_histories(run2.results / "histories.csv");
  const Histories r3 = read_histories(run3.results / "histories.csv");
  ASSERT_FALSE(r2.rows.empty());
  ASSERT_FALSE(r3.rows.empty());
  EXPECT_EQ(nodes_in_hole(run2.scene), 1);
  EXPECT_EQ(nodes_in_hole(run3.scene), 9);
  // The charge reaches the gas through those nodes and loads the rock.
  for (const Histories* r : {&r2, &r3}) {
    EXPECT_GT(r->last("gas.released_mass"), 0.0);
    EXPECT_GT(r->max_abs("gas.peak_pressure"), 1e8);
    EXPECT_GT(r->last("solid.external_work"), 0.0);
  }
}

}  // namespace
}  // namespace blast::testing
