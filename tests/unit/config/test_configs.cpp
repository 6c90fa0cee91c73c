// Every scene shipped under configs/ must resolve.
#include "common/config/scene.hpp"
#include "tests/unit/config/describers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace blast::config {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> scenes;
  const fs::path root = fs::path(BLAST_SOURCE_DIR) / "configs";
  if (!fs::is_directory(root)) return scenes;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      scenes.push_back(entry.path());
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(ShippedScenes, AllResolve) {
  const std::vector<fs::path> scenes = shipped_scenes();
  ASSERT_FALSE(scenes.empty()) << "no scene files under " BLAST_SOURCE_DIR "/configs";
  for (const fs::path& scene : scenes) {
    try {
      (void)load_scene(scene, test::bundled());
    } catch (const ConfigError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

}  // namespace
}  // namespace blast::config
