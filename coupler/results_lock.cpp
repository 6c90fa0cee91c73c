#include "coupler/results_lock.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace blast::coupler {

ResultsLock ResultsLock::acquire(const std::filesystem::path& results) {
  const std::filesystem::path file = results / ".blastsim.lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(
        fmt::format("cannot open '{}': {}", file.string(), std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    [[maybe_unused]] const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    throw ResultsBusy(fmt::format(
        "results folder '{}' is in use by another run (coupler pid {}): wait for it to end, "
        "or give this run another folder (--results or scene.output.folder)",
        results.string(), std::string(pid).empty() ? "unknown" : std::string(pid)));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(fmt::format("cannot write '{}': {}", file.string(), std::strerror(err)));
  }
  return ResultsLock(fd);
}

ResultsLock& ResultsLock::operator=(ResultsLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

ResultsLock::~ResultsLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace blast::coupler
