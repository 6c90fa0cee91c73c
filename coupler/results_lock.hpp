// blast::coupler — one run at a time per results folder.
//
// Two couplers writing one results folder would corrupt each other's files while both
// reported success. A run holds an exclusive flock(2) on <results>/.blastsim.lock, which
// names its pid, for its whole life; the kernel releases it when the process ends, however
// it ends, so a killed run never leaves the folder locked.
#pragma once

#include <filesystem>
#include <stdexcept>

namespace blast::coupler {

/// The run cannot start: another live run holds the results folder. The message names it.
class ResultsBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ResultsLock {
 public:
  ResultsLock() = default;
  /// Locks `results` (an existing folder) or throws ResultsBusy naming the holder's pid.
  static ResultsLock acquire(const std::filesystem::path& results);
  ResultsLock(ResultsLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  ResultsLock& operator=(ResultsLock&& o) noexcept;
  ResultsLock(const ResultsLock&) = delete;
  ResultsLock& operator=(const ResultsLock&) = delete;
  ~ResultsLock();

 private:
  explicit ResultsLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace blast::coupler
