// Unit tests of time windows and sub-cycling: window ends exact over 10^5 windows, the last
// sub-step of every window lands on its end, no round-off sliver steps.
#include "common/coupling/segment.hpp"
#include "common/coupling/time_windows.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::coupling {
namespace {

TEST(TimeWindows, CountsWholeWindowsDespiteRoundOff) {
  EXPECT_EQ(TimeWindows(0.0, 1e-3, 1e-6).count(), 1000u);
  EXPECT_EQ(TimeWindows(0.0, 1.0, 1e-5).count(), 100000u);
  EXPECT_EQ(TimeWindows(0.0, 1e-3, 3e-4).count(), 4u);  // last window 1e-4
  const TimeWindows w(0.1, 0.7, 0.1);
  EXPECT_EQ(w.count(), 6u);
  EXPECT_EQ(w.end(5), 0.7);  // the end time exactly, whatever 0.1 + 6 * 0.1 rounds to
}

TEST(TimeWindows, EndsAreComputedFromTheIndexNotAccumulated) {
  const TimeWindows w(0.25, 1.25, 1e-5);
  double accumulated = 0.25;
  double worst_drift = 0.0;
  for (std::uint64_t k = 0; k + 1 < w.count(); ++k) {
    ASSERT_EQ(w.end(k), 0.25 + static_cast<double>(k + 1) * 1e-5);
    ASSERT_EQ(w.begin(k + 1), w.end(k));
    accumulated += 1e-5;
    worst_drift = std::max(worst_drift, std::abs(accumulated - w.end(k)));
  }
  EXPECT_EQ(w.end(w.count() - 1), 1.25);
  // What accumulation would have done (documents why we do not accumulate).
  EXPECT_GT(worst_drift, 1e-14);
}

/// Sub-cycles `windows` windows of length W with own step dt; checks every window.
void check_subcycling(double t0, double W, double dt, std::uint64_t windows) {
  const TimeWindows tw(t0, t0 + static_cast<double>(windows) * W, W);
  ASSERT_EQ(tw.count(), windows);
  const double q = W / dt;
  const auto whole = static_cast<std::uint64_t>(std::floor(q + 1e-9));
  const bool divides = std::abs(q - std::round(q)) < 1e-9;
  const std::uint64_t expected_steps = divides ? whole : whole + 1;
  const double expected_last = divides ? dt : W - static_cast<double>(whole) * dt;
  WindowClock clock;
  for (std::uint64_t k = 0; k < windows; ++k) {
    clock.begin(tw.begin(k), tw.end(k));
    bool done = false;
    while (!done) done = clock.advance(std::min(dt, clock.remaining()));
    ASSERT_EQ(clock.time(), tw.end(k)) << "window " << k;
    ASSERT_EQ(clock.steps(), expected_steps) << "window " << k;
    ASSERT_GT(clock.min_step(), expected_last * (1.0 - 1e-6)) << "sliver step in window " << k;
  }
}

TEST(WindowClock, SubstepsOf3em7LandOnEveryEndOf1e5Windows) {
  check_subcycling(0.0, 1e-5, 3e-7, 100000);
}

TEST(WindowClock, SubstepsOf7em6LandOnEveryEndOf1e5Windows) {
  check_subcycling(0.0, 1e-5, 7e-6, 100000);
}

TEST(WindowClock, DividingStepLeavesNoSliverFromALateStart) {
  check_subcycling(12.5, 1e-5, 1e-6, 100000);  // 10 steps exactly, never an 11th of 1e-20 s
}

TEST(WindowClock, RefusesToOvershootOrStandStill) {
  WindowClock c;
  c.begin(0.0, 1e-5);
  EXPECT_THROW(c.advance(2e-5), ProtocolError);
  EXPECT_THROW(c.advance(0.0), ProtocolError);
  EXPECT_THROW(c.advance(-1e-7), ProtocolError);
  EXPECT_THROW(c.advance(std::nan("")), ProtocolError);
  EXPECT_TRUE(c.advance(1e-5 * (1 + 1e-12)));  // round-off above the end still lands
  EXPECT_EQ(c.time(), 1e-5);
}

}  // namespace
}  // namespace blast::coupling
