// blast::coupling::acceleration — the next iterate of an implicit coupling window
// (docs/COUPLING.md §13).
//
// Inside a window the coupler solves the fixed point x = H(x), x being the values (at the
// window end) that later participants send back to earlier ones, H one pass of the serial
// window. Iteration i ran with x~_i and produced H(x~_i); the residual is
// r_i = H(x~_i) - x~_i, and the accelerator gives x~_{i+1}:
//   constant:  x~_{i+1} = x~_i + omega r_i;
//   aitken:    the same with omega_i = -omega_{i-1} r_{i-1}.(r_i - r_{i-1}) / |r_i - r_{i-1}|^2
//              (omega_0 = omega in every window);
//   iqn-ils:   x~_{i+1} = H(x~_i) + W alpha, alpha = argmin |V alpha + r_i|, where the
//              columns of V and W are the differences of successive residuals and outputs of
//              this window and of the last reuse_windows converged ones (newest first; QR by
//              modified Gram-Schmidt, columns nearly dependent on newer ones dropped: the QR1
//              filter); with no column yet, x~_{i+1} = x~_i + omega r_i.
#pragma once

#include "common/coupling/acceleration/settings.hpp"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace blast::coupling::acceleration {

class Accelerator {
 public:
  virtual ~Accelerator() = default;
  /// A new window: this window's iterates are forgotten (IQN-ILS keeps older windows'
  /// columns).
  virtual void begin_window() = 0;
  /// Iteration i ran with `in` (x~_i) and produced `out` (H(x~_i)); writes x~_{i+1} into
  /// `result`. All three have the same size, fixed for the run; `result` may be `out`.
  virtual void next(std::span<const double> in, std::span<const double> out,
                    std::span<double> result) = 0;
  /// The window converged (IQN-ILS keeps its columns for the next windows).
  virtual void end_window() {}
  /// The relaxation factor of the last next() (constant, aitken) or 0 (a quasi-Newton step).
  virtual double last_omega() const = 0;
};

/// The accelerator settings.accelerator names (one of the choices of
/// coupling.implicit.accelerator): the only place names map to models.
std::unique_ptr<Accelerator> make_accelerator(const Settings& settings);

/// The accelerators' names, as the scene key coupling.implicit.accelerator accepts them.
std::vector<std::string> accelerator_names();

}  // namespace blast::coupling::acceleration
