// blast::gas — the resolved scene section `gas` (model "porous-flow") turned into the
// solver's objects. The keys, units and ranges are declared once in gas_solver/schema.cpp
// (defaults from params.hpp and detonation.hpp); here they are only read.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/detonation.hpp"
#include "gas_solver/eos/eos.hpp"
#include "gas_solver/integrators/integrator.hpp"
#include "gas_solver/params.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blast::gas {

struct Probe {
  std::string name;
  std::array<double, 2> position;
};

struct GasScene {
  Params params;
  Eos eos;
  std::vector<Charge> charges;  ///< gas.explosive (one) or gas.charges (several); none: []
  nlohmann::json time_integration;
  std::vector<Probe> probes;
  nlohmann::json prescribed_solid;
};

/// From the resolved gas section. Throws std::invalid_argument naming the key on a value
/// the schema cannot check alone (a probe outside the grid).
GasScene read_gas_scene(const nlohmann::json& gas, const grid::Grid& g);

/// Vs,n(0) of gas.prescribed_solid (gas-only scenes): none -> 0; uniform -> (1-phi) V_n;
/// block-with-hole -> ∫ N_n over the block minus ∫ N_n over the hole (geometry.hpp).
std::vector<double> prescribed_solid_volume(const nlohmann::json& cfg, const grid::Grid& g);

}  // namespace blast::gas
