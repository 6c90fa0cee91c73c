// blast::coupler — supervision of the participant processes.
//
// The coupler never blocks without a bound: it waits on the segment's `wake` semaphore in
// slices of 100 ms and between slices checks every participant: has its process exited,
// has it reported a failure, does its heartbeat still move. Any of these stops the run:
// the abort flag is raised, every participant is woken to see it, and processes that do
// not leave by themselves within a grace period are killed.
#pragma once

#include "common/coupling/segment.hpp"
#include "coupler/child_process.hpp"

#include <chrono>
#include <csignal>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace blast::coupler {

/// The run cannot go on; the message says why, naming the participant.
class RunFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run was ended by a signal to the coupler (its number in `signal`).
class Interrupted : public RunFailed {
 public:
  Interrupted(int sig, const std::string& what) : RunFailed(what), signal(sig) {}
  int signal;
};

class Supervisor {
 public:
  /// `children[i]` runs the participant of control block i.
  Supervisor(coupling::Segment& segment, std::vector<ChildProcess>& children,
             double timeout_seconds, double startup_timeout_seconds);

  /// Blocks until every participant in `who` is in state `target` (and, for WindowDone,
  /// has finished window `window`). Throws RunFailed if a participant dies, fails, or shows
  /// no progress for the timeout (the startup timeout before it has initialized).
  void wait_for(const std::vector<std::size_t>& who, coupling::ParticipantState target,
                std::uint64_t window = 0);

  /// Posts a command to participant i (`iteration`: of an implicit window, from 0).
  void command(std::size_t i, coupling::Command cmd, std::uint64_t window = 0,
               double begin = 0.0, double end = 0.0, std::uint32_t flags = 0,
               std::uint32_t iteration = 0);

  /// Raises the abort flag with `message`, wakes everyone and stops the processes within
  /// `grace`. Returns one line per participant on how it ended.
  std::string abort(const std::string& message, std::chrono::milliseconds grace);

  /// Waits (bounded) for every process to exit after Finish; throws RunFailed if one fails.
  void wait_all_exited(std::chrono::milliseconds limit);

  /// Called between two waiting slices (at most every 100 ms), e.g. for a progress line.
  void on_slice(std::function<void()> f) { on_slice_ = std::move(f); }

  /// Where participant i is: state, window, simulated time, sub-steps and last sub-step.
  std::string position(std::size_t i) const;

  /// The signal number set by SIGINT / SIGTERM / SIGHUP (main.cpp): the run stops at the
  /// next check with Interrupted.
  static volatile std::sig_atomic_t interrupted;

 private:
  void check(coupling::ParticipantState target);  ///< every process, heartbeat, exit
  void check_failed() const;                      ///< cheap: reported failures, signals
  std::string failure_report(std::size_t i, const std::string& what) const;

  coupling::Segment& seg_;
  std::vector<ChildProcess>& children_;
  double timeout_;
  double startup_timeout_;
  /// What the liveness rule watches of one participant: a change of any restarts its clock.
  struct Watch {
    std::uint64_t progress = 0;
    std::uint32_t state = 0;
    std::uint64_t window = 0;
    std::chrono::steady_clock::time_point seen;
  };
  void check_progress(std::size_t i, std::chrono::steady_clock::time_point now);
  std::function<void()> on_slice_;
  std::vector<Watch> watch_;
  std::chrono::steady_clock::time_point last_check_ = std::chrono::steady_clock::now();
};

}  // namespace blast::coupler
