// blast::coupler — one participant process: spawned, watched, reaped.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace blast::coupler {

/// OMP_NUM_THREADS of a participant (its section's `threads`; docs/SOLID.md, "Threads"):
/// `threads` > 0 as given; 0 (auto): the coupler's own OMP_NUM_THREADS when it has one (an
/// override for benchmarks), else the cores this process may run on shared among the
/// `side_by_side` participants that compute at the same time, at least 1.
unsigned participant_threads(unsigned threads, std::size_t side_by_side);

/// The share of the machine's CPU time that was busy between two readings of /proc/stat's
/// first line ("cpu  user nice system idle iowait irq softirq steal ..."): 1 - (idle +
/// iowait) / all, of the differences; -1 when a line does not parse or no time passed.
double busy_share(const std::string& before, const std::string& after);

class ChildProcess {
 public:
  /// Starts `executable args...` in a process group of its own, with stdout and stderr
  /// appended to `log`. The child dies with the coupler (PR_SET_PDEATHSIG). Throws
  /// std::runtime_error if it cannot start, with exec's reason (errno).
  /// `environment`: NAME=VALUE entries that replace or add to the coupler's own in the child.
  static ChildProcess spawn(std::string name, const std::filesystem::path& executable,
                            const std::vector<std::string>& args,
                            const std::filesystem::path& log,
                            const std::vector<std::string>& environment = {});

  /// Takes charge of a child this process forked itself (benchmarks, tests).
  static ChildProcess adopt(std::string name, pid_t pid, std::filesystem::path log) {
    return ChildProcess(std::move(name), pid, std::move(log));
  }

  ChildProcess(ChildProcess&&) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ~ChildProcess();  ///< kills and reaps a child still running

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::filesystem::path& log() const { return log_; }

  /// Reaps the child if it has exited (non-blocking), after ending every process left in its
  /// process group (what a wrapper script started). True once it has exited.
  bool poll();
  bool exited() const { return status_.has_value(); }
  /// Exited with status 0.
  bool succeeded() const;
  /// "exited with status 3", "was killed by signal 9 (SIGKILL)", "is running".
  std::string describe_exit() const;
  /// Waits up to `grace` for the child to exit by itself, then kills it and its process group
  /// (SIGKILL) and reaps.
  void stop(std::chrono::milliseconds grace);

 private:
  ChildProcess(std::string name, pid_t pid, std::filesystem::path log);
  void end_group() const;  ///< SIGKILL to every process of the child's group
  std::string name_;
  pid_t pid_ = -1;
  std::filesystem::path log_;
  std::optional<int> status_;
};

/// The last `lines` lines of a text file ("" if unreadable).
std::string tail_of_file(const std::filesystem::path& file, std::size_t lines);

}  // namespace blast::coupler
