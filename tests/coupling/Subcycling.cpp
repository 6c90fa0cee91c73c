// Sub-cycling through the real runtime: participants whose own steps (3e-7 s and 7e-6 s) do
// not divide the window (1e-5 s) land exactly on every window end over 10^5 windows, with
// the same number of sub-steps in every window and no sliver step.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blast::testing {
namespace {

TEST(Subcycling, ParticipantsLandOnEveryWindowEndOf1e5Windows) {
  const nlohmann::json scene = load_test_scene("Subcycling");
  const double W = scene["coupling"]["window"];
  const double t0 = scene["scene"]["start_time"];
  const auto dir = scratch_dir("subcycling");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Histories h = read_histories(dir / "results" / "histories.csv");
  ASSERT_EQ(h.rows.size(), 100000u);

  struct Expect {
    std::string role;
    double steps;     // sub-steps in every window
    double min_step;  // the short last one
  };
  const std::vector<Expect> expect = {{"solid", 34.0, W - 33 * 3e-7}, {"gas", 2.0, W - 7e-6}};
  // Window lengths t_{k+1} - t_k carry the round-off of the absolute time (ulp(1 s) =
  // 2.2e-16 s), and so does the short last sub-step; a sliver would be off by ~1e-7 s.
  const double round_off = 4.0 * std::numeric_limits<double>::epsilon() * 1.0;
  const std::size_t time = column_of(h, "time"), window = column_of(h, "window");
  for (std::size_t k = 0; k < h.rows.size(); ++k) {
    const auto& row = h.rows[k];
    ASSERT_EQ(row[window], static_cast<double>(k));
    ASSERT_EQ(row[time], k + 1 == h.rows.size() ? 1.0 : t0 + static_cast<double>(k + 1) * W)
        << "window " << k << " did not end where it should";
    for (const auto& e : expect) {
      ASSERT_EQ(row[column_of(h, e.role + ".steps")], e.steps) << e.role << ", window " << k;
      ASSERT_NEAR(row[column_of(h, e.role + ".min_step")], e.min_step, round_off)
          << e.role << ", window " << k << ": a sliver step";
    }
  }
}

}  // namespace
}  // namespace blast::testing
