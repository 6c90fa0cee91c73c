// Internal to blast::config: the sections of the scene schema, one per file
// (scene_schema_<section>.cpp), assembled in scene_schema.cpp.
#pragma once

#include "common/config/describe.hpp"
#include "common/config/schema.hpp"

#include <string>

namespace blast::config {

ObjectSchema scene_section();     ///< `scene`: name, time span, output
ObjectSchema grid_section();      ///< `grid`: the interface G-mesh, defined once
ObjectSchema coupling_section();  ///< `coupling`: scheme, window, timeouts

/// How a participant is started: `executable`, `arguments`, `describe`
/// (scene_schema_participants.cpp).
ObjectSchema launch_keys();

/// A section with `describe` false: the launch keys, `writes` and `order` (required) and
/// `options` (free-form).
ObjectSchema undescribed_participant_schema();

/// Resolves participant section `section` (`value` as the user gave it), asking
/// `describer` when its `describe` key is true.
nlohmann::json resolve_participant(const std::string& section, const nlohmann::json& value,
                                   const Describer& describer);

}  // namespace blast::config
