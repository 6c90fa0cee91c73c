#include "coupler/run.hpp"

#include "common/coupling/segment.hpp"
#include "common/coupling/time_windows.hpp"
#include "common/io/xdmf.hpp"
#include "common/version.hpp"
#include "coupler/child_process.hpp"
#include "coupler/histories.hpp"
#include "coupler/implicit.hpp"
#include "coupler/participants.hpp"
#include "coupler/restart.hpp"
#include "coupler/results_lock.hpp"
#include "coupler/schedule.hpp"
#include "coupler/summary.hpp"
#include "coupler/supervisor.hpp"
#include "coupler/window_control.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <optional>

#include <unistd.h>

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

/// The stages of one window (docs/DESIGN.md §3): serial-explicit runs the participants one
/// after the other in their order (each later one sees the earlier ones' window-end values);
/// parallel-explicit runs all at once on window-start data.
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
                                       const fs::path& resolved_scene, std::uint64_t scene_hash) {
  const json& g = scene.at("grid");
  coupling::SegmentLayout layout;
  layout.grid.nx = g.at("cells")[0].get<std::int64_t>();
  layout.grid.ny = g.at("cells")[1].get<std::int64_t>();
  layout.grid.x0 = g.at("origin")[0].get<double>();
  layout.grid.y0 = g.at("origin")[1].get<double>();
  layout.grid.a = g.at("cell_size").get<double>();
  layout.grid.thickness = g.at("thickness").get<double>();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    layout.participants.push_back(ps[i].name);
    for (const std::string& field : ps[i].writes)
      layout.fields.push_back({field, static_cast<std::uint32_t>(i), layout.grid.node_count()});
  }
  layout.start_time = scene.at("scene").at("start_time").get<double>();
  layout.end_time = scene.at("scene").at("end_time").get<double>();
  layout.timeout_seconds = scene.at("coupling").at("timeout").get<double>();
  layout.scene_file = fs::absolute(resolved_scene).string();
  layout.scene_hash = scene_hash;
  return layout;
}

/// Writes `j` to `file` atomically (a temporary file renamed over it, so a reader sees the
/// old or the new text, never a part); throws naming the file if any byte did not reach it.
/// Returns the text written.
std::string write_json(const fs::path& file, const json& j) {
  const fs::path tmp = file.string() + ".tmp";
  const std::string text = j.dump(2) + "\n";
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.close();
    if (!out)
      throw std::runtime_error(
          fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(errno)));
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot write '{}': {}", file.string(), ec.message()));
  return text;
}

/// The scalars participant i declared: their count, checked (a participant is not trusted).
std::uint32_t declared_scalars(const coupling::Segment& seg, std::uint32_t i) {
  const auto& cb = seg.control(i);
  if (cb.n_scalars > coupling::kMaxScalars)
    throw RunFailed(fmt::format("participant '{}' declared {} scalars, at most {} fit: the run "
                                "is stopped",
                                coupling::text_of(cb.name), cb.n_scalars, coupling::kMaxScalars));
  for (std::uint32_t s = 0; s < cb.n_scalars; ++s) {
    if (cb.scalar_roles[s] >= coupling::kScalarRoleCount)
      throw RunFailed(fmt::format("participant '{}' declared scalar {} with unknown role {}",
                                  coupling::text_of(cb.name), s, cb.scalar_roles[s]));
    if (!(std::isfinite(cb.scalar_targets[s]) && cb.scalar_targets[s] >= 0.0))
      throw RunFailed(fmt::format("participant '{}' declared scalar {} with target {}: the run "
                                  "is stopped",
                                  coupling::text_of(cb.name), s, cb.scalar_targets[s]));
  }
  return cb.n_scalars;
}

/// Columns of histories.csv: time, window, (implicit: the window's iterations; adaptive
/// windows: the window's length and estimate), then each participant's scalars and step counts.
std::vector<Column> history_columns(const coupling::Segment& seg, bool implicit, bool adaptive) {
  std::vector<Column> cols{{"time"}, {"window"}};
  if (implicit) cols.push_back({"coupling.iterations"});
  if (adaptive) {
    cols.push_back({"coupling.window"});
    cols.push_back({"coupling.estimate"});
  }
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    const std::string name = coupling::text_of(cb.name);
    for (std::uint32_t s = 0; s < declared_scalars(seg, i); ++s)
      cols.push_back({fmt::format("{}.{}", name, coupling::text_of(cb.scalar_names[s])),
                      static_cast<coupling::ScalarRole>(cb.scalar_roles[s]),
                      cb.scalar_targets[s]});
    cols.push_back({name + ".steps"});
    cols.push_back({name + ".min_step"});
  }
  return cols;
}

std::vector<std::string> names_of(const std::vector<Column>& cols) {
  std::vector<std::string> names;
  for (const Column& c : cols) names.push_back(c.name);
  return names;
}

/// The row for the window just completed (iterations < 0: not implicit; `coupling`: the
/// adaptive windows' columns, empty otherwise); throws RunFailed on a non-finite scalar.
std::vector<double> history_row(const coupling::Segment& seg, double t, std::uint64_t window,
                                double iterations, const std::vector<double>& coupling) {
  std::vector<double> row{t, static_cast<double>(window)};
  if (iterations >= 0) row.push_back(iterations);
  row.insert(row.end(), coupling.begin(), coupling.end());
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    for (std::uint32_t s = 0; s < declared_scalars(seg, i); ++s) {
      const double v = cb.scalar_values[s];
      if (!std::isfinite(v))
        throw RunFailed(fmt::format(
            "participant '{}' published {}.{} = {} at t = {:.6e} s (window {}): the run is "
            "stopped",
            coupling::text_of(cb.name), coupling::text_of(cb.name),
            coupling::text_of(cb.scalar_names[s]), v, t, window));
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
    spdlog::info("t = {:.4e} s of {:.4e} s | window {}{} ({:.1f} %) | wall {:.1f} s | ETA {:.1f} s",
                 t, t1_, done, windows_ ? fmt::format("/{}", windows_) : std::string(),
                 100.0 * fraction, wall, eta);
  }

 private:
  double interval_;
  bool quiet_;
  double t0_, t1_;
  std::uint64_t windows_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

/// Where a participant was when the report was made: its state, window, simulated time
/// and sub-steps in that window (what an interrupted run's report needs).
json position_of(const coupling::ControlBlock& cb) {
  return {{"state", cb.state.load()},
          {"window", cb.window_index},
          {"time", cb.sim_time.load()},
          {"substeps_in_window", cb.substeps_so_far.load()},
          {"last_substep", cb.last_substep.load()}};
}

json participant_report(const coupling::Segment& seg, const std::vector<ChildProcess>& children,
                        const std::vector<ParticipantSpec>& specs) {
  json out = json::object();
  for (std::size_t i = 0; i < children.size(); ++i) {
    const auto& cb = seg.control(i);
    out[specs[i].name] = {{"executable", specs[i].executable.string()},
                          {"pid", children[i].pid()},
                          {"log", children[i].log().string()},
                          {"exit", children[i].describe_exit()},
                          {"compute_seconds", cb.compute_seconds},
                          {"steps", cb.steps_total},
                          {"position", position_of(cb)}};
  }
  return out;
}

/// The field files the participants declared at initialisation, as paths in `results`.
std::vector<fs::path> declared_field_files(const coupling::Segment& seg, const fs::path& results) {
  std::vector<fs::path> files;
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    const std::uint32_t n = std::min<std::uint32_t>(cb.n_field_files, coupling::kMaxFieldFiles);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::string name = coupling::text_of(cb.field_files[k]);
      if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
        continue;  // the participant library refuses these; a forged one is skipped
      files.push_back(results / name);
    }
  }
  return files;
}

/// scene.xdmf over the field files the participants declared (none written: no file).
void write_scene_xdmf(const fs::path& results, const std::vector<fs::path>& files) {
  if (std::ranges::none_of(files, [](const fs::path& f) { return fs::exists(f); })) return;
  try {
    const std::size_t steps = io::write_xdmf(results / "scene.xdmf", files);
    spdlog::info("wrote {} ({} output times): open it in ParaView",
                 (results / "scene.xdmf").string(), steps);
  } catch (const std::exception& e) {
    spdlog::error("cannot write scene.xdmf: {}", e.what());
  }
}

/// Phase 2: the results folder, locked for this run, with the resolved scene the
/// participants read (its hash goes into the segment) and a run.json that says "running"
/// until the run's own report replaces it (a killed run never shows an older run's report).
fs::path prepare_results(const json& scene, const RunOptions& options, ResultsLock& lock,
                         const std::string& started, std::uint64_t& scene_hash) {
  const fs::path results = options.results.empty() ? results_folder(scene) : options.results;
  fs::create_directories(results / "logs");
  lock = ResultsLock::acquire(results);
  scene_hash = coupling::fnv1a64(write_json(results / "scene.resolved.json", scene));
  write_json(results / "run.json", {{"blastsim", {{"version", kVersion}, {"git", kGitDescribe}}},
                                    {"started", started},
                                    {"status", "running"},
                                    {"coupler_pid", ::getpid()},
                                    {"scene", scene}});
  return results;
}

/// On-disk restart in this run (coupler/restart.hpp).
struct RestartPlan {
  bool enabled = false;  ///< coupling.restart.enabled
  fs::path results;
  std::uint64_t scene_hash = 0;
  std::optional<restart::Latest> resume;  ///< a resumed run: the set it resumes from

  json restarted_from() const {
    if (!resume) return nullptr;
    return {{"window", resume->state.window}, {"time", resume->state.time},
            {"set", resume->set.string()}};
  }
};

/// Phase 2 of a resumed run (coupler --restart): the results folder as the killed run left
/// it, locked; its scene.resolved.json is kept byte for byte (its hash is the set's) and
/// run.json says "running" with where it resumes.
void prepare_resume(const RunOptions& options, ResultsLock& lock, const std::string& started,
                    const json& scene, RestartPlan& plan) {
  plan.results = options.results;
  const fs::path& results = plan.results;
  fs::create_directories(results / "logs");
  lock = ResultsLock::acquire(results);
  // The killed run's logs stay beside the new ones.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(results / "logs", ec))
    if (entry.path().extension() == ".log")
      fs::rename(entry.path(), entry.path().string() + ".before-restart", ec);
  std::ifstream in(results / "scene.resolved.json", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  plan.scene_hash = coupling::fnv1a64(bytes);
  plan.resume = restart::read_latest(results, plan.scene_hash);
  const json& sc = scene.at("scene");
  const coupling::TimeWindows w(sc.at("start_time").get<double>(), sc.at("end_time").get<double>(),
                                scene.at("coupling").at("window").get<double>());
  const restart::CouplerState& st = plan.resume->state;
  const bool adaptive = scene.at("coupling").value("window_control", std::string()) == "adaptive";
  if (adaptive ? !(st.window > 0 && st.time > sc.at("start_time").get<double>() &&
                   st.time < sc.at("end_time").get<double>())
               : (st.window == 0 || st.window >= w.count() || w.begin(st.window) != st.time))
    throw std::runtime_error(fmt::format(
        "restart set '{}' resumes at window {} (t = {:.17g} s), which is not a window start of "
        "this scene's {} windows",
        plan.resume->set.string(), st.window, st.time, w.count()));
  write_json(results / "run.json", {{"blastsim", {{"version", kVersion}, {"git", kGitDescribe}}},
                                    {"started", started},
                                    {"status", "running"},
                                    {"coupler_pid", ::getpid()},
                                    {"restarted_from", plan.restarted_from()},
                                    {"scene", scene}});
  spdlog::info("resuming from restart set {} at window {} (t = {:.6e} s)",
               plan.resume->set.string(), st.window, st.time);
  const json& cp = scene.at("coupling");
  if (cp.at("scheme") == "implicit" && cp.at("implicit").at("accelerator") == "iqn-ils" &&
      cp.at("implicit").at("reuse_windows").get<int>() > 0)
    spdlog::warn("coupling.implicit.accelerator iqn-ils reuses the columns of earlier windows, "
                 "which a restart set does not hold: the resumed run converges to the same "
                 "tolerance, not to the same bits (docs/COUPLING.md, \"Restart\")");
}

/// Phase 3: a fresh segment; stale ones of dead runs are removed first.
coupling::Segment create_segment(const json& scene, const std::vector<ParticipantSpec>& specs,
                                 const fs::path& resolved, const RestartPlan& plan) {
  for (const auto& name : coupling::Segment::remove_stale())
    spdlog::warn("removed stale coupling segment /dev/shm/{} of a run that died", name);
  coupling::SegmentLayout layout = segment_layout(scene, specs, resolved, plan.scene_hash);
  if (plan.resume) {
    layout.restart_set = fs::absolute(plan.resume->set).string();
    layout.restart_time = plan.resume->state.time;
  }
  coupling::Segment seg = coupling::Segment::create(layout);
  spdlog::info("coupling segment /dev/shm/{} ({} bytes)", seg.name(), seg.header().total_bytes);
  return seg;
}

/// Phase 4: one process per participant, its output in logs/<name>.log.
std::vector<ChildProcess> start_participants(const std::vector<ParticipantSpec>& specs,
                                             const coupling::Segment& seg,
                                             const fs::path& results, const json& scene) {
  std::vector<ChildProcess> children;
  // serial-explicit and implicit: one participant computes at a time, each may use every
  // core; parallel-explicit: all at once, the cores shared (docs/SOLID.md, "Threads").
  const bool together = scene.at("coupling").at("scheme").get<std::string>() == "parallel-explicit";
  for (const auto& s : specs) {
    const unsigned threads = participant_threads(scene.at(s.name).at("threads").get<unsigned>(),
                                                 together ? specs.size() : 1);
    children.push_back(ChildProcess::spawn(s.name, s.executable,
                                           command_line(s, seg.name(), results / "scene.resolved.json"),
                                           results / "logs" / (s.name + ".log"),
                                           {"OMP_NUM_THREADS=" + std::to_string(threads)}));
    spdlog::info("started participant '{}' (pid {}): {}", s.name, children.back().pid(),
                 s.executable.string());
  }
  return children;
}

/// What the supervised part of a run ended with.
struct Outcome {
  std::uint64_t windows_done = 0;
  std::uint64_t windows_planned = 0;
  std::optional<std::string> failure;
  int signal = 0;  ///< the signal that interrupted the run; 0: none
  std::optional<std::uint64_t> window;  ///< the last window started
  Clock::time_point window_started;
  std::optional<RunSummary> summary;
  std::optional<IterationTotals> iterations;  ///< implicit coupling only
  std::optional<WindowSequence> windows;      ///< the run's windows, once planned
  json restarted_from;  ///< a resumed run: the set's window, time and folder; null otherwise
};

/// The window loop's settings, read once from the resolved scene.
struct WindowPlan {
  std::string scheme;
  double start, end, output_every, history_every, progress_interval;
  coupling::acceleration::Settings implicit;
  bool is_implicit() const { return scheme == "implicit"; }

  static WindowPlan of(const json& scene) {
    const json& sc = scene.at("scene");
    const json& cp = scene.at("coupling");
    const double t0 = sc.at("start_time").get<double>();
    return {cp.at("scheme").get<std::string>(), t0, sc.at("end_time").get<double>(),
            sc.at("output").at("every").get<double>(),
            sc.at("output").at("history_every").get<double>(),
            sc.at("progress_interval").get<double>(), implicit_settings(cp)};
  }
};

/// One window of an explicit scheme, stage by stage (`flags`: the restart and checkpoint
/// bits of this attempt; `attempt`: the repeats of the window so far, docs/COUPLING.md §15).
void run_explicit_window(const std::vector<std::vector<std::size_t>>& stages, Supervisor& sup,
                         std::uint64_t k, double t0, double t1, bool output, std::uint32_t flags,
                         std::uint32_t attempt) {
  for (std::size_t st = 0; st < stages.size(); ++st) {
    const std::uint32_t f = flags | (output ? coupling::kWriteOutput : 0u) |
                            (st > 0 ? coupling::kEndDataReady : 0u);
    for (std::size_t i : stages[st]) sup.command(i, Command::Advance, k, t0, t1, f, attempt);
    sup.wait_for(stages[st], ParticipantState::WindowDone, k);
  }
}

/// Restart sets during the windows (coupler/restart.hpp): asked for at the window after
/// each output time, committed once every participant wrote its state in that window.
class RestartSets {
 public:
  RestartSets(const RestartPlan& plan, const coupling::Segment& seg, const HistoryWriter& histories,
              const Outcome& outcome, const WindowSequence& windows)
      : plan_(plan), seg_(seg), histories_(histories), outcome_(outcome), windows_(windows) {
    on_ = plan.enabled && can_restart();
  }

  /// Before window k: the ActionFlag bits that ask for a set (0: none this window).
  std::uint32_t begin(std::uint64_t k, double t0) {
    set_.reset();
    const bool due = on_ && after_output_;
    after_output_ = false;
    if (!due) return 0;
    restart::CouplerState st{k, t0, plan_.scene_hash, histories_.rows(), histories_.bytes(),
                             outcome_.summary->state(), nullptr, windows_.state()};
    if (outcome_.iterations)
      st.iterations = {{"windows", outcome_.iterations->windows},
                       {"iterations", outcome_.iterations->iterations},
                       {"max_in_window", outcome_.iterations->max_in_window},
                       {"not_converged", outcome_.iterations->not_converged}};
    set_ = restart::begin_set(plan_.results, seg_, st);
    coupling::copy_text(seg_.header().restart_set, fs::absolute(*set_).string());
    return coupling::kWriteRestart;
  }

  /// After window k (`output`: it ended at an output time).
  void end(std::uint64_t k, bool output) {
    after_output_ = output;
    if (!set_) return;
    const std::string missing = restart::missing_states(seg_, *set_, k);
    if (missing.empty()) {
      restart::commit_set(plan_.results, *set_);
    } else {
      spdlog::warn("restart set {} is incomplete and not used: {}", set_->string(), missing);
    }
  }

 private:
  bool can_restart() const {
    for (std::uint32_t i = 0; i < seg_.header().n_participants; ++i)
      if (seg_.control(i).restart_capable != 1) {
        spdlog::warn("participant '{}' cannot write restart states (it declares no restart "
                     "support): this run writes no restart sets (coupling.restart.enabled)",
                     coupling::text_of(seg_.control(i).name));
        return false;
      }
    return true;
  }

  const RestartPlan& plan_;
  const coupling::Segment& seg_;
  const HistoryWriter& histories_;
  const Outcome& outcome_;
  const WindowSequence& windows_;
  bool on_ = false;
  bool after_output_ = false;
  std::optional<fs::path> set_;
};

/// Phase 6: every window (explicit: stage by stage; implicit: iterated until it converges,
/// coupler/implicit.hpp); a history row at the history times; restart sets after the outputs.
void run_windows(const WindowPlan& plan, WindowSequence& w, Supervisor& sup,
                 const coupling::Segment& seg, std::size_t n, HistoryWriter& histories,
                 Outcome& outcome, bool quiet, const RestartPlan& restarts) {
  Progress progress(plan.progress_interval, quiet, plan.start, plan.end, w.planned());
  const auto stages = window_stages(plan.scheme, n);
  std::optional<ImplicitWindows> implicit;
  if (plan.is_implicit()) implicit.emplace(plan.implicit, seg);
  if (implicit && outcome.iterations) implicit->restore(*outcome.iterations);
  RestartSets sets(restarts, seg, histories, outcome, w);
  // A window longer than progress_interval: where each participant is (issue 14: a step
  // that collapsed shows as a tiny last sub-step instead of silence).
  auto last_line = Clock::now();
  sup.on_slice([&] {
    if (quiet || seconds_since(outcome.window_started) < plan.progress_interval ||
        seconds_since(last_line) < plan.progress_interval)
      return;
    last_line = Clock::now();
    for (std::size_t i = 0; i < n; ++i)
      spdlog::info("  window {} for {:.1f} s: '{}' {}", *outcome.window,
                   seconds_since(outcome.window_started), coupling::text_of(seg.control(i).name),
                   sup.position(i));
  });
  struct Unset { Supervisor& s; ~Unset() { s.on_slice({}); } } unset{sup};  // it captures this frame
  while (w.more()) {
    const std::uint64_t k = w.index();
    const double t0 = w.begin();
    outcome.window = k;
    outcome.window_started = Clock::now();
    const std::uint32_t restart_flags = sets.begin(k, t0);
    double iterations = -1.0;
    double t1 = w.end();
    bool last = w.last(), output = false;
    // An attempt refused by the adaptive windows is run again, shorter, from the
    // participants' checkpoints of the window start (docs/COUPLING.md §15).
    for (bool accepted = false; !accepted;) {
      t1 = w.end();
      last = w.last();
      output = (plan.output_every > 0 && passes_event(t0, t1, plan.start, plan.output_every)) || last;
      if (implicit) {
        iterations = implicit->run(sup, k, t0, t1, output, restart_flags);
        outcome.iterations = implicit->totals();
      } else {
        const std::uint32_t flags = w.attempt() > 0 ? coupling::kReadCheckpoint
                                    : restart_flags | (w.checkpoint() ? coupling::kWriteCheckpoint : 0u);
        run_explicit_window(stages, sup, k, t0, t1, output, flags, w.attempt());
      }
      accepted = w.completed(seg);  // the estimate it measured is in this window's row
    }
    outcome.windows_done = k + 1;  // w is the next window
    {  // every window's row (a non-finite scalar stops the run here); histories.csv's at its times
      const std::vector<double> coupling_columns =
          w.adaptive() ? std::vector<double>{t1 - t0, w.last_estimate()} : std::vector<double>{};
      const std::vector<double> row = history_row(seg, t1, k, iterations, coupling_columns);
      outcome.summary->window_end(row);
      if (last || passes_event(t0, t1, plan.start, plan.history_every)) {
        histories.row(row);
        outcome.summary->observe(row);
      }
    }
    sets.end(k, output && !last);
    progress.update(t1, outcome.windows_done, last);
  }
}

/// A resumed run, after the handshake: the segment's fields and scalars and the summary's
/// and the implicit totals' accumulators as the set holds them.
void resume_from_set(const RestartPlan& plan, const coupling::Segment& seg, Outcome& outcome) {
  const restart::Latest& r = *plan.resume;
  restart::restore_interface(seg, r.set, plan.scene_hash, r.state.window);
  try {
    outcome.summary->restore(r.state.summary);
    if (!r.state.iterations.is_null()) {
      const json& it = r.state.iterations;
      outcome.iterations = IterationTotals{it.at("windows").get<std::uint64_t>(),
                                           it.at("iterations").get<std::uint64_t>(),
                                           it.at("max_in_window").get<std::uint32_t>(),
                                           it.at("not_converged").get<std::uint64_t>()};
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("restart set file '{}' is refused: {}",
                                         (r.set / "coupler.json").string(), e.what()));
  }
}

/// Phases 5-7: handshake, windows, finish. Failures end up in outcome.failure.
Outcome supervise(const json& scene, const RunOptions& options, const coupling::Segment& seg,
                  Supervisor& sup, std::size_t n, const fs::path& results,
                  const RestartPlan& restarts, bool checkpoints) {
  Outcome outcome;
  outcome.restarted_from = restarts.restarted_from();
  std::vector<std::size_t> everyone;
  for (std::size_t i = 0; i < n; ++i) everyone.push_back(i);
  try {
    const WindowPlan plan = WindowPlan::of(scene);
    WindowSequence& windows = outcome.windows.emplace(scene);
    outcome.windows_planned = windows.planned();
    // 5. Handshake: every participant declares its fields, scalars and field files.
    sup.wait_for(everyone, ParticipantState::Initialized);
    windows.attach(seg, checkpoints);
    const std::vector<Column> columns = history_columns(seg, plan.is_implicit(), windows.adaptive());
    std::optional<HistoryWriter> histories;
    Targets targets = Targets::of(scene);
    for (std::size_t i = 0; i < n; ++i) targets.run_order.push_back(coupling::text_of(seg.control(i).name));
    outcome.summary.emplace(columns, std::move(targets));
    if (restarts.resume) {
      histories.emplace(results / "histories.csv", names_of(columns),
                        restarts.resume->state.history_rows, restarts.resume->state.history_bytes);
      resume_from_set(restarts, seg, outcome);
      try {
        windows.resume(restarts.resume->state.window, restarts.resume->state.time,
                       restarts.resume->state.windows);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("restart set file '{}' is refused: {}",
                                             (restarts.resume->set / "coupler.json").string(),
                                             e.what()));
      }
    } else {
      histories.emplace(results / "histories.csv", names_of(columns));
    }
    // 6. The windows.
    run_windows(plan, windows, sup, seg, n, *histories, outcome, options.quiet, restarts);
    // 7. Finish: every participant leaves its loop and exits 0.
    for (std::size_t i : everyone) sup.command(i, Command::Finish);
    sup.wait_for(everyone, ParticipantState::Finalized);
    sup.wait_all_exited(std::chrono::seconds(10));
  } catch (const Interrupted& e) {
    outcome.failure = e.what();
    outcome.signal = e.signal;
  } catch (const RunFailed& e) {
    outcome.failure = e.what();
  } catch (const std::exception& e) {
    outcome.failure = fmt::format("coupler error: {}", e.what());
  }
  return outcome;
}

/// run.json's "interrupted": the signal, the last window started, the wall time spent in
/// it and where each participant was.
json interruption(const Outcome& outcome, const json& participants) {
  const char* abbrev = sigabbrev_np(outcome.signal);
  json where = json::object();
  for (const auto& [name, p] : participants.items()) where[name] = p.at("position");
  json out = {{"signal", fmt::format("SIG{}", abbrev ? abbrev : "?")},
              {"signal_number", outcome.signal},
              {"participants", where}};
  if (outcome.window) {
    out["window"] = *outcome.window;
    out["window_wall_seconds"] = seconds_since(outcome.window_started);
  }
  return out;
}

/// Phase 8: run.json (the resolved scene, versions, wall times, counts), scene.xdmf, and the
/// last lines of the log, the verdict on the targets last. Returns the exit code
/// (`fail_on_missed_target`: kExitMissedTarget for a completed run that misses a target).
void log_summary(const Outcome& outcome, double wall, const json& participants);

int report(const json& scene, const std::string& started, double wall, const Outcome& outcome,
           const json& participants, const std::string& segment, const fs::path& results,
           const std::vector<fs::path>& field_files, bool fail_on_missed_target) {
  json run = {{"blastsim", {{"version", kVersion}, {"git", kGitDescribe}}},
              {"started", started},
              {"status", outcome.signal ? "interrupted" : outcome.failure ? "failed" : "completed"},
              {"message", outcome.failure.value_or("")},
              {"coupler_pid", ::getpid()},
              {"segment", segment},
              {"scheme", scene.at("coupling").at("scheme")},
              {"windows", {{"planned", outcome.windows_planned}, {"completed", outcome.windows_done}}},
              {"wall_seconds", wall},
              {"participants", participants},
              {"scene", scene}};
  if (outcome.summary) run["summary"] = outcome.summary->to_json(wall, participants);
  if (outcome.windows && outcome.windows->adaptive()) {
    const json windows = outcome.windows->summary();
    run["windows"]["adaptive"] = windows;
    run["windows"]["planned"] = nullptr;  // not known before the run
    if (run.contains("summary")) run["summary"]["windows"] = windows;
  }
  if (outcome.signal) run["interrupted"] = interruption(outcome, participants);
  if (!outcome.restarted_from.is_null()) run["restarted_from"] = outcome.restarted_from;
  if (outcome.iterations) {
    const json totals = outcome.iterations->to_json(
        scene.at("coupling").at("implicit").at("accelerator").get<std::string>());
    run["implicit"] = totals;
    if (run.contains("summary")) run["summary"]["implicit"] = totals;
  }
  write_json(results / "run.json", run);
  write_scene_xdmf(results, field_files);
  // Interrupted: 128 + the signal, as a shell reports a process the signal ended.
  if (outcome.signal) return 128 + outcome.signal;
  if (outcome.failure) return 1;
  spdlog::info("completed {} windows in {:.2f} s wall; results in {}", outcome.windows_done, wall,
               results.string());
  log_summary(outcome, wall, participants);
  // The verdict on the targets is the last line (docs/COUPLING.md §6).
  if (!outcome.summary) return 0;
  const bool missed = outcome.summary->missed();
  if (missed)
    spdlog::warn("{}", outcome.summary->verdict());
  else
    spdlog::info("{}", outcome.summary->verdict());
  return missed && fail_on_missed_target ? kExitMissedTarget : 0;
}

/// The completed run's summary lines (before the verdict on the targets).
void log_summary(const Outcome& outcome, double wall, const json& participants) {
  if (outcome.summary)
    for (const std::string& line : outcome.summary->lines(wall, participants))
      spdlog::info("{}", line);
  if (outcome.windows) {
    for (const std::string& line : outcome.windows->lines()) {
      if (line.starts_with("warning: "))
        spdlog::warn("{}", line.substr(9));
      else
        spdlog::info("{}", line);
    }
  }
  if (outcome.iterations)
    spdlog::info("implicit coupling: {} iterations in {} windows (mean {:.2f}, at most {}); {} "
                 "windows not converged",
                 outcome.iterations->iterations, outcome.iterations->windows,
                 outcome.iterations->windows
                     ? static_cast<double>(outcome.iterations->iterations) /
                           static_cast<double>(outcome.iterations->windows)
                     : 0.0,
                 outcome.iterations->max_in_window, outcome.iterations->not_converged);
}

}  // namespace

json resumed_scene(const fs::path& results) {
  const fs::path file = results / "scene.resolved.json";
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error(fmt::format(
        "cannot read '{}': {} (coupler --restart takes the results folder of a run)", file.string(),
        std::strerror(errno)));
  try {
    json scene = json::parse(in);
    (void)scene.at("coupling").at("restart").at("enabled").get<bool>();
    return scene;
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("'{}' is not a resolved scene of this coupler: {}", file.string(), e.what()));
  }
}

fs::path results_folder(const json& scene) {
  const std::string folder = scene.at("scene").at("output").at("folder").get<std::string>();
  return folder.empty() ? fs::path("results") / scene.at("scene").at("name").get<std::string>()
                        : fs::path(folder);
}

int run_scene(const json& scene, const RunOptions& options) {
  const auto wall_start = Clock::now();
  const std::string started = now_iso8601();
  // 1. The participants the scene names (checks executables before anything starts).
  const std::vector<ParticipantSpec> specs = participants_of(scene, options.coupler_dir);
  check_checkpoints(scene, specs);
  // 2.-4. Results folder, segment, processes.
  ResultsLock lock;
  RestartPlan restarts;
  restarts.enabled = scene.at("coupling").at("restart").at("enabled").get<bool>();
  if (options.restart)
    prepare_resume(options, lock, started, scene, restarts);
  else
    restarts.results = prepare_results(scene, options, lock, started, restarts.scene_hash);
  const fs::path& results = restarts.results;
  coupling::Segment seg = create_segment(scene, specs, results / "scene.resolved.json", restarts);
  std::vector<ChildProcess> children = start_participants(specs, seg, results, scene);
  const json& cp = scene.at("coupling");
  Supervisor sup(seg, children, cp.at("timeout").get<double>(),
                 cp.at("startup_timeout").get<double>());
  // 5.-7. Handshake, windows, finish; on failure every process is stopped.
  const bool checkpoints =
      std::ranges::all_of(specs, [](const ParticipantSpec& p) { return p.checkpoint; });
  const Outcome outcome =
      supervise(scene, options, seg, sup, children.size(), results, restarts, checkpoints);
  std::string ending;
  if (outcome.failure) ending = sup.abort(*outcome.failure, std::chrono::milliseconds(1000));
  // 8. Report; the segment goes, whatever happened.
  const json participants = participant_report(seg, children, specs);
  const std::vector<fs::path> field_files = declared_field_files(seg, results);
  seg.remove();
  const int code = report(scene, started, seconds_since(wall_start), outcome, participants,
                          seg.name(), results, field_files, options.fail_on_missed_target);
  if (outcome.failure) {
    spdlog::error("run failed: {}", *outcome.failure);
    spdlog::error("how the participants ended:\n{}", ending);
  }
  return code;
}

}  // namespace blast::coupler
