#include "tests/coupling/coupled_run.hpp"

#include "common/coupling/segment.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace blast::testing {
namespace fs = std::filesystem;

nlohmann::json load_test_scene(const std::string& name) {
  std::ifstream in(fs::path(BLAST_SOURCE_DIR) / "tests" / "coupling" / (name + ".json"));
  if (!in) throw std::runtime_error("no test scene " + name + ".json");
  return nlohmann::json::parse(in);
}

std::size_t column_of(const Histories& h, const std::string& name) {
  const std::size_t k = h.index(name);
  if (k == h.columns.size()) throw std::runtime_error("histories.csv has no column " + name);
  return k;
}

fs::path write_scene(const nlohmann::json& scene, const fs::path& dir) {
  nlohmann::json s = scene;
  s["scene"]["output"]["folder"] = (dir / "results").string();
  const fs::path file = dir / "scene.json";
  std::ofstream(file) << s.dump(2);
  return file;
}

ProcessResult run_coupler(const fs::path& scene, std::chrono::milliseconds limit,
                          const std::vector<std::string>& extra) {
  std::vector<std::string> argv{(bin_dir() / "coupler").string(), "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(scene.string());
  return run_process(argv, limit);
}

std::vector<std::string> segments_in_dev_shm() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator("/dev/shm")) {
    const std::string n = e.path().filename().string();
    if (n.rfind(coupling::Segment::prefix(), 0) == 0) out.push_back(n);
  }
  return out;
}

std::string word_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto from = at + key.size();
  const auto to = text.find_first_of(" )\n", from);
  return text.substr(from, to - from);
}

}  // namespace blast::testing
