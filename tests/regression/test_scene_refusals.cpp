// Whole runs that the models refuse at set-up or in the first windows (issue 12): each must
// end with a non-zero exit, quickly, and the coupler's output must carry the model's message
// naming the key. Before issue 12 each of these ran silently to exit 0, or for minutes.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Runs configs/examples/`example` edited by `edit` to 1 ms at most, expecting a refusal.
ProcessResult refused_run(const std::string& example, const std::string& name,
                          const std::function<void(json&)>& edit) {
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "configs/examples" / example);
  json scene = json::parse(in);
  edit(scene);
  const fs::path dir = scratch_dir(name);
  scene["scene"]["output"]["folder"] = (dir / "results").string();
  std::ofstream(dir / "scene.json") << scene.dump(2);
  const ProcessResult r = run_process(
      {(bin_dir() / "coupler").string(), "--quiet", (dir / "scene.json").string()},
      std::chrono::seconds(60));
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.exit_code, 0) << r.output;
  return r;
}

void expect_in(const ProcessResult& r, const std::string& text) {
  EXPECT_NE(r.output.find(text), std::string::npos) << "no '" << text << "' in:\n" << r.output;
}

TEST(GasRefusals, MaxSubstepsStopsAStiffGasInItsFirstWindow) {
  const ProcessResult r = refused_run("gas-only-example2.json", "max-substeps", [](json& s) {
    s["gas"]["permeability_max"] = 1e10;
    s["gas"]["time_integration"]["max_substeps"] = 5;
  });
  expect_in(r, "gas.time_integration.max_substeps = 5");
  EXPECT_LT(r.seconds, 30.0) << r.output;
}

TEST(GasRefusals, DuplicateProbeNames) {
  const ProcessResult r = refused_run("gas-only-example2.json", "duplicate-probes", [](json& s) {
    s["gas"]["probes"][1]["name"] = s["gas"]["probes"][0]["name"];
  });
  expect_in(r, "gas.probes[0].name and gas.probes[1].name are both \"centre\"");
}

TEST(GasRefusals, AChargeOffTheGrid) {
  const ProcessResult r = refused_run("gas-only-example2.json", "charge-off-grid", [](json& s) {
    s["gas"]["explosive"]["region"]["centre"] = {50.0, 50.0};
  });
  expect_in(r, "gas.explosive.region has no G-node inside the grid");
}

TEST(SolidRefusals, ACoupledSolidOffTheGrid) {
  const ProcessResult r = refused_run("example2-gmesh3.json", "solid-off-grid", [](json& s) {
    s["solid"]["geometry"]["centre"] = {50.0, 50.0};
  });
  expect_in(r, "overlaps no G-cell");
}

}  // namespace
}  // namespace blast::testing
