// blast::coupler — asking a participant's program what it implements: `EXE [arguments...]
// --describe` with stdin from /dev/null, a time limit and an output limit (describe.hpp).
#include "coupler/describe.hpp"

#include "coupler/executable.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace blast::coupler {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kErrorTail = 2000;  ///< bytes of stderr kept for the message

/// What one run of the program left behind.
struct Captured {
  std::string out;
  std::string err;
  int status = 0;  ///< waitpid status; valid unless timed_out
  bool timed_out = false;
  bool too_much = false;
};

[[noreturn]] void exec_child(const fs::path& exe, const std::vector<std::string>& args,
                             int out_fd, int err_fd) {
  ::setpgid(0, 0);  // its own group: a time limit kills whatever it started, too
  const int null_fd = ::open("/dev/null", O_RDONLY);
  if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
  ::dup2(out_fd, STDOUT_FILENO);
  ::dup2(err_fd, STDERR_FILENO);
  std::vector<char*> argv;
  std::string program = exe.string();
  argv.push_back(program.data());
  std::vector<std::string> copies = args;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(program.c_str(), argv.data());
  const std::string message = fmt::format("cannot execute {}: {}\n", program, std::strerror(errno));
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, message.data(), message.size());
  ::_exit(127);
}

/// Reads what is there on `fd` into `into`; false at end of file.
bool drain(int fd, std::string& into) {
  char buffer[65536];
  const ssize_t n = ::read(fd, buffer, sizeof buffer);
  if (n > 0) into.append(buffer, static_cast<std::size_t>(n));
  return n > 0 || (n < 0 && (errno == EINTR || errno == EAGAIN));
}

void kill_group(pid_t pid) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
}

/// Reads both pipes until they close, the deadline passes or stdout exceeds its limit.
void collect(Captured& c, int out_fd, int err_fd, Clock::time_point deadline,
             std::size_t output_limit) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  while (fds[0].fd >= 0 || fds[1].fd >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      c.timed_out = true;
      return;
    }
    if (::poll(fds, 2, static_cast<int>(left.count())) < 0 && errno != EINTR) return;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      if (!drain(fds[i].fd, i == 0 ? c.out : c.err)) fds[i].fd = -1;
    }
    if (c.err.size() > 2 * kErrorTail) c.err.erase(0, c.err.size() - kErrorTail);
    if (c.out.size() > output_limit) {
      c.too_much = true;
      return;
    }
  }
}

/// Waits for the child until the deadline (it may close its pipes and go on running).
void reap(Captured& c, pid_t pid, Clock::time_point deadline) {
  while (!c.timed_out && !c.too_much) {
    const pid_t r = ::waitpid(pid, &c.status, WNOHANG);
    if (r == pid) {
      kill_group(pid);  // whatever it left running
      return;
    }
    if (r < 0 && errno != EINTR) return;
    if (Clock::now() >= deadline) c.timed_out = true;
    else std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill_group(pid);
  while (::waitpid(pid, &c.status, 0) < 0 && errno == EINTR) {
  }
}

Captured run_captured(const fs::path& exe, const std::vector<std::string>& args,
                      std::chrono::milliseconds time_limit, std::size_t output_limit) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(exe, args, out[1], err[1]);
  ::close(out[1]);
  ::close(err[1]);
  Captured c;
  if (pid < 0) {
    ::close(out[0]);
    ::close(err[0]);
    throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  }
  const auto deadline = Clock::now() + time_limit;
  collect(c, out[0], err[0], deadline, output_limit);
  reap(c, pid, deadline);
  ::close(out[0]);
  ::close(err[0]);
  return c;
}

std::string command_line(const fs::path& exe, const std::vector<std::string>& args) {
  std::string cmd = exe.string();
  for (const std::string& a : args) cmd += " " + a;
  return cmd;
}

/// The last lines of what the program said on stderr, for the message.
std::string said(const std::string& err) {
  std::string tail = err.size() > kErrorTail ? err.substr(err.size() - kErrorTail) : err;
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  return tail.empty() ? "" : fmt::format("; it said: {}", tail);
}

/// What went wrong with a run, or "" when it exited 0.
std::string failure(const Captured& c, std::chrono::milliseconds time_limit,
                    std::size_t output_limit) {
  if (c.too_much)
    return fmt::format("printed more than {} bytes; it was stopped", output_limit);
  if (c.timed_out)
    return fmt::format("did not finish within {:.3g} s and was killed (a program that does not "
                       "implement --describe: give the section \"describe\": false with its "
                       "writes and order)",
                       static_cast<double>(time_limit.count()) / 1000.0);
  if (WIFSIGNALED(c.status))
    return fmt::format("was killed by signal {} ({}){}", WTERMSIG(c.status),
                       strsignal(WTERMSIG(c.status)), said(c.err));
  if (WIFEXITED(c.status) && WEXITSTATUS(c.status) != 0)
    return fmt::format("exited with status {}, not 0{}", WEXITSTATUS(c.status), said(c.err));
  return "";
}

}  // namespace

ProcessDescriber::ProcessDescriber(fs::path coupler_dir, std::chrono::milliseconds time_limit,
                                   std::size_t output_limit)
    : coupler_dir_(std::move(coupler_dir)), time_limit_(time_limit), output_limit_(output_limit) {}

config::Description ProcessDescriber::describe(const std::string& section,
                                               const std::string& executable,
                                               const std::vector<std::string>& arguments) const {
  const std::string key = section + ".executable";
  const fs::path exe = resolve_executable(section, executable, coupler_dir_);
  std::vector<std::string> args = arguments;
  args.emplace_back("--describe");
  const std::string cmd = command_line(exe, args);
  Captured c;
  try {
    c = run_captured(exe, args, time_limit_, output_limit_);
  } catch (const std::exception& e) {
    throw config::ConfigError(key, fmt::format("{}: cannot run '{}': {}", key, cmd, e.what()));
  }
  if (const std::string what = failure(c, time_limit_, output_limit_); !what.empty())
    throw config::ConfigError(key, fmt::format("{}: '{}' {}", key, cmd, what));
  try {
    return config::parse_description(c.out, fmt::format("{}: what '{}' printed", key, cmd));
  } catch (const config::ConfigError& e) {
    throw config::ConfigError(key, e.what());
  }
}

}  // namespace blast::coupler
