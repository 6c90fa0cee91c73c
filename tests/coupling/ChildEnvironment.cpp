// The environment the coupler gives its participants (coupler/child_process.cpp): OpenMP
// threads wait passively unless the user's environment or the coupler's overrides say
// otherwise (docs/SOLID.md, "Threads": spinning threads made a 2-thread solid 5x slower than
// one thread on a loaded machine).
#include "coupler/child_process.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

namespace blast::coupler {
namespace {

/// The lines `env` prints when started as a participant would be.
std::string environment_of_child(const std::vector<std::string>& overrides) {
  const std::filesystem::path log =
      std::filesystem::temp_directory_path() /
      ("blast-child-env-" + std::to_string(::getpid()) + ".log");
  ChildProcess child = ChildProcess::spawn("env", "/usr/bin/env", {}, log, overrides);
  for (int k = 0; k < 1000 && !child.poll(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(child.succeeded()) << child.describe_exit();
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(log);
  return "\n" + text;
}

TEST(ChildEnvironment, OpenMpThreadsWaitPassivelyByDefault) {
  ::unsetenv("OMP_WAIT_POLICY");
  const std::string env = environment_of_child({"OMP_NUM_THREADS=2"});
  EXPECT_NE(env.find("\nOMP_WAIT_POLICY=PASSIVE\n"), std::string::npos) << env;
  EXPECT_NE(env.find("\nOMP_NUM_THREADS=2\n"), std::string::npos) << env;
}

TEST(ChildEnvironment, TheUsersWaitPolicyIsKept) {
  ::setenv("OMP_WAIT_POLICY", "ACTIVE", 1);
  const std::string env = environment_of_child({});
  ::unsetenv("OMP_WAIT_POLICY");
  EXPECT_NE(env.find("\nOMP_WAIT_POLICY=ACTIVE\n"), std::string::npos) << env;
  EXPECT_EQ(env.find("PASSIVE"), std::string::npos) << env;
}

TEST(ChildEnvironment, AnOverrideOfTheWaitPolicyIsKept) {
  ::unsetenv("OMP_WAIT_POLICY");
  const std::string env = environment_of_child({"OMP_WAIT_POLICY=ACTIVE"});
  EXPECT_NE(env.find("\nOMP_WAIT_POLICY=ACTIVE\n"), std::string::npos) << env;
  EXPECT_EQ(env.find("PASSIVE"), std::string::npos) << env;
}

TEST(ChildEnvironment, BusyShareOfTwoProcStatLines) {
  // user 100, system 50, idle 100, iowait 0 of 250 (hundredths of a second): 60 % busy.
  EXPECT_DOUBLE_EQ(busy_share("cpu  100 0 50 800 50 0 0 0 0 0", "cpu  200 0 100 900 50 0 0 0 0 0"),
                   0.6);
  // iowait counts as idle; steal as busy.
  EXPECT_DOUBLE_EQ(busy_share("cpu  0 0 0 0 0 0 0 0", "cpu  0 0 0 50 50 0 0 100"), 0.5);
  EXPECT_EQ(busy_share("cpu  1 2 3", "cpu  1 2 3"), -1);                      // too short
  EXPECT_EQ(busy_share("cpu0 1 2 3 4 5", "cpu0 2 3 4 5 6"), -1);              // not the total
  EXPECT_EQ(busy_share("cpu  1 2 3 4 5", "cpu  1 2 3 4 5"), -1);              // no time passed
  EXPECT_EQ(busy_share("cpu  1 2 3 4 5", "cpu  1 2 3 4 5 6"), -1);            // other fields
}

}  // namespace
}  // namespace blast::coupler
