// blast::config — loading a scene file: the schema, then the checks that relate keys.
#include "common/config/scene.hpp"

#include "common/config/json_file.hpp"
#include "common/config/messages.hpp"

#include <fmt/format.h>

#include <cstdint>

namespace blast::config {

using detail::format_number;
using nlohmann::json;

namespace {

constexpr std::int64_t kMaxGridNodes = 100'000'000;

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

void check_participants(const json& scene) {
  if (!scene.contains("solid") && !scene.contains("gas")) {
    throw ConfigError("", "the scene has neither a 'solid' nor a 'gas' section: nothing to run");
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

}  // namespace

json resolve_scene(const json& scene, const std::string& origin) {
  try {
    json resolved = scene_schema().resolve(scene);
    check_time_span(resolved);
    check_window(resolved);
    check_participants(resolved);
    check_grid_size(resolved);
    return resolved;
  } catch (const ConfigError& e) {
    if (origin.empty()) throw;
    throw ConfigError(e.path(), fmt::format("{}: {}", origin, e.what()));
  }
}

json load_scene(const std::filesystem::path& file) {
  return resolve_scene(detail::read_json_file(file, "scene file"), file.string());
}

}  // namespace blast::config
