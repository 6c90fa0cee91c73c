// Benchmark of the coupling runtime (not a test): the cost of one coupling window with two
// participants, beside a raw semaphore ping-pong and a memcpy of the same bytes measured in
// the same run.
//
//   build/release/bin/bench_coupling [--windows N]
//
// Per window of the serial-explicit scheme the coupler commands each participant once and
// waits for its reply: two round trips. The field hand-off is zero-copy (the writer fills
// its slot in place, the reader reads the partner's slot in place); we time a writer that
// copies its state into the slot and a reader that copies the slot out, i.e. two memcpys of
// the field per participant pair, and compare with two memcpys of the same bytes.
#include "common/coupling/participant.hpp"
#include "common/coupling/segment.hpp"
#include "coupler/supervisor.hpp"

#include <boost/interprocess/sync/interprocess_semaphore.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {
using Clock = std::chrono::steady_clock;
namespace bc = blast::coupling;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Median of `repeats` timings of f() (seconds).
template <class F>
double median_time(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(seconds(t0));
  }
  std::nth_element(t.begin(), t.begin() + repeats / 2, t.end());
  return t[repeats / 2];
}

/// Round trip of two process-shared semaphores between two processes (seconds).
double raw_ping_pong(int trips) {
  namespace bip = boost::interprocess;
  void* mem = ::mmap(nullptr, 2 * sizeof(bip::interprocess_semaphore), PROT_READ | PROT_WRITE,
                     MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  auto* ping = new (mem) bip::interprocess_semaphore(0);
  auto* pong = new (static_cast<char*>(mem) + sizeof(bip::interprocess_semaphore))
      bip::interprocess_semaphore(0);
  const pid_t child = ::fork();
  if (child == 0) {
    for (int i = 0; i < trips; ++i) {
      ping->wait();
      pong->post();
    }
    ::_exit(0);
  }
  const auto t0 = Clock::now();
  for (int i = 0; i < trips; ++i) {
    ping->post();
    pong->wait();
  }
  const double per = seconds(t0) / trips;
  ::waitpid(child, nullptr, 0);
  ::munmap(mem, 2 * sizeof(bip::interprocess_semaphore));
  return per;
}

/// A participant that only hands its field over: copies state -> slot, slot -> state.
[[noreturn]] void bench_participant(const std::string& segment, const std::string& role) {
  try {
    bc::Participant p(segment, role);
    const bool solid = role == "solid";
    const std::string mine = solid ? "solid_volume" : "pressure";
    const std::string theirs = solid ? "pressure" : "solid_volume";
    std::vector<double> state(p.nodeCount(), 1.0), input(p.nodeCount());
    p.initialize({{mine}, {theirs}, {}, {}});
    while (p.isCouplingOngoing()) {
      const auto in = p.readData(theirs);
      std::memcpy(input.data(), in.data(), in.size_bytes());
      state[0] += input[0] * 1e-300;
      auto out = p.writeData(mine);
      std::memcpy(out.data(), state.data(), out.size_bytes());
      p.advance(p.maxTimeStepSize());
    }
    p.finalize();
    ::_exit(0);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench participant {}: {}\n", role, e.what());
    ::_exit(1);
  }
}

/// Seconds per serial-explicit window with two hand-off participants on an n x n grid.
double window_cost(std::int64_t n, std::uint64_t windows) {
  bc::SegmentLayout layout;
  layout.participants = {"gas", "solid"};
  const auto nodes = static_cast<std::size_t>((n + 1) * (n + 1));
  layout.fields = {{"pressure", 0, nodes}, {"solid_volume", 1, nodes}};
  layout.grid = {n, n, 0.0, 0.0, 1.0, 1.0};
  layout.start_time = 0.0;
  layout.end_time = static_cast<double>(windows);
  layout.timeout_seconds = 30.0;
  bc::Segment seg = bc::Segment::create(layout);
  std::vector<blast::coupler::ChildProcess> children;
  for (const std::string role : {"gas", "solid"}) {
    const pid_t pid = ::fork();
    if (pid == 0) bench_participant(seg.name(), role);
    children.push_back(blast::coupler::ChildProcess::adopt(role, pid, "/dev/null"));
  }
  blast::coupler::Supervisor sup(seg, children, 30.0, 30.0);
  sup.wait_for({0, 1}, bc::ParticipantState::Initialized);
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < windows; ++k) {
    const double a = static_cast<double>(k), b = static_cast<double>(k + 1);
    sup.command(0, bc::Command::Advance, k, a, b, 0);
    sup.wait_for({0}, bc::ParticipantState::WindowDone, k);
    sup.command(1, bc::Command::Advance, k, a, b, bc::kEndDataReady);
    sup.wait_for({1}, bc::ParticipantState::WindowDone, k);
  }
  const double per = seconds(t0) / static_cast<double>(windows);
  for (std::size_t i : {0u, 1u}) sup.command(i, bc::Command::Finish);
  sup.wait_for({0, 1}, bc::ParticipantState::Finalized);
  sup.wait_all_exited(std::chrono::seconds(10));
  return per;
}

/// One memcpy of `bytes` between buffers that are not in cache (a large buffer is streamed
/// through before each copy), as the reader of a slot written on another core sees it.
double cold_memcpy_cost(std::size_t bytes) {
  std::vector<char> a(bytes, 1), b(bytes, 2), flush(64u << 20, 3);
  std::vector<double> t;
  for (int r = 0; r < 9; ++r) {
    for (std::size_t i = 0; i < flush.size(); i += 64) flush[i] = static_cast<char>(flush[i] + 1);
    const auto t0 = Clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    t.push_back(seconds(t0));
    a[static_cast<std::size_t>(r) % bytes] = b[bytes / 2];
  }
  std::nth_element(t.begin(), t.begin() + 4, t.end());
  return t[4];
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t windows = 5000;
  int repeats = 7;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--windows") windows = std::stoull(argv[i + 1]);
    if (std::string(argv[i]) == "--repeats") repeats = std::stoi(argv[i + 1]);
  }
  fmt::print("blastsim coupling benchmark: medians of {} interleaved repetitions\n\n", repeats);

  // 1. Handshake: a window with two participants and tiny fields, beside raw ping-pongs
  //    measured in the same repetitions (the machine is shared: interleave, take medians).
  std::vector<double> pings, handshakes;
  for (int r = 0; r < repeats; ++r) {
    pings.push_back(raw_ping_pong(static_cast<int>(2 * windows)));
    handshakes.push_back(window_cost(1, windows));
  }
  const double ping = median(pings), handshake = median(handshakes);
  fmt::print("raw semaphore ping-pong round trip              {:8.2f} us\n", ping * 1e6);
  fmt::print("coupling window (serial, 2 participants, 2x2)   {:8.2f} us = {:.2f} x 2 raw round "
             "trips (target <= 2)\n\n",
             handshake * 1e6, handshake / (2 * ping));

  // 2. Field hand-off: each window the gas writes its field (copy in) and the solid reads it
  //    (copy out), and the other way round: four copies of one field's bytes.
  fmt::print("{:>10} {:>12} {:>12} {:>14} {:>18} {:>8}\n", "grid", "bytes/field", "window us",
             "hand-off us", "4 cold memcpy us", "ratio");
  for (std::int64_t n : {25, 200, 1000}) {
    const std::uint64_t w = n >= 1000 ? 100 : n >= 200 ? 1000 : windows;
    const std::size_t bytes = static_cast<std::size_t>((n + 1) * (n + 1)) * sizeof(double);
    std::vector<double> costs, base;
    for (int r = 0; r < std::max(3, repeats / 2); ++r) {
      costs.push_back(window_cost(n, w));
      base.push_back(window_cost(1, w));
    }
    const double cost = median(costs);
    const double handoff = std::max(0.0, cost - median(base));
    const double copies = 4 * cold_memcpy_cost(bytes);
    fmt::print("{:>6}x{:<4} {:>12} {:>12.2f} {:>14.2f} {:>18.2f} {:>8.2f}\n", n, n, bytes,
               cost * 1e6, handoff * 1e6, copies * 1e6, handoff / copies);
  }
  fmt::print("\nratio: hand-off time over cold memcpy of the same bytes (1 = memcpy speed)\n");
  return 0;
}
