#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace blast::testing {

std::size_t Histories::index(const std::string& c) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == c) return k;
  return columns.size();
}

std::vector<double> Histories::column(const std::string& c) const {
  const std::size_t k = index(c);
  if (k == columns.size()) {
    ADD_FAILURE() << "histories: no column " << c;
    return {};
  }
  std::vector<double> v;
  for (const auto& r : rows) v.push_back(r[k]);
  return v;
}

double Histories::last(const std::string& c) const {
  const std::vector<double> v = column(c);
  return v.empty() ? std::nan("") : v.back();
}

double Histories::max_abs(const std::string& c) const {
  const std::vector<double> v = column(c);
  if (v.empty()) return std::nan("");
  double m = 0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

Histories read_histories(const std::filesystem::path& file) {
  Histories h;
  std::ifstream in(file);
  if (!in) ADD_FAILURE() << "cannot read " << file;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (h.columns.empty()) {
      h.columns = cells;
      continue;
    }
    std::vector<double> row;
    for (const std::string& c : cells) row.push_back(std::stod(c));
    h.rows.push_back(row);
  }
  return h;
}

SceneRun run_scene(const std::filesystem::path& file, const std::string& name,
                   const std::function<void(nlohmann::json&)>& edit, std::chrono::seconds limit) {
  SceneRun run;
  const std::filesystem::path dir = scratch_dir(name);
  std::ifstream in(file);
  if (!in) ADD_FAILURE() << "cannot read the scene " << file;
  run.scene = nlohmann::json::parse(in);
  if (edit) edit(run.scene);
  run.results = dir / "results";
  run.scene["scene"]["output"]["folder"] = run.results.string();
  const std::filesystem::path scene = dir / "scene.json";
  std::ofstream(scene) << run.scene.dump(2);
  run.process = run_process({(bin_dir() / "coupler").string(), "--quiet", scene.string()}, limit);
  EXPECT_EQ(run.process.exit_code, 0) << run.process.output;
  return run;
}

double energy_budget_error(const std::filesystem::path& results) {
  std::ifstream in(results / "run.json");
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json* budget = nullptr;
  if (!report.is_discarded() && report.contains("summary") &&
      report["summary"].contains("energy_budget"))
    budget = &report["summary"]["energy_budget"];
  if (budget == nullptr || !budget->contains("relative_error")) {
    ADD_FAILURE() << "no summary.energy_budget.relative_error in " << (results / "run.json");
    return std::nan("");
  }
  const double e = budget->at("relative_error").get<double>();
  std::printf("energy budget %.3e\n", e);
  return e;
}

}  // namespace blast::testing
