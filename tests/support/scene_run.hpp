// Test support: run a scene of the source tree through the coupler, and read what it wrote.
#pragma once

#include "tests/support/run_process.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace blast::testing {

/// histories.csv (or any CSV with a header line; lines starting with '#' are comments).
struct Histories {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// The index of column `c`, or columns.size() when there is none.
  std::size_t index(const std::string& c) const;
  /// Column `c` (a test failure and {} when there is none).
  std::vector<double> column(const std::string& c) const;
  /// Its last value (a test failure and NaN when there is none).
  double last(const std::string& c) const;
  /// Its largest absolute value (a test failure and NaN when there is none).
  double max_abs(const std::string& c) const;
};

Histories read_histories(const std::filesystem::path& file);

struct SceneRun {
  nlohmann::json scene;           ///< the scene as run (edited, outputs redirected)
  std::filesystem::path results;  ///< its output folder
  ProcessResult process;          ///< how the coupler ended (a test failure if not with 0)
};

/// Reads the scene `file`, applies `edit`, sends its outputs to a fresh scratch directory
/// named after `name`, and runs the coupler (--quiet) on it, killed at `limit`.
SceneRun run_scene(const std::filesystem::path& file, const std::string& name,
                   const std::function<void(nlohmann::json&)>& edit = {},
                   std::chrono::seconds limit = std::chrono::seconds(240));

/// The relative error of the energy budget in the coupler's summary (run.json
/// summary.energy_budget.relative_error), printed; NaN and a test failure when unreadable.
double energy_budget_error(const std::filesystem::path& results);

}  // namespace blast::testing
