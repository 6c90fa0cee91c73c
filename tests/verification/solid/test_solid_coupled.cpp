// The solid-only scenes run through the real coupler, with no gas process:
//   * configs/examples/solid-only-pressurised-hole.json at a short end time: exit 0,
//     histories.csv, solid.h5 read back step by step, scene.xdmf;
//   * configs/verification/solid-lame-dynamic.json (S3 dynamic, docs/PHYSICS.md §4, through the
//     scene file, the coupler and solid.h5): the front reaches a + c_p t within 2 element
//     sizes, as in S3Lame.DynamicFrontArrivesAtTheWaveSpeed.
#include "common/io/h5_file.hpp"
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;

fs::path shipped(const std::string& file) { return fs::path(BLAST_SOURCE_DIR) / file; }

/// histories.csv: one row per window, the solid's columns finite, energy balanced.
void expect_histories(const Histories& h) {
  ASSERT_EQ(h.rows.size(), 20u);  // windows of 1e-6 s to 2e-5 s
  int checked = 0;
  for (const char* name :
       {"kinetic_energy", "strain_energy", "external_work", "damping_work", "energy_residual",
        "momentum_x", "momentum_y", "time_step", "total_steps", "energy_balance_error",
        "mean_velocity_x", "mean_velocity_y", "max_speed", "contact_energy", "friction_work",
        "contact_pairs", "fragments"}) {
    const std::size_t c = h.index(std::string("solid.") + name);
    ASSERT_LT(c, h.columns.size()) << "no column solid." << name;
    for (const auto& row : h.rows) EXPECT_TRUE(std::isfinite(row[c])) << name;
    ++checked;
  }
  EXPECT_EQ(checked, 17);
  EXPECT_EQ(h.last("solid.fragments"), 1.0);  // one intact body
  EXPECT_EQ(h.last("solid.contact_pairs"), 0.0);
  const double work = h.last("solid.external_work");
  EXPECT_GT(work, 0.0);  // the pressure on the hole wall does work
  const std::vector<double> time = h.column("time"), residual = h.column("solid.energy_residual"),
                            balance = h.column("solid.energy_balance_error");
  ASSERT_EQ(residual.size(), time.size());
  ASSERT_EQ(balance.size(), time.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    EXPECT_LT(std::abs(residual[k]), 1e-5 * work) << "at t = " << time[k];
    EXPECT_LT(std::abs(balance[k]), 1e-5) << "at t = " << time[k];
  }
}

/// Output step `k` of solid.h5 at time k `every`: a triangle mesh and finite node and cell
/// fields of matching shapes.
void expect_solid_step(const io::H5File& f, const io::StepInfo& step, std::size_t k,
                       double every, double end) {
  const std::string& s = step.group;
  EXPECT_EQ(step.cycle, k);
  EXPECT_NEAR(step.time, static_cast<double>(k) * every, 1e-12 * end) << s;
  const auto xy = f.shape(s + "/coordinates");
  ASSERT_EQ(xy.size(), 2u) << s;
  ASSERT_EQ(xy[1], 2u) << s;
  const std::uint64_t nodes = xy[0];
  const auto conn_shape = f.shape(s + "/connectivity");
  ASSERT_EQ(conn_shape.size(), 2u) << s;
  ASSERT_EQ(conn_shape[1], 3u) << s;
  const std::uint64_t cells = conn_shape[0];
  EXPECT_GT(cells, 1000u) << s;
  const std::vector<std::int64_t> conn = f.read_ints(s + "/connectivity");
  ASSERT_EQ(conn.size(), 3 * cells);
  EXPECT_GE(*std::min_element(conn.begin(), conn.end()), 0) << s;
  EXPECT_LT(*std::max_element(conn.begin(), conn.end()), static_cast<std::int64_t>(nodes)) << s;
  for (const char* name : {"displacement", "velocity"})
    EXPECT_EQ(f.shape(s + "/" + name), (std::vector<std::uint64_t>{nodes, 2})) << s << name;
  EXPECT_EQ(f.shape(s + "/stress"), (std::vector<std::uint64_t>{cells, 3})) << s;
  for (const char* name : {"coordinates", "displacement", "velocity", "stress"})
    for (double v : f.read_doubles(s + "/" + name)) ASSERT_TRUE(std::isfinite(v)) << s << name;
}

TEST(SolidOnly, PressurisedHoleSceneRunsThroughTheCoupler) {
  const double end = 2e-5, every = 5e-6;
  const SceneRun run = run_scene(
      shipped("configs/examples/solid-only-pressurised-hole.json"), "SolidOnlyPressurisedHole",
      [&](nlohmann::json& scene) {
        scene["scene"]["end_time"] = end;
        scene["scene"]["output"]["every"] = every;
      },
      std::chrono::seconds(120));
  ASSERT_EQ(run.process.exit_code, 0);
  const fs::path& results = run.results;
  ASSERT_NO_FATAL_FAILURE(expect_histories(read_histories(results / "histories.csv")));
  // The fragment outputs beside solid.h5.
  for (const char* file : {"fragments.csv", "passing.csv", "fragments.json"})
    EXPECT_TRUE(fs::exists(results / file)) << file;

  // solid.h5: cycle 0 at t = 0, then every `every` to the end.
  const io::H5File f = io::H5File::open_read(results / "solid.h5");
  EXPECT_EQ(f.attribute_string("/", "kind"), "solid");
  const auto steps = f.steps();
  ASSERT_EQ(steps.size(), 5u);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ASSERT_NO_FATAL_FAILURE(expect_solid_step(f, steps[k], k, every, end));
    if (k > 0) {
      EXPECT_GT(steps[k].time, steps[k - 1].time) << steps[k].group;
    }
  }
  // The hole wall moves out: some displacement at the end, none at the start.
  const auto u0 = f.read_doubles(steps.front().group + "/displacement");
  const auto u1 = f.read_doubles(steps.back().group + "/displacement");
  const auto absmax = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  EXPECT_EQ(absmax(u0), 0.0);
  EXPECT_GT(absmax(u1), 0.0);
  EXPECT_TRUE(fs::exists(results / "scene.xdmf"));
}

TEST(SolidOnly, LameDynamicSceneFrontArrivesAtTheWaveSpeed) {
  const SceneRun run = run_scene(shipped("configs/verification/solid-lame-dynamic.json"),
                                 "SolidLameDynamic", {}, std::chrono::seconds(120));
  ASSERT_EQ(run.process.exit_code, 0);
  const auto& sol = run.scene.at("solid");
  const double a = sol.at("geometry").at("inner_radius"), b = sol.at("geometry").at("outer_radius");
  const double E = sol.at("material").at("young"), nu = sol.at("material").at("poisson");
  const double rho = sol.at("material").at("density"), p = sol.at("prescribed_pressure").at("peak");
  const double h = sol.at("mesh").at("element_size");
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const double cp = std::sqrt((lambda + 2 * mu) / rho);  // plane strain
  const io::H5File f = io::H5File::open_read(run.results / "solid.h5");
  int checked = 0;
  for (const auto& st : f.steps()) {
    const double expected = a + cp * st.time;
    if (st.time <= 0 || expected > b - 4 * h) continue;  // before the front reaches the outside
    const auto xy = f.read_doubles(st.group + "/coordinates");
    const auto u = f.read_doubles(st.group + "/displacement");
    const auto v = f.read_doubles(st.group + "/velocity");
    // Front: the largest radius where the radial velocity reaches half the jump of a
    // cylindrical step wave, p / (rho c_p) sqrt(a / r) (as S3Lame).
    double front = a;
    for (std::size_t n = 0; 2 * n < xy.size(); ++n) {
      const double X = xy[2 * n] - u[2 * n], Y = xy[2 * n + 1] - u[2 * n + 1];
      const double R = std::hypot(X, Y);
      const double vr = (v[2 * n] * X + v[2 * n + 1] * Y) / R;
      if (vr >= 0.5 * p / (rho * cp) * std::sqrt(a / R)) front = std::max(front, R);
    }
    EXPECT_NEAR(front, expected, 2 * h) << "t = " << st.time;
    ++checked;
  }
  EXPECT_GE(checked, 4);  // outputs every 1e-4 s while the front crosses the ring
}

}  // namespace
}  // namespace blast::testing
