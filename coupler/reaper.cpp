#include "coupler/reaper.hpp"

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdint>

#include <fcntl.h>
#include <linux/close_range.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

namespace blast::coupler::reaper {
namespace {

/// One message on the socket: a group to watch (> 0) or to forget (< 0, its negative).
using Message = std::int32_t;

/// More groups than a run starts (4 participants and their describers, with headroom): a
/// message beyond it is dropped, as if the reaper did not exist for that group.
constexpr std::size_t kMaxGroups = 256;

/// The coupler's end of the socket pair (SOCK_CLOEXEC: no participant holds it). A socket, not
/// a pipe, so that a write after the reaper died fails with EPIPE (MSG_NOSIGNAL) instead of
/// raising SIGPIPE in the coupler.
int write_end = -1;
pid_t reaper_pid = 0;

/// The reaper's life: collect the groups, and on end-of-file end those still listed. Only
/// async-signal-safe calls (it runs in a fork of a process that may have threads).
[[noreturn]] void reap(int read_end) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGTSTP, SIGTTIN, SIGTTOU, SIGPIPE})
    ::signal(sig, SIG_IGN);
  ::prctl(PR_SET_NAME, "blast-reaper");
  std::array<pid_t, kMaxGroups> groups{};
  Message m = 0;
  for (;;) {
    const ssize_t got = ::read(read_end, &m, sizeof m);
    if (got < 0 && errno == EINTR) continue;
    if (got != static_cast<ssize_t>(sizeof m)) break;  // end of file: the coupler is gone
    const pid_t g = m > 0 ? m : -m;
    for (pid_t& slot : groups) {
      if (m > 0 && slot == 0) {
        slot = g;
        break;
      }
      if (m < 0 && slot == g) {
        slot = 0;
        break;
      }
    }
  }
  for (const pid_t g : groups)
    if (g > 0) ::kill(-g, SIGKILL);  // ESRCH when the group is already empty: fine
  ::_exit(0);
}

/// Forks the reaper once. False if it could not be started.
bool started() {
  if (write_end >= 0) return true;
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) return false;
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return false;
  }
  if (child == 0) {
    // Nothing of the coupler's but the socket: not the results folder's lock (which must be
    // free the moment the coupler is gone), not the segment, not the terminal or a harness's
    // pipe on stdout (which waits for end-of-file).
    ::dup2(fds[0], 3);
    ::close_range(4, ~0U, 0);
    const int null = ::open("/dev/null", O_RDWR);
    for (int fd = 0; fd < 3; ++fd) ::dup2(null, fd);
    if (null > 2) ::close(null);
    // Its own group, so that a group kill aimed at the coupler's terminal job (or a test
    // harness killing the coupler's group) does not take the reaper before it has reaped.
    ::setpgid(0, 0);
    reap(3);
  }
  ::close(fds[0]);
  write_end = fds[1];
  reaper_pid = child;
  return true;
}

void send(Message m) {
  if (!started()) return;
  ssize_t put = 0;
  do put = ::send(write_end, &m, sizeof m, MSG_NOSIGNAL);
  while (put < 0 && errno == EINTR);
}

}  // namespace

void watch(pid_t group) {
  if (group > 0) send(static_cast<Message>(group));
}

void released(pid_t group) {
  if (group > 0 && write_end >= 0) send(-static_cast<Message>(group));
}

pid_t pid() { return reaper_pid; }

}  // namespace blast::coupler::reaper
