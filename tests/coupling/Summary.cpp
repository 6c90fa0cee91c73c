// The end-of-run summary (coupler/summary.hpp): balance errors taken from the "_error"
// scalars, largest over the run and final; the interface work of a gas–solid run; and
// run.json of a real run carries it.
#include "coupler/summary.hpp"
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace blast::testing {
namespace {

using nlohmann::json;

TEST(Summary, LargestAndFinalBalanceErrorsOfTheErrorColumnsOnly) {
  coupler::RunSummary s(
      {"time", "window", "gas.mass_balance_error", "gas.mass", "solid.energy_error"});
  s.observe({1e-5, 0, 1e-14, 2.0, -3e-3});
  s.observe({2e-5, 1, -4e-14, 1.0, 1e-3});
  const json j = s.to_json(2.0, json::object());
  ASSERT_EQ(j["balance_errors"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["gas.mass_balance_error"]["max_abs"].get<double>(), 4e-14);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["gas.mass_balance_error"]["final"].get<double>(), -4e-14);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["solid.energy_error"]["max_abs"].get<double>(), 3e-3);
  EXPECT_FALSE(j.contains("interface_work"));  // no gas.work / solid.external_work columns
}

TEST(Summary, InterfaceWorkMismatchOfACoupledRun) {
  coupler::RunSummary s({"time", "gas.work", "solid.external_work"});
  s.observe({1.0, 100.0, 99.0});
  const json j = s.to_json(1.0, json{{"gas", {{"compute_seconds", 0.25}, {"steps", 7}}}});
  EXPECT_DOUBLE_EQ(j["interface_work"]["relative_mismatch"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["components"]["gas"]["share_of_wall"].get<double>(), 0.25);
  EXPECT_EQ(j["components"]["gas"]["steps"].get<std::uint64_t>(), 7u);
}

TEST(Summary, EnergyBudgetOfTheSceneFromTheLastRow) {
  coupler::RunSummary s({"time", "gas.energy_in", "gas.internal_energy", "gas.escaped_energy",
                         "solid.kinetic_energy", "solid.strain_energy", "solid.dissipated_energy"});
  s.observe({1.0, 100.0, 100.0, 0.0, 0.0, 0.0, 0.0});
  s.observe({2.0, 1000.0, 600.0, 100.0, 150.0, 100.0, 40.0});  // 10 J unaccounted for
  const json j = s.to_json(1.0, json::object());
  ASSERT_TRUE(j.contains("energy_budget")) << j.dump(2);
  EXPECT_DOUBLE_EQ(j["energy_budget"]["relative_error"].get<double>(), 0.01);
  EXPECT_EQ(j["energy_budget"]["out"].size(), 5u);
  EXPECT_FALSE(coupler::RunSummary({"time", "gas.energy_in"})
                   .to_json(1.0, json::object())
                   .contains("energy_budget"));
}

TEST(Summary, RunJsonOfARealRunHasItAndTheLogPrintsIt) {
  const auto dir = scratch_dir("summary");
  const auto r =
      run_coupler(write_scene(load_test_scene("Outputs"), dir), std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "results" / "run.json");
  const json run = json::parse(in);
  ASSERT_TRUE(run.contains("summary")) << run.dump(2);
  for (const std::string role : {"gas", "solid"}) {
    const json& c = run["summary"]["components"][role];
    EXPECT_GT(c["steps"].get<std::uint64_t>(), 0u) << role;
    EXPECT_GE(c["compute_seconds"].get<double>(), 0.0) << role;
    EXPECT_LE(c["share_of_wall"].get<double>(), 1.0) << role;
  }
  EXPECT_NE(r.output.find("summary: "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace blast::testing
