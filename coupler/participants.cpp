#include "coupler/participants.hpp"

#include "common/config/schema.hpp"

#include <fmt/format.h>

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

fs::path resolve_executable(const std::string& role, const std::string& name,
                            const fs::path& coupler_dir) {
  const std::string key = role + ".executable";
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

}  // namespace

std::string field_written_by(const std::string& role) {
  return role == "solid" ? "solid_volume" : "pressure";
}

std::vector<ParticipantSpec> participants_of(const nlohmann::json& scene,
                                             const fs::path& coupler_dir) {
  std::vector<ParticipantSpec> out;
  for (const std::string role : {"gas", "solid"}) {
    if (!scene.contains(role)) continue;
    const std::string exe = scene.at(role).at("executable").get<std::string>();
    out.push_back({role, resolve_executable(role, exe, coupler_dir), field_written_by(role)});
  }
  return out;
}

}  // namespace blast::coupler
