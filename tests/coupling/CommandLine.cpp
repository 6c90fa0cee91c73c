// The coupler's command line: --print-config, --list-keys, usage errors.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace blast::testing {
namespace {
using namespace std::chrono_literals;

std::string coupler() { return (bin_dir() / "coupler").string(); }

TEST(CommandLine, PrintConfigPrintsTheResolvedScene) {
  const auto dir = scratch_dir("print-config");
  const auto scene = write_scene(load_test_scene("CInterface"), dir);
  const auto r = run_process({coupler(), "--print-config", scene.string()}, 20s);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["coupling"]["timeout"], 30.0);                     // a default, filled in
  EXPECT_EQ(j["solid"]["executable"], "blast_test_linear_solid");  // the model's default
  EXPECT_EQ(j["grid"]["thickness"], 1.0);
  EXPECT_FALSE(std::filesystem::exists(dir / "results")) << "--print-config ran the scene";
}

TEST(CommandLine, ListKeysDocumentsEveryKey) {
  const auto r = run_process(
      {coupler(), "--list-keys", "--describe-executable", "solid=blast_test_linear_solid"}, 20s);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"| scene.end_time |", "| grid.cell_size |", "| coupling.window |",
                          "| coupling.timeout |", "solid(model=linear-ode).time_step"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
}

TEST(CommandLine, SceneKeysDocumentIsCurrent) {
  // As scripts/update-scene-keys.sh runs it: the core keys and the bundled models'.
  const auto r = run_process({coupler(), "--list-keys", "--describe-executable", "gas=gas_solver",
                              "--describe-executable", "solid=solid_solver"},
                             20s);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(std::filesystem::path(BLAST_SOURCE_DIR) / "docs" / "SCENE-KEYS.md");
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_NE(doc.str().find(r.output), std::string::npos)
      << "docs/SCENE-KEYS.md is out of date with the scene schema: run "
         "scripts/update-scene-keys.sh";
}

TEST(CommandLine, MissingSceneIsAUsageError) {
  const auto r = run_process({coupler()}, 20s);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give a scene file"), std::string::npos) << r.output;
  const auto bad = run_process({coupler(), "--no-such-option", "x.json"}, 20s);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(bad.signal, 0);
}

}  // namespace
}  // namespace blast::testing
