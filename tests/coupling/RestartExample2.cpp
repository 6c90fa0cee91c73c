// Issue 12's last item (docs/COUPLING.md, "Restart"): the coupler of a shortened Example 2
// (configs/examples/example2-gmesh3.json, the real gas and solid solvers) is killed with
// SIGKILL once a restart set is complete, resumed with `coupler --restart <results
// folder>`, and its histories.csv, the fragment files and every output step of solid.h5 and
// gas.h5 (the final fields among them) are bit for bit those of an uninterrupted run of the
// same scene. The resumed part holds the first cracks (from 1e-4 s) and the fragmentation.
#include "common/io/h5_file.hpp"
#include "tests/coupling/restart_run.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <string>

namespace blast::testing {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using json = nlohmann::json;

constexpr double kEndTime = 1.5e-4;  // s: 15 windows of 1e-5 s
constexpr double kOutputEvery = 3e-5;  // s: restart sets at windows 3, 6, 9, 12

json shortened_example2() {
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "configs/examples/example2-gmesh3.json");
  json scene = json::parse(in);
  scene["scene"]["end_time"] = kEndTime;
  scene["scene"]["output"]["every"] = kOutputEvery;
  return scene;
}

/// Every dataset under `group`, recursively: its path and its values' bytes.
void collect(const io::H5File& h5, const std::string& group, std::map<std::string, std::string>& out) {
  for (const std::string& name : h5.datasets(group)) {
    const std::string path = group + "/" + name;
    std::vector<double> v;
    try {
      v = h5.read_doubles(path);
    } catch (const io::H5Error&) {
      collect(h5, path, out);  // a group
      continue;
    }
    out[path] = std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
}

/// Each output step of a field file: its cycle, time and every dataset's bytes.
std::map<std::string, std::string> contents(const fs::path& file) {
  std::map<std::string, std::string> out;
  const io::H5File h5 = io::H5File::open_read(file);
  for (const io::StepInfo& s : h5.steps()) {
    out[s.group + "@cycle"] = std::to_string(s.cycle);
    out[s.group + "@time"] = std::string(reinterpret_cast<const char*>(&s.time), sizeof s.time);
    collect(h5, s.group, out);
  }
  return out;
}

void expect_same_steps(const fs::path& whole, const fs::path& resumed) {
  const auto a = contents(whole), b = contents(resumed);
  EXPECT_GT(a.size(), 4u) << whole;
  std::size_t differ = 0;
  for (const auto& [key, bytes] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      ADD_FAILURE() << resumed << " lacks " << key;
    } else if (it->second != bytes && ++differ <= 5) {
      ADD_FAILURE() << resumed << ": " << key << " differs from the uninterrupted run's";
    }
  }
  for (const auto& [key, bytes] : b)
    if (!a.count(key)) ADD_FAILURE() << resumed << " has " << key << ", the uninterrupted run not";
  EXPECT_EQ(differ, 0u);
  std::printf("%s: %zu datasets and step attributes compared\n", resumed.filename().c_str(), a.size());
}

TEST(RestartExample2, KilledCouplerResumesBitForBit) {
  const KilledAndResumed r = kill_and_resume(shortened_example2(), scratch_dir("restart-example2"), 300s, 3);
  std::printf("killed after the set of window %llu\n", static_cast<unsigned long long>(r.killed_after_set));
  ASSERT_GE(r.killed_after_set, 3u);
  ASSERT_LT(r.killed_after_set, 15u);
  EXPECT_EQ(bytes_of(r.resumed / "histories.csv"), bytes_of(r.whole / "histories.csv"));
  for (const char* file : {"fragments.csv", "fragments.json", "passing.csv"})
    EXPECT_EQ(bytes_of(r.resumed / file), bytes_of(r.whole / file)) << file;
  expect_same_steps(r.whole / "solid.h5", r.resumed / "solid.h5");
  expect_same_steps(r.whole / "gas.h5", r.resumed / "gas.h5");
  const json whole = json::parse(bytes_of(r.whole / "run.json"));
  const json resumed = json::parse(bytes_of(r.resumed / "run.json"));
  for (const char* part : {"balance_errors", "energy_budget", "interface_work"})
    EXPECT_EQ(resumed.at("summary").value(part, json()), whole.at("summary").value(part, json())) << part;
}

}  // namespace
}  // namespace blast::testing
