// Hostile scene files (issue 12): limits checked before anything big is allocated or parsed
// (common/config/json_file.cpp), quantities several keys give together and the run's name
// (common/config/scene_limits.cpp). Each case here failed on the main of 2026-12-17 (d3a9ac8):
// a crash, a message without file or key, or a scene accepted that should not be.
#include "common/config/scene.hpp"
#include "common/config/scene_schema_sections.hpp"

#include "tests/unit/config/config_error.hpp"
#include "tests/unit/config/describers.hpp"
#include "tests/unit/config/scratch_folder.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace blast::config {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::error_of;

using test::kScene;

/// `text` of kScene with `from` replaced by `to` (which must be there).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = kScene;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// `depth` arrays nested in each other around a 1.
std::string nested(std::size_t depth) {
  return std::string(depth, '[') + "1" + std::string(depth, ']');
}

class HostileFile : public test::ScratchFolder {
 protected:
  fs::path write(const std::string& text) const { return ScratchFolder::write("x.json", text); }
  ConfigError load_error(const fs::path& file) const {
    return error_of([&] { (void)load_scene(file, test::bundled()); });
  }
  std::string message(const std::string& text) const { return load_error(write(text)).what(); }
};

TEST_F(HostileFile, RefusesNestingDeeperThan64BeforeBuildingIt) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path file = write(edited("[10, 10]", nested(100000)));
  const ConfigError e = load_error(file);
  std::string path = "grid.cells";  // the 65th level: the top object, grid, cells, 62 arrays
  for (int level = 0; level < 62; ++level) path += "[0]";
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": arrays and objects are nested more "
                                                        "than 64 deep at 'grid.cells[0]",
                                        0),
            0u)
      << e.what();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST_F(HostileFile, AcceptsNesting64Deep) {
  EXPECT_NO_THROW((void)load_json_file(write(nested(64))));
  std::string path;
  for (int level = 0; level < 64; ++level) path += "[0]";
  EXPECT_EQ(error_of([&] { (void)load_json_file(write(nested(65))); }).path(), path);
}

TEST_F(HostileFile, RefusesANumberBeyondADoubleWithItsPlaceAndKey) {
  const fs::path file = write(edited("0.1", "1e400"));
  const ConfigError e = load_error(file);
  EXPECT_EQ(e.path(), "grid.cell_size");
  EXPECT_EQ(std::string(e.what()),
            file.string() + ":3:34: the number 1e400 at 'grid.cell_size' is beyond the range of "
                            "a double (magnitude at most 1.8e308): write a smaller number");
  EXPECT_EQ(load_error(write(edited("[10, 10]", "[10, -1e999]"))).path(), "grid.cells[1]");
}

TEST_F(HostileFile, AcceptsMinusZeroDenormalsAndUnderflow) {
  const json read = load_json_file(write(R"([-0, -0.0, 4.9e-324, 1e-400, 1.7976931348623157e308])"));
  EXPECT_TRUE(std::signbit(read.at(1).get<double>()));
  EXPECT_GT(read.at(2).get<double>(), 0.0);
  EXPECT_EQ(read.at(3).get<double>(), 0.0);
}

TEST_F(HostileFile, RefusesLongStringsAndKeys) {
  EXPECT_NO_THROW((void)load_json_file(write("[\"" + std::string(4096, 'a') + "\"]")));
  const ConfigError e = load_error(write(edited("\"t\"", "\"" + std::string(4097, 'a') + "\"")));
  EXPECT_EQ(e.path(), "scene.name");
  EXPECT_NE(std::string(e.what()).find("the string at 'scene.name' has 4097 characters; at most "
                                       "4096 are allowed: shorten it"),
            std::string::npos)
      << e.what();
  const std::string key(5000, 'k');
  EXPECT_EQ(load_error(write(edited("\"scene\"", "\"" + key + "\": 1, \"scene\""))).path(), key);
}

TEST_F(HostileFile, RefusesAnArrayOfMoreThanAMillionElements) {
  std::string elements = "0";
  for (int i = 0; i < 1'000'000; ++i) elements += ",0";
  const std::string text = edited("[10, 10]", "[" + elements + "]");
  const ConfigError e = load_error(write(text));
  EXPECT_EQ(e.path(), "grid.cells");
  EXPECT_NE(std::string(e.what()).find("'grid.cells' has more than 1000000 elements"),
            std::string::npos)
      << e.what();
}

TEST_F(HostileFile, ChecksKeysGivenTwiceInLinearTime) {
  std::string members = "\"k0\": 0";
  for (int i = 1; i < 200'000; ++i) members += ", \"k" + std::to_string(i) + "\": 0";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(load_json_file(write("{" + members + "}")).size(), 200'000u);
  const ConfigError e = error_of([&] { (void)load_json_file(write("{" + members + ", \"k7\": 1}")); });
  EXPECT_EQ(e.path(), "k7");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST_F(HostileFile, RefusesWhatIsNotARegularFileBeforeOpeningIt) {
  const fs::path fifo = dir_ / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(std::string(load_error(fifo).what()),
            "cannot read scene file '" + fifo.string() +
                "': it is a FIFO (named pipe); give a regular JSON file");
  EXPECT_EQ(std::string(load_error("/dev/zero").what()),
            "cannot read scene file '/dev/zero': it is a character device; give a regular JSON "
            "file");
}

TEST_F(HostileFile, RefusesAFileOver16MiBWithoutReadingIt) {
  const fs::path file = write(kScene);
  fs::resize_file(file, 10'000'000'000);  // sparse: nothing is written
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(std::string(load_error(file).what()),
            "cannot read scene file '" + file.string() +
                "': it has 10000000000 bytes; at most 16777216 (16 MiB) are read: give the scene "
                "file itself, not data");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  fs::resize_file(file, 16u << 20);  // the limit itself is read: a scene, then NULs
  EXPECT_EQ(std::string(load_error(file).what()),
            file.string() + ":7:1: the file contains a NUL character; a scene file is text");
}

// --- quantities several keys give together ----------------------------------------------

json minimal_scene() { return json::parse(kScene); }

json with(const std::string& pointer, const json& value) {
  json scene = minimal_scene();
  scene[json::json_pointer(pointer)] = value;
  return scene;
}

ConfigError resolve_error(const json& scene) {
  return error_of([&] { (void)resolve_scene(scene, "", test::bundled()); });
}

TEST(DerivedLimits, RefuseAGridExtentBeyondADouble) {
  const ConfigError e = resolve_error(with("/grid/cell_size", 1e308));
  EXPECT_EQ(e.path(), "grid.cell_size");
  EXPECT_STREQ(e.what(), "grid.origin[0] + grid.cells[0] * grid.cell_size = 0 + 10 * 1e+308 m = "
                         "inf m: the grid's x extent must stay within +-10000000 m; use smaller "
                         "cells, fewer cells or an origin nearer 0");
  EXPECT_EQ(resolve_error(with("/grid/origin", {0.0, -1e308})).path(), "grid.cell_size");
}

TEST(DerivedLimits, RefuseCellsTooSmallToTellNodesApart) {
  json scene = with("/grid/origin", {1e6, 0.0});
  scene["grid"]["cell_size"] = 1e-6;
  const ConfigError e = resolve_error(scene);
  EXPECT_EQ(e.path(), "grid.cell_size");
  EXPECT_NE(std::string(e.what()).find("node coordinates would not be told apart"),
            std::string::npos);
}

TEST(DerivedLimits, RefuseAGridLargerThanTheMemory) {
  const json scene = with("/grid/cells", {9999, 9999});
  ASSERT_GT(available_memory(), 0.0);  // Linux: /proc/meminfo
  EXPECT_DOUBLE_EQ(grid_memory_estimate(scene), 1e8 * 512);
  if (grid_memory_estimate(scene) <= available_memory()) GTEST_SKIP() << "this machine fits it";
  const ConfigError e = resolve_error(scene);
  EXPECT_EQ(e.path(), "grid.cells");
  EXPECT_EQ(std::string(e.what()).rfind("grid.cells gives 100000000 grid nodes, which need about 52 "
                                        "GB (segment and gas arrays, 512 bytes a node)",
                                        0),
            0u)
      << e.what();
}

TEST(DerivedLimits, RefuseMoreThan1e8CouplingWindows) {
  const ConfigError tiny = resolve_error(with("/coupling/window", 1e-30));
  EXPECT_EQ(tiny.path(), "coupling.window");
  EXPECT_STREQ(tiny.what(), "(scene.end_time - scene.start_time) / coupling.window = (0.001 s - 0 "
                            "s) / 1e-30 s gives 1e+27 coupling windows; at most 100000000 are "
                            "allowed: use a longer coupling.window or an earlier scene.end_time");
  const ConfigError late = resolve_error(with("/scene/end_time", 1e308));
  EXPECT_NE(std::string(late.what()).find("(1e+308 s - 0 s) / 1e-06 s gives inf coupling windows"),
            std::string::npos)
      << late.what();
  EXPECT_NO_THROW((void)resolve_scene(with("/coupling/window", 1e-11), "", test::bundled()));
}

TEST(RunName, NamesOneFolderUnderResults) {
  for (const char* bad : {"..", "../x", "/tmp/abs", ".", "", ".hidden", "a/b", "a b", "a\\b"}) {
    const ConfigError e = resolve_error(with("/scene/name", bad));
    EXPECT_EQ(e.path(), "scene.name") << bad;
    EXPECT_NE(std::string(e.what()).find("a run's name is 1 to 64 characters of A-Z, a-z, 0-9, "
                                         "'.', '_', '-', not starting with '.'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(resolve_error(with("/scene/name", std::string(65, 'a'))).path(), "scene.name");
  for (const std::string& good : std::vector<std::string>{"a", "Blast-1.v2_final", std::string(64, 'a')})
    EXPECT_NO_THROW((void)resolve_scene(with("/scene/name", good), "", test::bundled())) << good;
}

TEST(RunName, OutputFolderIsAPathOfItsOwn) {
  for (const std::string& bad : std::vector<std::string>{".", "./", "././", "  ", std::string("out\0x", 5)}) {
    const ConfigError e = resolve_error(with("/scene/output/folder", bad));
    EXPECT_EQ(e.path(), "scene.output.folder") << bad;
  }
  for (const char* good : {"", "out", "/tmp/blast results", "../elsewhere", "a/./b"})
    EXPECT_NO_THROW((void)resolve_scene(with("/scene/output/folder", good), "", test::bundled()))
        << good;
}

}  // namespace
}  // namespace blast::config
