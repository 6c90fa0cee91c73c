#include "common/coupling/participant.hpp"

#include "common/coupling/time_windows.hpp"
#include "common/coupling/wait.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>

#include <unistd.h>

namespace blast::coupling {
namespace {

using Clock = std::chrono::steady_clock;

std::string argument(int argc, const char* const* argv, std::string_view option) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == option && i + 1 < argc) return argv[i + 1];
    if (arg.size() > option.size() && arg.substr(0, option.size()) == option &&
        arg[option.size()] == '=')
      return std::string(arg.substr(option.size() + 1));
  }
  throw ProtocolError(fmt::format(
      "missing command-line option {} NAME: participants are started by the coupler "
      "(run `coupler SCENE.json`), not by hand",
      option));
}

}  // namespace

struct Participant::Impl {
  Segment seg;
  int me = -1;
  std::string role;
  bool initialized = false;
  bool finalized = false;
  bool ongoing = false;
  WindowClock clock;
  std::uint64_t window = 0;
  std::uint32_t iteration = 0;  ///< implicit coupling: the iteration of `window`, from 0
  std::uint32_t flags = 0;
  bool output_due = false;  ///< the window advance() just completed is an output time
  /// Implicit coupling: whether the participant asked requiresWritingCheckpoint() /
  /// requiresReadingCheckpoint() since the command that set the flag (checked at the first
  /// advance() of the window: a participant that never asks cannot have saved or restored).
  mutable bool asked_write = false, asked_read = false;
  /// On-disk restart: restartWritten() came in the current window; isRestart() was asked.
  bool restart_done = false;
  mutable bool asked_is_restart = false;
  bool checked_resume = false;  ///< the resumed run's first advance() was checked
  std::vector<std::string> scalar_names;
  /// The fields this participant declared it writes, and whether writeData() handed out
  /// each one's slot in the current window (a field left alone keeps its values).
  std::vector<std::size_t> written_fields;
  std::vector<bool> touched;
  std::uint64_t steps_total = 0;
  double compute_seconds = 0.0;
  Clock::time_point compute_since = Clock::now();

  Impl(const std::string& segment, const std::string& r, const LayoutExpectation& expect)
      : seg(Segment::attach(segment, expect)), role(r) {
    me = seg.find_participant(role);
    if (me < 0)
      throw ProtocolError(fmt::format("segment '{}' has no participant named '{}'", segment, role));
    // A full disk or RLIMIT_FSIZE must make a write fail with EFBIG (reported by the solver,
    // naming its file), not kill the process with SIGXFSZ mid-write.
    std::signal(SIGXFSZ, SIG_IGN);
    check_scene_file();
    cb().pid = ::getpid();
    cb().progress.fetch_add(1);
    cb().state = static_cast<std::uint32_t>(ParticipantState::Attached);
    beat();
  }

  /// The scene file must be byte for byte the one the coupler resolved for this run.
  void check_scene_file() const {
    const std::uint64_t want = header().scene_hash;
    if (want == 0) return;
    const std::string file = text_of(header().scene_file);
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof())
      fail(fmt::format("cannot read the run's scene file '{}'", file));
    if (fnv1a64(bytes) != want)
      fail(fmt::format(
          "the scene file '{}' is not the one the coupler resolved for this run (its contents "
          "changed after the coupler wrote it): is another run writing the same results folder?",
          file));
  }

  SegmentHeader& header() const { return seg.header(); }
  ControlBlock& cb() const { return seg.control(static_cast<std::size_t>(me)); }
  void beat() { cb().heartbeat.fetch_add(1, std::memory_order_relaxed); }

  /// A misuse of the library: its message goes into the control block before it is thrown,
  /// so that the coupler's headline says what went wrong even if the participant exits
  /// without abort() (the first error is kept; abort() may replace it).
  [[noreturn]] void fail(const std::string& what) const {
    ControlBlock& c = cb();
    if (c.message[0] == '\0') copy_text(c.message, "protocol error: " + what);
    throw ProtocolError(what);
  }

  /// Where the participant is inside its window, for the coupler's progress line and
  /// run.json; and, when its simulated time moved, proof of progress (coupler/supervisor.cpp).
  void record_position(double before, double dt) {
    ControlBlock& c = cb();
    const double now = clock.time();
    c.sim_time = now;
    c.substeps_so_far = clock.steps();
    c.last_substep = dt;
    if (now != before) c.progress.fetch_add(1);
  }
  void set_state(ParticipantState s) { cb().state = static_cast<std::uint32_t>(s); }

  int field_index(std::string_view name) const {
    const int f = seg.find_field(name);
    if (f < 0) fail(fmt::format("this run exchanges no field named '{}'", name));
    return f;
  }
  std::span<const double> partner_slot(std::string_view name, int which) const {
    const int f = field_index(name);
    if (seg.field(static_cast<std::size_t>(f)).writer == static_cast<std::uint32_t>(me))
      fail(fmt::format("participant '{}' reads field '{}', which it writes itself",
                                      role, name));
    return seg.slot(static_cast<std::size_t>(f), static_cast<int>((window + which) % 2));
  }

  /// Throws if the run cannot go on: someone aborted, or the coupler is gone or hung.
  void check_run(std::uint64_t& coupler_beat, Clock::time_point& coupler_seen) {
    beat();
    const SegmentHeader& h = header();
    if (h.abort_flag.load() != 0) throw Aborted(fmt::format("run aborted: {}", text_of(h.abort_message)));
    if (!process_alive(h.creator_pid)) {
      // Nobody else will remove it: leave nothing behind in /dev/shm; but only a segment
      // named as the coupler names them, never any file the participant was pointed at.
      const bool ours = seg.name().rfind(Segment::prefix(), 0) == 0 &&
                        seg.name().find(fmt::format("{}-", h.creator_pid)) != std::string::npos;
      if (ours) seg.remove();
      throw Aborted(fmt::format("the coupler (pid {}) is gone{}", h.creator_pid,
                                ours ? fmt::format("; removed segment '{}'", seg.name()) : ""));
    }
    const std::uint64_t b = h.coupler_heartbeat.load();
    const auto now = Clock::now();
    if (b != coupler_beat) {
      coupler_beat = b;
      coupler_seen = now;
    } else if (std::chrono::duration<double>(now - coupler_seen).count() > h.timeout_seconds) {
      throw Aborted(fmt::format("the coupler (pid {}) shows no progress for {} s", h.creator_pid,
                                h.timeout_seconds));
    }
  }

  /// Blocks until the coupler posts a command, then takes it.
  void wait_command() {
    compute_seconds += std::chrono::duration<double>(Clock::now() - compute_since).count();
    std::uint64_t coupler_beat = header().coupler_heartbeat.load();
    auto coupler_seen = Clock::now();
    wait_polling(cb().go, [&] { check_run(coupler_beat, coupler_seen); });
    check_run(coupler_beat, coupler_seen);
    compute_since = Clock::now();
    take_command();
  }

  void take_command() {
    ControlBlock& c = cb();
    switch (static_cast<Command>(c.command)) {
      case Command::Advance:
        window = c.window_index;
        iteration = c.iteration;
        flags = c.flags;
        asked_write = asked_read = false;
        restart_done = false;
        clock.begin(c.window_start, c.window_end);
        c.sim_time = c.window_start;
        c.substeps_so_far = 0;
        ongoing = true;
        set_state(ParticipantState::Running);
        return;
      case Command::Finish:
        ongoing = false;
        return;
      case Command::None:
        break;
    }
    fail(fmt::format("unknown command {} from the coupler", c.command));
  }

  /// A written field whose slot was not asked for in this window keeps the values it had at
  /// the window start (without this the partner would read those of two windows ago: the
  /// slots alternate).
  void carry_unwritten_fields() {
    for (std::size_t k = 0; k < written_fields.size(); ++k) {
      if (!touched[k]) {
        const std::size_t f = written_fields[k];
        const auto from = seg.slot(f, static_cast<int>(window % 2));
        const auto to = seg.slot(f, static_cast<int>((window + 1) % 2));
        std::copy(from.begin(), from.end(), to.begin());
      }
      touched[k] = false;
    }
  }

  /// The checkpoint call order (participant.hpp): before the first sub-step of a window
  /// whose command asks to save or restore, the participant must have asked.
  void check_checkpoint_calls() const {
    if (clock.steps() != 0) return;
    if ((flags & kWriteCheckpoint) && !asked_write)
      fail(fmt::format(
          "window {} is coupled implicitly and needs a checkpoint, but advance() came without "
          "requiresWritingCheckpoint(): ask it before the first advance() of every window and "
          "save the state when it is true (common/coupling/participant.hpp)",
          window));
    if ((flags & kReadCheckpoint) && !asked_read)
      fail(fmt::format(
          "window {} is repeated (implicit coupling, iteration {}), but advance() came without "
          "requiresReadingCheckpoint(): ask it after every advance() and restore the state "
          "saved at the window start when it is true (common/coupling/participant.hpp)",
          window, iteration));
  }

  bool restart_asked() const {
    return ongoing && (flags & kWriteRestart) && clock.steps() == 0;
  }
  bool resumed() const { return header().is_restart == 1; }

  /// The restart call order (participant.hpp): a window that asks for a restart state must
  /// have it written before its first sub-step; a resumed run must have asked isRestart().
  void check_restart_calls() {
    if (clock.steps() != 0) return;
    if ((flags & kWriteRestart) && !restart_done)
      fail(fmt::format(
          "window {}: the coupler asked for a restart state at t = {} s, but advance() came "
          "without restartWritten(): ask requiresWritingRestart() at the top of the loop, write "
          "the state to restartPath() when it is true and call restartWritten() "
          "(common/coupling/participant.hpp)",
          window, clock.time()));
    if (!checked_resume && resumed() && !asked_is_restart)
      fail(fmt::format(
          "window {}: this run resumes from the restart set '{}', but advance() came without "
          "isRestart(): read the state from restartPath() after initialize() "
          "(common/coupling/participant.hpp)",
          window, text_of(header().restart_set)));
    checked_resume = true;
  }

  void publish_window() {
    carry_unwritten_fields();
    ControlBlock& c = cb();
    steps_total += clock.steps();
    c.steps_in_window = clock.steps();
    c.min_step_in_window = clock.min_step();
    c.steps_total = steps_total;
    c.compute_seconds =
        compute_seconds + std::chrono::duration<double>(Clock::now() - compute_since).count();
    set_state(ParticipantState::WindowDone);
    header().wake.post();
  }

  void declare_scalars(const std::vector<Scalar>& scalars) {
    if (scalars.size() > kMaxScalars)
      fail(fmt::format("participant '{}' declares {} scalars, at most {} fit",
                                      role, scalars.size(), kMaxScalars));
    ControlBlock& c = cb();
    scalar_names.clear();
    for (std::size_t i = 0; i < scalars.size(); ++i) {
      const std::string& name = scalars[i].name;
      if (name.empty() || name.size() >= kScalarNameLength)
        fail(fmt::format("scalar name '{}' must have 1 to {} characters", name,
                                        kScalarNameLength - 1));
      if (std::ranges::find(scalar_names, name) != scalar_names.end())
        fail(fmt::format("participant '{}' declares scalar '{}' twice", role, name));
      if (static_cast<std::uint8_t>(scalars[i].role) >= kScalarRoleCount)
        fail(fmt::format("scalar '{}' has an unknown role {}", name,
                                        static_cast<int>(scalars[i].role)));
      const double target = scalars[i].target;
      if (!(std::isfinite(target) && target >= 0.0) ||
          (target > 0.0 && scalars[i].role != ScalarRole::BalanceError))
        fail(fmt::format("scalar '{}' has target {}: a target is a finite, non-negative bound "
                         "of a BalanceError scalar (0: none)",
                         name, target));
      copy_text(c.scalar_names[i], name);
      c.scalar_roles[i] = static_cast<std::uint8_t>(scalars[i].role);
      c.scalar_values[i] = 0.0;
      c.scalar_targets[i] = target;
      scalar_names.push_back(name);
    }
    c.n_scalars = static_cast<std::uint32_t>(scalars.size());
  }

  void declare_field_files(const std::vector<std::string>& files) {
    if (files.size() > kMaxFieldFiles)
      fail(fmt::format("participant '{}' declares {} field files, at most {} fit",
                                      role, files.size(), kMaxFieldFiles));
    ControlBlock& c = cb();
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string& f = files[i];
      const bool bare = f.find('/') == std::string::npos && f != "." && f != "..";
      if (f.size() < 4 || f.size() >= kFileNameLength || !bare || !f.ends_with(".h5"))
        fail(fmt::format(
            "field file '{}' must be a bare file name of 4 to {} characters ending in .h5", f,
            kFileNameLength - 1));
      copy_text(c.field_files[i], f);
    }
    c.n_field_files = static_cast<std::uint32_t>(files.size());
  }

  void check_declared_fields(const Interface& iface) const {
    for (const auto& w : iface.writes) {
      const int f = field_index(w);
      if (seg.field(static_cast<std::size_t>(f)).writer != static_cast<std::uint32_t>(me))
        fail(
            fmt::format("participant '{}' declares that it writes '{}', which another "
                        "participant writes",
                        role, w));
    }
    for (const auto& r : iface.reads) (void)partner_slot(r, 0);
    for (std::uint32_t f = 0; f < header().n_fields; ++f) {
      const FieldDescriptor& d = seg.field(f);
      if (d.writer == static_cast<std::uint32_t>(me) &&
          std::ranges::find(iface.writes, std::string_view(d.name)) == iface.writes.end())
        fail(fmt::format(
            "the scene says participant '{}' writes field '{}' ({}.writes), but it does not "
            "declare it in initialize()",
            role, d.name, role));
    }
  }

  void track_written_fields() {
    for (std::uint32_t f = 0; f < header().n_fields; ++f)
      if (seg.field(f).writer == static_cast<std::uint32_t>(me)) written_fields.push_back(f);
    touched.assign(written_fields.size(), false);
  }
};

Participant::Participant(int argc, const char* const* argv, const LayoutExpectation& expect)
    : Participant(argument(argc, argv, "--blast-segment"),
                  argument(argc, argv, "--blast-participant"), expect) {}

Participant::Participant(const std::string& segment, const std::string& role,
                         const LayoutExpectation& expect)
    : impl_(std::make_unique<Impl>(segment, role, expect)) {}

Participant::~Participant() {
  if (!impl_ || impl_->finalized) return;
  ControlBlock& c = impl_->cb();
  if (c.message[0] == '\0') copy_text(c.message, "the participant stopped without finalize()");
  impl_->set_state(ParticipantState::Failed);
  impl_->header().wake.post();
}

const std::string& Participant::name() const { return impl_->role; }
const grid::Grid& Participant::grid() const { return impl_->header().grid; }
std::size_t Participant::nodeCount() const { return grid().node_count(); }
std::string Participant::sceneFile() const { return text_of(impl_->header().scene_file); }
bool Participant::hasData(std::string_view field) const {
  return impl_->seg.find_field(field) >= 0;
}

void Participant::initialize(const Interface& iface) {
  if (impl_->initialized) impl_->fail("initialize() called twice");
  if (impl_->resumed() && !iface.restart)
    impl_->fail(fmt::format(
        "this run resumes from the restart set '{}', but participant '{}' declares no restart "
        "support (Interface::restart): it cannot resume; start the run anew",
        text_of(impl_->header().restart_set), impl_->role));
  impl_->cb().restart_capable = iface.restart ? 1 : 0;
  impl_->cb().restart_written = 0;
  impl_->check_declared_fields(iface);
  impl_->declare_scalars(iface.scalars);
  impl_->declare_field_files(iface.field_files);
  impl_->track_written_fields();
  impl_->initialized = true;
  impl_->set_state(ParticipantState::Initialized);
  impl_->header().wake.post();
  impl_->wait_command();
}

bool Participant::isCouplingOngoing() const {
  impl_->beat();
  return impl_->initialized && impl_->ongoing;
}

double Participant::maxTimeStepSize() const {
  if (!impl_->ongoing) impl_->fail("maxTimeStepSize() outside the coupling loop");
  return impl_->clock.remaining();
}

void Participant::advance(double dt) {
  if (!impl_->ongoing) impl_->fail("advance() outside the coupling loop");
  impl_->beat();
  const SegmentHeader& h = impl_->header();
  if (h.abort_flag.load() != 0) throw Aborted(fmt::format("run aborted: {}", text_of(h.abort_message)));
  impl_->output_due = false;
  impl_->check_checkpoint_calls();
  impl_->check_restart_calls();
  const double before = impl_->clock.time();
  bool window_done = false;
  try {
    window_done = impl_->clock.advance(dt);
  } catch (const ProtocolError& e) {
    impl_->fail(e.what());
  }
  impl_->record_position(before, dt);
  if (!window_done) return;
  const bool output = (impl_->flags & kWriteOutput) != 0;
  impl_->publish_window();
  impl_->wait_command();
  // A repeated window (implicit coupling) has not completed: its output waits for the
  // iteration that converges.
  impl_->output_due = output && !(impl_->ongoing && (impl_->flags & kReadCheckpoint));
}

void Participant::startupProgress(std::string_view what) {
  impl_->beat();
  copy_text(impl_->cb().startup_stage, what);
  impl_->cb().progress.fetch_add(1);
}

void Participant::finalize() {
  if (impl_->finalized) return;
  if (impl_->ongoing) impl_->fail("finalize() before the coupler ended the run");
  impl_->finalized = true;
  impl_->set_state(ParticipantState::Finalized);
  impl_->header().wake.post();
}

void Participant::abort(std::string_view message) {
  ControlBlock& c = impl_->cb();
  copy_text(c.message, message);
  impl_->set_state(ParticipantState::Failed);
  impl_->finalized = true;  // reported: the destructor has nothing to add
  impl_->header().wake.post();
}

double Participant::time() const {
  if (impl_->initialized) return impl_->clock.time();
  return impl_->resumed() ? impl_->header().restart_time : impl_->header().start_time;
}
double Participant::windowStart() const { return impl_->clock.window_start(); }
double Participant::windowEnd() const { return impl_->clock.window_end(); }
std::uint64_t Participant::windowIndex() const { return impl_->window; }
bool Participant::requiresWritingCheckpoint() const {
  impl_->asked_write = true;
  return impl_->ongoing && (impl_->flags & kWriteCheckpoint) && impl_->clock.steps() == 0;
}
bool Participant::requiresReadingCheckpoint() const {
  impl_->asked_read = true;
  return impl_->ongoing && (impl_->flags & kReadCheckpoint) && impl_->clock.steps() == 0;
}
std::uint32_t Participant::iteration() const { return impl_->iteration; }
bool Participant::requiresOutput() const { return impl_->output_due; }
void Participant::setMaxNextWindow(double seconds) { impl_->cb().max_next_window = seconds; }

bool Participant::requiresWritingRestart() const { return impl_->restart_asked() && !impl_->restart_done; }

std::filesystem::path Participant::restartPath() const {
  const std::string set = text_of(impl_->header().restart_set);
  if (set.empty() || !(impl_->restart_asked() || impl_->resumed()))
    impl_->fail(
        "restartPath(): no restart state is asked for and this run resumes from none (ask "
        "requiresWritingRestart() or isRestart() first)");
  return std::filesystem::path(set) / (impl_->role + ".state");
}

void Participant::restartWritten() {
  if (!impl_->restart_asked())
    impl_->fail(fmt::format(
        "restartWritten() in window {} when no restart state is asked for (only when "
        "requiresWritingRestart() is true, before the window's first advance())",
        impl_->window));
  impl_->restart_done = true;
  impl_->cb().restart_written = impl_->window + 1;
}

std::uint64_t Participant::sceneHash() const { return impl_->header().scene_hash; }

bool Participant::isRestart() const {
  impl_->asked_is_restart = true;
  return impl_->resumed();
}

std::span<const double> Participant::readData(std::string_view field) const {
  return impl_->partner_slot(field, 0);
}

bool Participant::isEndDataAvailable() const { return impl_->flags & kEndDataReady; }

std::span<const double> Participant::readDataEnd(std::string_view field) const {
  if (!isEndDataAvailable())
    impl_->fail(fmt::format(
        "readDataEnd('{}'): the partner's window-end values are not available in this scheme",
        field));
  return impl_->partner_slot(field, 1);
}

void Participant::readDataAt(std::string_view field, double tau, std::span<double> out) const {
  const auto start = readData(field);
  if (out.size() != start.size())
    impl_->fail(fmt::format("readDataAt('{}'): out has {} values, the field {}", field,
                                    out.size(), start.size()));
  if (!isEndDataAvailable()) {
    std::copy(start.begin(), start.end(), out.begin());
    return;
  }
  const auto end = readDataEnd(field);
  const double length = windowEnd() - windowStart();
  const double w = std::clamp(tau / length, 0.0, 1.0);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (1.0 - w) * start[i] + w * end[i];
}

std::span<double> Participant::writeData(std::string_view field) {
  const int f = impl_->field_index(field);
  if (impl_->seg.field(static_cast<std::size_t>(f)).writer != static_cast<std::uint32_t>(impl_->me))
    impl_->fail(fmt::format("participant '{}' may not write field '{}'", name(), field));
  const int s = impl_->initialized ? static_cast<int>((impl_->window + 1) % 2) : 0;
  const auto it = std::ranges::find(impl_->written_fields, static_cast<std::size_t>(f));
  if (it != impl_->written_fields.end()) impl_->touched[it - impl_->written_fields.begin()] = true;
  return impl_->seg.slot(static_cast<std::size_t>(f), s);
}

void Participant::writeScalar(std::string_view scalar, double value) {
  const auto& names = impl_->scalar_names;
  const auto it = std::find(names.begin(), names.end(), scalar);
  if (it == names.end())
    impl_->fail(fmt::format("scalar '{}' was not declared in initialize()", scalar));
  impl_->cb().scalar_values[it - names.begin()] = value;
}

}  // namespace blast::coupling
