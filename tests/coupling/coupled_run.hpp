// Support for the coupled tests: each test Name.cpp loads its scene Name.json from this
// folder (docs/CONTRIBUTING.md rule 13), adjusts it, runs the real coupler on it and reads the results.
#pragma once

#include "tests/support/run_process.hpp"
#include "tests/support/scene_run.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace blast::testing {

/// The scene `tests/coupling/<name>.json`.
nlohmann::json load_test_scene(const std::string& name);

/// The index of column `name` of `h` (tests/support/scene_run.hpp); throws if absent.
std::size_t column_of(const Histories& h, const std::string& name);

/// Writes `scene` (results folder forced into `dir`) to dir/scene.json; returns its path.
std::filesystem::path write_scene(const nlohmann::json& scene, const std::filesystem::path& dir);

/// Runs `coupler <scene>` to completion within `limit`.
ProcessResult run_coupler(const std::filesystem::path& scene, std::chrono::milliseconds limit,
                          const std::vector<std::string>& extra = {});

/// The names of this user's segments in /dev/shm.
std::vector<std::string> segments_in_dev_shm();

/// The value after `key` in `text` up to the next space or ')' (e.g. the pid in "(pid 12)").
std::string word_after(const std::string& text, const std::string& key);

}  // namespace blast::testing
