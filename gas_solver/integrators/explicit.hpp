// blast::gas::ExplicitIntegrator — forward Euler on eqs. 31-32 (the paper's scheme),
// sub-stepping each window under the bound of docs/PHYSICS.md §3, recomputed before every
// sub-step from the current state (porosity floor included): h = safety * bound.
#pragma once

#include "gas_solver/integrators/integrator.hpp"

#include <stdexcept>

namespace blast::gas {

/// A step was asked above the stability bound.
class StabilityError : public GasError {
 public:
  using GasError::GasError;
};

class ExplicitIntegrator final : public Integrator {
 public:
  /// safety in (0, 1]; max_substeps per coupling window (gas.counters.substeps, which the
  /// caller resets at each window start) before giving up with a clear error.
  ExplicitIntegrator(double safety, long max_substeps);
  std::string_view name() const override { return "explicit"; }
  void advance(GasSolver& gas, double dt) override;
  double max_step(GasSolver& gas) const override;

  /// One forward-Euler step of exactly h. Throws StabilityError, before changing anything,
  /// if h exceeds the bound (a step must never silently produce negative masses or NaN).
  void step(GasSolver& gas, double h) const;
  /// The bound of docs/PHYSICS.md §3 at the current state (computes the element coefficients).
  static double bound(GasSolver& gas);

 private:
  /// One step of h from coefficients already computed.
  static void take(GasSolver& gas, double h, double t_new);
  /// Throws GasError naming gas.time_integration.max_substeps when the window has used them.
  void check_substeps(GasSolver& gas, double b) const;
  double safety_;
  long max_substeps_;
};

}  // namespace blast::gas
