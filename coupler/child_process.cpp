#include "coupler/child_process.hpp"

#include "coupler/reaper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>
#include <thread>

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace blast::coupler {

ChildProcess::ChildProcess(std::string name, pid_t pid, std::filesystem::path log)
    : name_(std::move(name)), pid_(pid), log_(std::move(log)) {}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : name_(std::move(o.name_)), pid_(o.pid_), log_(std::move(o.log_)), status_(o.status_) {
  o.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exited()) stop(std::chrono::milliseconds(0));
}

unsigned participant_threads(unsigned threads, std::size_t side_by_side) {
  if (threads > 0) return threads;
  if (const char* own = std::getenv("OMP_NUM_THREADS"); own != nullptr && *own != '\0') {
    const unsigned long n = std::strtoul(own, nullptr, 10);
    if (n > 0) return static_cast<unsigned>(n);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cores = ::sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
  const std::size_t share = static_cast<std::size_t>(cores) / std::max<std::size_t>(1, side_by_side);
  return static_cast<unsigned>(std::max<std::size_t>(1, share));
}

double busy_share(const std::string& before, const std::string& after) {
  const auto fields = [](const std::string& line, std::vector<double>& v) {
    std::istringstream in(line);
    std::string name;
    if (!(in >> name) || name != "cpu") return false;
    for (double t; in >> t;) v.push_back(t);
    return v.size() >= 5;  // up to iowait
  };
  std::vector<double> a, b;
  if (!fields(before, a) || !fields(after, b) || a.size() != b.size()) return -1;
  double all = 0;
  for (std::size_t k = 0; k < a.size() && k < 8; ++k) all += b[k] - a[k];  // to steal
  const double idle = (b[3] - a[3]) + (b[4] - a[4]);
  if (!(all > 0) || idle < 0 || idle > all) return -1;
  return 1.0 - idle / all;
}

namespace {

/// The cores busy now: /proc/stat read twice 0.1 s apart (busy_share times the cores); the
/// 1-minute load average where that fails. Not the load average alone: just after a build
/// (the README's commands) it still says two cores busy for a minute or more.
double busy_cores(long cores) {
  const auto first_line = [] {
    std::ifstream in("/proc/stat");
    std::string line;
    std::getline(in, line);
    return line;
  };
  const std::string before = first_line();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double share = busy_share(before, first_line());
  if (share >= 0) return share * static_cast<double>(cores);
  double load = static_cast<double>(cores);
  return ::getloadavg(&load, 1) == 1 ? load : static_cast<double>(cores);
}

/// The coupler's environment with `overrides` (NAME=VALUE) in place of its entries of the
/// same names; the strings live in `storage`, the pointers end with nullptr.
std::vector<char*> child_environment(const std::vector<std::string>& overrides,
                                     std::vector<std::string>& storage) {
  storage = overrides;
  const auto overridden = [&](const char* entry) {
    return std::ranges::any_of(overrides, [&](const std::string& o) {
      const std::size_t eq = o.find('=');
      return std::strncmp(entry, o.c_str(), eq + 1) == 0;
    });
  };
  const auto sets_wait = [](std::string_view e) {
    return e.starts_with("OMP_WAIT_POLICY=") || e.starts_with("GOMP_SPINCOUNT=");
  };
  bool wait_policy = std::ranges::any_of(
      overrides, [](const std::string& o) { return o.starts_with("OMP_WAIT_POLICY="); });
  bool wait_set = std::ranges::any_of(overrides, sets_wait);
  for (char** e = environ; *e != nullptr; ++e) {
    if (overridden(*e)) continue;
    storage.emplace_back(*e);
    wait_policy = wait_policy || std::strncmp(*e, "OMP_WAIT_POLICY=", 16) == 0;
    wait_set = wait_set || sets_wait(*e);
  }
  // OpenMP threads that wait at a barrier sleep, unless the user's environment says
  // otherwise: libgomp's own spin (300 000, about 6 ms on the project's VM) made a 2-thread
  // solid 5x slower than one thread on a loaded machine. On a machine with an idle core at
  // the start (fewer than the cores less one half busy, busy_cores) they first spin 10 000
  // times (about 0.25 ms): the solid's second thread waits for the contact's tasks at the
  // end of each step's region (docs/SOLID.md, "Contact beside the forces"), and one that
  // sleeps there first needs a futex wake-up; a spin this short still sleeps while the
  // solid waits for the coupler (docs/SOLID.md, "Threads").
  if (!wait_policy) storage.emplace_back("OMP_WAIT_POLICY=PASSIVE");
  const long cores = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (!wait_set) {
    static const double busy = busy_cores(cores);  // once: the participants start together
    if (busy < static_cast<double>(cores) - 0.5) storage.emplace_back("GOMP_SPINCOUNT=10000");
  }
  std::vector<char*> out;
  for (auto& entry : storage) out.push_back(entry.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

ChildProcess ChildProcess::spawn(std::string name, const std::filesystem::path& executable,
                                 const std::vector<std::string>& args,
                                 const std::filesystem::path& log,
                                 const std::vector<std::string>& environment) {
  std::vector<std::string> argv_storage{executable.string()};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  std::vector<char*> envp = child_environment(environment, env_storage);

  // A fresh log per run (a rerun into the same results folder must not show old lines).
  const int log_fd =
      ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw std::runtime_error(fmt::format("cannot open log file '{}': {}", log.string(),
                                         std::strerror(errno)));
  // exec's errno comes back through a pipe that a successful exec closes (O_CLOEXEC).
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw std::runtime_error(
        fmt::format("cannot start '{}': pipe failed: {}", name, std::strerror(errno)));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error(fmt::format("cannot start '{}': fork failed: {}", name,
                                         std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::close(report[0]);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    // Its own process group: a Ctrl-C in the terminal reaches only the coupler, which then
    // stops the participants in order instead of having them die mid-write; and stop()
    // ends the whole group, so that what a wrapper script started ends with the run.
    ::setpgid(0, 0);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    const int err = errno;
    [[maybe_unused]] auto n = ::write(report[1], &err, sizeof err);
    ::_exit(127);
  }
  ::close(log_fd);
  ::close(report[1]);
  int exec_errno = 0;
  ssize_t got = 0;
  do got = ::read(report[0], &exec_errno, sizeof exec_errno);
  while (got < 0 && errno == EINTR);
  ::close(report[0]);
  if (got == static_cast<ssize_t>(sizeof exec_errno)) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    throw std::runtime_error(fmt::format("cannot start participant '{}': exec of '{}' failed: {}",
                                         name, executable.string(), std::strerror(exec_errno)));
  }
  ::setpgid(pid, pid);  // also from this side: no race with a kill of the group
  reaper::watch(pid);   // ended by the reaper if this process dies without ending it
  return ChildProcess(std::move(name), pid, log);
}

bool ChildProcess::poll() {
  if (exited() || pid_ <= 0) return true;
  // Look before reaping: while the child is a zombie its pid, which is also its process
  // group's id, cannot be reused, so what it left running in its group is ended safely.
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
      info.si_pid != pid_)
    return false;
  end_group();
  int status = 0;
  if (::waitpid(pid_, &status, 0) == pid_) status_ = status;
  reaper::released(pid_);
  return exited();
}

void ChildProcess::end_group() const {
  if (pid_ > 0) ::kill(-pid_, SIGKILL);  // ESRCH when nobody is left: fine
}

bool ChildProcess::succeeded() const {
  return status_ && WIFEXITED(*status_) && WEXITSTATUS(*status_) == 0;
}

std::string ChildProcess::describe_exit() const {
  if (!status_) return "is running";
  if (WIFEXITED(*status_)) return fmt::format("exited with status {}", WEXITSTATUS(*status_));
  if (WIFSIGNALED(*status_)) {
    const int sig = WTERMSIG(*status_);
    const char* abbrev = sigabbrev_np(sig);
    return fmt::format("was killed by signal {} (SIG{})", sig, abbrev ? abbrev : "?");
  }
  return fmt::format("ended with wait status {}", *status_);
}

void ChildProcess::stop(std::chrono::milliseconds grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!poll() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (exited()) return;
  end_group();
  ::kill(pid_, SIGKILL);
  int status = 0;
  if (::waitpid(pid_, &status, 0) == pid_) status_ = status;
  reaper::released(pid_);
}

std::string tail_of_file(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "    | " + l + "\n";
  return out;
}

}  // namespace blast::coupler
