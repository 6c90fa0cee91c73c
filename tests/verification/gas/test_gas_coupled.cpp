// The gas-only Example 2 scene (configs/examples/gas-only-example2.json) run through the
// real coupler, with no solid process: histories.csv and gas.h5.
#include "common/io/h5_file.hpp"
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;

TEST(GasOnly, Example2SceneRunsThroughTheCoupler) {
  const SceneRun run = run_scene(
      fs::path(BLAST_SOURCE_DIR) / "configs/examples/gas-only-example2.json", "GasOnlyExample2",
      [](nlohmann::json& scene) { scene["scene"]["end_time"] = 5e-4; }, std::chrono::seconds(120));
  ASSERT_EQ(run.process.exit_code, 0);
  const Histories h = read_histories(run.results / "histories.csv");
  const double peak = h.last("gas.peak_pressure");
  EXPECT_GT(peak, 1.5e9);
  EXPECT_LT(peak, 2.5e9);
  EXPECT_LT(std::abs(h.last("gas.mass_balance_error")), 1e-12);
  EXPECT_LT(std::abs(h.last("gas.energy_balance_error")), 1e-12);
  EXPECT_GT(h.last("gas.probe_centre"), 1.5e9);
  const io::H5File f = io::H5File::open_read(run.results / "gas.h5");
  EXPECT_EQ(f.attribute_string("/", "kind"), "gas");
  const auto steps = f.steps();
  ASSERT_EQ(steps.size(), 6u);  // cycle 0 and every 1e-4 s to 5e-4 s
  EXPECT_EQ(steps.front().cycle, 0u);
  EXPECT_EQ(f.shape(steps.back().group + "/pressure"), (std::vector<std::uint64_t>{25, 25}));
  for (const char* name : {"pressure", "density", "temperature", "mass", "internal_energy", "porosity"})
    EXPECT_TRUE(f.exists(steps.back().group + "/" + name)) << name;
  EXPECT_EQ(f.attribute_doubles("/", "cells"), (std::vector<double>{24, 24}));
}

}  // namespace
}  // namespace blast::testing
