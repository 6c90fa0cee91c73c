#include "tests/coupling/restart_run.hpp"

#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

namespace blast::testing {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << file;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json run_json(const fs::path& results) {
  return nlohmann::json::parse(bytes_of(results / "run.json"));
}

std::uint64_t latest_window(const fs::path& results) {
  std::ifstream in(results / "restart" / "latest");
  std::string name;
  if (!(in >> name) || name.rfind("window-", 0) != 0) return 0;
  return std::stoull(name.substr(7));
}

namespace {

/// The participants' pids the coupler printed ("started participant 'gas' (pid 12)").
std::vector<pid_t> participant_pids(const std::string& output) {
  std::vector<pid_t> pids;
  std::size_t at = 0;
  const std::string key = "started participant '";
  while ((at = output.find(key, at)) != std::string::npos) {
    at += key.size();
    const std::string pid = word_after(output.substr(at), "(pid ");
    if (!pid.empty()) pids.push_back(std::stoi(pid));
  }
  return pids;
}

}  // namespace

KilledAndResumed kill_and_resume(const nlohmann::json& scene, const fs::path& dir,
                                 std::chrono::seconds limit, std::uint64_t min_window) {
  KilledAndResumed out;
  const fs::path whole_dir = dir / "whole", resumed_dir = dir / "resumed";
  fs::create_directories(whole_dir);
  fs::create_directories(resumed_dir);
  out.whole = whole_dir / "results";
  out.resumed = resumed_dir / "results";
  const ProcessResult whole = run_coupler(write_scene(scene, whole_dir), limit);
  EXPECT_EQ(whole.exit_code, 0) << whole.output;
  BackgroundProcess coupler({(bin_dir() / "coupler").string(), "--quiet",
                             write_scene(scene, resumed_dir).string()},
                            resumed_dir / "killed.log");
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (latest_window(out.resumed) < std::max<std::uint64_t>(min_window, 1) &&
         std::chrono::steady_clock::now() < deadline && alive(coupler.pid()))
    std::this_thread::sleep_for(5ms);
  out.killed_after_set = latest_window(out.resumed);
  EXPECT_EQ(::kill(coupler.pid(), SIGKILL), 0);
  out.killed = coupler.wait(10s);
  EXPECT_EQ(out.killed.signal, SIGKILL) << "the coupler ended before it was killed:\n"
                                        << out.killed.output;
  for (const pid_t pid : participant_pids(out.killed.output)) {
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (alive(pid) && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
    EXPECT_FALSE(alive(pid)) << "participant pid " << pid << " outlived the killed coupler";
  }
  out.resume = run_process({(bin_dir() / "coupler").string(), "--quiet", "--restart",
                            out.resumed.string()},
                           limit);
  EXPECT_EQ(out.resume.exit_code, 0) << out.resume.output;
  return out;
}

}  // namespace blast::testing
