// A full disk, as RLIMIT_FSIZE makes it (set by the shell before exec of the coupler, and
// inherited by the participants): the gas solver's HDF5 write fails with EFBIG instead of
// killing it with SIGXFSZ or crashing it at exit; the coupler's message names the file, the
// exit status is non-zero, and run.json and histories.csv are whole.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace blast::testing {
namespace {
using namespace std::chrono_literals;

TEST(FullDisk, FieldFileTooLargeIsReportedNamingTheFile) {
  const auto dir = scratch_dir("full-disk");
  const auto scene = write_scene(load_test_scene("FullDisk"), dir);
  // ulimit -f counts 512-byte blocks in dash: 50 KiB, about two output times of gas.h5.
  const std::string line = "ulimit -f 100 && exec '" + (bin_dir() / "coupler").string() +
                           "' --quiet '" + scene.string() + "'";
  const ProcessResult r = run_process({"/bin/sh", "-c", line}, 60s);
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.signal, 0) << r.output;
  const std::string file = (dir / "results" / "gas.h5").string();
  EXPECT_NE(r.output.find("cannot write HDF5 file '" + file + "' (File too large)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("participant 'gas'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("SIGSEGV"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("SIGXFSZ"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("SIGABRT"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exited with status 1"), std::string::npos) << r.output;
  std::ifstream report(dir / "results" / "run.json");
  ASSERT_TRUE(report.good());
  EXPECT_EQ(nlohmann::json::parse(report)["status"], "failed");
  std::ifstream in(dir / "results" / "histories.csv");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace blast::testing
