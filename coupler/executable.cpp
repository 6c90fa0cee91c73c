// blast::coupler — finding a participant's program (executable.hpp).
#include "coupler/executable.hpp"

#include "common/config/schema.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <sstream>
#include <vector>

#include <unistd.h>

namespace blast::coupler {
namespace fs = std::filesystem;

namespace {

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

fs::path resolve_executable(const std::string& section, const std::string& name,
                            const fs::path& coupler_dir) {
  const std::string key = section + ".executable";
  if (name.empty())
    throw config::ConfigError(key, fmt::format("{}: the program's name is empty", key));
  if (name.find('/') != std::string::npos) {
    const fs::path p = fs::absolute(name);
    if (!is_executable_file(p))
      throw config::ConfigError(
          key, fmt::format("{}: '{}' is not an executable file (looked at {})", key, name,
                           p.string()));
    return p;
  }
  if (is_executable_file(coupler_dir / name)) return coupler_dir / name;
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env != nullptr ? path_env : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && is_executable_file(fs::path(dir) / name)) return fs::path(dir) / name;
  throw config::ConfigError(
      key, fmt::format("{}: program '{}' not found beside the coupler ({}) nor on PATH; build "
                       "it, or give its path",
                       key, name, coupler_dir.string()));
}

}  // namespace blast::coupler
