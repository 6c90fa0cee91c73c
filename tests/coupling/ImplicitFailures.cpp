// What implicit coupling refuses and how a window that does not converge ends
// (docs/COUPLING.md §13): a participant that cannot checkpoint is refused before anything
// starts, naming its key; one that never asks for its checkpoints fails at the first advance
// naming the window; a window not converged in max_iterations stops the run naming the
// window and each field's residual, or, with on_no_convergence "continue", is counted; and
// output is asked once per output time, after the iteration that converged, not per iteration.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace blast::testing {
namespace {

ProcessResult run(const nlohmann::json& scene, const std::string& name) {
  const auto dir = scratch_dir("implicit-failures-" + name);
  return run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
}

TEST(ImplicitFailures, AParticipantThatCannotCheckpointIsRefusedNamingItsKey) {
  nlohmann::json scene = load_test_scene("ImplicitFailures");
  scene["gas"]["executable"] = "blast_test_linear_gas_c";  // its --describe says no checkpoint
  const ProcessResult r = run(scene, "no-checkpoint");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("gas.checkpoint is false"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("coupling.scheme"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started participant"), std::string::npos) << r.output;
}

TEST(ImplicitFailures, AParticipantThatNeverAsksForItsCheckpointsFailsNamingTheWindow) {
  nlohmann::json scene = load_test_scene("ImplicitFailures");
  scene["solid"]["fault"]["ignore_checkpoints"] = true;
  const ProcessResult r = run(scene, "ignores");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("window 0 is coupled implicitly and needs a checkpoint"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("requiresWritingCheckpoint()"), std::string::npos) << r.output;
}

TEST(ImplicitFailures, AWindowNotConvergedStopsTheRunNamingTheWindowAndTheResiduals) {
  nlohmann::json scene = load_test_scene("ImplicitFailures");
  scene["coupling"]["implicit"]["max_iterations"] = 3;
  const ProcessResult r = run(scene, "stop");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  for (const char* part : {"window 0 (", "has not converged in 3 iterations", "solid.solid_volume",
                           "gas.pressure", "coupling.implicit.on_no_convergence"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
}

TEST(ImplicitFailures, OnNoConvergenceContinueGoesOnAndCountsTheWindows) {
  nlohmann::json scene = load_test_scene("ImplicitFailures");
  scene["coupling"]["implicit"]["max_iterations"] = 3;
  scene["coupling"]["implicit"]["on_no_convergence"] = "continue";
  const auto dir = scratch_dir("implicit-failures-continue");
  const ProcessResult r = run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "results" / "run.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report.at("implicit").at("windows_not_converged"), 10);
  EXPECT_EQ(report.at("implicit").at("iterations"), 30);
  EXPECT_EQ(report.at("implicit").at("max_in_window"), 3);
  EXPECT_EQ(report.at("summary").at("implicit").at("windows"), 10);
}

TEST(ImplicitFailures, OutputIsAskedOnlyAfterTheIterationThatConverged) {
  nlohmann::json scene = load_test_scene("ImplicitFailures");
  scene["scene"]["output"]["every"] = 2e-5;  // 5 output times in 10 windows of 2+ iterations
  const auto dir = scratch_dir("implicit-failures-outputs");
  const ProcessResult r = run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string role : {"gas", "solid"}) {
    std::ifstream in(dir / "results" / "logs" / (role + ".log"));
    std::stringstream log;
    log << in.rdbuf();
    const std::string text = log.str();
    std::size_t count = 0;
    for (auto at = text.find(": output "); at != std::string::npos;
         at = text.find(": output ", at + 1))
      ++count;
    EXPECT_EQ(count, 5u) << role << ":\n" << text;
    EXPECT_NE(text.find(role + ": output 5 at t = 1.000000000e-04 s"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace blast::testing
