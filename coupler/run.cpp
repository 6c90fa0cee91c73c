#include "coupler/run.hpp"

#include "common/coupling/segment.hpp"
#include "common/coupling/time_windows.hpp"
#include "common/io/xdmf.hpp"
#include "common/version.hpp"
#include "coupler/child_process.hpp"
#include "coupler/histories.hpp"
#include "coupler/participants.hpp"
#include "coupler/schedule.hpp"
#include "coupler/summary.hpp"
#include "coupler/supervisor.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <optional>

namespace blast::coupler {
namespace fs = std::filesystem;
using coupling::Command;
using coupling::ParticipantState;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}", fmt::localtime(t));
}

/// The stages of one window: serial-explicit runs gas, then solid (which then sees the
/// gas's window-end values); parallel-explicit runs both at once on window-start data.
std::vector<std::vector<std::size_t>> window_stages(const std::string& scheme, std::size_t n) {
  std::vector<std::vector<std::size_t>> stages;
  if (scheme == "parallel-explicit") {
    stages.emplace_back();
    for (std::size_t i = 0; i < n; ++i) stages.back().push_back(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) stages.push_back({i});
  }
  return stages;
}

coupling::SegmentLayout segment_layout(const json& scene, const std::vector<ParticipantSpec>& ps,
                                       const fs::path& resolved_scene) {
  const json& g = scene.at("grid");
  coupling::SegmentLayout layout;
  layout.grid.nx = g.at("cells")[0].get<std::int64_t>();
  layout.grid.ny = g.at("cells")[1].get<std::int64_t>();
  layout.grid.x0 = g.at("origin")[0].get<double>();
  layout.grid.y0 = g.at("origin")[1].get<double>();
  layout.grid.a = g.at("cell_size").get<double>();
  layout.grid.thickness = g.at("thickness").get<double>();
  const auto nodes = static_cast<std::size_t>((layout.grid.nx + 1) * (layout.grid.ny + 1));
  for (std::size_t i = 0; i < ps.size(); ++i) {
    layout.participants.push_back(ps[i].role);
    layout.fields.push_back({ps[i].writes, static_cast<std::uint32_t>(i), nodes});
  }
  layout.start_time = scene.at("scene").at("start_time").get<double>();
  layout.end_time = scene.at("scene").at("end_time").get<double>();
  layout.timeout_seconds = scene.at("coupling").at("timeout").get<double>();
  layout.scene_file = fs::absolute(resolved_scene).string();
  return layout;
}

void write_json(const fs::path& file, const json& j) {
  std::ofstream out(file);
  out << j.dump(2) << "\n";
}

/// Columns of histories.csv: time, window, then each participant's scalars and step counts.
std::vector<std::string> history_columns(const coupling::Segment& seg) {
  std::vector<std::string> cols{"time", "window"};
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    for (std::uint32_t s = 0; s < cb.n_scalars; ++s)
      cols.push_back(fmt::format("{}.{}", cb.name, cb.scalar_names[s]));
    cols.push_back(fmt::format("{}.steps", cb.name));
    cols.push_back(fmt::format("{}.min_step", cb.name));
  }
  return cols;
}

/// The row for the window just completed; throws RunFailed on a non-finite scalar.
std::vector<double> history_row(const coupling::Segment& seg, double t, std::uint64_t window) {
  std::vector<double> row{t, static_cast<double>(window)};
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    for (std::uint32_t s = 0; s < cb.n_scalars; ++s) {
      const double v = cb.scalar_values[s];
      if (!std::isfinite(v))
        throw RunFailed(fmt::format(
            "participant '{}' published {}.{} = {} at t = {:.6e} s (window {}): the run is "
            "stopped",
            cb.name, cb.name, cb.scalar_names[s], v, t, window));
      row.push_back(v);
    }
    row.push_back(static_cast<double>(cb.steps_in_window));
    row.push_back(cb.min_step_in_window);
  }
  return row;
}

class Progress {
 public:
  Progress(double interval, bool quiet, double t0, double t1, std::uint64_t windows)
      : interval_(interval), quiet_(quiet), t0_(t0), t1_(t1), windows_(windows) {}
  void update(double t, std::uint64_t done, bool force = false) {
    if (quiet_ || (!force && seconds_since(last_) < interval_)) return;
    last_ = Clock::now();
    const double wall = seconds_since(start_);
    const double fraction = (t - t0_) / (t1_ - t0_);
    const double eta = fraction > 0 ? wall * (1.0 - fraction) / fraction : 0.0;
    spdlog::info("t = {:.4e} s of {:.4e} s | window {}/{} ({:.1f} %) | wall {:.1f} s | ETA {:.1f} s",
                 t, t1_, done, windows_, 100.0 * fraction, wall, eta);
  }

 private:
  double interval_;
  bool quiet_;
  double t0_, t1_;
  std::uint64_t windows_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

json participant_report(const coupling::Segment& seg, const std::vector<ChildProcess>& children,
                        const std::vector<ParticipantSpec>& specs) {
  json out = json::object();
  for (std::size_t i = 0; i < children.size(); ++i) {
    const auto& cb = seg.control(i);
    out[specs[i].role] = {{"executable", specs[i].executable.string()},
                          {"pid", children[i].pid()},
                          {"log", children[i].log().string()},
                          {"exit", children[i].describe_exit()},
                          {"compute_seconds", cb.compute_seconds},
                          {"steps", cb.steps_total}};
  }
  return out;
}

/// scene.xdmf over whatever field files the participants wrote (none: no file).
void write_scene_xdmf(const fs::path& results) {
  const std::vector<fs::path> files{results / "gas.h5", results / "solid.h5"};
  if (!fs::exists(files[0]) && !fs::exists(files[1])) return;
  try {
    const std::size_t steps = io::write_xdmf(results / "scene.xdmf", files);
    spdlog::info("wrote {} ({} output times): open it in ParaView",
                 (results / "scene.xdmf").string(), steps);
  } catch (const std::exception& e) {
    spdlog::error("cannot write scene.xdmf: {}", e.what());
  }
}

}  // namespace

fs::path results_folder(const json& scene) {
  const std::string folder = scene.at("scene").at("output").at("folder").get<std::string>();
  return folder.empty() ? fs::path("results") / scene.at("scene").at("name").get<std::string>()
                        : fs::path(folder);
}

int run_scene(const json& scene, const RunOptions& options) {
  const auto wall_start = Clock::now();
  const std::string started = now_iso8601();

  // 1. Participants the scene needs (checks executables before anything starts).
  const std::vector<ParticipantSpec> specs = participants_of(scene, options.coupler_dir);

  // 2. Results folder, with the resolved scene the participants read.
  const fs::path results = options.results.empty() ? results_folder(scene) : options.results;
  fs::create_directories(results / "logs");
  const fs::path resolved = results / "scene.resolved.json";
  write_json(resolved, scene);

  // 3. A fresh segment; stale ones of dead runs are removed first.
  for (const auto& name : coupling::Segment::remove_stale())
    spdlog::warn("removed stale coupling segment /dev/shm/{} of a run that died", name);
  coupling::Segment seg = coupling::Segment::create(segment_layout(scene, specs, resolved));
  spdlog::info("coupling segment /dev/shm/{} ({} bytes)", seg.name(), seg.header().total_bytes);

  // 4. Start the participants.
  std::vector<ChildProcess> children;
  for (const auto& s : specs) {
    children.push_back(ChildProcess::spawn(
        s.role, s.executable, {"--blast-segment", seg.name(), "--blast-participant", s.role,
                                       "--blast-scene", fs::absolute(resolved).string()},
        results / "logs" / (s.role + ".log")));
    spdlog::info("started participant '{}' (pid {}): {}", s.role, children.back().pid(),
                 s.executable.string());
  }

  const json& coupling_cfg = scene.at("coupling");
  Supervisor sup(seg, children, coupling_cfg.at("timeout").get<double>(),
                 coupling_cfg.at("startup_timeout").get<double>());
  std::vector<std::size_t> everyone;
  for (std::size_t i = 0; i < children.size(); ++i) everyone.push_back(i);

  const json& sc = scene.at("scene");
  const double t_start = sc.at("start_time").get<double>();
  const double t_end = sc.at("end_time").get<double>();
  const coupling::TimeWindows windows(t_start, t_end, coupling_cfg.at("window").get<double>());
  const std::string scheme = coupling_cfg.at("scheme").get<std::string>();
  const double output_every = sc.at("output").at("every").get<double>();
  const double history_every = sc.at("output").at("history_every").get<double>();

  std::uint64_t windows_done = 0;
  std::optional<std::string> failure;
  std::optional<RunSummary> summary;
  try {
    // 5. Handshake: every participant declares its fields and scalars.
    sup.wait_for(everyone, ParticipantState::Initialized);
    HistoryWriter histories(results / "histories.csv", history_columns(seg));
    summary.emplace(history_columns(seg));
    Progress progress(sc.at("progress_interval").get<double>(), options.quiet, t_start, t_end,
                      windows.count());

    // 6. The windows.
    const auto stages = window_stages(scheme, children.size());
    for (std::uint64_t k = 0; k < windows.count(); ++k) {
      const double t0 = windows.begin(k), t1 = windows.end(k);
      const bool last = k + 1 == windows.count();
      std::uint32_t flags = (passes_event(t0, t1, t_start, output_every) && output_every > 0) || last
                                ? coupling::kWriteOutput
                                : 0u;
      for (std::size_t st = 0; st < stages.size(); ++st) {
        const std::uint32_t f = flags | (st > 0 ? coupling::kEndDataReady : 0u);
        for (std::size_t i : stages[st]) sup.command(i, Command::Advance, k, t0, t1, f);
        sup.wait_for(stages[st], ParticipantState::WindowDone, k);
      }
      windows_done = k + 1;
      if (last || passes_event(t0, t1, t_start, history_every)) {
        const std::vector<double> row = history_row(seg, t1, k);
        histories.row(row);
        summary->observe(row);
      }
      progress.update(t1, windows_done, last);
    }

    // 7. Finish: every participant leaves its loop and exits 0.
    for (std::size_t i : everyone) sup.command(i, Command::Finish);
    sup.wait_for(everyone, ParticipantState::Finalized);
    sup.wait_all_exited(std::chrono::seconds(10));
  } catch (const RunFailed& e) {
    failure = e.what();
  } catch (const std::exception& e) {
    failure = fmt::format("coupler error: {}", e.what());
  }

  std::string ending;
  if (failure) ending = sup.abort(*failure, std::chrono::milliseconds(1000));

  // 8. run.json: the resolved scene, versions, wall times, counts.
  const double wall = seconds_since(wall_start);
  const json participants = participant_report(seg, children, specs);
  json report = {{"blastsim", {{"version", kVersion}, {"git", kGitDescribe}}},
                 {"started", started},
                 {"status", failure ? "failed" : "completed"},
                 {"message", failure.value_or("")},
                 {"segment", seg.name()},
                 {"scheme", scheme},
                 {"windows", {{"planned", windows.count()}, {"completed", windows_done}}},
                 {"wall_seconds", wall},
                 {"participants", participants},
                 {"scene", scene}};
  if (summary) report["summary"] = summary->to_json(wall, participants);
  write_json(results / "run.json", report);
  seg.remove();
  write_scene_xdmf(results);

  if (failure) {
    spdlog::error("run failed: {}", *failure);
    spdlog::error("how the participants ended:\n{}", ending);
    return 1;
  }
  spdlog::info("completed {} windows in {:.2f} s wall; results in {}", windows_done, wall,
               results.string());
  if (summary)
    for (const std::string& line : summary->lines(wall, participants)) spdlog::info("{}", line);
  return 0;
}

}  // namespace blast::coupler
