// Reading scene files: every way reading can fail names the file, and the line and column
// of a syntax error.
#include "common/config/scene.hpp"

#include "tests/unit/config/config_error.hpp"
#include "tests/unit/config/describers.hpp"
#include "tests/unit/config/scratch_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace blast::config {
namespace {

namespace fs = std::filesystem;
using test::error_of;

using test::kScene;

/// A fresh folder for each test, removed afterwards.
class SceneFile : public test::ScratchFolder {
 protected:
  std::string load_error(const fs::path& file) const {
    return error_of([&] { (void)load_scene(file, test::bundled()); }).what();
  }
};

TEST_F(SceneFile, LoadsAValidScene) {
  const nlohmann::json scene = load_scene(write("ok.json", kScene), test::bundled());
  EXPECT_EQ(scene.at("scene").at("name"), "t");
  EXPECT_EQ(scene.at("coupling").at("scheme"), "serial-explicit");
}

TEST_F(SceneFile, PrefixesSchemaErrorsWithTheFileName) {
  std::string text = kScene;
  text.replace(text.find("1e-6"), 4, "-1e-6");
  const fs::path file = write("x.json", text);
  const ConfigError e = error_of([&] { (void)load_scene(file, test::bundled()); });
  EXPECT_EQ(e.path(), "coupling.window");
  EXPECT_EQ(std::string(e.what()),
            file.string() + ": coupling.window must be in (0, inf) s, got -1e-06");
}

TEST_F(SceneFile, GivesTheLineAndColumnOfASyntaxError) {
  std::string text = kScene;
  text.replace(text.find("0.1,"), 4, "0.1 ");  // the comma after cell_size is missing
  const fs::path file = write("x.json", text);
  // The column is that of the last character read: the end of the unexpected "cells".
  EXPECT_EQ(load_error(file), file.string() +
                                  ":3:41: malformed JSON: syntax error while parsing object - "
                                  "unexpected string literal; expected '}'");
}

TEST_F(SceneFile, GivesTheLineAndColumnOfAnUnexpectedEnd) {
  const fs::path file = write("x.json", "{\n  \"scene\": {\n");
  EXPECT_EQ(load_error(file), file.string() +
                                  ":3:1: malformed JSON: syntax error while parsing object key - "
                                  "unexpected end of input; expected string literal");
}

TEST_F(SceneFile, GivesTheLineOfAnUnterminatedString) {
  const fs::path file = write("x.json", "{\n  \"scene\": {\"name\": \"ab\n}}");
  const std::string message = load_error(file);
  // Column 24 is the newline inside the string (nlohmann itself would say column 0).
  EXPECT_EQ(message.rfind(file.string() + ":2:24: malformed JSON: syntax error while parsing "
                                          "value - invalid string: control character U+000A",
                          0),
            0u)
      << message;
}

TEST_F(SceneFile, RejectsAKeyGivenTwice) {
  std::string text = kScene;
  text.replace(text.find("\"name\": \"t\""), 11, R"("name": "t", "name": "u")");
  const fs::path file = write("x.json", text);
  const ConfigError e = error_of([&] { (void)load_scene(file, test::bundled()); });
  EXPECT_EQ(e.path(), "scene.name");
  EXPECT_EQ(std::string(e.what()),
            file.string() + ": key 'scene.name' is given twice; keep only one");
}

TEST_F(SceneFile, RejectsAKeyGivenTwiceInsideAnArray) {
  const fs::path file = write("x.json", R"({"a": [1, {"x": 1}, {"x": 1, "y": [], "x": 2}]})");
  EXPECT_EQ(std::string(error_of([&] { (void)load_json_file(file); }).what()),
            file.string() + ": key 'a[2].x' is given twice; keep only one");
}

TEST_F(SceneFile, AcceptsTheSameKeyInDifferentObjects) {
  const fs::path file =
      write("x.json", R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 3}, {"x": 4}]})");
  EXPECT_EQ(load_json_file(file).at("c").at(1).at("x"), 4);
}

TEST_F(SceneFile, RejectsAMissingFile) {
  const fs::path file = dir_ / "nope.json";
  EXPECT_EQ(load_error(file),
            "cannot open scene file '" + file.string() + "': No such file or directory");
  EXPECT_EQ(std::string(error_of([&] { (void)load_json_file(file); }).what()),
            "cannot open JSON file '" + file.string() + "': No such file or directory");
}

TEST_F(SceneFile, RejectsADirectory) {
  EXPECT_EQ(load_error(dir_),
            "cannot read scene file '" + dir_.string() + "': it is a directory, not a file");
}

TEST_F(SceneFile, RejectsAnEmptyFile) {
  for (const char* text : {"", " \n\t\n"}) {
    const fs::path file = write("empty.json", text);
    EXPECT_EQ(load_error(file), file.string() + ": the file is empty; expected a JSON document");
  }
}

TEST_F(SceneFile, RejectsAFileThatIsNotAnObject) {
  const fs::path file = write("x.json", "[1, 2]");
  EXPECT_EQ(load_error(file),
            file.string() + ": top level: expected an object, got [1,2] (an array)");
}

}  // namespace
}  // namespace blast::config
