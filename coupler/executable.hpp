// blast::coupler — which program a participant section's `executable` names.
#pragma once

#include <filesystem>
#include <string>

namespace blast::coupler {

/// The program `name` of scene section `section`: a bare name is looked up beside the coupler
/// (`coupler_dir`), then on PATH; a name with a '/' is taken relative to the current
/// directory. Not found or not executable: config::ConfigError naming `<section>.executable`,
/// the value and where it looked.
std::filesystem::path resolve_executable(const std::string& section, const std::string& name,
                                         const std::filesystem::path& coupler_dir);

}  // namespace blast::coupler
