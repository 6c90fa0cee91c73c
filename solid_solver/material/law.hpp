// blast::solid::material — the material laws, registered by the name the scene uses
// (solid.material.model; docs/CONTRIBUTING.md rule 10). The element kernels are templated on the law,
// chosen once per step by std::visit, so no per-element dispatch.
#pragma once

#include "solid_solver/material/elasticity.hpp"
#include "solid_solver/material/neo_hookean.hpp"
#include "solid_solver/material/stvenant_kirchhoff.hpp"

#include <string>
#include <variant>
#include <vector>

namespace blast::solid::material {

using Law = std::variant<StVenantKirchhoff, NeoHookean>;

/// The law registered under `name`; throws std::invalid_argument listing the known names.
Law make_law(const std::string& name, const Lame& constants);
std::vector<std::string> law_names();

}  // namespace blast::solid::material
