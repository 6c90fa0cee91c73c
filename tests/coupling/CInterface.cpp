// Gas participants written in C and in Python (ctypes) against blast_participant.h, as a
// third-party solver would be, reproduce the C++ participant of the same model, window by
// window.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace blast::testing {
namespace {

Histories run(const nlohmann::json& scene, const std::string& name) {
  const auto dir = scratch_dir(name);
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_histories(dir / "results" / "histories.csv");
}

/// Runs the C++ gas and `external` in its place; their histories must agree to round-off.
void expect_same_as_cpp(const std::string& name, const std::string& external) {
  const nlohmann::json cpp = load_test_scene("CInterface");
  nlohmann::json other = cpp;
  other["gas"] = {{"model", "external"}, {"executable", external}};
  const Histories a = run(cpp, "cpp-gas-" + name);
  const Histories b = run(other, name + "-gas");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 50u);
  for (const char* col : {"gas.first", "gas.last", "gas.mean", "solid.first", "solid.last"}) {
    const std::size_t ia = column_of(a, col), ib = column_of(b, col);
    for (std::size_t k = 0; k < a.rows.size(); ++k)
      ASSERT_NEAR(a.rows[k][ia], b.rows[k][ib], 1e-13 * (1.0 + std::abs(a.rows[k][ia])))
          << name << ": " << col << " in window " << k;
  }
  EXPECT_GT(std::abs(a.last("gas.mean")), 1e-3);  // the gas really was driven
}

TEST(CInterface, CGasParticipantMatchesTheCppOne) {
  expect_same_as_cpp("c", (bin_dir() / "blast_test_linear_gas_c").string());
}

TEST(CInterface, PythonGasParticipantThroughCtypesMatchesTheCppOne) {
  ::setenv("BLAST_PARTICIPANT_LIBRARY", BLAST_PARTICIPANT_LIBRARY, 1);
  expect_same_as_cpp("python", std::string(BLAST_SOURCE_DIR) +
                                   "/tests/coupling/participants/linear_gas.py");
}

}  // namespace
}  // namespace blast::testing
