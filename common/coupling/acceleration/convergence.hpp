// blast::coupling::acceleration — when one field of an implicit window has converged
// (docs/COUPLING.md §13): the 2-norm over the nodes of its change over the last iteration
// against the relative tolerance times the 2-norm of its new values, with an absolute floor.
#pragma once

#include "common/coupling/acceleration/settings.hpp"

#include <span>

namespace blast::coupling::acceleration {

struct FieldResidual {
  double change = 0.0;  ///< ||current - previous||_2
  double norm = 0.0;    ///< ||current||_2
  bool converged = false;
  /// change / norm (0 when both are 0; infinite when only the norm is).
  double relative() const;
};

/// Precondition: previous.size() == current.size().
FieldResidual measure(std::span<const double> previous, std::span<const double> current,
                      const Settings& settings);

}  // namespace blast::coupling::acceleration
