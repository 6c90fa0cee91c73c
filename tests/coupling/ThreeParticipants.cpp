// A scene of three participants: the coupler takes the third one's field, scalars and
// energy terms from what it declares, knowing nothing of it (docs/DESIGN.md §1). The tracer
// (tests/coupling/participants/tracer/) integrates dz/dt = s - r z exactly, so its mean is
// s/r (1 - exp(-r t)) and its energy_in equals stored + decayed to round-off.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace blast::testing {
namespace {

using nlohmann::json;

json run_json(const std::filesystem::path& dir) {
  std::ifstream in(dir / "results" / "run.json");
  return json::parse(in);
}

TEST(ThreeParticipants, TheThirdOnesFieldScalarsAndEnergyTermsComeFromItsDeclarations) {
  const json scene = load_test_scene("ThreeParticipants");
  const auto dir = scratch_dir("three-participants");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Its scalars are columns of histories.csv, and its mean follows the exact solution.
  const Histories h = read_histories(dir / "results" / "histories.csv");
  ASSERT_EQ(h.rows.size(), 20u);
  const double s = scene["heat"]["source"], rate = scene["heat"]["rate"];
  for (const auto& row : h.rows) {
    const double t = row[column_of(h, "time")];
    EXPECT_NEAR(row[column_of(h, "heat.mean")], s / rate * (1.0 - std::exp(-rate * t)), 1e-12)
        << "t = " << t;
  }
  EXPECT_GT(h.last("solid.mean"), 0.0);  // the two linear sides ran beside it

  // The resolved scene says what each writes; run.json's budget holds the tracer's terms.
  const json run = run_json(dir);
  EXPECT_EQ(run["scene"]["heat"]["writes"], json::array({"tracer"}));
  const json& budget = run["summary"]["energy_budget"];
  ASSERT_TRUE(budget["in"].contains("heat.energy_in")) << budget.dump(2);
  ASSERT_TRUE(budget["out"].contains("heat.stored")) << budget.dump(2);
  ASSERT_TRUE(budget["out"].contains("heat.decayed")) << budget.dump(2);
  EXPECT_EQ(budget["out"].size(), 2u) << "only declared EnergyOut scalars: " << budget.dump(2);
  EXPECT_GT(budget["in_total"].get<double>(), 0.0);
  EXPECT_LT(std::abs(budget["relative_error"].get<double>()), 1e-12) << budget.dump(2);
  EXPECT_FALSE(run["summary"].contains("interface_work"));  // nobody declared any
  EXPECT_NE(r.output.find("heat.energy_in"), std::string::npos) << r.output;
}

TEST(ThreeParticipants, TwoWritersOfOneFieldAreRefusedBeforeAnythingStarts) {
  json scene = load_test_scene("ThreeParticipants");
  scene["heat"]["field"] = "pressure";
  scene["heat"]["writes"] = json::array({"pressure"});
  const auto dir = scratch_dir("three-participants-clash");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("heat.writes: field 'pressure' is written by 'gas' already"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "results" / "histories.csv"));
}

TEST(ThreeParticipants, AFieldTheSceneSaysItWritesButItDoesNotDeclareStopsTheRun) {
  json scene = load_test_scene("ThreeParticipants");
  scene["heat"]["writes"] = json::array({"tracer", "extra"});
  const auto dir = scratch_dir("three-participants-undeclared");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("writes field 'extra' (heat.writes)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace blast::testing
