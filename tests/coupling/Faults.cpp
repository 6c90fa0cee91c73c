// Fault handling of the runtime: a participant killed with -9, a participant that hangs, a
// participant of another protocol version, a stale segment of an earlier run. Every
// process must exit non-zero within a bounded time, the message must name the participant
// and how it ended, and nothing of the run may be left in /dev/shm.
#include "tests/coupling/coupled_run.hpp"

#include "common/coupling/segment.hpp"

#include <boost/interprocess/shared_memory_object.hpp>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace blast::testing {
namespace {
using namespace std::chrono_literals;

/// A long run in the background; gives the pids of the coupler's participants.
struct LiveRun {
  std::filesystem::path dir;
  std::unique_ptr<BackgroundProcess> coupler;
  std::map<std::string, pid_t> pids;
  std::string segment;

  LiveRun(const std::string& name, const nlohmann::json& scene) : dir(scratch_dir(name)) {
    const auto file = write_scene(scene, dir);
    coupler = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{(bin_dir() / "coupler").string(), file.string()},
        dir / "coupler.log");
    for (const std::string role : {"gas", "solid"}) {
      const std::string key = "started participant '" + role + "' (pid ";
      EXPECT_TRUE(coupler->wait_for_output(key, 20s)) << coupler->output();
      pids[role] = std::stoi(word_after(coupler->output(), key));
    }
    segment = word_after(coupler->output(), "coupling segment /dev/shm/");
  }
};

void expect_clean_failure(const ProcessResult& r, const LiveRun& run, const std::string& who,
                          const std::string& how, double limit_seconds,
                          double since_seconds) {
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.signal, 0) << "the coupler itself crashed:\n" << r.output;
  EXPECT_LT(r.seconds - since_seconds, limit_seconds) << r.output;
  EXPECT_NE(r.output.find("participant '" + who + "'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(how), std::string::npos) << r.output;
  for (const auto& [role, pid] : run.pids) EXPECT_FALSE(alive(pid)) << role << " still runs";
  const auto left = segments_in_dev_shm();
  EXPECT_EQ(std::find(left.begin(), left.end(), run.segment), left.end())
      << "segment " << run.segment << " left in /dev/shm";
}

/// The other participant noticed by itself and exited non-zero (not killed by the coupler).
void expect_peer_exited_by_itself(const std::string& output, const std::string& peer) {
  const std::string line = "participant '" + peer + "' (pid ";
  const auto at = output.rfind(line);
  ASSERT_NE(at, std::string::npos) << output;
  const std::string rest = output.substr(at, output.find('\n', at) - at);
  EXPECT_NE(rest.find("exited with status"), std::string::npos) << rest;
  EXPECT_EQ(rest.find("exited with status 0"), std::string::npos) << rest;
  EXPECT_EQ(rest.find("killed by the coupler"), std::string::npos) << rest;
}

void kill_and_check(const std::string& victim, const std::string& peer) {
  LiveRun run("kill-" + victim, load_test_scene("Faults"));
  std::this_thread::sleep_for(500ms);  // mid-run
  const auto t_kill = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(run.pids[victim], SIGKILL), 0);
  const ProcessResult r = run.coupler->wait(10s);
  const double after_kill =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count();
  std::printf("kill -9 %s: the coupler exited %.3f s later\n", victim.c_str(), after_kill);
  EXPECT_LT(after_kill, 2.0) << r.output;
  expect_clean_failure(r, run, victim, "was killed by signal 9 (SIGKILL)", 1e9, 0.0);
  expect_peer_exited_by_itself(r.output, peer);
}

TEST(Faults, KillSolidStopsEveryoneWithin2s) { kill_and_check("solid", "gas"); }
TEST(Faults, KillGasStopsEveryoneWithin2s) { kill_and_check("gas", "solid"); }

TEST(Faults, HungParticipantIsDetectedAfterTheTimeout) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["solid"]["fault"]["hang_at"] = 0.05;
  const double timeout = scene["coupling"]["timeout"];
  LiveRun run("hang", scene);
  const ProcessResult r = run.coupler->wait(30s);
  expect_clean_failure(r, run, "solid", "declared hung", 1e9, 0.0);
  EXPECT_NE(r.output.find("coupling.timeout = 1 s"), std::string::npos) << r.output;
  expect_peer_exited_by_itself(r.output, "gas");
  // Detected after the timeout, and promptly after it (the run itself takes ~0.1 s to t=0.05).
  EXPECT_GT(r.seconds, timeout);
  EXPECT_LT(r.seconds, timeout + 10.0);
}

TEST(Faults, ParticipantExitingMidRunIsReported) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["gas"]["fault"]["exit_at"] = 0.01;
  LiveRun run("exit", scene);
  const ProcessResult r = run.coupler->wait(20s);
  expect_clean_failure(r, run, "gas", "exited with status 3", 1e9, 0.0);
}

TEST(Faults, InterruptStopsEveryProcessAndCleansUp) {
  LiveRun run("interrupt", load_test_scene("Faults"));
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(::kill(run.coupler->pid(), SIGINT), 0);
  const ProcessResult r = run.coupler->wait(10s);
  EXPECT_LT(r.seconds, 20.0);
  EXPECT_NE(r.output.find("interrupted by a signal"), std::string::npos) << r.output;
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.signal, 0) << r.output;
  for (const auto& [role, pid] : run.pids) EXPECT_FALSE(alive(pid)) << role << " still runs";
  const auto left = segments_in_dev_shm();
  EXPECT_EQ(std::find(left.begin(), left.end(), run.segment), left.end());
  // The report of a failed run is still written.
  std::ifstream report(run.dir / "results" / "run.json");
  ASSERT_TRUE(report.good());
  EXPECT_EQ(nlohmann::json::parse(report)["status"], "failed");
}

TEST(Faults, OtherProtocolVersionIsRefused) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["gas"]["fault"]["protocol_version"] = 99;
  const auto dir = scratch_dir("protocol");
  const auto r = run_coupler(write_scene(scene, dir), 20s);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_NE(r.output.find("participant 'gas'"), std::string::npos) << r.output;
  const std::string expected = "protocol version mismatch: the coupler speaks protocol version " +
                               std::to_string(coupling::kProtocolVersion) +
                               ", this participant speaks version 99";
  EXPECT_NE(r.output.find(expected), std::string::npos)
      << r.output;
}

TEST(Faults, StaleSegmentOfAKilledRunDoesNotDisturbANewOne) {
  // Its own namespace (inherited by the coupler): couplers of tests running meanwhile must
  // not clean up the stale segment before this run does.
  ::setenv("BLAST_SEGMENT_NAMESPACE", ("stale" + std::to_string(::getpid())).c_str(), 1);
  // An earlier coupler killed with -9 left its segment; its pid is dead.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  namespace bip = boost::interprocess;
  const std::string stale =
      coupling::Segment::prefix() + std::to_string(dead) + "-0123456789abcdef";
  {
    bip::shared_memory_object shm(bip::create_only, stale.c_str(), bip::read_write);
    shm.truncate(4096);
  }
  nlohmann::json scene = load_test_scene("Faults");
  scene["scene"]["end_time"] = 1e-3;
  const auto dir = scratch_dir("stale");
  const auto r = run_coupler(write_scene(scene, dir), 60s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("removed stale coupling segment /dev/shm/" + stale), std::string::npos)
      << r.output;
  EXPECT_FALSE(coupling::Segment::exists(stale));
  ::unsetenv("BLAST_SEGMENT_NAMESPACE");
}

}  // namespace
}  // namespace blast::testing
