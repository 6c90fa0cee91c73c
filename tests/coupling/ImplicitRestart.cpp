// A window run again from the linear-ode participant's checkpoint gives the same bits
// (docs/COUPLING.md §13): the test plays the coupler for the real gas executable
// (blast_test_linear_gas) through a segment of its own, repeats window 0 with the same
// partner values, with other values, and with the first ones again, then window 1 twice.
#include "common/coupling/segment.hpp"
#include "coupler/child_process.hpp"
#include "coupler/supervisor.hpp"
#include "tests/coupling/coupled_run.hpp"
#include "tests/coupling/participants/linear_ode_schema.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

namespace blast::testing {
namespace {
namespace fs = std::filesystem;
using coupling::Command;
using coupling::ParticipantState;

/// Plays the coupler of a run whose only live participant is the linear-ode gas.
struct GasAlone {
  static constexpr double kWindow = 1e-5;
  fs::path dir = scratch_dir("implicit-restart");
  coupling::Segment seg;
  std::vector<coupler::ChildProcess> children;
  std::optional<coupler::Supervisor> sup;

  static coupling::SegmentLayout layout(const fs::path& scene) {
    coupling::SegmentLayout l;
    l.participants = {"gas", "solid"};  // the solid is played by the test
    l.grid = {2, 2, 0.0, 0.0, 0.5, 1.0};
    l.fields = {{"pressure", 0, l.grid.node_count()}, {"solid_volume", 1, l.grid.node_count()}};
    l.end_time = 1e-3;
    l.scene_file = scene.string();
    return l;
  }
  static fs::path write_scene(const fs::path& dir) {
    nlohmann::json gas = linear_ode_description("gas")
                             .at("linear-ode")
                             .keys.resolve(nlohmann::json::object(), "gas");
    gas["initial"] = 0.25;
    const fs::path file = dir / "scene.resolved.json";
    std::ofstream(file) << nlohmann::json{{"gas", gas}}.dump(2);
    return file;
  }
  GasAlone() : seg(coupling::Segment::create(layout(write_scene(dir)))) {
    children.push_back(
        coupler::ChildProcess::spawn("gas", bin_dir() / "blast_test_linear_gas",
                                     {"--blast-segment", seg.name(), "--blast-participant", "gas",
                                      "--blast-scene", (dir / "scene.resolved.json").string()},
                                     dir / "gas.log"));
    sup.emplace(seg, children, 30.0, 30.0);
    sup->wait_for({0}, ParticipantState::Initialized);
  }
  ~GasAlone() { seg.remove(); }  // a child still running is killed by its ChildProcess
  /// The solid's window-end values of window k: `level` + node index / 10.
  void partner_end(std::uint64_t k, double level) {
    auto end = seg.slot(1, static_cast<int>((k + 1) % 2));
    for (std::size_t i = 0; i < end.size(); ++i) end[i] = level + 0.1 * static_cast<double>(i);
  }
  /// One iteration of window k; returns the gas's window-end values and its scalars.
  std::vector<double> iterate(std::uint64_t k, std::uint32_t iteration) {
    const std::uint32_t flags =
        coupling::kEndDataReady |
        (iteration == 0 ? coupling::kWriteCheckpoint : coupling::kReadCheckpoint);
    sup->command(0, Command::Advance, k, kWindow * static_cast<double>(k),
                 kWindow * static_cast<double>(k + 1), flags, iteration);
    sup->wait_for({0}, ParticipantState::WindowDone, k);
    const auto end = seg.slot(0, static_cast<int>((k + 1) % 2));
    std::vector<double> out(end.begin(), end.end());
    const auto& cb = seg.control(0);
    out.insert(out.end(), cb.scalar_values, cb.scalar_values + cb.n_scalars);
    return out;
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ImplicitRestart, AWindowRunAgainFromItsCheckpointGivesTheSameBits) {
  GasAlone run;
  auto start = run.seg.slot(1, 0);  // the solid's values at the start
  for (std::size_t i = 0; i < start.size(); ++i) start[i] = 1.0 - 0.05 * static_cast<double>(i);
  run.partner_end(0, 0.5);
  const std::vector<double> first = run.iterate(0, 0);
  const std::vector<double> again = run.iterate(0, 1);  // same input, from the checkpoint
  EXPECT_TRUE(same_bits(first, again));
  run.partner_end(0, 0.9);
  const std::vector<double> other = run.iterate(0, 2);  // other input: other output
  EXPECT_FALSE(same_bits(first, other));
  EXPECT_NE(first[0], other[0]);
  run.partner_end(0, 0.5);
  EXPECT_TRUE(same_bits(first, run.iterate(0, 3)));  // restored after another iterate
  // Window 1 starts from window 0's last iteration (the same bits as its first).
  run.partner_end(1, 0.7);
  const std::vector<double> w1 = run.iterate(1, 0);
  EXPECT_FALSE(same_bits(first, w1));
  EXPECT_TRUE(same_bits(w1, run.iterate(1, 1)));
  run.sup->command(0, Command::Finish);
  run.sup->wait_for({0}, ParticipantState::Finalized);
  run.sup->wait_all_exited(std::chrono::seconds(10));
}

}  // namespace
}  // namespace blast::testing
