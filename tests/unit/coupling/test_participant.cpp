// Unit tests of the Participant library against a coupler played by the test itself, in
// one process: what a written field holds when a window does not write it, and the checks
// of what a participant declares at initialize() against what the scene laid out.
#include "common/coupling/participant.hpp"
#include "common/coupling/segment.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>
#include <thread>

namespace blast::coupling {
namespace {

using namespace std::chrono_literals;

/// One participant "a" writing field "fa" on a 2 x 2 grid; a second participant "b" that
/// never attaches (it writes "fb"), so that "fa" has a reader in principle.
SegmentLayout two_participants() {
  SegmentLayout l;
  l.participants = {"a", "b"};
  l.grid = {2, 2, 0.0, 0.0, 1.0, 1.0};
  l.fields = {{"fa", 0, l.grid.node_count()}, {"fb", 1, l.grid.node_count()}};
  l.start_time = 0.0;
  l.end_time = 1.0;
  return l;
}

/// Plays the coupler's side for participant 0: waits (bounded) for `state`.
void wait_state(Segment& seg, ParticipantState state) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (seg.control(0).state.load() != static_cast<std::uint32_t>(state)) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "participant never reached state "
                                                          << static_cast<int>(state);
    seg.header().coupler_heartbeat.fetch_add(1);
    std::this_thread::sleep_for(1ms);
  }
}

void command(Segment& seg, Command cmd, std::uint64_t k = 0) {
  ControlBlock& cb = seg.control(0);
  cb.command = static_cast<std::uint32_t>(cmd);
  cb.window_index = k;
  cb.window_start = 0.25 * static_cast<double>(k);
  cb.window_end = 0.25 * static_cast<double>(k + 1);
  cb.flags = 0;
  if (cmd == Command::Advance) cb.state = static_cast<std::uint32_t>(ParticipantState::Running);
  cb.go.post();
}

TEST(Participant, AFieldNotWrittenInAWindowKeepsItsValuesInsteadOfThoseOfTwoWindowsAgo) {
  Segment seg = Segment::create(two_participants());
  // Window 0 writes 1, window 1 writes 2, windows 2 and 3 write nothing.
  auto solver = std::async(std::launch::async, [name = seg.name()] {
    Participant p(name, "a");
    std::ranges::fill(p.writeData("fa"), 0.5);  // initial data
    p.initialize({{"fa"}, {}, {}, {}});
    while (p.isCouplingOngoing()) {
      const std::uint64_t k = p.windowIndex();
      if (k < 2) std::ranges::fill(p.writeData("fa"), static_cast<double>(k + 1));
      p.advance(p.maxTimeStepSize());
    }
    p.finalize();
  });
  wait_state(seg, ParticipantState::Initialized);
  const std::size_t fa = 0;
  std::vector<double> window_end_values;
  for (std::uint64_t k = 0; k < 4; ++k) {
    command(seg, Command::Advance, k);
    wait_state(seg, ParticipantState::WindowDone);
    window_end_values.push_back(seg.slot(fa, static_cast<int>((k + 1) % 2))[4]);
  }
  command(seg, Command::Finish);
  wait_state(seg, ParticipantState::Finalized);
  solver.get();
  // Without the carry the window-2 slot would still hold window 0's 1.0.
  EXPECT_EQ(window_end_values, (std::vector<double>{1.0, 2.0, 2.0, 2.0}));
}

TEST(Participant, RefusesToDeclareWithoutAFieldTheSceneSaysItWrites) {
  Segment seg = Segment::create(two_participants());
  auto solver = std::async(std::launch::async, [name = seg.name()] {
    Participant p(name, "a");
    try {
      p.initialize({{}, {}, {}, {}});
    } catch (const ProtocolError& e) {
      p.abort(e.what());
      return std::string(e.what());
    }
    return std::string();
  });
  const std::string message = solver.get();
  EXPECT_NE(message.find("writes field 'fa' (a.writes)"), std::string::npos) << message;
}

TEST(Participant, RefusesDuplicateScalarsAndBadFieldFileNames) {
  Segment seg = Segment::create(two_participants());
  for (const Interface& bad :
       {Interface{{"fa"}, {}, {"x", "x"}, {}}, Interface{{"fa"}, {}, {}, {"../x.h5"}},
        Interface{{"fa"}, {}, {}, {"x.txt"}}, Interface{{"fa"}, {}, {}, {"a", "b", "c", "d", "e"}},
        // a target on a scalar that is no balance error, and targets that bound nothing
        Interface{{"fa"}, {}, {Scalar{"x", ScalarRole::EnergyIn, 1e-3}}, {}},
        Interface{{"fa"}, {}, {Scalar{"x", ScalarRole::BalanceError, -1e-3}}, {}},
        Interface{{"fa"}, {}, {Scalar{"x", ScalarRole::BalanceError, std::nan("")}}, {}}}) {
    auto solver = std::async(std::launch::async, [name = seg.name(), bad] {
      Participant p(name, "a");
      try {
        p.initialize(bad);
      } catch (const ProtocolError& e) {
        p.abort(e.what());
        return std::string(e.what());
      }
      return std::string();
    });
    EXPECT_FALSE(solver.get().empty());
  }
}

}  // namespace
}  // namespace blast::coupling
