// Unit tests of adaptive windows (docs/COUPLING.md §15): the controller
// (common/coupling/time_windows.hpp), the landing on events, and the interface-work estimate
// (coupler/window_control.hpp) against models whose mismatch is known exactly.
#include "common/coupling/time_windows.hpp"
#include "coupler/window_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace blast::coupler {
namespace {

using coupling::AdaptiveSettings;
using coupling::WindowController;

AdaptiveSettings settings() {
  AdaptiveSettings s;
  s.tolerance = 1e-2;
  s.min_window = 1e-8;
  s.max_window = 1e-3;
  s.growth = 2.0;
  s.shrink = 0.2;
  s.safety = 0.8;
  return s;
}

TEST(WindowController, KeepsTheWindowAtTheTargetAndGrowsOrShrinksWithinItsLimits) {
  const WindowController c(settings(), 1);
  EXPECT_DOUBLE_EQ(c.next(1e-5, 0.8e-2, 1e-5).window, 1e-5);      // r = safety * tol
  EXPECT_DOUBLE_EQ(c.next(1e-5, 0.4e-2, 1e-5).window, 2e-5);      // half the error: twice
  EXPECT_DOUBLE_EQ(c.next(1e-5, 0.0, 1e-5).window, 2e-5);         // nothing measured: growth
  EXPECT_DOUBLE_EQ(c.next(1e-5, 1e-6, 1e-5).window, 2e-5);        // the growth limit
  EXPECT_DOUBLE_EQ(c.next(1e-5, 1.0, 1e-5).window, 0.2 * 1e-5);   // the shrink limit
  EXPECT_DOUBLE_EQ(c.next(8e-4, 1e-6, 8e-4).window, 1e-3);        // max_window
  const auto pinned = c.next(2e-8, 1.0, 2e-8);
  EXPECT_DOUBLE_EQ(pinned.window, 1e-8);                          // min_window ...
  EXPECT_TRUE(pinned.pinned);                                     // ... and it says so
  EXPECT_FALSE(c.next(1e-5, 1.0, 1e-5).pinned);
}

TEST(WindowController, SecondOrderTakesTheSquareRoot) {
  const WindowController c(settings(), 2);
  EXPECT_DOUBLE_EQ(c.next(1e-5, 0.25 * 1e-2, 1e-5).window, 0.8 * 2.0 * 1e-5);
}

TEST(WindowController, AWindowCutShortToLandOnAnEventDoesNotHoldTheNextOneBack) {
  const WindowController c(settings(), 1);
  // Asked for 1e-5, landed after 1e-7 with a tiny estimate: back to 1e-5 at once ...
  EXPECT_DOUBLE_EQ(c.next(1e-7, 1e-6, 1e-5).window, 1e-5);
  // ... but not when the estimate asks for less: then the shrink limit of the cut window.
  EXPECT_DOUBLE_EQ(c.next(1e-7, 0.4, 1e-5).window, 0.2 * 1e-7);  // the shrink limit
}

/// A window sequence driven by r = C W^p: the controller settles where C W^p = safety^p tol,
/// so halving the tolerance divides the window by 2^(1/p).
double settled_window(double tolerance, int order) {
  AdaptiveSettings s = settings();
  s.tolerance = tolerance;
  const WindowController c(s, order);
  const double C = order == 1 ? 1e3 : 1e8;
  double w = 1e-6;
  for (int k = 0; k < 200; ++k) w = c.next(w, C * std::pow(w, order), w).window;
  EXPECT_NEAR(C * std::pow(w, order), std::pow(0.8, order) * tolerance, 1e-9 * tolerance);
  return w;
}

TEST(WindowController, SettlesWhereTheEstimateMeetsTheToleranceWithTheEstimatesOrder) {
  for (const int p : {1, 2})
    for (const double tol : {1e-2, 5e-3, 2.5e-3})
      EXPECT_NEAR(settled_window(tol, p) / settled_window(tol / 2, p), std::pow(2.0, 1.0 / p),
                  1e-9)
          << "order " << p << " tolerance " << tol;
}

TEST(WindowEvents, NextEventIsComputedFromItsIndexAndTheEndIsExact) {
  EXPECT_EQ(coupling::next_event(0.0, 0.0, 5e-5, 2.5e-4), 5e-5);
  EXPECT_EQ(coupling::next_event(5e-5, 0.0, 5e-5, 2.5e-4), 2.0 * 5e-5);    // on an event: the next
  EXPECT_EQ(coupling::next_event(2.4e-4, 0.0, 5e-5, 2.5e-4), 2.5e-4);      // the end, exactly
  EXPECT_EQ(coupling::next_event(1e-5, 0.0, 0.0, 2.5e-4), 2.5e-4);         // no events: the end
  // 10^5 events: each is start + j * every, never an accumulated sum.
  double t = 0.25;
  for (int j = 1; j < 100000; ++j) {
    const double e = coupling::next_event(t, 0.25, 1e-5, 10.0);
    ASSERT_EQ(e, 0.25 + j * 1e-5) << j;
    t = e;
  }
}

TEST(WindowEvents, WindowsLandOnTheTargetWithoutASliver) {
  EXPECT_EQ(coupling::land_window(0.0, 1e-5, 3e-5), 1e-5);
  EXPECT_EQ(coupling::land_window(2e-5, 1e-5, 3e-5), 3e-5);           // exactly the target
  EXPECT_EQ(coupling::land_window(1.5e-5, 1e-5, 3e-5), 3e-5 - 0.75e-5);  // half of 1.5 windows
  EXPECT_EQ(coupling::land_window(3e-5 - 1e-5 * (1 + 1e-12), 1e-5, 3e-5), 3e-5);  // round-off
}

TEST(InterfaceWorkEstimate, WithoutLagItIsTheWindowsRelativeMismatch) {
  InterfaceWorkEstimate e(0);
  auto m = e.observe(0, 1e-5, 1.00, 1.02);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->window, 0u);
  EXPECT_NEAR(m->estimate, 0.02 / 1.02, 1e-15);
  m = e.observe(1, 1e-5, 2.00, 2.02);  // the same increments: no mismatch in this window
  EXPECT_NEAR(m->estimate, 0.0, 1e-14);
}

TEST(InterfaceWorkEstimate, AMismatchAtRoundOffOfTheSumsIsNone) {
  InterfaceWorkEstimate e(0);
  (void)e.observe(0, 1e-5, 1e6, 1e6);
  const auto m = e.observe(1, 1e-5, 1e6 + 1e-12, 1e6 + 2e-12);  // below the sums' ulps
  EXPECT_EQ(m->estimate, 0.0);
}

TEST(InterfaceWorkEstimate, AWindowWithoutWorkIsMeasuredAgainstTheRunsMeanWork) {
  InterfaceWorkEstimate e(0);
  for (std::uint64_t k = 0; k < 10; ++k)
    (void)e.observe(k, 1e-5, static_cast<double>(k + 1), static_cast<double>(k + 1));
  // The work stops, the sides differ by 1e-3: against the mean work of a window (10/11 J).
  const auto m = e.observe(10, 1e-5, 10.0, 10.001);
  EXPECT_NEAR(m->estimate, 1e-3 / (10.001 / 11.0), 1e-12);
}

/// A serial-explicit model with the lag of the shipped solvers: the worker's force p(t), the
/// partner's displacement V(t); the partner receives the integral of p dV over the window
/// (exact), the worker sees the window's dV only at the start of the next window and does
/// p(t_k) (V(t_k) - V(t_{k-1})). Returns the largest estimate over [0, T].
double lagged_estimate(double window) {
  const std::function<double(double)> p = [](double t) { return 1.0 + 0.5 * std::sin(3e3 * t); };
  const std::function<double(double)> V = [](double t) { return 1e-3 * t + 2e-8 * std::cos(5e3 * t); };
  const auto work = [&](double a, double b) {  // the integral of p V' over [a, b], Simpson
    const int n = 200;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double t = a + (b - a) * i / n, h = 1e-9;
      const double dv = (V(t + h) - V(t - h)) / (2 * h);
      s += (i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0) * p(t) * dv;
    }
    return s * (b - a) / (3.0 * n);
  };
  InterfaceWorkEstimate e(1);
  double done = 0.0, received = 0.0, largest = 0.0;
  for (std::uint64_t k = 0; (static_cast<double>(k) + 1) * window <= 1e-3 * (1 + 1e-9); ++k) {
    const double t0 = static_cast<double>(k) * window, t1 = t0 + window;
    received += work(t0, t1);
    if (k > 0) done += p(t0) * (V(t0) - V(t0 - window));
    const auto m = e.observe(k, window, done, received);
    EXPECT_EQ(m.has_value(), k > 0);
    if (m) {
      EXPECT_EQ(m->window, k - 1);
      largest = std::max(largest, m->estimate);
    }
  }
  return largest;
}

TEST(InterfaceWorkEstimate, IsFirstOrderInTheWindowForTheLaggedSerialScheme) {
  double previous = lagged_estimate(2e-5);
  for (const double w : {1e-5, 5e-6, 2.5e-6}) {
    const double r = lagged_estimate(w);
    EXPECT_NEAR(std::log2(previous / r), 1.0, 0.2) << "window " << w;
    previous = r;
  }
}

}  // namespace
}  // namespace blast::coupler
