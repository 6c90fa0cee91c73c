// Example 2 on the paper's three G-meshes (PHYSICS.md §1.3, paper §5.2): G-mesh 1 has no gas
// node in the hole, so no charge is released and the rock sees no load at all; G-mesh 2 has
// one node in the hole (4, 4); G-mesh 3 has nine. Short runs of the shipped scenes
// (configs/examples/example2-gmesh*.json) on a coarse rock mesh.
#include "tests/support/run_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ExampleRun {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  json scene;
  double last(const std::string& c) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == c) return rows.back()[k];
    ADD_FAILURE() << "no column " << c;
    return std::nan("");
  }
  double max_abs(const std::string& c) const {
    double m = 0;
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == c)
        for (const auto& r : rows) m = std::max(m, std::abs(r[k]));
    return m;
  }
};

ExampleRun run_example(int gmesh) {
  const fs::path dir = scratch_dir("example2-gmesh" + std::to_string(gmesh));
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "configs/examples" /
                   ("example2-gmesh" + std::to_string(gmesh) + ".json"));
  json scene = json::parse(in);
  scene["scene"]["end_time"] = 5e-5;
  scene["scene"]["output"] = {{"every", 5e-5}, {"folder", (dir / "results").string()}};
  scene["solid"]["mesh"]["element_size"] = 0.04;
  std::ofstream(dir / "scene.json") << scene.dump(2);
  const ProcessResult r =
      run_process({(bin_dir() / "coupler").string(), "--quiet", (dir / "scene.json").string()},
                  std::chrono::seconds(240));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ExampleRun out;
  out.scene = scene;
  std::ifstream h(dir / "results" / "histories.csv");
  std::string line;
  std::getline(h, line);
  std::stringstream head(line);
  for (std::string c; std::getline(head, c, ',');) out.columns.push_back(c);
  while (std::getline(h, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) row.push_back(std::stod(v));
    out.rows.push_back(row);
  }
  EXPECT_FALSE(out.rows.empty());
  return out;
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
  const ExampleRun r = run_example(1);
  ASSERT_FALSE(r.rows.empty());
  EXPECT_EQ(nodes_in_hole(r.scene), 0);
  EXPECT_EQ(r.last("gas.released_mass"), 0.0);
  EXPECT_EQ(r.last("gas.burnt_nodes"), 0.0);
  EXPECT_NEAR(r.max_abs("gas.peak_pressure"), 101325.0, 1e-6 * 101325.0);
  // The gas pressure is the ambient everywhere, which the rock is in equilibrium with: no
  // load, no motion, no work (to the round-off of p - p_ambient: a real blast is ~1e8 J).
  EXPECT_LT(r.max_abs("solid.external_work"), 1e-9);
  EXPECT_LT(r.max_abs("solid.kinetic_energy"), 1e-9);
}

TEST(Example2GMeshes, GMesh2HasOneNodeInTheHoleAndGMesh3Nine) {
  const ExampleRun r2 = run_example(2), r3 = run_example(3);
  ASSERT_FALSE(r2.rows.empty());
  ASSERT_FALSE(r3.rows.empty());
  EXPECT_EQ(nodes_in_hole(r2.scene), 1);
  EXPECT_EQ(nodes_in_hole(r3.scene), 9);
  // The charge reaches the gas through those nodes and loads the rock.
  for (const ExampleRun* r : {&r2, &r3}) {
    EXPECT_GT(r->last("gas.released_mass"), 0.0);
    EXPECT_GT(r->max_abs("gas.peak_pressure"), 1e8);
    EXPECT_GT(r->last("solid.external_work"), 0.0);
  }
}

}  // namespace
}  // namespace blast::testing
