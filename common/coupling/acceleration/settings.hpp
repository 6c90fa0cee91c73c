// blast::coupling::acceleration — the settings of implicit coupling (docs/COUPLING.md §13):
// when a window's iterations have converged, how many are allowed, and which accelerator
// computes the next iterate. The defaults here are the scene's (coupling.implicit.*,
// common/config/scene_schema_coupling.cpp), stated once.
#pragma once

#include <cstdint>
#include <string>

namespace blast::coupling::acceleration {

struct Settings {
  /// A field has converged when ||x_i - x_{i-1}||_2 <= max(relative_tolerance ||x_i||_2,
  /// absolute_tolerance) (2-norms over the nodes, in the field's unit).
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-14;
  std::int64_t max_iterations = 50;
  /// What a window that has not converged in max_iterations does: "stop" (the run fails,
  /// exit 1) or "continue" (warns and takes the last iterate).
  std::string on_no_convergence = "stop";
  /// "constant" (under-relaxation by omega), "aitken" (dynamic relaxation starting from
  /// omega in each window), "iqn-ils" (interface quasi-Newton, least squares).
  std::string accelerator = "iqn-ils";
  double omega = 0.5;  ///< the relaxation factor (aitken, iqn-ils: of the first iteration)
  /// IQN-ILS: the columns of the last `reuse_windows` converged windows are kept (0: none).
  std::int64_t reuse_windows = 8;
  /// IQN-ILS: a column whose part orthogonal to the newer ones is smaller than
  /// qr_filter times its norm is dropped (QR1 filter).
  double qr_filter = 1e-10;
};

}  // namespace blast::coupling::acceleration
