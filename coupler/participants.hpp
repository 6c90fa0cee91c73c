// blast::coupler — the participants of a resolved scene and what each exchanges.
//
// The coupler knows no model: every top-level section of a scene other than the core ones
// (`scene`, `grid`, `coupling`) is a participant, named by its section. Its resolved keys
// say everything the coupler needs (docs/COUPLING.md): the program (`executable`, looked up
// as docs/COUPLING.md says, and `arguments` put before the protocol's own), the fields it
// writes (`writes`, from its model's description) and its place in the serial-explicit
// window (`order`, lower first; ties by name).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace blast::coupler {

struct ParticipantSpec {
  std::string name;                    ///< the scene section, e.g. "gas"
  std::filesystem::path executable;    ///< resolved, existing, executable
  std::vector<std::string> arguments;  ///< given before the protocol's options
  std::vector<std::string> writes;     ///< fields it writes
  std::int64_t order = 0;              ///< place in the serial-explicit window
  bool checkpoint = false;             ///< saves and restores its state (implicit coupling)
};

/// The participants of a resolved scene (config::resolve_scene has checked that each field
/// has one writer), in serial order. Throws config::ConfigError naming `<name>.executable` if
/// a program is missing or not executable.
std::vector<ParticipantSpec> participants_of(const nlohmann::json& scene,
                                             const std::filesystem::path& coupler_dir);

/// coupling.scheme "implicit" repeats windows from checkpoints: every participant must say
/// it checkpoints (`<name>.checkpoint`, from its --describe). Else config::ConfigError naming
/// the participant's key and coupling.scheme.
void check_checkpoints(const nlohmann::json& scene, const std::vector<ParticipantSpec>& specs);

/// The command line of a participant: its arguments, then the protocol's three options.
std::vector<std::string> command_line(const ParticipantSpec& p, const std::string& segment,
                                      const std::filesystem::path& resolved_scene);

}  // namespace blast::coupler
