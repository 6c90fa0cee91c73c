// blast::gas — time integrators of the gas, chosen by name (gas.time_integration.type;
// docs/CONTRIBUTING.md rule 10): "explicit" (forward Euler sub-steps under the bound of docs/PHYSICS.md §3)
// and "implicit" (backward Euler or TR-BDF2 on the mass, Newton with a Krylov solve).
#pragma once

#include "gas_solver/solver.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace blast::gas {

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string_view name() const = 0;
  /// Advances the solver from its time t to t + dt exactly, in as many sub-steps as needed.
  virtual void advance(GasSolver& gas, double dt) = 0;
  /// The largest step this integrator would take next from the current state (s).
  virtual double max_step(GasSolver& gas) const = 0;
};

/// From the resolved scene object gas.time_integration.
std::unique_ptr<Integrator> make_integrator(const nlohmann::json& cfg);
std::vector<std::string> integrator_names();

}  // namespace blast::gas
