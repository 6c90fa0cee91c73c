#include "coupler/participants.hpp"

#include "common/config/scene.hpp"
#include "coupler/executable.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace blast::coupler {
namespace fs = std::filesystem;

std::vector<ParticipantSpec> participants_of(const nlohmann::json& scene,
                                             const fs::path& coupler_dir) {
  std::vector<ParticipantSpec> out;
  for (const auto& [name, section] : scene.items()) {
    if (config::is_core_section(name)) continue;
    out.push_back({name,
                   resolve_executable(name, section.at("executable").get<std::string>(),
                                      coupler_dir),
                   section.at("arguments").get<std::vector<std::string>>(),
                   section.at("writes").get<std::vector<std::string>>(),
                   section.at("order").get<std::int64_t>()});
  }
  std::ranges::stable_sort(out, {}, [](const ParticipantSpec& p) { return p.order; });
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
