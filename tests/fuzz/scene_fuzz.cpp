// SceneFuzz: hostile scenes mutated from the shipped ones (configs/**/*.json, mutations.hpp),
// with a fixed seed, must each be accepted or refused with a message naming the file: no
// crash, no hang (issue 12).
//
// Where the scenes go: 1200 mutants are loaded in-process (config::load_scene with the
// in-process describer of tests/unit/config/describers.hpp: the same file reading, limits and
// resolution as the coupler's), and 1000 others through the real `coupler --print-config FILE`
// (10 s limit each, two launches in flight: the coupler asks solid_solver --describe, about
// 0.15 s of loading Gmsh's libraries, for most scenes), whose exit code and message are checked.
// A sample of 12 more, numbers only scaled within their ranges and end_time cut to 3 windows,
// are run (`coupler FILE`, 60 s limit each): exit 0 or 1 with a message, no segment left.
// Under the asan preset (ctest --preset asan -R SceneFuzz) a sanitizer report counts as a crash.
// Each test prints its counts: scenes, exit 0, exit 1, crashes, hangs.
#include "tests/fuzz/mutations.hpp"

#include "common/config/scene.hpp"
#include "common/coupling/segment.hpp"
#include "tests/support/run_process.hpp"
#include "tests/unit/config/describers.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <deque>
#include <memory>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace blast::fuzz {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr std::uint64_t kSeed = 20261217;
constexpr int kInProcess = 1200;
constexpr int kThroughCoupler = 1000;
constexpr std::size_t kInFlight = 2;  ///< coupler launches at a time
constexpr int kRuns = 12;

struct Counts {
  int scenes = 0, accepted = 0, refused = 0, crashes = 0, hangs = 0, bad_messages = 0;
  void print(const std::string& what) const {
    std::cout << what << ": " << scenes << " scenes, " << accepted << " exit 0, " << refused
              << " exit 1, " << crashes << " crashes, " << hangs << " hangs, " << bad_messages
              << " without a message naming the file\n";
  }
};

const std::vector<std::pair<fs::path, json>>& shipped() {
  static const auto scenes = shipped_scenes(fs::path(BLAST_SOURCE_DIR) / "configs");
  return scenes;
}

fs::path write(const fs::path& dir, int index, const std::string& text) {
  const fs::path file = dir / ("mutant-" + std::to_string(index) + ".json");
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

/// The `index`-th mutant of the run seeded `seed`: the families and scenes in turn.
Mutant mutant(Mutator& mutator, int index) {
  const auto& scenes = shipped();
  const json& scene = scenes[static_cast<std::size_t>(index / 4) % scenes.size()].second;
  return mutator.mutate(scene, static_cast<Family>(index % 4));
}

TEST(SceneFuzz, MutantsLoadedInProcessAreAcceptedOrRefusedWithTheFile) {
  ASSERT_GE(shipped().size(), 5u);
  const fs::path dir = testing::scratch_dir("scene_fuzz_in_process");
  Mutator mutator(kSeed);
  Counts counts;
  for (int i = 0; i < kInProcess; ++i) {
    const Mutant m = mutant(mutator, i);
    const fs::path file = write(dir, i, m.text);
    ++counts.scenes;
    try {
      (void)config::load_scene(file, config::test::bundled());
      ++counts.accepted;
    } catch (const config::ConfigError& e) {
      ++counts.refused;
      const bool named = std::string(e.what()).find(file.string()) != std::string::npos;
      counts.bad_messages += named ? 0 : 1;
      EXPECT_TRUE(named) << m.description << ": " << e.what();
    } catch (const std::exception& e) {
      ++counts.bad_messages;
      ADD_FAILURE() << m.description << ": not a ConfigError: " << e.what();
    }
    fs::remove(file);
  }
  counts.print("in-process");
  fs::remove_all(dir);
  EXPECT_GT(counts.accepted, 0);
  EXPECT_GT(counts.refused, kInProcess / 4);
}

/// Exit 0, or exit 1 with a message (naming `file` unless `file` is empty); counted in `counts`.
void check_outcome(const testing::ProcessResult& r, const fs::path& file, const Mutant& m,
                   Counts& counts) {
  const std::string named_in = file.empty() ? r.output.substr(0, 1) : file.string();
  ++counts.scenes;
  if (r.timed_out) {
    ++counts.hangs;
    ADD_FAILURE() << m.description << ": still running after " << r.seconds << " s";
  } else if (r.signal != 0 || r.output.find("Sanitizer") != std::string::npos ||
             r.output.find("runtime error:") != std::string::npos) {  // asan preset: a report
    ++counts.crashes;
    ADD_FAILURE() << m.description << ": signal " << r.signal << " or sanitizer report\n"
                  << r.output;
  } else if (r.exit_code == 0) {
    ++counts.accepted;
  } else {
    ++counts.refused;
    const bool named = r.exit_code == 1 && !named_in.empty() &&
                       r.output.find(named_in) != std::string::npos;
    counts.bad_messages += named ? 0 : 1;
    EXPECT_TRUE(named) << m.description << ": exit " << r.exit_code << "\n" << r.output;
  }
}

/// One mutant's `coupler --print-config` launch, still running.
struct Launch {
  Mutant mutant;
  fs::path file;
  std::unique_ptr<testing::BackgroundProcess> process;
};

TEST(SceneFuzz, MutantsThroughTheCouplerExitZeroOrOneWithTheFile) {
  const fs::path dir = testing::scratch_dir("scene_fuzz_coupler");
  const std::string coupler = (testing::bin_dir() / "coupler").string();
  Mutator mutator(kSeed + 1);
  Counts counts;
  const auto start = std::chrono::steady_clock::now();
  std::deque<Launch> running;
  const auto finish_oldest = [&] {
    Launch& l = running.front();
    check_outcome(l.process->wait(10s), l.file, l.mutant, counts);
    fs::remove(l.file);
    running.pop_front();
  };
  for (int i = 0; i < kThroughCoupler; ++i) {
    if (running.size() == kInFlight) finish_oldest();
    Launch l{mutant(mutator, i), {}, nullptr};
    l.file = write(dir, i, l.mutant.text);
    l.process = std::make_unique<testing::BackgroundProcess>(
        std::vector<std::string>{coupler, "--print-config", l.file.string()},
        dir / ("log-" + std::to_string(i)));
    running.push_back(std::move(l));
  }
  while (!running.empty()) finish_oldest();
  counts.print("coupler --print-config");
  fs::remove_all(dir);
  std::cout << "wall time: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  EXPECT_EQ(counts.scenes, kThroughCoupler);
  EXPECT_EQ(counts.crashes + counts.hangs + counts.bad_messages, 0);
  EXPECT_GT(counts.refused, kThroughCoupler / 4);
}

/// A mutant that resolves, cut to three windows and writing into `results`.
std::pair<json, std::string> runnable_mutant(Mutator& mutator, int index, const fs::path& results) {
  const auto& scenes = shipped();
  for (int attempt = 0;; ++attempt) {
    const json& original = scenes[static_cast<std::size_t>(index + attempt) % scenes.size()].second;
    auto [scene, description] = mutator.scale_a_number(original);
    try {
      const json resolved = config::resolve_scene(scene, "", config::test::bundled());
      const double start = resolved.at("scene").at("start_time").get<double>();
      scene["scene"]["end_time"] = start + 3 * resolved.at("coupling").at("window").get<double>();
      scene["scene"]["output"]["folder"] = results.string();
      (void)config::resolve_scene(scene, "", config::test::bundled());
      return {scene, description};
    } catch (const config::ConfigError&) {
      if (attempt > 100) throw;  // scaling never keeps a scene valid: a bug of this test
    }
  }
}

bool segment_left(pid_t coupler) {
  const std::string prefix = coupling::Segment::prefix() + std::to_string(coupler) + "-";
  for (const auto& entry : fs::directory_iterator("/dev/shm"))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) return true;
  return false;
}

TEST(SceneFuzz, SampleOfMutantsRunsToAnEnd) {
  const fs::path dir = testing::scratch_dir("scene_fuzz_runs");
  const std::string coupler = (testing::bin_dir() / "coupler").string();
  Mutator mutator(kSeed + 2);
  Counts counts;
  for (int i = 0; i < kRuns; ++i) {
    const auto [scene, description] = runnable_mutant(mutator, i, dir / ("results-" + std::to_string(i)));
    const fs::path file = write(dir, i, scene.dump(2));
    testing::BackgroundProcess run({coupler, "-q", file.string()}, dir / ("log-" + std::to_string(i)));
    const testing::ProcessResult r = run.wait(60s);
    Mutant m;
    m.description = file.filename().string() + " " + description;
    check_outcome(r, "", m, counts);  // a failing run names a participant, not always the file
    if (r.exit_code == 1) std::cout << m.description << ": exit 1: " << r.output.substr(0, 300) << "\n";
    EXPECT_FALSE(segment_left(run.pid())) << m.description << ": segment left in /dev/shm";
  }
  counts.print("coupler runs");
  EXPECT_EQ(counts.crashes + counts.hangs + counts.bad_messages, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace blast::fuzz
