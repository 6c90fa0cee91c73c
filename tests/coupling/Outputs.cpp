// Output times: a participant is asked for output right after the window that ends at each
// multiple of scene.output.every (and at the end), at that window's end time.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace blast::testing {
namespace {

std::string read_file(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_outputs(double every, int expected) {
  nlohmann::json scene = load_test_scene("Outputs");
  scene["scene"]["output"]["every"] = every;
  const auto dir = scratch_dir("outputs-" + std::to_string(expected));
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string role : {"gas", "solid"}) {
    const std::string log = read_file(dir / "results" / "logs" / (role + ".log"));
    std::size_t count = 0;
    for (auto at = log.find(": output "); at != std::string::npos; at = log.find(": output ", at + 1))
      ++count;
    EXPECT_EQ(count, static_cast<std::size_t>(expected)) << role << ":\n" << log;
    // The last output is at the end time exactly, the first at `every` (or the end).
    EXPECT_NE(log.find(role + ": output " + std::to_string(expected) + " at t = 1.000000000e-03 s"),
              std::string::npos) << log;
    if (expected > 1) {
      char first[64];
      std::snprintf(first, sizeof first, ": output 1 at t = %.9e s", every);
      EXPECT_NE(log.find(role + first), std::string::npos) << log;
    }
  }
}

TEST(Outputs, RequestedAtEveryOutputTimeAndAtTheEnd) { expect_outputs(1e-4, 10); }
TEST(Outputs, OnlyAtTheEndWhenEveryIsZero) { expect_outputs(0.0, 1); }
TEST(Outputs, IntervalsNotAMultipleOfTheWindow) { expect_outputs(2.5e-4, 4); }

}  // namespace
}  // namespace blast::testing
