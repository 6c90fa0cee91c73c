// blast::config — loading a scene file: the core sections, the checks that relate keys, then
// each participant section against what its executable describes.
#include "common/config/scene.hpp"

#include "common/config/json_file.hpp"
#include "common/config/messages.hpp"
#include "common/config/scene_schema_sections.hpp"
#include "common/coupling/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <map>

namespace blast::config {

using detail::format_number;
using nlohmann::json;

namespace {

constexpr std::int64_t kMaxGridNodes = 100'000'000;
constexpr std::size_t kMaxSectionName = 31;  ///< a participant's name fills a segment slot

void check_time_span(const json& scene) {
  const double start = scene.at("scene").at("start_time").get<double>();
  const double end = scene.at("scene").at("end_time").get<double>();
  if (end <= start) {
    throw ConfigError(
        "scene.end_time",
        fmt::format("scene.end_time ({} s) must be greater than scene.start_time ({} s)",
                    format_number(end), format_number(start)));
  }
}

void check_window(const json& scene) {
  const double start = scene.at("scene").at("start_time").get<double>();
  const double end = scene.at("scene").at("end_time").get<double>();
  const double window = scene.at("coupling").at("window").get<double>();
  if (window > end - start) {
    throw ConfigError("coupling.window",
                      fmt::format("coupling.window ({} s) must not exceed the simulated time "
                                  "scene.end_time - scene.start_time ({} s - {} s = {} s)",
                                  format_number(window), format_number(end), format_number(start),
                                  format_number(end - start)));
  }
}

void check_grid_size(const json& scene) {
  const json& cells = scene.at("grid").at("cells");
  const std::int64_t nx = cells.at(0).get<std::int64_t>();
  const std::int64_t ny = cells.at(1).get<std::int64_t>();
  const std::int64_t nodes = (nx + 1) * (ny + 1);
  if (nodes > kMaxGridNodes) {
    throw ConfigError("grid.cells",
                      fmt::format("grid.cells [{}, {}] gives {} grid nodes, (nx+1)(ny+1); at "
                                  "most {} are allowed: use fewer, larger cells",
                                  nx, ny, nodes, kMaxGridNodes));
  }
}

bool valid_section_name(const std::string& name) {
  return !name.empty() && name.size() <= kMaxSectionName &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
         });
}

/// A top-level key that is not a core section names a participant; one that looks like a
/// misspelt core section (and has no executable) is reported as that.
void check_section_name(const std::string& key, const json& value) {
  const bool participant_like = value.is_object() && value.contains("executable");
  if (const auto close = did_you_mean(key, core_schema().key_names()); close && !participant_like)
    throw ConfigError(key, fmt::format("unknown key '{}'; did you mean '{}'?", key, *close));
  if (valid_section_name(key)) return;
  throw ConfigError(key, fmt::format("top-level key '{}' is neither a core section (scene, grid, "
                                     "coupling) nor a participant's name (1 to {} characters of "
                                     "a-z, 0-9, '_', '-')",
                                     key, kMaxSectionName));
}

/// The participant sections of `scene`, by name; the core sections go to `core`.
std::map<std::string, json> split_sections(const json& scene, json& core) {
  std::map<std::string, json> participants;
  core = json::object();
  for (auto it = scene.begin(); it != scene.end(); ++it) {
    if (is_core_section(it.key())) {
      core[it.key()] = *it;
      continue;
    }
    check_section_name(it.key(), *it);
    participants.emplace(it.key(), *it);
  }
  return participants;
}

void check_participant_count(const std::map<std::string, json>& participants) {
  if (participants.empty()) {
    throw ConfigError("", "the scene has neither a 'solid' nor a 'gas' section, nor any other "
                          "participant section: nothing to run");
  }
  if (participants.size() > coupling::kMaxParticipants) {
    std::vector<std::string> names;
    for (const auto& [name, section] : participants) names.push_back(name);
    throw ConfigError("", fmt::format("the scene has {} participant sections ({}); at most {} "
                                      "can take part in a run",
                                      names.size(), detail::join(names, ", "),
                                      coupling::kMaxParticipants));
  }
}

/// Two participants writing one field would overwrite each other.
void check_writes_unique(const json& resolved, const std::map<std::string, json>& participants) {
  std::map<std::string, std::string> writer;
  for (const auto& [name, section] : participants) {
    for (const json& field : resolved.at(name).at("writes")) {
      const auto [it, fresh] = writer.emplace(field.get<std::string>(), name);
      if (fresh) continue;
      throw ConfigError(name + ".writes",
                        fmt::format("{}.writes: field '{}' is written by '{}' already; each "
                                    "field has one writer",
                                    name, it->first, it->second));
    }
  }
}

json resolve_checked(const json& scene, const Describer& describer) {
  if (!scene.is_object()) return core_schema().resolve(scene);  // throws: not an object
  json core;
  const std::map<std::string, json> participants = split_sections(scene, core);
  json resolved = core_schema().resolve(core);
  check_time_span(resolved);
  check_window(resolved);
  check_window_count(resolved);
  check_adaptive_windows(resolved);
  check_run_name(resolved);
  check_grid_size(resolved);
  check_grid_limits(resolved);
  check_participant_count(participants);
  for (const auto& [name, section] : participants)
    resolved[name] = resolve_participant(name, section, describer);
  check_writes_unique(resolved, participants);
  return resolved;
}

}  // namespace

bool is_core_section(const std::string& key) {
  const auto names = core_schema().key_names();
  return std::find(names.begin(), names.end(), key) != names.end();
}

json resolve_scene(const json& scene, const std::string& origin, const Describer& describer) {
  try {
    return resolve_checked(scene, describer);
  } catch (const ConfigError& e) {
    if (origin.empty()) throw;
    throw ConfigError(e.path(), fmt::format("{}: {}", origin, e.what()));
  }
}

json load_scene(const std::filesystem::path& file, const Describer& describer) {
  return resolve_scene(detail::read_json_file(file, "scene file"), file.string(), describer);
}

}  // namespace blast::config
