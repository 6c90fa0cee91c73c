#include "gas_solver/integrators/explicit.hpp"

#include "gas_solver/update.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::gas {

ExplicitIntegrator::ExplicitIntegrator(double safety, long max_substeps)
    : safety_(safety), max_substeps_(max_substeps) {
  assert(safety > 0.0 && safety <= 1.0 && max_substeps > 0);
}

double ExplicitIntegrator::bound(GasSolver& gas) {
  element_coefficients(gas.grid, gas.prm, gas.s);           // steps 5-7
  const double b = explicit_bound(gas.grid, gas.prm, gas.s);  // docs/PHYSICS.md §3
  // +inf is legitimate (no flow: K_max = 0 or no porosity); NaN or <= 0 is not a step.
  if (!(b > 0.0))
    throw GasError(fmt::format(
        "the explicit bound of the gas (docs/PHYSICS.md §3) is {} s at t = {:.6e} s: it comes "
        "from gas.permeability_max = {} m^2/(Pa s), grid.cell_size = {} m and the gas state "
        "(gas.eos, gas.explosive); use physical values",
        b, gas.t, gas.prm.permeability_max, gas.grid.a));
  return b;
}

void ExplicitIntegrator::take(GasSolver& gas, double h, double t_new) {
  fluxes(gas.grid, gas.prm, gas.s);   // step 6: H_e p, assembled per node
  update_mass_energy(gas.s, h);       // steps 13-14 (eqs. 31, 32)
  gas.finish_step(t_new);             // charge, boundary, steps 2-4 and 8
  ++gas.counters.substeps;
  gas.counters.min_step = gas.counters.min_step > 0.0 ? std::min(gas.counters.min_step, h) : h;
}

void ExplicitIntegrator::step(GasSolver& gas, double h) const {
  const double b = bound(gas);
  gas.counters.last_bound = b;
  if (!(h <= b * (1.0 + 1e-12)))
    throw StabilityError(fmt::format(
        "explicit gas step {:.6e} s exceeds the stability bound {:.6e} s (docs/PHYSICS.md §3) by "
        "{:.3g}x: take smaller steps (gas.time_integration.safety_factor <= 1) or use "
        "gas.time_integration.type = \"implicit\"",
        h, b, h / b));
  take(gas, h, gas.t + h);
}

void ExplicitIntegrator::check_substeps(GasSolver& gas, double b) const {
  // Counted per coupling window (the caller resets gas.counters at each window start), as
  // the key says: the coupler gives the gas one sub-step per advance() call.
  if (gas.counters.substeps == 0) gas.counters.window_start = gas.t;
  if (gas.counters.substeps < max_substeps_) return;
  throw GasError(fmt::format(
      "gas.time_integration.max_substeps = {}: the explicit gas has taken that many sub-steps "
      "in the window from t = {:.6e} s and is at t = {:.6e} s, with an explicit bound of "
      "{:.3e} s (docs/PHYSICS.md §3): the gas is stiff (gas.permeability_max = {} m^2/(Pa s)). "
      "Use gas.time_integration.type = \"implicit\", a smaller coupling.window, or a larger "
      "gas.time_integration.max_substeps",
      max_substeps_, gas.counters.window_start, gas.t, b, gas.prm.permeability_max));
}

void ExplicitIntegrator::advance(GasSolver& gas, double dt) {
  const double t_end = gas.t + dt;
  while (gas.t < t_end) {
    const double b = bound(gas);
    gas.counters.last_bound = b;
    const double left = t_end - gas.t;
    double h = std::min(left, safety_ * b);
    // no step over the next burn: before it the unburnt explosive may seal every flow (an
    // infinite bound), and the front is resolved by sub-steps (docs/GAS.md)
    const auto& burns = gas.detonation.burns();
    if (gas.detonation.burnt() < burns.size() && burns[gas.detonation.burnt()].time > gas.t)
      h = std::min(h, burns[gas.detonation.burnt()].time - gas.t);
    // land on the window end exactly; never leave a sliver (docs/DESIGN.md §3)
    const bool last = left - h <= 1e-9 * dt;
    if (last) h = left;
    check_substeps(gas, b);
    take(gas, h, last ? t_end : gas.t + h);
  }
}

double ExplicitIntegrator::max_step(GasSolver& gas) const { return safety_ * bound(gas); }

}  // namespace blast::gas
