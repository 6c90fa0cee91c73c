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
