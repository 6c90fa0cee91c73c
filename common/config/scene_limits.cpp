// blast::config — limits on what a scene's keys give together: quantities computed from
// several keys (the grid's extent and memory, the number of coupling windows) must be finite
// and sane before anything is allocated, and the run's name must name one folder under
// results/. Model-specific quantities are the models' own checks.
#include "common/config/messages.hpp"
#include "common/config/scene_schema_sections.hpp"
#include "common/coupling/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace blast::config {

using detail::format_number;
using nlohmann::json;

namespace {

constexpr double kMaxCoordinate = 1e7;       ///< m: larger than the Earth's radius
constexpr double kMinRelativeCellSize = 1e-9;  ///< cell size over the largest coordinate
constexpr double kMaxWindows = 1e8;          ///< coupling windows in one run
constexpr std::size_t kMaxNameLength = 64;   ///< characters of scene.name
/// Estimate of the grid's memory per node (check_grid_memory says how).
constexpr std::size_t kGridBytesPerNode =
    2 * coupling::kMaxFields * sizeof(double) + 48 * sizeof(double);

void check_axis_extent(const json& grid, int axis) {
  const double origin = grid.at("origin").at(axis).get<double>();
  const double cells = grid.at("cells").at(axis).get<double>();
  const double size = grid.at("cell_size").get<double>();
  const double end = origin + cells * size;
  const double largest = std::max(std::abs(origin), std::abs(end));
  const char* const name = axis == 0 ? "x" : "y";
  if (!std::isfinite(end) || largest > kMaxCoordinate) {
    throw ConfigError("grid.cell_size",
                      fmt::format("grid.origin[{0}] + grid.cells[{0}] * grid.cell_size = {1} + {2} "
                                  "* {3} m = {4} m: the grid's {5} extent must stay within +-{6} "
                                  "m; use smaller cells, fewer cells or an origin nearer 0",
                                  axis, format_number(origin), format_number(cells),
                                  format_number(size), format_number(end), name,
                                  format_number(kMaxCoordinate)));
  }
  if (size < kMinRelativeCellSize * largest) {
    throw ConfigError("grid.cell_size",
                      fmt::format("grid.cell_size ({} m) is below {} of the grid's largest {} "
                                  "coordinate ({} m): node coordinates would not be told apart; "
                                  "move grid.origin nearer 0 or use larger cells",
                                  format_number(size), format_number(kMinRelativeCellSize), name,
                                  format_number(largest)));
  }
}

}  // namespace

double available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    double kib = 0.0;
    fields >> kib;
    return kib * 1024.0;
  }
  return 0.0;
}

namespace {

/// The memory a run needs for its grid, estimated per node: the segment holds two slots of
/// one double per node for each of at most kMaxFields fields (2 * 8 * 8 B = 128 B), and the
/// gas solver keeps about 48 doubles per node (conserved and previous state, fluxes, geometry,
/// the implicit integrator's vectors: 384 B). bytes = (nx+1)(ny+1) * kGridBytesPerNode.
void check_grid_memory(const json& scene) {
  const double needed = grid_memory_estimate(scene);
  const double nodes = needed / static_cast<double>(kGridBytesPerNode);
  const double available = available_memory();
  if (available <= 0.0 || needed <= available) return;
  throw ConfigError("grid.cells",
                    fmt::format("grid.cells gives {} grid nodes, which need about {} GB (segment "
                                "and gas arrays, {} bytes a node); this machine has {} GB "
                                "available (MemAvailable in /proc/meminfo): use fewer, larger "
                                "cells",
                                format_number(nodes), format_number(std::ceil(needed / 1e9)),
                                kGridBytesPerNode, format_number(std::floor(available / 1e9))));
}

bool name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         c == '.' || c == '_' || c == '-';
}

void check_output_folder(const json& output) {
  const std::string& folder = output.at("folder").get_ref<const std::string&>();
  if (folder.find('\0') != std::string::npos) {
    throw ConfigError("scene.output.folder",
                      fmt::format("scene.output.folder = {} contains a NUL character: write the "
                                  "folder's path without it",
                                  detail::format_value(output.at("folder"))));
  }
  if (folder.empty()) return;  // results/<scene.name>
  const std::string normal = std::filesystem::path(folder).lexically_normal().string();
  const bool blank = std::all_of(folder.begin(), folder.end(), [](char c) { return c == ' '; });
  if (!blank && normal != "." && normal != "./" && !normal.empty()) return;
  throw ConfigError("scene.output.folder",
                    fmt::format("scene.output.folder = {} names no folder of its own once "
                                "normalised ('{}'): give a folder's path, or leave the key out "
                                "for results/<scene.name>",
                                detail::format_value(output.at("folder")), normal));
}

}  // namespace

double grid_memory_estimate(const json& scene) {
  const json& cells = scene.at("grid").at("cells");
  const double nodes = (cells.at(0).get<double>() + 1.0) * (cells.at(1).get<double>() + 1.0);
  return nodes * static_cast<double>(kGridBytesPerNode);
}

void check_grid_limits(const json& scene) {
  const json& grid = scene.at("grid");
  check_axis_extent(grid, 0);
  check_axis_extent(grid, 1);
  check_grid_memory(scene);
}

void check_window_count(const json& scene) {
  const double start = scene.at("scene").at("start_time").get<double>();
  const double end = scene.at("scene").at("end_time").get<double>();
  const double window = scene.at("coupling").at("window").get<double>();
  const double windows = (end - start) / window;
  // TimeWindows (common/coupling/time_windows.hpp) takes a count within 1e-9 of a whole
  // number for that number: so does this limit.
  if (std::isfinite(windows) && windows <= kMaxWindows * (1.0 + 1e-9)) return;
  throw ConfigError("coupling.window",
                    fmt::format("(scene.end_time - scene.start_time) / coupling.window = ({} s - "
                                "{} s) / {} s gives {:.3g} coupling windows; at most {} are allowed: "
                                "use a longer coupling.window or an earlier scene.end_time",
                                format_number(end), format_number(start), format_number(window),
                                windows, format_number(kMaxWindows)));
}

void check_run_name(const json& scene) {
  const json& value = scene.at("scene").at("name");
  const std::string& name = value.get_ref<const std::string&>();
  const bool ok = !name.empty() && name.size() <= kMaxNameLength && name.front() != '.' &&
                  std::all_of(name.begin(), name.end(), name_character);
  if (!ok) {
    throw ConfigError("scene.name",
                      fmt::format("scene.name = {}: a run's name is 1 to {} characters of A-Z, "
                                  "a-z, 0-9, '.', '_', '-', not starting with '.' (it names the "
                                  "folder results/<scene.name>): rename it, e.g. \"blast-1\"",
                                  detail::format_value(value), kMaxNameLength));
  }
  check_output_folder(scene.at("scene").at("output"));
}

}  // namespace blast::config
