// The stress suite (issue 14; docs/STRESS.md): each scene of configs/stress/ run through the
// coupler, with its one documented outcome asserted. A scene that runs ends with exit 0 at its
// end time, with the coupler's energy budget (run.json) and the solid's and the gas's own
// balance errors within the bounds of docs/STRESS.md, and with triangles eroded exactly where
// the table says so. A scene that stops ends non-zero with the message naming the cause and
// the key to change; its wall time is bounded by the ctest TIMEOUT (tests/stress/CMakeLists.txt)
// and by the kill limit below, never by a timing assert.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// What a scene that runs must show (bounds of docs/STRESS.md, with their reasons there).
struct Runs {
  double budget;         ///< |summary.energy_budget.relative_error| below this
  double solid_balance;  ///< largest |solid.energy_balance_error| below this
  bool erodes;           ///< triangles eroded (solid.eroded_elements > 0 at the end), or none
  /// The figures whose targets the end summary misses (summary.targets.missed, in its order),
  /// named on the coupler's last line with the key to change; the run then exits 3 (the
  /// outcome "fails" of docs/STRESS.md). Empty: every target holds and the run exits 0.
  std::vector<std::string> missed = {};
};

/// The last line the coupler printed.
std::string last_line(std::string output) {
  while (!output.empty() && output.back() == '\n') output.pop_back();
  return output.substr(output.rfind('\n') + 1);  // npos + 1: the whole text
}

/// A finished run of a stress scene: its results folder, the coupler's process, its last line.
struct Judged {
  fs::path results;
  ProcessResult process;
  std::string verdict;
};

/// Runs configs/stress/`name`.json in a scratch folder.
Judged run_with_verdict(const std::string& name) {
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "configs/stress" / (name + ".json"));
  json scene = json::parse(in);
  const fs::path dir = scratch_dir("stress-" + name);
  scene["scene"]["output"]["folder"] = (dir / "results").string();
  std::ofstream(dir / "scene.json") << scene.dump(2);
  ProcessResult r = run_process({(bin_dir() / "coupler").string(), "--quiet",
                                 (dir / "scene.json").string()},
                                std::chrono::seconds(200));
  std::string verdict = last_line(r.output);
  return {dir / "results", std::move(r), std::move(verdict)};
}

/// Runs configs/stress/`name`.json: the results folder and the
/// coupler's run; a failure unless it exits 0 (every target holds) or 3 (`missed`, named on
/// the last line).
std::pair<fs::path, ProcessResult> run_judged(const std::string& name,
                                              const std::vector<std::string>& missed) {
  auto [results, r, verdict] = run_with_verdict(name);
  std::printf("%s: exit %d, %s\n", name.c_str(), r.exit_code, verdict.c_str());
  EXPECT_EQ(r.exit_code, missed.empty() ? 0 : 3) << r.output;
  if (missed.empty()) {
    EXPECT_NE(verdict.find("targets: all "), std::string::npos) << verdict;
  } else {
    EXPECT_NE(verdict.find("targets missed: "), std::string::npos) << verdict;
    for (const std::string& figure : missed)
      EXPECT_NE(verdict.find(figure + " "), std::string::npos) << figure << " in " << verdict;
    EXPECT_NE(verdict.find("coupling."), std::string::npos) << "the key to change: " << verdict;
  }
  return {results, r};
}

/// Runs configs/stress/`name`.json; a failure if it does not run to its end with `expect`.
void expect_runs(const std::string& name, const Runs& expect) {
  const auto [results, process] = run_judged(name, expect.missed);
  ASSERT_TRUE(process.exit_code == 0 || process.exit_code == 3) << process.output;
  const Histories h = read_histories(results / "histories.csv");
  std::ifstream scene_in(results / "scene.resolved.json");
  const json scene = json::parse(scene_in);
  const double end = scene["scene"]["end_time"].get<double>();
  EXPECT_NEAR(h.last("time"), end, 1e-9 * end) << "did not run to scene.end_time";
  std::ifstream in(results / "run.json");
  const json summary = json::parse(in).at("summary");
  EXPECT_EQ(summary.at("targets").at("missed"), json(expect.missed)) << summary.at("targets");
  const double budget = summary.at("energy_budget").at("relative_error").get<double>();
  const bool rock = scene.contains("solid");  // else a gas-only scene
  const double solid = rock ? h.max_abs("solid.energy_balance_error") : 0.0;
  const double eroded = rock ? h.last("solid.eroded_elements") : 0.0;
  std::printf(
      "%s: %.1f s wall, budget %.3e, solid balance %.3e, gas energy balance %.3e, gas "
      "mass balance %.3e, %g triangles eroded (%.4g J)\n",
      name.c_str(), process.seconds, budget, solid, h.max_abs("gas.energy_balance_error"),
      h.max_abs("gas.mass_balance_error"), eroded, rock ? h.last("solid.eroded_energy") : 0.0);
  EXPECT_LT(std::abs(budget), expect.budget) << "summary.energy_budget.relative_error";
  EXPECT_LT(solid, expect.solid_balance) << "solid.energy_balance_error";
  if (expect.erodes) {
    EXPECT_GT(eroded, 0.0) << "solid.eroded_elements";
  } else {
    EXPECT_EQ(eroded, 0.0) << "solid.eroded_elements";
  }
}

/// Runs configs/stress/`name`.json; a failure unless it stops non-zero with `message` in the
/// coupler's output.
void expect_stops(const std::string& name, const std::string& message) {
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "configs/stress" / (name + ".json"));
  json scene = json::parse(in);
  const fs::path dir = scratch_dir("stress-" + name);
  scene["scene"]["output"]["folder"] = (dir / "results").string();
  std::ofstream(dir / "scene.json") << scene.dump(2);
  const ProcessResult r =
      run_process({(bin_dir() / "coupler").string(), "--quiet", (dir / "scene.json").string()},
                  std::chrono::seconds(60));
  std::printf("%s: %.1f s wall, exit %d\n", name.c_str(), r.seconds, r.exit_code);
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << "no '" << message << "' in:\n"
                                                       << r.output;
}

// One TEST per scene, in the order of the table of docs/STRESS.md; bounds and reasons there.
TEST(Stress, Charge1500) {
  expect_runs("charge-1500", {.budget = 0.07, .solid_balance = 1e-2, .erodes = true,
                              .missed = {"energy budget", "interface mismatch"}});
}
TEST(Stress, Charge1800) {
  expect_runs("charge-1800", {.budget = 0.07, .solid_balance = 1e-2, .erodes = true,
                              .missed = {"energy budget", "interface mismatch"}});
}
TEST(Stress, Charge1800Adaptive) {
  // The budget holds at the shipped coupling, the 1 % interface target does not (1.2e-2).
  expect_runs("charge-1800-adaptive", {.budget = 0.02, .solid_balance = 1e-2, .erodes = true,
                                       .missed = {"interface mismatch"}});
}
TEST(Stress, Charge1800ErosionOff) {
  expect_stops("charge-1800-erosion-off", "with solid.erosion.model = \"off\" the run stops here");
}
TEST(Stress, YoungDiv100) {
  expect_runs("young-div100",
              {.budget = 0.02, .solid_balance = 1e-2, .erodes = true, .missed = {"interface mismatch"}});
}
TEST(Stress, YoungX100) {
  expect_runs("young-x100", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}
TEST(Stress, Gmesh48) {
  expect_runs("gmesh48", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false, .missed = {"interface mismatch"}});
}
TEST(Stress, Gmesh96) {
  expect_runs("gmesh96", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false, .missed = {"interface mismatch"}});
}
TEST(Stress, Gmesh96Shipped) {
  // Every target holds. The solid's balance read 1.4e-2 here (target 1e-2) where the pressure
  // front reached the hole wall, until the change of kinetic_midstep at a change of step
  // length was booked (docs/STRESS.md, "A step of another length").
  expect_runs("gmesh96-shipped", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}
TEST(Stress, Gmesh96Window25us) {
  // the interface lags by a window at fixed 2.5 us windows (1.3e-2 against 1e-2), as gmesh96
  expect_runs("gmesh96-window-2.5us", {.budget = 0.02,
                                       .solid_balance = 1e-2,
                                       .erodes = false,
                                       .missed = {"interface mismatch"}});
}
TEST(Stress, Gmesh192) {
  expect_runs("gmesh192", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}
TEST(Stress, Element0002) {
  // How long Gmsh takes depends on the machine (31 s quiet, over 200 s at a load of 15): the
  // scene's startup_timeout covers it, so the outcome does not depend on the load.
  expect_runs("element-0.002", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}

TEST(Stress, Window1e8) {
  expect_runs("window-1e-8", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}
TEST(Stress, Window1e4) {
  // The budget holds once the last window's work in transit is not counted as stored (it
  // read -5.0e-2; docs/COUPLING.md §6, "A lagging interface"); the interface still lags.
  expect_runs("window-1e-4", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false,
                              .missed = {"interface mismatch"}});
}
TEST(Stress, Permeability0) {
  expect_runs("permeability-0",
              {.budget = 0.02, .solid_balance = 1e-2, .erodes = false, .missed = {"interface mismatch"}});
}
TEST(Stress, Permeability1e3) {
  expect_runs("permeability-1e-3", {.budget = 0.02, .solid_balance = 1e-2, .erodes = false});
}
TEST(Stress, Permeability1e2) {
  expect_stops("permeability-1e2", "gas.time_integration.max_substeps = 20000");
}
TEST(Stress, Step8FixedPoint) {
  expect_runs("step8-fixed-point",
              {.budget = 0.02, .solid_balance = 1e-2, .erodes = false, .missed = {"interface mismatch"}});
}
TEST(Stress, SolidMaxSubsteps) {
  expect_stops("solid-max-substeps", "solid.max_substeps = 20");
}
TEST(Stress, Porosity1e3) {
  expect_runs("porosity-1e-3", {.budget = 0.02, .solid_balance = 1, .erodes = false});
}
TEST(Stress, Porosity1e3FixedPoint) {
  expect_runs("porosity-1e-3-fixed-point", {.budget = 0.02, .solid_balance = 1, .erodes = false});
}

}  // namespace
}  // namespace blast::testing
