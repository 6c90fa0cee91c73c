// Adaptive windows (docs/COUPLING.md §15) on the linear test model
// (tests/coupling/participants/linear_ode.hpp, both sides publishing their interface work): the
// error follows the tolerance at the estimate's order (serial-explicit: first order, so
// halving the tolerance halves the error); the windows land on the output times and the end
// time; a sudden onset after a quiet phase is repeated in shorter windows instead of accepted
// in a long one; a killed adaptive run resumes bit for bit, with repeats too; hostile keys are refused naming the path,
// the value and the fix.
#include "tests/coupling/coupled_run.hpp"
#include "tests/coupling/participants/linear_ode.hpp"
#include "tests/coupling/restart_run.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

namespace blast::testing {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using json = nlohmann::json;

struct Outcome {
  double error = 0.0;     ///< largest end-time error over the first and last node
  double mismatch = 0.0;  ///< summary.interface_work.relative_mismatch
  json windows;           ///< summary.windows
};

Outcome run(json scene, const std::string& name) {
  const fs::path dir = scratch_dir(name);
  // These runs sweep the tolerance beyond the targets and judge the error themselves: a missed
  // target is a point of the sweep (docs/COUPLING.md §6).
  const auto r = run_coupler(write_scene(scene, dir), 300s, {"--accept-missed-targets"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const Histories h = read_histories(dir / "results" / "histories.csv");
  const double T = scene["scene"]["end_time"];
  EXPECT_EQ(h.last("time"), T);
  const json& s = scene["solid"];
  const json& g = scene["gas"];
  Outcome out;
  for (const bool last : {false, true}) {
    const double ks = last ? 1.0 + s["node_spread"].get<double>() : 1.0;
    const double kg = last ? 1.0 + g["node_spread"].get<double>() : 1.0;
    // The gas's source (docs/COUPLING.md §15, the onset case; 0 elsewhere) from its start.
    const auto z = coupled_exact_with_source(
        s["rate"].get<double>() * ks, s["gain"].get<double>() * ks, g["gain"].get<double>() * kg,
        g["rate"].get<double>() * kg, s["initial"], g["initial"], 0.0, g.value("source", 0.0),
        g.value("source_start", 0.0), T);
    const std::string node = last ? "last" : "first";
    out.error = std::max(out.error, std::abs(h.last("solid." + node) - z[0]));
    out.error = std::max(out.error, std::abs(h.last("gas." + node) - z[1]));
  }
  const json report = run_json(dir / "results");
  out.mismatch = report.at("summary").at("interface_work").at("relative_mismatch").get<double>();
  out.windows = report.at("summary").at("windows");
  return out;
}

TEST(AdaptiveWindows, TheErrorFollowsTheToleranceAtTheEstimatesOrder) {
  const json base = load_test_scene("AdaptiveWindows");
  const double tol0 = base["coupling"]["adaptive"]["tolerance"];
  std::vector<Outcome> runs;
  for (int k = 0; k < 4; ++k) {
    json scene = base;
    scene["coupling"]["adaptive"]["tolerance"] = tol0 / std::pow(2.0, k);
    runs.push_back(run(scene, "adaptive-order-" + std::to_string(k)));
    EXPECT_EQ(runs.back().windows.at("pinned"), 0);
  }
  for (int k = 0; k < 3; ++k) {
    const double order = std::log2(runs[k].error / runs[k + 1].error);
    const double mismatch_order = std::log2(runs[k].mismatch / runs[k + 1].mismatch);
    std::printf("tolerance %.3e: error %.3e, mismatch %.3e, %s windows of %.3e to %.3e s; "
                "observed order %.3f (error), %.3f (mismatch)\n",
                tol0 / std::pow(2.0, k), runs[k].error, runs[k].mismatch,
                runs[k].windows.at("count").dump().c_str(),
                runs[k].windows.at("smallest").get<double>(),
                runs[k].windows.at("largest").get<double>(), order, mismatch_order);
    EXPECT_NEAR(order, 1.0, 0.2);  // serial-explicit: first order in the window, W ~ tolerance
    EXPECT_LT(runs[k].mismatch, 2.0 * tol0 / std::pow(2.0, k));
  }
}

/// A sudden onset after a quiet phase (docs/COUPLING.md §15, "Repeated windows"): both sides
/// at rest until the gas's source switches on at 0.4 ms, the solid first (lag 0), fields only
/// at the end (no landing points), so the windows have grown to max_window by the onset.
json onset_scene() {
  json scene = load_test_scene("AdaptiveWindows");
  scene["scene"]["output"]["every"] = scene["scene"]["end_time"];
  scene["solid"]["initial"] = 0.0;
  scene["solid"]["order"] = -1;  // the received side first: the estimate is of the window just run
  scene["gas"]["initial"] = 0.0;
  scene["gas"]["source"] = 1.0e3;
  scene["gas"]["source_start"] = 4.0e-4;
  scene["coupling"]["adaptive"]["tolerance"] = 2.0e-3;
  return scene;
}

TEST(AdaptiveWindows, ASuddenOnsetIsRepeatedInShorterWindows) {
  json scene = onset_scene();
  const double tol = scene["coupling"]["adaptive"]["tolerance"];
  scene["coupling"]["adaptive"]["repeat_above"] = 1e6;  // never: the onset is accepted
  const Outcome accepted = run(scene, "adaptive-onset-accepted");
  scene["coupling"]["adaptive"]["repeat_above"] = 2.0;  // the default
  const Outcome repeated = run(scene, "adaptive-onset-repeated");
  for (const auto* o : {&accepted, &repeated})
    std::printf("repeat_above %s: error %.3e, mismatch %.3e, %s windows of %.3e to %.3e s, %s "
                "repeated, largest estimate %.3e\n",
                o == &accepted ? "1e6" : "2", o->error, o->mismatch,
                o->windows.at("count").dump().c_str(), o->windows.at("smallest").get<double>(),
                o->windows.at("largest").get<double>(), o->windows.at("repeated").dump().c_str(),
                o->windows.at("largest_estimate").get<double>());
  EXPECT_EQ(accepted.windows.at("repeated"), 0);
  EXPECT_GT(accepted.mismatch, 2.0 * tol) << "the onset accepted in a long window is not seen";
  EXPECT_GT(repeated.windows.at("repeated").get<int>(), 0);
  EXPECT_LT(repeated.mismatch, 2.0 * tol);
  // The onset window accepted at max_window (estimate 0.61 when measured); repeated, the
  // largest accepted estimate is that of a window without a checkpoint (docs/COUPLING.md §15).
  EXPECT_GT(accepted.windows.at("largest_estimate").get<double>(), 50.0 * tol);
  EXPECT_LT(repeated.windows.at("largest_estimate").get<double>(),
            0.1 * accepted.windows.at("largest_estimate").get<double>());
  EXPECT_LT(repeated.error, 0.5 * accepted.error);
}

TEST(AdaptiveWindows, AKilledRunWithRepeatedWindowsResumesBitForBit) {
  json scene = onset_scene();
  scene["scene"]["output"]["every"] = 1e-4;  // restart sets at the output times
  const KilledAndResumed r = kill_and_resume(scene, scratch_dir("adaptive-onset-restart"), 120s, 1);
  EXPECT_EQ(r.killed.signal, 9);
  EXPECT_EQ(r.resume.exit_code, 0) << r.resume.output;
  EXPECT_EQ(bytes_of(r.resumed / "histories.csv"), bytes_of(r.whole / "histories.csv"));
  const json whole = run_json(r.whole), resumed = run_json(r.resumed);
  EXPECT_GT(whole.at("summary").at("windows").at("repeated").get<int>(), 0);
  for (const char* part : {"windows", "interface_work", "balance_errors"})
    EXPECT_EQ(resumed.at("summary").value(part, json()), whole.at("summary").value(part, json()))
        << part;
}

TEST(AdaptiveWindows, WindowsLandOnTheOutputTimesAndTheEndTime) {
  const json scene = load_test_scene("AdaptiveWindows");
  const fs::path dir = scratch_dir("adaptive-landing");
  const auto r = run_coupler(write_scene(scene, dir), 300s);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Histories h = read_histories(dir / "results" / "histories.csv");
  const std::vector<double> t = h.column("time"), w = h.column("coupling.window");
  const double every = scene["scene"]["output"]["every"];
  for (int j = 1; j <= 4; ++j)
    EXPECT_NE(std::find(t.begin(), t.end(), j * every), t.end()) << "no window ends at " << j * every;
  EXPECT_EQ(t.back(), scene["scene"]["end_time"].get<double>());
  // One row per window (history_every 0), each window starting where the last one ended.
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_DOUBLE_EQ(t[i] - t[i - 1], w[i]) << i;
  const json report = run_json(dir / "results");
  EXPECT_EQ(report.at("summary").at("windows").at("count").get<std::size_t>(), t.size());
  EXPECT_EQ(report.at("windows").at("completed").get<std::size_t>(), t.size());
  const double smallest = *std::min_element(w.begin(), w.end() - 1);
  const double largest = *std::max_element(w.begin(), w.end());
  EXPECT_EQ(report.at("summary").at("windows").at("largest").get<double>(), largest);
  EXPECT_GT(largest, 3.0 * smallest) << "the windows did not adapt";
  // The gas wrote its outputs at the output times (its log), the last at the end.
  std::ifstream log(dir / "results" / "logs" / "gas.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  for (int j = 1; j <= 4; ++j)
    EXPECT_NE(text.find(fmt::format("output {} at t = {:.9e} s", j, j * every)), std::string::npos)
        << text;
}

TEST(AdaptiveWindows, AKilledAdaptiveRunResumesBitForBit) {
  json scene = load_test_scene("AdaptiveWindows");
  scene["coupling"]["adaptive"]["tolerance"] = 1e-3;  // windows enough to be killed mid-run
  scene["scene"]["output"]["every"] = 1e-4;
  const KilledAndResumed r = kill_and_resume(scene, scratch_dir("adaptive-restart"), 120s, 1);
  EXPECT_EQ(r.killed.signal, 9);
  EXPECT_EQ(r.resume.exit_code, 0) << r.resume.output;
  EXPECT_EQ(bytes_of(r.resumed / "histories.csv"), bytes_of(r.whole / "histories.csv"));
  const json whole = run_json(r.whole), resumed = run_json(r.resumed);
  EXPECT_EQ(resumed.at("status"), "completed");
  EXPECT_EQ(resumed.at("restarted_from").at("window").get<std::uint64_t>(), r.killed_after_set);
  for (const char* part : {"windows", "interface_work", "balance_errors"})
    EXPECT_EQ(resumed.at("summary").value(part, json()), whole.at("summary").value(part, json()))
        << part;
}

/// A scene refused before anything starts: exit 1, the message naming every fragment.
void expect_refused(const std::string& pointer, const json& value,
                    const std::vector<std::string>& fragments) {
  json scene = load_test_scene("AdaptiveWindows");
  scene[json::json_pointer(pointer)] = value;
  const auto r = run_coupler(write_scene(scene, scratch_dir("adaptive-refused")), 20s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.signal, 0) << r.output;
  for (const std::string& f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.output;
  EXPECT_EQ(r.output.find("started participant"), std::string::npos) << "a process was started";
}

TEST(AdaptiveWindows, HostileKeysAreRefusedWithThePathTheValueAndTheFix) {
  expect_refused("/coupling/adaptive/min_window", 1e-3,
                 {"coupling.adaptive.min_window", "0.001", "max_window (0.0001 s)",
                  "make min_window at most max_window"});
  expect_refused("/coupling/adaptive/tolerance", 0.0, {"coupling.adaptive.tolerance", "0"});
  expect_refused("/coupling/adaptive/tolerance", -1.0, {"coupling.adaptive.tolerance", "-1"});
  expect_refused("/coupling/adaptive/tolerance", "small", {"coupling.adaptive.tolerance", "\"small\""});
  expect_refused("/coupling/adaptive/growth", 0.5, {"coupling.adaptive.growth", "0.5"});
  expect_refused("/coupling/adaptive/shrink", 0.0, {"coupling.adaptive.shrink", "0"});
  expect_refused("/coupling/window", 5e-10,
                 {"coupling.window", "5e-10", "[coupling.adaptive.min_window, "
                  "coupling.adaptive.max_window]", "choose a first window within"});
  expect_refused("/coupling/adaptive/min_window", 1e-20,
                 {"coupling.adaptive.min_window", "1e-20", "at most 1e8"});
  expect_refused("/coupling/adaptive/repeat_above", 0.5, {"coupling.adaptive.repeat_above", "0.5"});
  expect_refused("/coupling/window_control", "auto", {"coupling.window_control", "'auto'", "adaptive"});
}

TEST(AdaptiveWindows, ParticipantsWithoutInterfaceWorkAreRefused) {
  json scene = load_test_scene("AdaptiveWindows");
  scene["gas"]["interface_work"] = false;
  const auto r = run_coupler(write_scene(scene, scratch_dir("adaptive-no-work")), 20s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("InterfaceWorkDone"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("coupling.window_control"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace blast::testing
