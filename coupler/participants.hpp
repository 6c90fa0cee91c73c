// blast::coupler — which participants a scene needs, and what each exchanges.
//
// A scene runs only what it needs (docs/DESIGN.md §8): a `solid` section starts a solid
// participant, a `gas` section a gas participant. The roles fix the exchanged fields:
//   solid writes "solid_volume" (Vs,n(0) per G-node, m^3, eq. 28),
//   gas   writes "pressure"     (p_n per G-node, Pa).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace blast::coupler {

struct ParticipantSpec {
  std::string role;                     ///< "solid" or "gas": the scene section
  std::filesystem::path executable;     ///< resolved, existing, executable
  std::string writes;                   ///< the field this role writes
};

/// The participants of a resolved scene, in serial order (gas first: docs/DESIGN.md §3).
/// Executables: a bare name is looked up beside the coupler, then on PATH; a path is taken
/// relative to the current directory. Throws config::ConfigError naming
/// `<role>.executable` if one is missing or not executable.
std::vector<ParticipantSpec> participants_of(const nlohmann::json& scene,
                                             const std::filesystem::path& coupler_dir);

/// The field written by `role`.
std::string field_written_by(const std::string& role);

}  // namespace blast::coupler
