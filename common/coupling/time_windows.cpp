#include "common/coupling/time_windows.hpp"

#include "common/coupling/segment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::coupling {

TimeWindows::TimeWindows(double start, double end, double window)
    : start_(start), end_(end), window_(window) {
  assert(end > start && window > 0);
  // A duration that is a whole number of windows up to round-off (1e-3 / 1e-6) must not
  // grow a last window of 1e-19 s.
  const double n = (end - start) / window;
  const double whole = std::round(n);
  count_ = static_cast<std::uint64_t>(std::abs(n - whole) <= 1e-9 * std::max(1.0, n)
                                          ? std::max(whole, 1.0)
                                          : std::ceil(n));
}

double TimeWindows::begin(std::uint64_t k) const {
  assert(k < count_);
  return start_ + static_cast<double>(k) * window_;
}

double TimeWindows::end(std::uint64_t k) const {
  assert(k < count_);
  return k + 1 == count_ ? end_ : start_ + static_cast<double>(k + 1) * window_;
}

WindowController::WindowController(const AdaptiveSettings& settings, int order)
    : s_(settings), order_(order) {
  assert(order >= 1 && s_.tolerance > 0 && s_.min_window > 0 && s_.min_window <= s_.max_window);
  assert(s_.shrink > 0 && s_.shrink <= 1 && s_.growth >= 1 && s_.safety > 0 && s_.safety <= 1);
}

WindowController::Proposal WindowController::next(double window, double estimate,
                                                  double desired) const {
  assert(window > 0 && estimate >= 0);
  const double raw = estimate > 0
                         ? s_.safety * std::pow(s_.tolerance / estimate, 1.0 / order_)
                         : std::numeric_limits<double>::infinity();
  double wanted = window * std::clamp(raw, s_.shrink, s_.growth);
  if (desired > window) wanted = std::max(wanted, std::min(desired, window * raw));
  return {std::clamp(wanted, s_.min_window, s_.max_window), wanted < s_.min_window};
}

double next_event(double t, double start, double every, double end) {
  if (every <= 0.0) return end;
  const double j = std::floor((t - start) / every + 1e-9) + 1.0;
  const double event = start + j * every;
  return event >= end - 1e-9 * every ? end : event;  // an event on the end time is the end
}

double land_window(double t, double desired, double target) {
  assert(target > t && desired > 0);
  const double left = target - t;
  if (left <= desired * (1.0 + 1e-9)) return target;
  if (left < 2.0 * desired) return t + 0.5 * left;
  return t + desired;
}

void WindowClock::begin(double window_start, double window_end) {
  assert(window_end > window_start);
  start_ = window_start;
  end_ = window_end;
  length_ = window_end - window_start;
  tau_ = 0.0;
  steps_ = 0;
  min_step_ = std::numeric_limits<double>::infinity();
}

bool WindowClock::advance(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw ProtocolError(fmt::format("advance(dt): dt must be positive and finite, got {}", dt));
  const double left = length_ - tau_;
  if (dt > left + kLandingTolerance * length_)
    throw ProtocolError(fmt::format(
        "advance(dt = {:.6e} s) passes the window end by {:.3e} s; take "
        "dt = min(own step, maxTimeStepSize())",
        dt, dt - left));
  const double tau_new = tau_ + dt;
  tau_ = (length_ - tau_new <= kLandingTolerance * length_) ? length_ : tau_new;
  ++steps_;
  min_step_ = std::min(min_step_, dt);
  return at_end();
}

}  // namespace blast::coupling
