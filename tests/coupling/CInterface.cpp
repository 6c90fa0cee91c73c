// A gas participant written in C against blast_participant.h (as a third-party solver would
// be) reproduces the C++ participant of the same model, window by window.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

namespace blast::testing {
namespace {

Histories run(const nlohmann::json& scene, const std::string& name) {
  const auto dir = scratch_dir(name);
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_histories(dir / "results" / "histories.csv");
}

TEST(CInterface, CGasParticipantMatchesTheCppOne) {
  const nlohmann::json cpp = load_test_scene("CInterface");
  nlohmann::json c = cpp;
  c["gas"] = {{"model", "external"}, {"executable", (bin_dir() / "blast_test_linear_gas_c").string()}};
  const Histories a = run(cpp, "cpp-gas");
  const Histories b = run(c, "c-gas");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 50u);
  for (const char* col : {"gas.first", "gas.last", "gas.mean", "solid.first", "solid.last"}) {
    const std::size_t ia = a.column(col), ib = b.column(col);
    for (std::size_t k = 0; k < a.rows.size(); ++k)
      ASSERT_NEAR(a.rows[k][ia], b.rows[k][ib], 1e-13 * (1.0 + std::abs(a.rows[k][ia])))
          << col << " in window " << k;
  }
  EXPECT_GT(std::abs(a.last()[a.column("gas.mean")]), 1e-3);  // the gas really was driven
}

}  // namespace
}  // namespace blast::testing
