// Example 2 on G-mesh 3 (the shipped scene, to 0.2 ms): the gas reaches the cracks. At
// 0.2 ms the cracks have run from the hole into part of the rock. Every G-node whose support
// (its four cells) lies wholly outside the original hole is classed by what its support holds
// at that time, read from solid.h5:
//   * cracked: rock with at least one cracked element (damage > 0);
//   * intact:  rock, none cracked;
//   * free:    no rock at all (the space around the block).
// The gas must have reached cracked nodes (pressure well above ambient at several of them),
// while the intact rock and the space around the block stay at ambient: the min-porosity
// permeability keeps gas out of sealed rock (docs/PHYSICS.md §3) and the gas front has not left
// the block.
#include "common/io/h5_file.hpp"
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

enum class Support { cracked, intact, free };

struct NodeClasses {
  std::vector<double> cracked, intact, free;  ///< gas pressures (Pa) per class
};

TEST(Example2GasInCracks, GasReachesOpenCracksWhileIntactRockStaysAtAmbient) {
  const SceneRun run =
      run_scene(fs::path(BLAST_SOURCE_DIR) / "configs/examples/example2-gmesh3.json",
                "example2-gas-in-cracks", [](json& s) {
                  s["scene"]["end_time"] = 2e-4;
                  s["scene"]["output"]["every"] = 1e-4;
                });
  ASSERT_EQ(run.process.exit_code, 0);
  const json& scene = run.scene;

  const io::H5File gas = io::H5File::open_read(run.results / "gas.h5");
  const io::H5File solid = io::H5File::open_read(run.results / "solid.h5");
  const auto gsteps = gas.steps(), ssteps = solid.steps();
  ASSERT_EQ(gsteps.size(), 3u);
  ASSERT_EQ(ssteps.size(), 3u);
  ASSERT_NEAR(gsteps.back().time, 2e-4, 1e-12);
  const std::vector<double> p0 = gas.read_doubles(gsteps.front().group + "/pressure");
  const std::vector<double> p = gas.read_doubles(gsteps.back().group + "/pressure");
  const std::vector<double> xy = solid.read_doubles(ssteps.back().group + "/coordinates");
  const std::vector<std::int64_t> tri = solid.read_ints(ssteps.back().group + "/connectivity");
  const std::vector<double> damage = solid.read_doubles(ssteps.back().group + "/damage");

  const auto n = scene["grid"]["cells"][0].get<std::int64_t>();
  const double a = scene["grid"]["cell_size"].get<double>();
  const double x0 = scene["grid"]["origin"][0].get<double>(), y0 = scene["grid"]["origin"][1];
  ASSERT_EQ(p.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
  const double ambient = p0.front();  // a corner node, far from the charge

  // Cells holding rock, and cells holding a cracked element, by the element's centroid.
  std::vector<std::uint8_t> rock(static_cast<std::size_t>(n * n), 0), cracked(rock.size(), 0);
  for (std::size_t e = 0; e < damage.size(); ++e) {
    double cx = 0, cy = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      cx += xy[2 * static_cast<std::size_t>(tri[3 * e + k])] / 3;
      cy += xy[2 * static_cast<std::size_t>(tri[3 * e + k]) + 1] / 3;
    }
    const auto i = static_cast<std::int64_t>(std::floor((cx - x0) / a));
    const auto j = static_cast<std::int64_t>(std::floor((cy - y0) / a));
    if (i < 0 || j < 0 || i >= n || j >= n) continue;
    rock[static_cast<std::size_t>(i + n * j)] = 1;
    if (damage[e] > 0) cracked[static_cast<std::size_t>(i + n * j)] = 1;
  }

  // The original hole: 0.33 x 0.33 m at the centre. A node's support is [x - a, x + a]².
  const double half_hole = 0.165;
  NodeClasses classes;
  for (std::int64_t j = 0; j <= n; ++j)
    for (std::int64_t i = 0; i <= n; ++i) {
      const double x = x0 + a * static_cast<double>(i), y = y0 + a * static_cast<double>(j);
      if (std::max(std::abs(x), std::abs(y)) - a < half_hole) continue;  // touches the hole
      bool has_rock = false, has_crack = false;
      for (std::int64_t cj = j - 1; cj <= j; ++cj)
        for (std::int64_t ci = i - 1; ci <= i; ++ci) {
          if (ci < 0 || cj < 0 || ci >= n || cj >= n) continue;
          has_rock = has_rock || rock[static_cast<std::size_t>(ci + n * cj)];
          has_crack = has_crack || cracked[static_cast<std::size_t>(ci + n * cj)];
        }
      const double pn = p[static_cast<std::size_t>(i + (n + 1) * j)];
      (has_crack ? classes.cracked : has_rock ? classes.intact : classes.free).push_back(pn);
    }

  const auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  const auto above = [](const std::vector<double>& v, double limit) {
    return std::count_if(v.begin(), v.end(), [&](double q) { return q > limit; });
  };
  std::printf(
      "t = 0.2 ms, ambient %.6g Pa: cracked nodes %zu (%td above 2x ambient, max %.4g Pa), "
      "intact %zu (max %.6g Pa), free %zu (max %.6g Pa)\n",
      ambient, classes.cracked.size(), above(classes.cracked, 2 * ambient), max_of(classes.cracked),
      classes.intact.size(), max_of(classes.intact), classes.free.size(), max_of(classes.free));

  // Both kinds of rock exist at 0.2 ms: the cracks are on their way through the block.
  ASSERT_GE(classes.cracked.size(), 20u);
  ASSERT_GE(classes.intact.size(), 20u);
  // The gas is in the cracks: pressure above twice the ambient at ten or more cracked nodes,
  // and two orders of magnitude above it at one at least.
  EXPECT_GE(above(classes.cracked, 2 * ambient), 10);
  EXPECT_GT(max_of(classes.cracked), 100 * ambient);
  // ... and nowhere else: the intact rock and the free space stay within 1 % of the ambient.
  EXPECT_LT(max_of(classes.intact), 1.01 * ambient);
  EXPECT_LT(max_of(classes.free), 1.01 * ambient);
}

}  // namespace
}  // namespace blast::testing
