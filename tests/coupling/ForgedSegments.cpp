// Every participant program, given a forged or damaged segment on its command line, refuses
// it with a message and a non-zero exit: no crash, no hang (the checks are the participant
// library's: tests/unit/coupling/test_forged_segment.cpp holds them case by case).
#include "tests/coupling/coupled_run.hpp"
#include "tests/unit/coupling/forged_segments.hpp"

#include <gtest/gtest.h>

namespace blast::testing {
namespace {

using namespace std::chrono_literals;

TEST(ForgedSegments, EveryParticipantProgramRefusesEveryForgery) {
  const std::vector<std::string> programs = {"gas_solver", "solid_solver", "blast_test_linear_gas",
                                             "blast_test_linear_gas_c", "blast_test_tracer"};
  const auto forgeries = coupling::testing::forgeries();
  ASSERT_GE(forgeries.size(), 30u);
  int refused = 0;
  for (const auto& forgery : forgeries) {
    coupling::Segment seg = coupling::Segment::create(coupling::testing::valid_layout());
    forgery.apply(seg);
    for (const std::string& program : programs) {
      const ProcessResult r = run_process({(bin_dir() / program).string(), "--blast-segment",
                                           seg.name(), "--blast-participant", "gas",
                                           "--blast-scene", "/nonexistent/scene.json"},
                                          10s);
      EXPECT_EQ(r.signal, 0) << program << " with " << forgery.what << ":\n" << r.output;
      EXPECT_NE(r.exit_code, 0) << program << " with " << forgery.what << ":\n" << r.output;
      EXPECT_LT(r.seconds, 5.0) << program << " with " << forgery.what;
      EXPECT_FALSE(r.output.empty()) << program << " gave no message for " << forgery.what;
      refused += r.exit_code > 0 ? 1 : 0;
    }
  }
  std::printf("%d of %zu forged segments refused by the %zu participant programs\n", refused,
              forgeries.size() * programs.size(), programs.size());
}

}  // namespace
}  // namespace blast::testing
