// Support for the restart tests (docs/COUPLING.md, "Restart"): a scene run whole, and the
// same scene run again, its coupler killed with SIGKILL once a restart set is complete, then
// resumed with `coupler --restart <results folder>`.
#pragma once

#include "tests/support/run_process.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace blast::testing {

struct KilledAndResumed {
  std::filesystem::path whole;    ///< results folder of the uninterrupted run
  std::filesystem::path resumed;  ///< results folder of the killed, then resumed run
  ProcessResult killed;           ///< how the killed coupler ended (signal 9)
  ProcessResult resume;           ///< how `coupler --restart` ended
  std::uint64_t killed_after_set = 0;  ///< the window of the set it was killed after
  std::uint64_t windows_planned = 0;
};

/// Runs `scene` whole in dir/whole, then in dir/resumed: the coupler is killed with SIGKILL
/// once restart/latest names a set of window >= `min_window` (or any set when 0), its
/// participants are waited for (the reaper ends them), and `coupler --restart` resumes it.
/// Test failures (not exceptions) when a step does not go as planned.
KilledAndResumed kill_and_resume(const nlohmann::json& scene, const std::filesystem::path& dir,
                                 std::chrono::seconds limit, std::uint64_t min_window = 0);

/// A file's bytes ("" and a test failure when it cannot be read).
std::string bytes_of(const std::filesystem::path& file);

/// The run.json of a results folder, parsed.
nlohmann::json run_json(const std::filesystem::path& results);

/// The window of the set restart/latest names in `results` (0 when there is none).
std::uint64_t latest_window(const std::filesystem::path& results);

}  // namespace blast::testing
