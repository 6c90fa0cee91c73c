// blast::config — the blastsim scene file (docs/DESIGN.md §8).
//
// `scene_schema()` declares every key of a scene; its sections live one per file
// (scene_schema_*.cpp). `load_scene` reads a scene file, resolves it against the schema and
// applies the checks that relate several keys (for example coupling.window <= scene.end_time).
#pragma once

#include "common/config/schema.hpp"

#include <filesystem>

namespace blast::config {

/// The declaration of the whole scene file.
const ObjectSchema& scene_schema();

/// Reads, validates and resolves a scene file. Throws ConfigError naming the file and the
/// JSON path of the first mistake.
nlohmann::json load_scene(const std::filesystem::path& file);

/// Validates and resolves an in-memory scene (`origin` names it in messages).
nlohmann::json resolve_scene(const nlohmann::json& scene, const std::string& origin);

}  // namespace blast::config
