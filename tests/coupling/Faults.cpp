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
#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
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

  struct InFolder {
    std::filesystem::path dir;  ///< an existing folder (kept: it may hold an earlier run)
  };
  LiveRun(const std::string& name, const nlohmann::json& scene)
      : LiveRun(InFolder{scratch_dir(name)}, scene) {}
  LiveRun(const InFolder& folder, const nlohmann::json& scene) : dir(folder.dir) {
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

/// The solid stops making progress at t = `at` through fault `key`: the coupler declares it
/// hung after the timeout, and promptly after it (the run itself takes ~0.1 s to t = 0.05),
/// saying `why`. Returns the coupler's output.
std::string hang_and_check(const std::string& key, double at, const std::string& why) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["solid"]["fault"][key] = at;
  const double timeout = scene["coupling"]["timeout"];
  LiveRun run(key, scene);
  const ProcessResult r = run.coupler->wait(30s);
  expect_clean_failure(r, run, "solid", "declared hung", 1e9, 0.0);
  EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
  EXPECT_GT(r.seconds, timeout);
  EXPECT_LT(r.seconds, timeout + 10.0);
  return r.output;
}

TEST(Faults, HungParticipantIsDetectedAfterTheTimeout) {
  expect_peer_exited_by_itself(hang_and_check("hang_at", 0.05, "coupling.timeout = 1 s"), "gas");
}

TEST(Faults, ParticipantExitingMidRunIsReported) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["gas"]["fault"]["exit_at"] = 0.01;
  LiveRun run("exit", scene);
  const ProcessResult r = run.coupler->wait(20s);
  expect_clean_failure(r, run, "gas", "exited with status 3", 1e9, 0.0);
}

nlohmann::json run_json(const LiveRun& run) {
  std::ifstream report(run.dir / "results" / "run.json");
  EXPECT_TRUE(report.good()) << "no run.json in " << run.dir;
  return report.good() ? nlohmann::json::parse(report) : nlohmann::json::object();
}

/// histories.csv has its header and whole rows only (as many fields as the header).
void expect_whole_rows(const LiveRun& run) {
  std::ifstream in(run.dir / "results" / "histories.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "a cut last row";
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const auto columns = std::count(line.begin(), line.end(), ',');
  while (std::getline(lines, line)) EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns);
}

/// A signal to the coupler ends the run cleanly: exit 128 + signal, nothing left, and a
/// run.json that says "interrupted", by what, in which window, and where each participant was.
void signal_and_check(int sig, const std::string& name) {
  LiveRun run("signal-" + name, load_test_scene("Faults"));
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(::kill(run.coupler->pid(), sig), 0);
  const ProcessResult r = run.coupler->wait(10s);
  EXPECT_LT(r.seconds, 20.0);
  EXPECT_NE(r.output.find("interrupted by signal " + std::to_string(sig) + " (" + name + ")"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.exit_code, 128 + sig) << r.output;
  EXPECT_EQ(r.signal, 0) << r.output;
  for (const auto& [role, pid] : run.pids) EXPECT_FALSE(alive(pid)) << role << " still runs";
  const auto left = segments_in_dev_shm();
  EXPECT_EQ(std::find(left.begin(), left.end(), run.segment), left.end());
  const nlohmann::json report = run_json(run);
  EXPECT_EQ(report.value("status", ""), "interrupted") << report.dump(1);
  EXPECT_EQ(report.value("coupler_pid", 0), run.coupler->pid());
  const nlohmann::json& why = report["interrupted"];
  EXPECT_EQ(why.value("signal", ""), name) << why.dump(1);
  EXPECT_GT(why.value("window", 0), 0) << why.dump(1);
  EXPECT_GE(why.value("window_wall_seconds", -1.0), 0.0) << why.dump(1);
  for (const std::string role : {"gas", "solid"}) {
    const nlohmann::json& at = why["participants"][role];
    EXPECT_TRUE(at.contains("time") && at.contains("substeps_in_window")) << why.dump(1);
    EXPECT_GT(at.value("time", 0.0), 0.0) << why.dump(1);
  }
  expect_whole_rows(run);
}

TEST(Faults, InterruptStopsEveryProcessAndCleansUp) { signal_and_check(SIGINT, "SIGINT"); }
TEST(Faults, TerminateStopsEveryProcessAndCleansUp) { signal_and_check(SIGTERM, "SIGTERM"); }
TEST(Faults, HangupStopsEveryProcessAndCleansUp) { signal_and_check(SIGHUP, "SIGHUP"); }

TEST(Faults, GetterOnlyParticipantIsDeclaredHung) {
  hang_and_check("getters_at", 0.02, "only an advance() that moves its time is progress");
}

/// A misuse of the library by a participant that exits without abort(): the library's own
/// message is the coupler's headline, not "stopped without finalize()".
void library_error_and_check(const std::string& key, const nlohmann::json& value,
                             const std::string& message) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["gas"]["fault"][key] = value;
  scene["gas"]["fault"]["report_errors"] = false;
  LiveRun run("library-" + key, scene);
  const ProcessResult r = run.coupler->wait(20s);
  expect_clean_failure(r, run, "gas", message, 1e9, 0.0);
  const std::string headline = r.output.substr(r.output.find("run failed: "));
  EXPECT_NE(headline.find("participant 'gas'"), std::string::npos) << headline;
  EXPECT_NE(headline.find("failed: protocol error: "), std::string::npos) << headline;
  EXPECT_NE(headline.find(message), std::string::npos) << headline;
  EXPECT_EQ(headline.find("without finalize()"), std::string::npos) << headline;
}

TEST(Faults, AdvancePastTheWindowEndIsTheHeadline) {
  library_error_and_check("overrun_at", 0.01, "passes the window end");
}
TEST(Faults, ReadOfAFieldNotExchangedIsTheHeadline) {
  library_error_and_check("read_field", "temperature",
                          "this run exchanges no field named 'temperature'");
}

TEST(Faults, SecondCouplerOnTheSameResultsFolderIsRefusedNamingTheFirst) {
  LiveRun run("two-couplers", load_test_scene("Faults"));
  const ProcessResult second = run_coupler(run.dir / "scene.json", 20s);
  EXPECT_NE(second.exit_code, 0) << second.output;
  EXPECT_EQ(second.signal, 0) << second.output;
  EXPECT_NE(second.output.find(std::to_string(run.coupler->pid())), std::string::npos)
      << second.output;
  EXPECT_EQ(run_json(run).value("coupler_pid", 0), run.coupler->pid());
  ASSERT_EQ(::kill(run.coupler->pid(), SIGTERM), 0);
  EXPECT_FALSE(run.coupler->wait(10s).timed_out);
}

TEST(Faults, RunJsonAfterAKilledCouplerIsThisRunsNotThePreviousOne) {
  nlohmann::json scene = load_test_scene("Faults");
  scene["scene"]["end_time"] = 1e-3;
  const auto dir = scratch_dir("killed-coupler");
  ASSERT_EQ(run_coupler(write_scene(scene, dir), 60s).exit_code, 0);  // the previous run
  LiveRun run(LiveRun::InFolder{dir}, load_test_scene("Faults"));
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(::kill(run.coupler->pid(), SIGKILL), 0);
  run.coupler->wait(5s);
  const nlohmann::json report = run_json(run);
  EXPECT_EQ(report.value("status", ""), "running");
  EXPECT_EQ(report.value("coupler_pid", 0), run.coupler->pid());
  // The participants die with it (or notice it is gone); its segment is gone once the next
  // coupler has started.
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (const auto& [role, pid] : run.pids)
    while (alive(pid) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(20ms);
  for (const auto& [role, pid] : run.pids) EXPECT_FALSE(alive(pid)) << role << " still runs";
  EXPECT_EQ(run_coupler(write_scene(scene, scratch_dir("killed-coupler-next")), 60s).exit_code, 0);
  const auto left = segments_in_dev_shm();
  EXPECT_EQ(std::find(left.begin(), left.end(), run.segment), left.end());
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
