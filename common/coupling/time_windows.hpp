// blast::coupling — coupling time windows and sub-cycling inside them (docs/DESIGN.md §3).
//
// Window ends are computed from the start time and the window index, never accumulated, so
// that 10^5 windows land where they should. Inside a window a participant takes sub-steps
// of its own size; `WindowClock` lands the last one exactly on the window end and never
// leaves a round-off sliver behind.
#pragma once

#include <cstdint>
#include <limits>

namespace blast::coupling {

/// Fixed-length windows covering [start, end]; the last one ends exactly at `end`.
class TimeWindows {
 public:
  /// Preconditions: end > start, window > 0.
  TimeWindows(double start, double end, double window);

  std::uint64_t count() const { return count_; }
  /// Start of window k: start + k * window (k = 0 .. count-1).
  double begin(std::uint64_t k) const;
  /// End of window k; `end` itself for the last window.
  double end(std::uint64_t k) const;

 private:
  double start_, end_, window_;
  std::uint64_t count_;
};

/// coupling.adaptive (docs/COUPLING.md §15): the bounds and limits of the window controller.
/// The defaults are the scene keys' (common/config/scene_schema_coupling.cpp).
struct AdaptiveSettings {
  double tolerance = 5e-3;    ///< the per-window interface-work mismatch aimed at (1)
  double min_window = 1e-8;   ///< s
  double max_window = 1e-4;   ///< s
  double growth = 2.0;        ///< largest factor from one window to the next
  double shrink = 0.2;        ///< smallest factor from one window to the next
  double safety = 0.8;        ///< the controller aims at safety * tolerance
  /// A window whose estimate is above repeat_above * tolerance is run again, shorter, from
  /// the participants' checkpoints, when the estimate is known at the window's end (lag 0)
  /// and every participant checkpoints (docs/COUPLING.md §15, "Repeated windows").
  double repeat_above = 2.0;
};

/// The window-length controller of adaptive windows (docs/COUPLING.md §15): after a window
/// of length W whose error estimate is r, with r ~ C W^order,
///   W_next = W * clamp(safety * (tolerance / r)^(1/order), shrink, growth),
/// then bounded by [min_window, max_window]. r = 0 (nothing measurable): the growth limit.
class WindowController {
 public:
  /// Preconditions: the settings are valid (the scene schema checked them), order >= 1.
  WindowController(const AdaptiveSettings& settings, int order);

  struct Proposal {
    double window;  ///< the next window's length (s), within [min_window, max_window]
    bool pinned;    ///< the controller wanted less than min_window
  };
  /// The next window after one of length `window` (s) with estimate `estimate` (>= 0).
  /// `desired`: the length the controller had asked for that window (>= window; more when
  /// the window was cut short to land on an event): a cut window does not hold the next one
  /// back below min(desired, what the estimate allows).
  Proposal next(double window, double estimate, double desired) const;
  const AdaptiveSettings& settings() const { return s_; }
  int order() const { return order_; }

 private:
  AdaptiveSettings s_;
  int order_;
};

/// The first of the times start + j * every (j >= 1) after t (within 1e-9 of an interval
/// counts as on it: the same rule as the coupler's events), or `end` if that is earlier;
/// `every` 0: `end`. Computed from the index j, never accumulated.
double next_event(double t, double start, double every, double end);

/// The end of a window from t of about `desired` s that lands on `target` (the next event)
/// exactly: `target` when it is within desired (1 + 1e-9); half the way when it is less than
/// two windows away (no sliver window); t + desired otherwise. Precondition: target > t.
double land_window(double t, double desired, double target);

/// A participant's clock inside one window.
class WindowClock {
 public:
  /// A sub-step that ends closer to the window end than this fraction of the window length
  /// lands on it exactly, so round-off never leaves a sliver step of 1e-20 s behind.
  static constexpr double kLandingTolerance = 1e-9;

  void begin(double window_start, double window_end);

  /// Current time: start + elapsed, and exactly the window end once there.
  double time() const { return tau_ == length_ ? end_ : start_ + tau_; }
  double window_start() const { return start_; }
  double window_end() const { return end_; }
  /// The largest sub-step allowed now: what is left of the window.
  double remaining() const { return length_ - tau_; }
  bool at_end() const { return tau_ == length_; }

  /// Advances by dt (0 < dt <= remaining(), up to round-off). Returns true when the window
  /// end is reached. Throws ProtocolError if dt is not positive or overshoots the window.
  bool advance(double dt);

  std::uint64_t steps() const { return steps_; }
  double min_step() const { return min_step_; }

 private:
  // Time inside the window is kept as the elapsed time tau from its start, so that sub-step
  // sizes carry the round-off of the window length, not of the absolute time.
  double start_ = 0.0, end_ = 0.0, length_ = 0.0, tau_ = 0.0;
  std::uint64_t steps_ = 0;
  double min_step_ = std::numeric_limits<double>::infinity();
};

}  // namespace blast::coupling
