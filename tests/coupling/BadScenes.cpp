// Bad scenes through the real coupler: each exits non-zero, quickly, without a crash, with
// a message that names the file and the JSON path (or line) and says what is wrong.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

namespace blast::testing {
namespace {

struct BadScene {
  std::string file;                    // in tests/coupling/bad_scenes/
  std::vector<std::string> expected;   // fragments of the message
};

void PrintTo(const BadScene& s, std::ostream* os) { *os << s.file; }

class BadScenes : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadScenes, ExitNonZeroWithAMessageNamingThePath) {
  const BadScene& c = GetParam();
  const auto file = std::filesystem::path(BLAST_SOURCE_DIR) / "tests/coupling/bad_scenes" / c.file;
  const auto r = run_coupler(file, std::chrono::seconds(20));
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.signal, 0) << "crashed:\n" << r.output;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_LT(r.seconds, 10.0);
  for (const auto& e : c.expected) EXPECT_NE(r.output.find(e), std::string::npos) << "missing '" << e << "' in:\n" << r.output;
  EXPECT_EQ(r.output.find("started participant"), std::string::npos) << "a process was started";
}

INSTANTIATE_TEST_SUITE_P(
    Coupler, BadScenes,
    ::testing::Values(
        BadScene{"unknown_key.json", {"unknown_key.json", "coupling.windwo", "did you mean 'coupling.window'"}},
        BadScene{"wrong_type.json", {"wrong_type.json", "grid.cell_size", "expected a number", "\"0.5\""}},
        BadScene{"out_of_range.json", {"out_of_range.json", "coupling.window", "-1e-05"}},
        BadScene{"missing_key.json", {"missing_key.json", "scene.end_time"}},
        BadScene{"missing_executable.json", {"solid.executable", "no_such_solver"}},
        BadScene{"malformed.json", {"malformed.json:4:38:", "malformed JSON"}},
        BadScene{"bad_choice.json", {"coupling.scheme", "'serial'", "serial-explicit"}},
        BadScene{"nothing_to_run.json", {"neither a 'solid' nor a 'gas' section"}},
        BadScene{"does_not_exist.json", {"does_not_exist.json", "cannot open"}}),
    [](const ::testing::TestParamInfo<BadScene>& p) {
      return p.param.file.substr(0, p.param.file.find('.'));
    });

}  // namespace
}  // namespace blast::testing
