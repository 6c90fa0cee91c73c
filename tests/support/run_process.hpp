// Test support: run a program with a time limit and capture what it prints.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace blast::testing {

struct ProcessResult {
  int exit_code = -1;       ///< exit status, or -1 if killed by a signal
  int signal = 0;           ///< the signal that killed it, 0 if none
  bool timed_out = false;   ///< still running at the limit (then killed)
  double seconds = 0.0;     ///< wall time until it ended
  std::string output;       ///< stdout and stderr, interleaved
};

/// A program running in the background, its stdout and stderr going to `log`.
class BackgroundProcess {
 public:
  BackgroundProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
  ~BackgroundProcess();  ///< kills it if still running
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  pid_t pid() const { return pid_; }
  std::string output() const;
  /// Waits until the output contains `text` (true) or the limit passes (false).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds limit) const;
  /// Waits for it to end, killing it at the limit.
  ProcessResult wait(std::chrono::milliseconds limit);

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_;
  std::chrono::steady_clock::time_point start_;
  bool reaped_ = false;
};

/// Runs `argv` to completion (killed at `limit`).
ProcessResult run_process(const std::vector<std::string>& argv, std::chrono::milliseconds limit);

/// A fresh empty directory under the system temp dir, named after the current test.
std::filesystem::path scratch_dir(const std::string& name);

/// Directory of the test executables (bin/), where the coupler and participants are.
std::filesystem::path bin_dir();

/// True if process `pid` exists.
bool alive(pid_t pid);

}  // namespace blast::testing
