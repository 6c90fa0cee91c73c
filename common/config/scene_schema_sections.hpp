// Internal to blast::config: the sections of the scene schema, one per file
// (scene_schema_<section>.cpp), assembled by scene_schema() in scene_schema.cpp.
#pragma once

#include "common/config/schema.hpp"

#include <map>
#include <string>

namespace blast::config {

ObjectSchema scene_section();     ///< `scene`: name, time span, output
ObjectSchema grid_section();      ///< `grid`: the interface G-mesh, defined once
ObjectSchema coupling_section();  ///< `coupling`: scheme, window, timeouts

/// The alternatives of the `solid` and `gas` variants, keyed by their `model` name. A new
/// model is one more entry here (scene_schema_participants.cpp).
std::map<std::string, ObjectSchema> solid_models();
std::map<std::string, ObjectSchema> gas_models();

/// The real models, one file each: the FE/DE rock (scene_schema_solid_fdem.cpp) and the
/// paper's porous-medium detonation gas (scene_schema_gas_porous_flow.cpp).
ObjectSchema fdem_solid_model();
ObjectSchema porous_flow_gas_model();

}  // namespace blast::config
