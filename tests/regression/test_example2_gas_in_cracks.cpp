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

struct NodeClasses {
  std::vector<double> cracked, intact, free;  ///< gas pressures (Pa) per class
};

/// What the run wrote at 0.2 ms: the G-mesh, the gas pressures, the rock's mesh and damage.
struct LastStep {
  std::int64_t n = 0;  ///< cells a side
  double a = 0, x0 = 0, y0 = 0;
  double ambient = 0;  ///< the pressure of a corner node at the start, far from the charge
  std::vector<double> p, xy, damage;
  std::vector<std::int64_t> tri;
};

void read_last_step(const SceneRun& run, LastStep& out) {
  const io::H5File gas = io::H5File::open_read(run.results / "gas.h5");
  const io::H5File solid = io::H5File::open_read(run.results / "solid.h5");
  const auto gsteps = gas.steps(), ssteps = solid.steps();
  ASSERT_EQ(gsteps.size(), 3u);
  ASSERT_EQ(ssteps.size(), 3u);
  ASSERT_NEAR(gsteps.back().time, 2e-4, 1e-12);
  out.ambient = gas.read_doubles(gsteps.front().group + "/pressure").front();
  out.p = gas.read_doubles(gsteps.back().group + "/pressure");
  out.xy = solid.read_doubles(ssteps.back().group + "/coordinates");
  out.tri = solid.read_ints(ssteps.back().group + "/connectivity");
  out.damage = solid.read_doubles(ssteps.back().group + "/damage");
  const json& grid = run.scene["grid"];
  out.n = grid["cells"][0].get<std::int64_t>();
  out.a = grid["cell_size"].get<double>();
  out.x0 = grid["origin"][0].get<double>();
  out.y0 = grid["origin"][1].get<double>();
  ASSERT_EQ(out.p.size(), static_cast<std::size_t>((out.n + 1) * (out.n + 1)));
}

/// Per G-cell: holds rock, holds a cracked element (by the elements' centroids).
void cell_contents(const LastStep& st, std::vector<std::uint8_t>& rock,
                   std::vector<std::uint8_t>& cracked) {
  const std::int64_t n = st.n;
  rock.assign(static_cast<std::size_t>(n * n), 0);
  cracked.assign(rock.size(), 0);
  for (std::size_t e = 0; e < st.damage.size(); ++e) {
    double cx = 0, cy = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      cx += st.xy[2 * static_cast<std::size_t>(st.tri[3 * e + k])] / 3;
      cy += st.xy[2 * static_cast<std::size_t>(st.tri[3 * e + k]) + 1] / 3;
    }
    const auto i = static_cast<std::int64_t>(std::floor((cx - st.x0) / st.a));
    const auto j = static_cast<std::int64_t>(std::floor((cy - st.y0) / st.a));
    if (i < 0 || j < 0 || i >= n || j >= n) continue;
    rock[static_cast<std::size_t>(i + n * j)] = 1;
    if (st.damage[e] > 0) cracked[static_cast<std::size_t>(i + n * j)] = 1;
  }
}

/// The pressures of the nodes whose support lies outside the original hole (0.33 x 0.33 m at
/// the centre; a node's support is [x - a, x + a]²), by what their support holds.
NodeClasses classify(const LastStep& st) {
  std::vector<std::uint8_t> rock, cracked;
  cell_contents(st, rock, cracked);
  const std::int64_t n = st.n;
  const double half_hole = 0.165, a = st.a;
  NodeClasses classes;
  for (std::int64_t j = 0; j <= n; ++j)
    for (std::int64_t i = 0; i <= n; ++i) {
      const double x = st.x0 + a * static_cast<double>(i), y = st.y0 + a * static_cast<double>(j);
      if (std::max(std::abs(x), std::abs(y)) - a < half_hole) continue;  // touches the hole
      bool has_rock = false, has_crack = false;
      for (std::int64_t cj = j - 1; cj <= j; ++cj)
        for (std::int64_t ci = i - 1; ci <= i; ++ci) {
          if (ci < 0 || cj < 0 || ci >= n || cj >= n) continue;
          has_rock = has_rock || rock[static_cast<std::size_t>(ci + n * cj)];
          has_crack = has_crack || cracked[static_cast<std::size_t>(ci + n * cj)];
        }
      const double pn = st.p[static_cast<std::size_t>(i + (n + 1) * j)];
      (has_crack ? classes.cracked : has_rock ? classes.intact : classes.free).push_back(pn);
    }
  return classes;
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

std::ptrdiff_t above(const std::vector<double>& v, double limit) {
  return std::count_if(v.begin(), v.end(), [&](double q) { return q > limit; });
}

TEST(Example2GasInCracks, GasReachesOpenCracksWhileIntactRockStaysAtAmbient) {
  const SceneRun run =
      run_scene(fs::path(BLAST_SOURCE_DIR) / "configs/examples/example2-gmesh3.json",
                "example2-gas-in-cracks", [](json& s) {
                  s["scene"]["end_time"] = 2e-4;
                  s["scene"]["output"]["every"] = 1e-4;
                });
  ASSERT_EQ(run.process.exit_code, 0);
  LastStep st;
  ASSERT_NO_FATAL_FAILURE(read_last_step(run, st));
  const NodeClasses classes = classify(st);
  const double ambient = st.ambient;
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
