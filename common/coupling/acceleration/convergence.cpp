#include "common/coupling/acceleration/convergence.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace blast::coupling::acceleration {

double FieldResidual::relative() const {
  if (norm > 0.0) return change / norm;
  return change > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

FieldResidual measure(std::span<const double> previous, std::span<const double> current,
                      const Settings& settings) {
  assert(previous.size() == current.size());
  double dd = 0.0, cc = 0.0;
  for (std::size_t i = 0; i < current.size(); ++i) {
    const double d = current[i] - previous[i];
    dd += d * d;
    cc += current[i] * current[i];
  }
  FieldResidual r{std::sqrt(dd), std::sqrt(cc), false};
  r.converged =
      r.change <= std::max(settings.relative_tolerance * r.norm, settings.absolute_tolerance);
  return r;
}

}  // namespace blast::coupling::acceleration
