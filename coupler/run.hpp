// blast::coupler — one coupled run of a resolved scene (docs/DESIGN.md §1–3, §7).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

namespace blast::coupler {

struct RunOptions {
  std::filesystem::path coupler_dir;   ///< where bundled participants are looked up
  std::filesystem::path results;       ///< results folder (empty: from the scene)
  bool quiet = false;                  ///< no progress lines
  /// Resume the run of `results` from its latest restart set (coupler --restart): `scene`
  /// is that folder's scene.resolved.json (docs/COUPLING.md, "Restart").
  bool restart = false;
  /// A completed run whose summary misses a target exits kExitMissedTarget (the default: its
  /// results are not what the targets promise); false: 0 (coupler --accept-missed-targets,
  /// for studies that explore settings beyond the targets).
  bool fail_on_missed_target = true;
};

/// The exit status of a completed run that misses a target of its summary, unless
/// RunOptions::fail_on_missed_target is false (docs/COUPLING.md §8).
inline constexpr int kExitMissedTarget = 3;

/// Runs the scene to its end time. Returns the process exit code (0: completed). Scene
/// mistakes throw config::ConfigError before any process starts; a failed run returns
/// non-zero after printing why and cleaning up (no process, no segment left behind).
int run_scene(const nlohmann::json& scene, const RunOptions& options);

/// The resolved scene of a results folder to resume (coupler --restart): its
/// scene.resolved.json, parsed. Throws std::runtime_error naming the file.
nlohmann::json resumed_scene(const std::filesystem::path& results);

/// The results folder of a scene: scene.output.folder, or results/<scene.name>.
std::filesystem::path results_folder(const nlohmann::json& scene);

}  // namespace blast::coupler
