#include "coupler/participants.hpp"

#include "common/config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include <unistd.h>

namespace blast::coupler {
namespace fs = std::filesystem;
namespace {

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

fs::path resolve_executable(const std::string& section, const std::string& name,
                            const fs::path& coupler_dir) {
  const std::string key = section + ".executable";
  if (name.find('/') != std::string::npos) {
    const fs::path p = fs::absolute(name);
    if (!is_executable_file(p))
      throw config::ConfigError(
          key, fmt::format("{}: '{}' is not an executable file (looked at {})", key, name,
                           p.string()));
    return p;
  }
  if (is_executable_file(coupler_dir / name)) return coupler_dir / name;
  std::stringstream path_env(std::getenv("PATH") ? std::getenv("PATH") : "");
  for (std::string dir; std::getline(path_env, dir, ':');)
    if (!dir.empty() && is_executable_file(fs::path(dir) / name)) return fs::path(dir) / name;
  throw config::ConfigError(
      key, fmt::format("{}: program '{}' not found beside the coupler ({}) nor on PATH; build "
                       "it, or give its path",
                       key, name, coupler_dir.string()));
}

/// Two writers of one field would overwrite each other's slot.
void check_single_writers(const std::vector<ParticipantSpec>& ps) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      for (const std::string& f : ps[i].writes)
        if (std::ranges::find(ps[j].writes, f) != ps[j].writes.end())
          throw config::ConfigError(
              ps[i].name + ".writes",
              fmt::format("{}.writes: field '{}' is written by '{}' already; each field has one "
                          "writer: rename it in one of the two sections",
                          ps[i].name, f, ps[j].name));
}

}  // namespace

bool is_core_section(const std::string& key) {
  return key == "scene" || key == "grid" || key == "coupling";
}

std::vector<ParticipantSpec> participants_of(const nlohmann::json& scene,
                                             const fs::path& coupler_dir) {
  std::vector<ParticipantSpec> out;
  for (const auto& [name, section] : scene.items()) {
    if (is_core_section(name)) continue;
    out.push_back({name,
                   resolve_executable(name, section.at("executable").get<std::string>(),
                                      coupler_dir),
                   section.at("arguments").get<std::vector<std::string>>(),
                   section.at("writes").get<std::vector<std::string>>(),
                   section.at("order").get<std::int64_t>()});
  }
  std::ranges::stable_sort(out, {}, [](const ParticipantSpec& p) { return p.order; });
  check_single_writers(out);
  return out;
}

std::vector<std::string> command_line(const ParticipantSpec& p, const std::string& segment,
                                      const fs::path& resolved_scene) {
  std::vector<std::string> args = p.arguments;
  for (const std::string& a : {std::string("--blast-segment"), segment,
                               std::string("--blast-participant"), p.name,
                               std::string("--blast-scene"), fs::absolute(resolved_scene).string()})
    args.push_back(a);
  return args;
}

}  // namespace blast::coupler
