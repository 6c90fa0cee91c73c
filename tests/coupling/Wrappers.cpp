// A participant behind a wrapper shell script that starts the real one as a child (not
// exec) and leaves a grandchild of its own in the background: nothing of it survives the
// run, whether the run completes or the coupler is interrupted (coupler/child_process.cpp ends the
// participant's whole process group), or the coupler is killed with SIGKILL and cannot end it
// itself (coupler/reaper.hpp; issue 12: the grandchild lived on with ppid 1).
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <thread>

#include <sys/stat.h>

namespace blast::testing {
namespace {
using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// A wrapper around the real solid participant; the pid of its background grandchild goes
/// to `pid_file`. --describe goes straight to the real program.
fs::path write_wrapper(const fs::path& dir, const fs::path& pid_file) {
  const fs::path script = dir / "solid-wrapper.sh";
  std::ofstream(script) << "#!/bin/sh\n"
                        << "real='" << (bin_dir() / "blast_test_linear_solid").string() << "'\n"
                        << "case \"$*\" in *--describe*) exec \"$real\" \"$@\";; esac\n"
                        << "sleep 1000 &\n"
                        << "echo $! > '" << pid_file.string() << "'\n"
                        << "\"$real\" \"$@\"\n";
  ::chmod(script.c_str(), 0755);
  return script;
}

/// True if `pid` has ended (a zombie waiting for init to reap it has ended) within `limit`:
/// the group's SIGKILL is delivered asynchronously.
bool ends_within(pid_t pid, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_field, comm, state;
    if (!(stat >> pid_field >> comm >> state) || state == "Z" || state == "X") return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
}

pid_t grandchild(const fs::path& pid_file) {
  pid_t pid = 0;
  std::ifstream(pid_file) >> pid;
  return pid;
}

TEST(Wrappers, GrandchildOfAWrapperDoesNotSurviveACompletedRun) {
  const auto dir = scratch_dir("wrapper-completed");
  nlohmann::json scene = load_test_scene("Wrappers");
  scene["solid"]["executable"] = write_wrapper(dir, dir / "grandchild.pid").string();
  const ProcessResult r = run_coupler(write_scene(scene, dir), 60s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const pid_t g = grandchild(dir / "grandchild.pid");
  ASSERT_GT(g, 0);
  EXPECT_TRUE(ends_within(g, 2s)) << "the wrapper's grandchild " << g << " survived the run";
}

TEST(Wrappers, GrandchildOfAWrapperDoesNotSurviveAnInterruptedRun) {
  const auto dir = scratch_dir("wrapper-interrupted");
  nlohmann::json scene = load_test_scene("Wrappers");
  scene["scene"]["end_time"] = 100.0;
  scene["solid"]["executable"] = write_wrapper(dir, dir / "grandchild.pid").string();
  BackgroundProcess coupler({(bin_dir() / "coupler").string(), write_scene(scene, dir).string()},
                            dir / "coupler.log");
  ASSERT_TRUE(coupler.wait_for_output("window", 20s)) << coupler.output();
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(::kill(coupler.pid(), SIGTERM), 0);
  const ProcessResult r = coupler.wait(10s);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.output;
  const pid_t g = grandchild(dir / "grandchild.pid");
  ASSERT_GT(g, 0);
  EXPECT_TRUE(ends_within(g, 2s)) << "the wrapper's grandchild " << g << " survived the run";
}

/// The pid written to `file` once it is there (0 if it never is within `limit`).
pid_t pid_in(const fs::path& file, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (const pid_t pid = grandchild(file); pid > 0) return pid;
    std::this_thread::sleep_for(10ms);
  }
  return 0;
}

TEST(Wrappers, GrandchildOfAWrapperDoesNotSurviveASigkilledCoupler) {
  const auto dir = scratch_dir("wrapper-sigkill");
  nlohmann::json scene = load_test_scene("Wrappers");
  scene["scene"]["end_time"] = 100.0;
  scene["solid"]["executable"] = write_wrapper(dir, dir / "grandchild.pid").string();
  BackgroundProcess coupler({(bin_dir() / "coupler").string(), write_scene(scene, dir).string()},
                            dir / "coupler.log");
  ASSERT_TRUE(coupler.wait_for_output("window", 20s)) << coupler.output();
  const pid_t g = pid_in(dir / "grandchild.pid", 5s);
  ASSERT_GT(g, 0);
  ASSERT_FALSE(ends_within(g, 100ms)) << "the grandchild should run while the coupler does";
  ASSERT_EQ(::kill(coupler.pid(), SIGKILL), 0);
  coupler.wait(10s);
  EXPECT_TRUE(ends_within(g, 2s)) << "the wrapper's background child " << g
                                  << " survived the coupler's SIGKILL";
}

}  // namespace
}  // namespace blast::testing
