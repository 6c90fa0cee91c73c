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

// --- limits on quantities several keys give together (scene_limits.cpp) ------------------
/// The grid's extent (origin + cells * cell_size within +-1e7 m, cells told apart) and its
/// memory (grid_memory_estimate) against available_memory(): ConfigError naming the keys.
void check_grid_limits(const nlohmann::json& scene);
/// (end_time - start_time) / window at most 1e8 windows: ConfigError naming the keys.
void check_window_count(const nlohmann::json& scene);
/// coupling.window_control "adaptive": min_window <= max_window, finite, the first window
/// within them, at most 1e8 windows of min_window (scene_schema_coupling.cpp).
void check_adaptive_windows(const nlohmann::json& scene);
/// scene.name names one folder under results/; scene.output.folder is a path.
void check_run_name(const nlohmann::json& scene);
/// Bytes of MemAvailable in /proc/meminfo; 0 if it cannot be read (then not checked).
double available_memory();
/// Bytes the grid of the resolved `scene` needs in the segment and the gas arrays.
double grid_memory_estimate(const nlohmann::json& scene);

/// Resolves participant section `section` (`value` as the user gave it), asking
/// `describer` when its `describe` key is true.
nlohmann::json resolve_participant(const std::string& section, const nlohmann::json& value,
                                   const Describer& describer);

}  // namespace blast::config
