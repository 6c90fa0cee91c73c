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

/// The coupler's targets of a fixed-window serial-explicit run at 1e-5 s.
coupler::Targets fixed_targets(double budget = 0.02, double mismatch = 0.01) {
  return {budget, mismatch, "serial-explicit", "fixed", 1e-5, {}};
}

/// A gas and a solid as the shipped ones declare them: energy in and out, the interface work,
/// and a balance error with a target of 1e-2.
std::vector<coupler::Column> blast_columns() {
  return columns({{"gas.energy_in", ScalarRole::EnergyIn},
                  {"gas.internal_energy", ScalarRole::EnergyOut},
                  {"gas.work", ScalarRole::InterfaceWorkDone},
                  {"solid.external_work", ScalarRole::InterfaceWorkReceived},
                  {"solid.kinetic_energy", ScalarRole::EnergyOut},
                  {"solid.energy_balance_error", ScalarRole::BalanceError, 1e-2},
                  {"gas.drift", ScalarRole::BalanceError}});  // no target: not judged
}

TEST(SummaryTargets, AllHoldWhenEveryFigureIsWithinItsTarget) {
  coupler::RunSummary s(blast_columns(), fixed_targets());
  // in 1000 J; out 900 + 99.5 (budget 5e-4); work 100 against 99.5 (mismatch 5e-3).
  s.observe({1e-4, 1000.0, 900.0, 100.0, 99.5, 99.5, -9e-3, 1.0});
  const json t = s.to_json(1.0, json::object())["targets"];
  ASSERT_EQ(t["figures"].size(), 3u) << t.dump(2);
  EXPECT_EQ(t["missed"], json::array());
  for (const json& f : t["figures"]) EXPECT_EQ(f["status"], "holds") << f.dump();
  EXPECT_DOUBLE_EQ(t["figures"][2]["value"].get<double>(), 9e-3);  // the largest |.|
  EXPECT_FALSE(s.missed());
  EXPECT_EQ(s.verdict(), "targets: all 3 hold");
}

TEST(SummaryTargets, AMissNamesTheFigureItsTargetAndTheKeyToChange) {
  coupler::RunSummary s(blast_columns(), fixed_targets());
  // in 1000 J, out 900 + 159 (budget -5.9e-2); work 100 against 159 (mismatch 0.37).
  s.observe({1e-4, 1000.0, 900.0, 100.0, 159.0, 159.0, 7.5e-4, 0.0});
  EXPECT_TRUE(s.missed());
  const json t = s.targets();
  EXPECT_EQ(t["missed"], json({"energy budget", "interface mismatch"}));
  EXPECT_EQ(s.verdict(),
            "targets missed: energy budget -5.9e-2 (target 2.0e-2), interface mismatch 3.7e-1 "
            "(target 1.0e-2): the interface lags by a window (serial-explicit at fixed 1.0e-5 s "
            "windows): coupling.window_control \"adaptive\" or a smaller coupling.window");
  // The same figures judged at adaptive windows point at their tolerance instead.
  coupler::RunSummary adaptive(blast_columns(), {0.02, 0.01, "serial-explicit", "adaptive", 1e-6, {}});
  adaptive.observe({1e-4, 1000.0, 900.0, 100.0, 159.0, 159.0, 7.5e-4, 0.0});
  EXPECT_NE(adaptive.verdict().find("coupling.adaptive.tolerance"), std::string::npos)
      << adaptive.verdict();
}

TEST(SummaryTargets, AParticipantsBalanceMissNamesItsLog) {
  coupler::RunSummary s(blast_columns(), fixed_targets());
  s.observe({1e-4, 1000.0, 900.0, 100.0, 100.0, 100.0, 2e-2, 0.0});
  s.observe({2e-4, 1000.0, 900.0, 100.0, 100.0, 100.0, 1e-3, 0.0});  // the largest |.| counts
  EXPECT_EQ(s.targets()["missed"], json({"solid.energy_balance_error"}));
  EXPECT_EQ(s.verdict(),
            "targets missed: solid.energy_balance_error 2.0e-2 (target 1.0e-2): 'solid' does not "
            "keep its own balance: its log (logs/solid.log) and its documentation say what to "
            "change");
}

TEST(SummaryTargets, NoEnergyInAndWorkBelowTheFloorAreNoDataNotAMiss) {
  coupler::RunSummary none(blast_columns(), fixed_targets());
  EXPECT_FALSE(none.missed());  // no row yet: nothing to judge
  EXPECT_EQ(none.verdict(), "targets: all 1 hold (no data yet: solid.energy_balance_error)");
  // No energy in yet, and round-off work on both sides: a budget of nothing, a mismatch of 1.
  coupler::RunSummary idle(blast_columns(), fixed_targets());
  idle.observe({1e-8, 0.0, 0.0, 1e-300, 0.0, 0.0, 0.0, 0.0});
  const json t = idle.targets();
  EXPECT_EQ(t["missed"], json::array()) << t.dump(2);
  EXPECT_EQ(t["figures"][0]["status"], "no data");
  EXPECT_EQ(t["figures"][1]["status"], "no data");
  EXPECT_EQ(idle.verdict(), "targets: all 3 hold (no data yet: energy budget, interface mismatch)");
  // Work below 1e-4 of the energy in (the adaptive windows' floor) has not begun.
  coupler::RunSummary early(blast_columns(), fixed_targets());
  early.observe({1e-6, 1000.0, 1000.0, 0.05, 0.01, 0.01, 0.0, 0.0});
  EXPECT_EQ(early.targets()["figures"][1]["status"], "no data") << early.targets().dump(2);
  early.observe({2e-6, 1000.0, 1000.0, 0.5, 0.01, 0.01, 0.0, 0.0});  // above it: judged
  EXPECT_EQ(early.targets()["figures"][1]["status"], "missed") << early.targets().dump(2);
}

/// Three windows of a gas that books the rock's work a window late (docs/COUPLING.md §6, "A
/// lagging interface"): 10, 100 and 290 J received, done 0, 10 and 110 J; the energy in
/// 1000 J, the gas holding what it did not do, the rock what it received.
coupler::RunSummary three_lagging_windows(std::string scheme, std::vector<std::string> order) {
  coupler::Targets t = fixed_targets();
  t.scheme = std::move(scheme);
  t.run_order = std::move(order);
  coupler::RunSummary s(blast_columns(), t);
  const double done[] = {0.0, 10.0, 110.0}, received[] = {10.0, 110.0, 400.0};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> row{1e-5 * (k + 1), 1000.0, 1000.0 - done[k], done[k],
                                  received[k], received[k], 0.0, 0.0};
    s.window_end(row);
    if (k != 1) s.observe(row);  // histories.csv need not have every window
  }
  return s;
}

TEST(SummaryTargets, ALaggingInterfaceComparesTheWorkOfTheSameWindows) {
  for (const auto& [scheme, order] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"serial-explicit", {"gas", "solid"}}, {"parallel-explicit", {"solid", "gas"}}}) {
    const coupler::RunSummary s = three_lagging_windows(scheme, order);
    EXPECT_TRUE(s.lagging()) << scheme;
    const json j = s.to_json(1.0, json::object());
    EXPECT_DOUBLE_EQ(j["interface_work"]["in_transit"].get<double>(), 290.0) << scheme;
    EXPECT_DOUBLE_EQ(j["interface_work"]["relative_mismatch"].get<double>(), 0.0) << scheme;
    EXPECT_DOUBLE_EQ(j["energy_budget"]["relative_error"].get<double>(), 0.0) << scheme;
    EXPECT_FALSE(s.missed()) << s.verdict();
    // What the restart set keeps gives the same figures.
    coupler::RunSummary resumed(blast_columns(), coupler::Targets{0.02, 0.01, scheme, "fixed", 1e-5, order});
    resumed.restore(s.state());
    EXPECT_EQ(resumed.to_json(1.0, json::object())["interface_work"], j["interface_work"]);
  }
  // The rock first, or implicit coupling: the same windows, no lag; the last window's 290 J
  // are a mismatch of 0.725 and a budget error of -0.29.
  for (const auto& [scheme, order] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"serial-explicit", {"solid", "gas"}}, {"implicit", {"gas", "solid"}}}) {
    const coupler::RunSummary s = three_lagging_windows(scheme, order);
    EXPECT_FALSE(s.lagging()) << scheme;
    const json j = s.to_json(1.0, json::object());
    EXPECT_FALSE(j["interface_work"].contains("in_transit"));
    EXPECT_DOUBLE_EQ(j["interface_work"]["relative_mismatch"].get<double>(), 290.0 / 400.0);
    EXPECT_DOUBLE_EQ(j["energy_budget"]["relative_error"].get<double>(), -0.29);
    EXPECT_TRUE(s.missed());
  }
}

TEST(SummaryTargets, ATargetOfZeroIsNone) {
  coupler::RunSummary s(blast_columns(), fixed_targets(0.0, 0.0));
  s.observe({1e-4, 1000.0, 500.0, 100.0, 159.0, 159.0, 1e-3, 0.0});
  const json t = s.targets();
  ASSERT_EQ(t["figures"].size(), 1u) << t.dump(2);
  EXPECT_EQ(t["figures"][0]["figure"], "solid.energy_balance_error");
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

/// The last line of `output`.
std::string last_line(std::string output) {
  while (!output.empty() && output.back() == '\n') output.pop_back();
  return output.substr(output.rfind('\n') + 1);  // npos + 1: the whole text
}

TEST(SummaryTargets, ACoupledRunNamesAMissOnItsLastLineAndExitsThree) {
  // Two linear ODEs that exchange work, at fixed 1e-5 s windows: a mismatch well above 1e-9.
  json scene = load_test_scene("AdaptiveWindows");
  scene["scene"]["end_time"] = 1e-4;
  scene["scene"]["output"]["every"] = 1e-4;
  scene["coupling"]["window_control"] = "fixed";
  scene["coupling"]["window"] = 1e-5;
  scene["coupling"]["targets"]["interface_mismatch"] = 1e-9;
  const auto dir = scratch_dir("summary-targets-missed");
  const std::filesystem::path file = write_scene(scene, dir);
  const auto missed = run_coupler(file, std::chrono::seconds(60));
  EXPECT_EQ(missed.exit_code, 3) << missed.output;
  const std::string line = last_line(missed.output);
  EXPECT_NE(line.find("targets missed: interface mismatch "), std::string::npos) << line;
  EXPECT_NE(line.find("(target 1.0e-9)"), std::string::npos) << line;
  EXPECT_NE(line.find("coupling.window_control \"adaptive\""), std::string::npos) << line;
  std::ifstream in(dir / "results" / "run.json");
  const json targets = json::parse(in).at("summary").at("targets");
  EXPECT_EQ(targets.at("missed"), json({"interface mismatch"})) << targets.dump(2);
  EXPECT_GT(targets.at("figures").at(0).at("value").get<double>(), 1e-9);
  // --accept-missed-targets: the same run exits 0, with the same last line; the old option
  // names the default.
  const auto accepted = run_coupler(file, std::chrono::seconds(60), {"--accept-missed-targets"});
  EXPECT_EQ(accepted.exit_code, 0) << accepted.output;
  const std::string again = last_line(accepted.output);
  EXPECT_EQ(again.substr(again.find("targets")), line.substr(line.find("targets")));
  EXPECT_EQ(run_coupler(file, std::chrono::seconds(60), {"--fail-on-missed-target"}).exit_code, 3);
  // A target it meets: the last line says so, exit 0.
  scene["coupling"]["targets"]["interface_mismatch"] = 1.0;
  const auto held = run_coupler(write_scene(scene, scratch_dir("summary-targets-held")),
                                std::chrono::seconds(60));
  EXPECT_EQ(held.exit_code, 0) << held.output;
  EXPECT_NE(last_line(held.output).find("targets: all 1 hold"), std::string::npos) << held.output;
}

}  // namespace
}  // namespace blast::testing
