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
                   section.at("order").get<std::int64_t>(),
                   section.at("checkpoint").get<bool>()});
  }
  std::ranges::stable_sort(out, {}, [](const ParticipantSpec& p) { return p.order; });
  return out;
}

void check_checkpoints(const nlohmann::json& scene, const std::vector<ParticipantSpec>& specs) {
  if (scene.at("coupling").at("scheme").get<std::string>() != "implicit") return;
  for (const ParticipantSpec& p : specs) {
    if (p.checkpoint) continue;
    throw config::ConfigError(
        p.name + ".checkpoint",
        fmt::format("{}.checkpoint is false: participant '{}' ({}) cannot save and restore its "
                    "state, which coupling.scheme = \"implicit\" needs to repeat a window; its "
                    "--describe does not say \"checkpoint\": true. Use coupling.scheme "
                    "\"serial-explicit\", or a program that checkpoints",
                    p.name, p.name, p.executable.filename().string()));
  }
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
