#include "coupler/supervisor.hpp"

#include "common/coupling/wait.hpp"

#include <fmt/format.h>

#include <thread>

namespace blast::coupler {
using coupling::ParticipantState;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t Supervisor::interrupted = 0;

namespace {
ParticipantState state_of(const coupling::ControlBlock& c) {
  return static_cast<ParticipantState>(c.state.load());
}
const char* state_name(ParticipantState s) {
  switch (s) {
    case ParticipantState::Spawned: return "starting";
    case ParticipantState::Attached: return "attached";
    case ParticipantState::Initialized: return "initialized";
    case ParticipantState::Running: return "running";
    case ParticipantState::WindowDone: return "done with its window";
    case ParticipantState::Finalized: return "finalized";
    case ParticipantState::Failed: return "failed";
  }
  return "?";
}
}  // namespace

Supervisor::Supervisor(coupling::Segment& segment, std::vector<ChildProcess>& children,
                       double timeout_seconds, double startup_timeout_seconds)
    : seg_(segment),
      children_(children),
      timeout_(timeout_seconds),
      startup_timeout_(startup_timeout_seconds),
      watch_(children.size(), Watch{0, 0, 0, Clock::now()}) {}

std::string Supervisor::failure_report(std::size_t i, const std::string& what) const {
  const ChildProcess& c = children_[i];
  const auto& cb = seg_.control(i);
  std::string msg = fmt::format("participant '{}' (pid {}) {}", c.name(), c.pid(), what);
  if (const std::string why = coupling::text_of(cb.message); !why.empty()) msg += ": " + why;
  msg += fmt::format(" [window {}, t = {:.6e} .. {:.6e} s; it was {}]", cb.window_index,
                     cb.window_start, cb.window_end, position(i));
  const std::string tail = tail_of_file(c.log(), 8);
  if (!tail.empty()) msg += fmt::format("\n  last lines of {}:\n{}", c.log().string(), tail);
  return msg;
}

std::string Supervisor::position(std::size_t i) const {
  const auto& cb = seg_.control(i);
  const ParticipantState s = state_of(cb);
  if (s < ParticipantState::Initialized) {
    const std::string stage = coupling::text_of(cb.startup_stage);
    return fmt::format("{} (start-up{})", state_name(s), stage.empty() ? "" : ": " + stage);
  }
  return fmt::format("{} in window {}, t = {:.6e} s, {} sub-steps, last {:.3e} s", state_name(s),
                     cb.window_index, cb.sim_time.load(), cb.substeps_so_far.load(),
                     cb.last_substep.load());
}

void Supervisor::check_failed() const {
  if (const int sig = interrupted; sig != 0) {
    const char* abbrev = sigabbrev_np(sig);
    throw Interrupted(sig, fmt::format("interrupted by signal {} (SIG{})", sig,
                                       abbrev ? abbrev : "?"));
  }
  for (std::size_t i = 0; i < children_.size(); ++i)
    if (state_of(seg_.control(i)) == ParticipantState::Failed)
      throw RunFailed(failure_report(i, "failed"));
}

void Supervisor::check(ParticipantState target) {
  seg_.header().coupler_heartbeat.fetch_add(1);
  check_failed();
  const auto now = Clock::now();
  last_check_ = now;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    ChildProcess& child = children_[i];
    const auto& cb = seg_.control(i);
    const ParticipantState s = state_of(cb);
    const bool gone = child.poll();
    const bool finished_cleanly = target == ParticipantState::Finalized &&
                                  s == ParticipantState::Finalized && child.succeeded();
    if (gone && !finished_cleanly)
      throw RunFailed(failure_report(i, child.exited() && child.succeeded()
                                            ? "exited before the run ended"
                                            : child.describe_exit()));
    check_progress(i, now);
  }
}

/// The liveness rule (common/coupling/participant.hpp states it for the participant's side):
/// * start-up (Spawned, Attached): progress is attaching and each startupProgress() report;
///   two of them at most coupling.startup_timeout apart;
/// * Running: progress is an advance() that moves the simulated time (the control block's
///   `progress` counter; getters and the heartbeat do not count); at most coupling.timeout
///   apart, counted from the command;
/// * waiting for a command (Initialized, WindowDone) or Finalized: alive while its process is
///   (checked in check()).
void Supervisor::check_progress(std::size_t i, Clock::time_point now) {
  const auto& cb = seg_.control(i);
  const Watch seen_now{cb.progress.load(), cb.state.load(), cb.window_index, now};
  Watch& w = watch_[i];
  if (seen_now.progress != w.progress || seen_now.state != w.state || seen_now.window != w.window) {
    w = seen_now;
    return;
  }
  const auto s = static_cast<ParticipantState>(seen_now.state);
  const bool starting = s < ParticipantState::Initialized;
  if (!starting && s != ParticipantState::Running) return;
  const double limit = starting ? startup_timeout_ : timeout_;
  const double silent = std::chrono::duration<double>(now - w.seen).count();
  if (silent > limit)
    throw RunFailed(failure_report(
        i, fmt::format("shows no progress for {:.1f} s ({} = {} s{}): declared hung", silent,
                       starting ? "coupling.startup_timeout" : "coupling.timeout", limit,
                       starting ? "; start-up progress is reported by startupProgress()"
                                : "; only an advance() that moves its time is progress")));
}

void Supervisor::wait_for(const std::vector<std::size_t>& who, ParticipantState target,
                          std::uint64_t window) {
  auto reached = [&] {
    for (std::size_t i : who) {
      const auto& cb = seg_.control(i);
      if (state_of(cb) != target) return false;
      if (target == ParticipantState::WindowDone && cb.window_index != window) return false;
    }
    return true;
  };
  auto& wake = seg_.header().wake;
  while (!reached()) {
    bool woken = false;
    coupling::spin_wait(wake, woken);
    if (!woken) woken = coupling::timed_wait_slice(wake);
    if (!woken || Clock::now() - last_check_ > coupling::kPollInterval) {
      check(target);
      if (on_slice_) on_slice_();
    } else {
      check_failed();
    }
  }
}

void Supervisor::command(std::size_t i, coupling::Command cmd, std::uint64_t window,
                         double begin, double end, std::uint32_t flags,
                         std::uint32_t iteration) {
  auto& cb = seg_.control(i);
  cb.command = static_cast<std::uint32_t>(cmd);
  cb.window_index = window;
  cb.window_start = begin;
  cb.window_end = end;
  cb.flags = flags;
  cb.iteration = iteration;
  if (cmd == coupling::Command::Advance)
    cb.state = static_cast<std::uint32_t>(ParticipantState::Running);
  cb.go.post();
}

std::string Supervisor::abort(const std::string& message, std::chrono::milliseconds grace) {
  auto& h = seg_.header();
  coupling::copy_text(h.abort_message, message);
  h.abort_flag = 1;
  for (std::size_t i = 0; i < children_.size(); ++i) seg_.control(i).go.post();
  const auto deadline = Clock::now() + grace;
  bool all = false;
  while (!all && Clock::now() < deadline) {
    all = true;
    for (auto& c : children_) all = c.poll() && all;
    if (!all) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string report;
  for (auto& c : children_) {
    const bool by_itself = c.exited();
    c.stop(std::chrono::milliseconds(0));
    report += fmt::format("  participant '{}' (pid {}) {}{}\n", c.name(), c.pid(),
                          c.describe_exit(), by_itself ? "" : " (killed by the coupler)");
  }
  return report;
}

void Supervisor::wait_all_exited(std::chrono::milliseconds limit) {
  const auto deadline = Clock::now() + limit;
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      ChildProcess& c = children_[i];
      if (!c.poll()) {
        all = false;
        continue;
      }
      if (!c.succeeded()) throw RunFailed(failure_report(i, c.describe_exit()));
    }
    if (all) return;
    if (Clock::now() > deadline)
      throw RunFailed(fmt::format("participants did not exit within {} s after the run ended",
                                  std::chrono::duration<double>(limit).count()));
    seg_.header().coupler_heartbeat.fetch_add(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace blast::coupler
