// On-disk restart with the linear-ode participants (docs/COUPLING.md, "Restart"): a coupler
// killed with SIGKILL mid-run and resumed with `coupler --restart` writes the histories and
// the summary of the uninterrupted run bit for bit, in each scheme; a damaged, foreign or
// missing state is refused naming its file; a participant that skips the restart calls is
// a protocol error naming the window.
#include "tests/coupling/coupled_run.hpp"
#include "tests/coupling/restart_run.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

namespace blast::testing {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using json = nlohmann::json;

void expect_resumed_equals_whole(const json& scene, const std::string& name) {
  const KilledAndResumed r = kill_and_resume(scene, scratch_dir(name), 120s, 300);
  std::printf("%s: killed after the set of window %llu\n", name.c_str(),
              static_cast<unsigned long long>(r.killed_after_set));
  EXPECT_GE(r.killed_after_set, 300u);
  EXPECT_LT(r.killed_after_set, 1000u);
  EXPECT_EQ(bytes_of(r.resumed / "histories.csv"), bytes_of(r.whole / "histories.csv"));
  const json whole = run_json(r.whole), resumed = run_json(r.resumed);
  EXPECT_EQ(resumed.at("status"), "completed");
  EXPECT_EQ(resumed.at("restarted_from").at("window").get<std::uint64_t>(), r.killed_after_set);
  EXPECT_EQ(latest_window(r.resumed), 900u) << "the resumed run writes its own sets";
  for (const char* part : {"balance_errors", "energy_budget", "interface_work"})
    EXPECT_EQ(resumed.at("summary").value(part, json()), whole.at("summary").value(part, json()))
        << part;
  if (whole.contains("implicit")) {
    EXPECT_EQ(resumed.at("implicit"), whole.at("implicit"));
  }
}

TEST(Restart, KilledSerialExplicitRunResumesBitForBit) {
  expect_resumed_equals_whole(load_test_scene("Restart"), "restart-serial");
}

TEST(Restart, KilledParallelExplicitRunResumesBitForBit) {
  json scene = load_test_scene("Restart");
  scene["coupling"]["scheme"] = "parallel-explicit";
  expect_resumed_equals_whole(scene, "restart-parallel");
}

TEST(Restart, KilledImplicitRunResumesBitForBitWithAitken) {
  json scene = load_test_scene("Restart");
  scene["coupling"]["scheme"] = "implicit";
  scene["coupling"]["implicit"]["accelerator"] = "aitken";
  expect_resumed_equals_whole(scene, "restart-implicit");
}

TEST(Restart, KilledRunWithTheCGasResumesBitForBit) {
  json scene = load_test_scene("Restart");
  scene["gas"]["executable"] = "blast_test_linear_gas_c";  // common/coupling/blast_participant.h
  expect_resumed_equals_whole(scene, "restart-c-gas");
}

/// A completed run of the Restart scene in its own folder, with its last restart set.
fs::path completed_run(const std::string& name, const json& scene = load_test_scene("Restart")) {
  const fs::path dir = scratch_dir(name);
  const ProcessResult r = run_coupler(write_scene(scene, dir), 60s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(latest_window(dir / "results"), 900u);
  return dir / "results";
}

fs::path latest_set(const fs::path& results) {
  return results / "restart" / fmt::format("window-{:010}", latest_window(results));
}

ProcessResult resume(const fs::path& results) {
  return run_process({(bin_dir() / "coupler").string(), "--quiet", "--restart", results.string()},
                     60s);
}

/// The resumed run fails, its output naming `file` and `what`.
void expect_refused(const fs::path& results, const fs::path& file, const std::string& what) {
  const ProcessResult r = resume(results);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.signal, 0) << "crashed:\n" << r.output;
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << "no " << file << " in:\n" << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << "no '" << what << "' in:\n" << r.output;
}

void flip_byte(const fs::path& file, std::streamoff at) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(at);
  const char c = static_cast<char>(f.get() ^ 0x10);
  f.seekp(at);
  f.put(c);
}

TEST(Restart, ACorruptStateIsRefusedWithItsFileName) {
  const fs::path results = completed_run("restart-corrupt");
  const fs::path file = latest_set(results) / "gas.state";
  flip_byte(file, static_cast<std::streamoff>(fs::file_size(file) / 2));
  expect_refused(results, file, "checksum");
}

TEST(Restart, AShortStateIsRefusedWithItsFileName) {
  const fs::path results = completed_run("restart-short");
  const fs::path file = latest_set(results) / "solid.state";
  fs::resize_file(file, fs::file_size(file) - 8);
  expect_refused(results, file, "bytes");
}

TEST(Restart, AStateOfAnotherSceneIsRefusedWithItsFileName) {
  json other = load_test_scene("Restart");
  other["gas"]["initial"] = 0.5;
  const fs::path foreign = latest_set(completed_run("restart-foreign-other", other)) / "gas.state";
  const fs::path results = completed_run("restart-foreign");
  const fs::path file = latest_set(results) / "gas.state";
  fs::copy_file(foreign, file, fs::copy_options::overwrite_existing);
  expect_refused(results, file, "scene hash");
}

TEST(Restart, ACorruptSnapshotOrCouplerFileIsRefusedWithItsFileName) {
  const fs::path results = completed_run("restart-snapshot");
  const fs::path snapshot = latest_set(results) / "interface.bin";
  flip_byte(snapshot, 100);
  expect_refused(results, snapshot, "checksum");
  const fs::path coupler = latest_set(results) / "coupler.json";
  std::ofstream(coupler) << "{\"format\": 1, \"window\": ";
  expect_refused(results, coupler, "refused");
}

TEST(Restart, AnEditedSceneOrALatestOutsideTheFolderIsRefused) {
  const fs::path results = completed_run("restart-edited");
  std::ofstream(results / "restart" / "latest") << "../../x\n";
  expect_refused(results, results / "restart" / "latest", "not a restart set");
  std::ofstream(results / "restart" / "latest") << "window-0000000900\n";
  std::ofstream(results / "scene.resolved.json", std::ios::app) << " ";
  expect_refused(results, results / "scene.resolved.json", "scene hash");
}

TEST(Restart, AParticipantThatSkipsRestartWrittenIsAProtocolErrorNamingTheWindow) {
  json scene = load_test_scene("Restart");
  scene["solid"]["fault"]["ignore_restarts"] = true;
  const ProcessResult r = run_coupler(write_scene(scene, scratch_dir("restart-skipped")), 60s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("window 100: the coupler asked for a restart state"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("restartWritten()"), std::string::npos) << r.output;
}

TEST(Restart, NoSetsWhenDisabledOrAParticipantCannotRestart) {
  json scene = load_test_scene("Restart");
  scene["coupling"]["restart"]["enabled"] = false;
  const fs::path off = scratch_dir("restart-disabled");
  EXPECT_EQ(run_coupler(write_scene(scene, off), 60s).exit_code, 0);
  EXPECT_FALSE(fs::exists(off / "results" / "restart"));
  scene = load_test_scene("Restart");
  scene["gas"]["fault"]["no_restart"] = true;
  const fs::path cannot = scratch_dir("restart-cannot");
  const ProcessResult r = run_coupler(write_scene(scene, cannot), 60s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("participant 'gas' cannot write restart states"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(cannot / "results" / "restart"));
  expect_refused(cannot / "results", cannot / "results" / "restart" / "latest", "does not exist");
}

}  // namespace
}  // namespace blast::testing
