// blast::coupler — regular events (outputs, history rows) against coupling windows.
#pragma once

#include <cmath>

namespace blast::coupler {

/// True if a window (t0, t1] passes an event time start + j * every (j >= 1), or if
/// `every` is 0 (an event every window). Times within 1e-9 of an interval count as on it.
inline bool passes_event(double t0, double t1, double start, double every) {
  if (every <= 0.0) return true;
  const auto index = [&](double t) { return std::floor((t - start) / every + 1e-9); };
  return index(t1) > index(t0);
}

}  // namespace blast::coupler
