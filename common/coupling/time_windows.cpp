#include "common/coupling/time_windows.hpp"

#include "common/coupling/segment.hpp"

#include <fmt/format.h>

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
