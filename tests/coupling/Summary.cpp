// The end-of-run summary (coupler/summary.hpp): balance errors, the interface work and the
// energy budget from the roles the participants declare for their scalars, whatever their
// names; and run.json of a real run carries it.
#include "coupler/summary.hpp"
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace blast::testing {
namespace {

using coupling::ScalarRole;
using nlohmann::json;

/// Columns: "time" then the given (name, role) pairs.
std::vector<coupler::Column> columns(std::vector<coupler::Column> cols) {
  cols.insert(cols.begin(), coupler::Column{"time"});
  return cols;
}

TEST(Summary, LargestAndFinalBalanceErrorsOfTheDeclaredColumnsOnly) {
  coupler::RunSummary s(columns({{"window"},
                                 {"a.drift", ScalarRole::BalanceError},
                                 {"a.mass_balance_error"},  // the name alone means nothing
                                 {"b.residual", ScalarRole::BalanceError}}));
  s.observe({1e-5, 0, 1e-14, 2.0, -3e-3});
  s.observe({2e-5, 1, -4e-14, 1.0, 1e-3});
  const json j = s.to_json(2.0, json::object());
  ASSERT_EQ(j["balance_errors"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["a.drift"]["max_abs"].get<double>(), 4e-14);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["a.drift"]["final"].get<double>(), -4e-14);
  EXPECT_DOUBLE_EQ(j["balance_errors"]["b.residual"]["max_abs"].get<double>(), 3e-3);
  EXPECT_FALSE(j.contains("interface_work"));  // nobody declared interface work
  EXPECT_FALSE(j.contains("energy_budget"));
}

TEST(Summary, InterfaceWorkMismatchOfACoupledRun) {
  coupler::RunSummary s(columns({{"x.pushed", ScalarRole::InterfaceWorkDone},
                                 {"y.pushed_by_x", ScalarRole::InterfaceWorkReceived}}));
  s.observe({1.0, 100.0, 99.0});
  const json j = s.to_json(1.0, json{{"gas", {{"compute_seconds", 0.25}, {"steps", 7}}}});
  EXPECT_DOUBLE_EQ(j["interface_work"]["relative_mismatch"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["components"]["gas"]["share_of_wall"].get<double>(), 0.25);
  EXPECT_EQ(j["components"]["gas"]["steps"].get<std::uint64_t>(), 7u);
}

TEST(Summary, EnergyBudgetOfTheSceneFromTheLastRow) {
  const auto in = ScalarRole::EnergyIn, out = ScalarRole::EnergyOut;
  coupler::RunSummary s(columns({{"gas.energy_in", in},
                                 {"gas.internal_energy", out},
                                 {"gas.escaped_energy", out},
                                 {"gas.mass"},
                                 {"solid.kinetic_energy", out},
                                 {"solid.strain_energy", out},
                                 {"third.source", in},
                                 {"third.heat", out}}));
  s.observe({1.0, 100.0, 100.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0});
  s.observe({2.0, 900.0, 600.0, 100.0, 5.0, 150.0, 40.0, 100.0, 100.0});  // 10 J missing
  const json j = s.to_json(1.0, json::object());
  ASSERT_TRUE(j.contains("energy_budget")) << j.dump(2);
  EXPECT_DOUBLE_EQ(j["energy_budget"]["relative_error"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["energy_budget"]["in_total"].get<double>(), 1000.0);
  EXPECT_EQ(j["energy_budget"]["in"].size(), 2u);
  EXPECT_EQ(j["energy_budget"]["out"].size(), 5u);
  EXPECT_FALSE(coupler::RunSummary(columns({{"gas.energy_in", in}}))
                   .to_json(1.0, json::object())
                   .contains("energy_budget"));
}

TEST(Summary, WorkDoneOnNoDeclaredReceiverLeavesTheScene) {
  // A gas on a prescribed, rigid solid: its work is done on nothing that counts it.
  coupler::RunSummary s(columns({{"gas.energy_in", ScalarRole::EnergyIn},
                                 {"gas.internal_energy", ScalarRole::EnergyOut},
                                 {"gas.work", ScalarRole::InterfaceWorkDone}}));
  s.observe({1.0, 100.0, 70.0, 30.0});
  const json j = s.to_json(1.0, json::object());
  EXPECT_FALSE(j.contains("interface_work"));
  EXPECT_DOUBLE_EQ(j["energy_budget"]["out"]["gas.work"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["energy_budget"]["relative_error"].get<double>(), 0.0);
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
