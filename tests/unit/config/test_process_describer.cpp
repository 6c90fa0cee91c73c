// The coupler's Describer (coupler/describe.hpp): a program that is missing, fails, prints
// garbage or never ends gives a ConfigError naming `<section>.executable`, within the time
// limit; one that describes itself gives its description and a scene resolved against it.
#include "common/config/scene.hpp"
#include "coupler/describe.hpp"

#include "tests/unit/config/config_error.hpp"
#include "tests/unit/config/describers.hpp"
#include "tests/unit/config/scratch_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace blast::config {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::error_of;

class ProcessDescriber : public test::ScratchFolder {
 protected:
  /// An executable shell script `name` in the test's folder; its path.
  std::string script(const std::string& name, const std::string& body) const {
    const fs::path file = dir_ / name;
    std::ofstream(file) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(file, fs::perms::owner_all);
    return file.string();
  }

  /// The error of describing `exe` as section "heat", and how long it took (s).
  std::pair<ConfigError, double> failure(const std::string& exe,
                                         std::chrono::milliseconds limit = 10s,
                                         std::size_t output_limit = 4u << 20) const {
    const coupler::ProcessDescriber describer(dir_, limit, output_limit);
    const auto start = std::chrono::steady_clock::now();
    ConfigError e = error_of([&] { (void)describer.describe("heat", exe, {}); });
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    EXPECT_EQ(e.path(), "heat.executable") << e.what();
    return {e, took.count()};
  }

  static bool says(const ConfigError& e, const std::string& fragment) {
    return std::string(e.what()).find(fragment) != std::string::npos;
  }
};

TEST_F(ProcessDescriber, NamesTheExecutableThatIsMissing) {
  const auto [e, took] = failure("no_such_program_anywhere");
  EXPECT_TRUE(says(e, "heat.executable: program 'no_such_program_anywhere' not found beside the "
                      "coupler (" + dir_.string() + ") nor on PATH"))
      << e.what();
  const auto [f, took2] = failure("./no/such/file");
  EXPECT_TRUE(says(f, "'./no/such/file' is not an executable file")) << f.what();
}

TEST_F(ProcessDescriber, NamesTheExecutableThatFails) {
  const auto [e, took] = failure(script("fails", "echo 'no model here' >&2\nexit 1"));
  EXPECT_TRUE(says(e, "--describe' exited with status 1, not 0; it said: no model here")) << e.what();
  const auto [k, took2] = failure(script("dies", "kill -9 $$"));
  EXPECT_TRUE(says(k, "was killed by signal 9")) << k.what();
}

TEST_F(ProcessDescriber, NamesTheExecutableThatPrintsGarbage) {
  const auto [e, took] = failure(script("garbage", "echo 'Usage: solver [options]'"));
  EXPECT_TRUE(says(e, "heat.executable: what '")) << e.what();
  EXPECT_TRUE(says(e, "printed: the output is not a JSON document")) << e.what();
  EXPECT_TRUE(says(e, "it begins with: \"Usage: solver [options]")) << e.what();
  const auto [m, took2] =
      failure(script("malformed", R"(echo '{"blastsim_describe": 1, "models": {"m": 3}}')"));
  EXPECT_TRUE(says(m, "models.m: expected an object {doc, writes, order, keys}, got 3")) << m.what();
  const auto [big, took3] = failure(script("chatty", "yes"), 10s, 1000);
  EXPECT_TRUE(says(big, "printed more than 1000 bytes; it was stopped")) << big.what();
  EXPECT_LT(took3, 5.0);
}

TEST_F(ProcessDescriber, StopsAnExecutableThatNeverEndsAtTheTimeLimit) {
  // The shell waits for sleep, which holds stdout open too: the whole group is killed.
  const auto [e, took] = failure(script("sleeps", "sleep 1000\necho '{}'"), 500ms);
  EXPECT_TRUE(says(e, "did not finish within 0.5 s and was killed")) << e.what();
  EXPECT_GE(took, 0.45);
  EXPECT_LT(took, 5.0);
  const auto [r, took2] = failure(script("reads", "read line\nsleep 1000"), 500ms);
  EXPECT_TRUE(says(r, "did not finish")) << r.what();  // stdin is /dev/null: read returns
}

TEST_F(ProcessDescriber, ReadsTheDescriptionAndResolvesASceneAgainstIt) {
  const fs::path doc = dir_ / "gas.json";
  std::ofstream(doc) << description_to_json(gas::description()).dump();
  // The arguments come first, --describe last.
  script("my_gas", "[ \"$1\" = --fast ] && [ \"$2\" = --describe ] || exit 7\ncat " + doc.string());
  const coupler::ProcessDescriber describer(dir_);
  EXPECT_EQ(description_to_json(describer.describe("heat", "my_gas", {"--fast"})),
            description_to_json(gas::description()));
  const auto [e, took] = failure("my_gas");
  EXPECT_TRUE(says(e, "exited with status 7")) << e.what();

  const nlohmann::json scene = {
      {"scene", {{"name", "t"}, {"end_time", 1e-3}}},
      {"grid", {{"cell_size", 0.1}, {"cells", {4, 4}}}},
      {"coupling", {{"window", 1e-6}}},
      {"heat", {{"executable", "my_gas"}, {"arguments", {"--fast"}}, {"ambient_pressure", 2e5}}}};
  const nlohmann::json resolved = resolve_scene(scene, "s.json", describer);
  EXPECT_EQ(resolved.at("heat").at("model"), "porous-flow");
  EXPECT_EQ(resolved.at("heat").at("writes"), nlohmann::json::parse(R"(["pressure"])"));
  EXPECT_EQ(resolved.at("heat").at("permeability_max"), 3e-8);
  nlohmann::json typo = scene;
  typo["heat"]["ambient_presure"] = 1e5;
  EXPECT_STREQ(error_of([&] { (void)resolve_scene(typo, "s.json", describer); }).what(),
               "s.json: unknown key 'heat.ambient_presure'; did you mean 'heat.ambient_pressure'?");
}

}  // namespace
}  // namespace blast::config
