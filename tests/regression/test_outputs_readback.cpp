// The outputs a user opens: a coupled gas–solid run writes scene.xdmf over gas.h5 and
// solid.h5; every HDF5 dataset the XDMF file references exists, with the shape the XDMF
// declares, and the topology's sizes agree with the geometry's and the attributes'.
#include "common/io/h5_file.hpp"
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::uint64_t> dims(const std::string& text) {
  std::vector<std::uint64_t> d;
  std::istringstream in(text);
  for (std::uint64_t v; in >> v;) d.push_back(v);
  return d;
}

struct Reference {
  std::vector<std::uint64_t> dimensions;
  std::string file, dataset;
};

/// Every <DataItem Format="HDF" ... Dimensions="..">file:/path</DataItem> of the document.
std::vector<Reference> hdf_references(const std::string& xdmf) {
  static const std::regex item(
      R"re(<DataItem Format="HDF"[^>]*Dimensions="([0-9 ]+)"[^>]*>([^:<]+):([^<]+)</DataItem>)re");
  std::vector<Reference> out;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), item); it != std::sregex_iterator();
       ++it)
    out.push_back({dims((*it)[1]), (*it)[2], (*it)[3]});
  return out;
}

TEST(OutputsReadBack, EveryDatasetTheXdmfReferencesExistsWithItsShape) {
  const SceneRun run = run_scene(
      fs::path(BLAST_SOURCE_DIR) / "tests/regression/OutputsReadBack.json", "outputs-read-back");
  ASSERT_EQ(run.process.exit_code, 0);
  const fs::path& results = run.results;
  const std::string xdmf = read_text(results / "scene.xdmf");
  const std::vector<Reference> refs = hdf_references(xdmf);
  // Three output times (0, 5e-5, 1e-4 s), gas and solid fields at each.
  ASSERT_GE(refs.size(), 3u * 2u) << xdmf;
  std::size_t gas = 0, solid = 0;
  for (const Reference& ref : refs) {
    ASSERT_TRUE(ref.file == "gas.h5" || ref.file == "solid.h5") << ref.file;
    const io::H5File h5 = io::H5File::open_read(results / ref.file);
    ASSERT_TRUE(h5.exists(ref.dataset)) << ref.file << ":" << ref.dataset;
    auto shape = h5.shape(ref.dataset);  // gas arrays: declared on the grid's one layer
    if (ref.file == "gas.h5") shape.insert(shape.begin(), 1);
    EXPECT_EQ(shape, ref.dimensions) << ref.file << ":" << ref.dataset;
    (ref.file == "gas.h5" ? gas : solid)++;
  }
  EXPECT_GT(gas, 0u);
  EXPECT_GT(solid, 0u);

  // The times of the temporal collections (one per file) are the output times of both files.
  const std::regex time_re(R"re(<Time Value="([^"]+)"/>)re");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), time_re);
       it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1]));
  std::ranges::sort(times);
  times.erase(std::unique(times.begin(), times.end()), times.end());
  ASSERT_EQ(times.size(), 3u) << xdmf;
  for (const char* f : {"gas.h5", "solid.h5"}) {
    const auto steps = io::H5File::open_read(results / f).steps();
    ASSERT_EQ(steps.size(), times.size()) << f;
    for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_NEAR(steps[k].time, times[k], 1e-15) << f;
  }

  // The solid's topology: as many triangles as the connectivity has rows, node indices in
  // range of the coordinates of the same step.
  const io::H5File s = io::H5File::open_read(results / "solid.h5");
  for (const auto& st : s.steps()) {
    const std::string g = st.group;
    const auto conn = s.read_ints(g + "/connectivity");
    const auto xy = s.shape(g + "/coordinates");
    ASSERT_EQ(xy.size(), 2u);
    for (const std::int64_t n : conn) ASSERT_TRUE(n >= 0 && static_cast<std::uint64_t>(n) < xy[0]);
    for (const auto& name : s.datasets(g)) {
      const auto sh = s.shape(g + "/" + name);
      ASSERT_FALSE(sh.empty());
      // Per-node fields have a row per node, per-triangle fields a row per triangle.
      EXPECT_TRUE(sh[0] == xy[0] || sh[0] == s.shape(g + "/connectivity")[0]) << name;
    }
  }
}

}  // namespace
}  // namespace blast::testing
