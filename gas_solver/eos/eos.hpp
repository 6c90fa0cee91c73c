// blast::gas — the equation-of-state models, chosen by name in the scene (gas.eos.type;
// docs/CONTRIBUTING.md rule 10). A closed set held in a variant so that the per-node kernels are
// instantiated for each law and inlined (no virtual call per node).
#pragma once

#include "gas_solver/eos/cook.hpp"
#include "gas_solver/eos/ideal.hpp"
#include "gas_solver/eos/isothermal.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <variant>
#include <vector>

namespace blast::gas {

using Eos = std::variant<CookEos, IdealEos, IsothermalEos>;

/// Builds the law named by `cfg["type"]` from the resolved scene object gas.eos.
Eos make_eos(const nlohmann::json& cfg);
/// The registered names.
std::vector<std::string> eos_names();

/// Density (kg/m³) at which `eos` gives pressure p at temperature T (Newton on rho); for the
/// ambient state. Precondition: p >= 0, T > 0.
double density_at(const Eos& eos, double p, double T);

/// c_v of the law (0 for isothermal).
double cv_of(const Eos& eos);

}  // namespace blast::gas
