// The gas's restart state (gas_solver/checkpoint.hpp): a run saved after some windows and
// continued (A) and a fresh solver loaded from the file and run the same windows (B) end bit
// for bit equal, with the explicit and the implicit integrators, several timed charges mid-burn
// and crack flow; a truncated, corrupt or foreign file, another grid or integrator is refused
// naming the file and the record. A window repeated from the in-memory copy of the solver
// (implicit coupling) is bit for bit the first.
#include "common/io/state_file.hpp"
#include "gas_solver/checkpoint.hpp"
#include "gas_solver/integrators/integrator.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace blast::gas {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kWindow = 1e-5;  // s, as Example 2's coupling.window
constexpr std::uint64_t kHash = 0x5eed5eed5eedull;

/// Three charges in the hole of a block: one burning from t = 0, one from 2e-5 s, one from
/// 6e-5 s, so that at the save time (5 windows) one is mid-burn, one just started, one waits.
json scene_json(const std::string& integrator) {
  const auto disc = [](double x, double y, double r, double t0) {
    return json{{"region", {{"type", "circle"}, {"centre", {x, y}}, {"radius", r}}},
                {"initiation", {x, y}}, {"initiation_time", t0}};
  };
  json rect = disc(0.1, -0.1, 0.0, 6e-5);
  rect["region"] = {{"type", "rectangle"}, {"centre", {0.1, -0.1}}, {"size", {0.12, 0.12}}};
  return {{"charges", {disc(-0.1, -0.1, 0.08, 0.0), disc(0.05, 0.12, 0.08, 2e-5), rect}},
          {"eos", {{"type", "cook"}, {"gas_constant", 360}, {"cv", 1440}}},
          {"solid_compressibility", 0},
          {"boundary", "open"},
          {"time_integration", {{"type", integrator}}},
          {"prescribed_solid",
           {{"type", "block-with-hole"}, {"size", {0.8, 0.8}}, {"hole_size", 0.44}}}};
}

/// A solver of the scene, its integrator and its prescribed solid, as gas_solver/main.cpp
/// builds them.
struct Run {
  grid::Grid grid = testing::square_grid(32, 1.0, -0.5, -0.5);
  GasScene scene;
  std::unique_ptr<Integrator> integrator;
  GasSolver solver;
  bool cracks = false;
  std::array<std::vector<double>, 6> k;  ///< the cracks' line moments per G-cell (m²)

  Run(const std::string& type, bool crack_flow)
      : scene(read_gas_scene(porous_flow_schema().resolve(scene_json(type), "gas"), grid)),
        integrator(make_integrator(scene.time_integration)),
        solver(grid, scene.params, scene.eos, scene.charges),
        cracks(crack_flow) {
    if (!cracks) return;
    // cracks of 1 mm (w²/12) in a column of cells by the hole's right edge, with moments xx,
    // yy, xy, px, py, ss of a line density (gas_solver/update.hpp)
    for (std::vector<double>& m : k) m.assign(grid.node_count(), 0.0);
    const double w = 1e-6 / 12.0;
    for (std::int64_t j = 10; j < 22; ++j) {
      const std::size_t n = grid.node(22, j);
      k[0][n] = 0.2 * w, k[1][n] = w, k[2][n] = 0.3 * w, k[3][n] = 0.05 * w, k[4][n] = -0.1 * w;
      k[5][n] = 0.4 * w;
    }
  }
  void set_cracks() {
    set_crack_moments(grid, solver.prm, solver.s, {k[0], k[1], k[2], k[3], k[4], k[5]});
  }
  void start() {
    solver.initialise(prescribed_solid_volume(scene.prescribed_solid, grid), 0.0);
    if (cracks) set_cracks();
  }
  /// `n` windows of kWindow, each in the sub-steps and calls of couple_one_step
  /// (gas_solver/main.cpp).
  void windows(int n) {
    for (int w = 0; w < n; ++w) {
      const double start = solver.t, end = start + kWindow;
      solver.counters = {};
      solver.s.peak_pressure = 0.0;
      double t = start;
      while (end - t > 1e-9 * kWindow) {
        const double dt = std::min(integrator->max_step(solver), end - t);
        if (cracks) set_cracks();
        integrator->advance(solver, dt);
        (void)integrator->max_step(solver);  // gas_solver/main.cpp: setMaxNextWindow
        t = end - t - dt <= 1e-9 * kWindow ? end : t + dt;
        solver.t = t;
      }
    }
  }
};

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("blast_gas_" + std::to_string(::getpid()) + "_" + name);
}

/// Bitwise equality of two arrays, naming the first index that differs.
::testing::AssertionResult same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " values";
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "index " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

void expect_same_state(const GasSolver& a, const GasSolver& b) {
  EXPECT_EQ(a.t, b.t);
  const auto arrays = [](const GasSolver& g) {
    const State& s = g.s;
    return std::vector<const std::vector<double>*>{&s.M, &s.U, &s.p, &s.Vp, &s.phi, &s.rho,
                                                   &s.T, &s.e, &s.c2, &s.Vx, &s.kc_yy,
                                                   &s.kc_px};
  };
  const auto fa = arrays(a), fb = arrays(b);
  for (std::size_t k = 0; k < fa.size(); ++k) EXPECT_TRUE(same_bits(*fa[k], *fb[k])) << "array " << k;
  const Diagnostics da = a.diagnostics(), db = b.diagnostics();
  EXPECT_EQ(da.mass_error, db.mass_error);
  EXPECT_EQ(da.energy_error, db.energy_error);
  EXPECT_EQ(da.work, db.work);
  EXPECT_EQ(da.escaped_mass, db.escaped_mass);
  EXPECT_EQ(a.balance.released_energy, b.balance.released_energy);
  EXPECT_EQ(a.s.peak_pressure, b.s.peak_pressure);
  EXPECT_EQ(a.detonation.burnt(), b.detonation.burnt());
  EXPECT_EQ(a.counters.substeps, b.counters.substeps);
  EXPECT_EQ(a.counters.step8_iterations, b.counters.step8_iterations);
  EXPECT_EQ(a.counters.linear_iterations, b.counters.linear_iterations);
}

/// Save after 5 windows, run 5 more (A); load into a fresh solver, run the same 5 (B).
void check_resume_is_bitwise(const std::string& type, bool cracks) {
  Run a(type, cracks);
  a.start();
  a.windows(5);
  // mid-burn: some charge nodes burnt, some not (the test is about the burn state)
  ASSERT_GT(a.solver.detonation.burnt(), 0u);
  ASSERT_LT(a.solver.detonation.burnt(), a.solver.detonation.charge_nodes());
  const fs::path file = temp_file(type + (cracks ? "_cracks" : "") + ".state");
  save_state(file, a.solver, a.integrator->name(), {7}, kHash);
  a.windows(5);

  Run b(type, cracks);  // built from the scene, never initialised: the file is its whole state
  const LoopCounters loop = load_state(file, b.solver, b.integrator->name(), kHash);
  EXPECT_EQ(loop.output_cycle, 7u);
  // the loaded state written again is the same file, byte for byte
  const fs::path again = temp_file(type + "_again.state");
  save_state(again, b.solver, b.integrator->name(), loop, kHash);
  const auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(file), bytes(again));
  b.windows(5);
  expect_same_state(a.solver, b.solver);
  EXPECT_GT(a.solver.detonation.burnt(), 0u);
  fs::remove(file);
  fs::remove(again);
}

TEST(GasCheckpoint, ResumedExplicitRunIsBitwiseTheUninterruptedOne) {
  check_resume_is_bitwise("explicit", false);
}

TEST(GasCheckpoint, ResumedImplicitRunIsBitwiseTheUninterruptedOne) {
  check_resume_is_bitwise("implicit", false);
}

TEST(GasCheckpoint, ResumedExplicitRunWithCrackFlowIsBitwiseTheUninterruptedOne) {
  check_resume_is_bitwise("explicit", true);
}

/// Implicit coupling (issue 13): gas_solver/main.cpp copies the GasSolver at the window start
/// and restores it to repeat the window; the integrator object is the same one throughout.
void check_repeated_window_is_bitwise(const std::string& type, bool cracks) {
  Run run(type, cracks);
  run.start();
  run.windows(4);
  const GasSolver start = run.solver;  // requiresWritingCheckpoint()
  run.windows(1);
  const GasSolver first = run.solver;
  run.solver = start;  // requiresReadingCheckpoint()
  run.windows(1);
  expect_same_state(first, run.solver);
  EXPECT_GT(first.counters.substeps, 0);
}

TEST(GasCheckpoint, ARepeatedExplicitWindowIsBitwiseTheFirst) {
  check_repeated_window_is_bitwise("explicit", true);
}

TEST(GasCheckpoint, ARepeatedImplicitWindowIsBitwiseTheFirst) {
  check_repeated_window_is_bitwise("implicit", false);
}

TEST(GasCheckpoint, TheGasSaysItCheckpoints) {
  EXPECT_TRUE(description().at("porous-flow").checkpoint);  // gas_solver --describe
}

/// A saved state of the explicit scene after two windows.
fs::path saved(const std::string& name) {
  Run a("explicit", false);
  a.start();
  a.windows(2);
  const fs::path f = temp_file(name);
  save_state(f, a.solver, a.integrator->name(), {2}, kHash);
  return f;
}

/// The message of the io::StateFileError that loading `f` throws ("" if none).
std::string refusal(const fs::path& f, const std::string& type = "explicit",
                    std::uint64_t hash = kHash) {
  Run b(type, false);
  try {
    load_state(f, b.solver, b.integrator->name(), hash);
  } catch (const io::StateFileError& e) {
    return e.what();
  }
  return "";
}

TEST(GasCheckpoint, ATruncatedStateIsRefusedNamingTheFile) {
  const fs::path f = saved("truncated.state");
  const auto size = fs::file_size(f);
  for (const auto keep : {std::uintmax_t{0}, std::uintmax_t{20}, size / 2, size - 1}) {
    fs::resize_file(f, keep);
    const std::string m = refusal(f);
    EXPECT_NE(m.find(f.string()), std::string::npos) << keep << " bytes: '" << m << "'";
  }
  fs::remove(f);
}

TEST(GasCheckpoint, ACorruptStateIsRefusedByItsChecksum) {
  const fs::path f = saved("corrupt.state");
  {
    std::fstream io(f, std::ios::binary | std::ios::in | std::ios::out);
    io.seekp(static_cast<std::streamoff>(fs::file_size(f) / 3));
    io.put('\x7f');
  }
  const std::string m = refusal(f);
  EXPECT_NE(m.find("checksum"), std::string::npos) << m;
  EXPECT_NE(m.find(f.string()), std::string::npos) << m;
  fs::remove(f);
}

TEST(GasCheckpoint, AnotherScenesOrIntegratorsStateIsRefusedNamingTheRecord) {
  const fs::path f = saved("foreign.state");
  const std::string scene = refusal(f, "explicit", kHash + 1);
  EXPECT_NE(scene.find("scene_hash"), std::string::npos) << scene;
  const std::string integrator = refusal(f, "implicit");
  EXPECT_NE(integrator.find("integrator"), std::string::npos) << integrator;
  fs::remove(f);
}

TEST(GasCheckpoint, AStateOfAnotherGridIsRefusedNamingTheGrid) {
  const fs::path f = saved("grid.state");
  const grid::Grid coarse = testing::square_grid(16, 1.0, -0.5, -0.5);
  const GasScene scene =
      read_gas_scene(porous_flow_schema().resolve(scene_json("explicit"), "gas"), coarse);
  GasSolver other(coarse, scene.params, scene.eos, scene.charges);
  try {
    load_state(f, other, "explicit", kHash);
    FAIL() << "a 32x32 state loaded into a 16x16 solver";
  } catch (const io::StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("grid: a 32x32 grid"), std::string::npos) << e.what();
  }
  fs::remove(f);
}

TEST(GasCheckpoint, AGasStateIsNotAnotherParticipantsState) {
  const fs::path f = saved("magic.state");
  try {
    io::StateReader r(f, {"BLSTSOL", kStateVersion, kHash, 0.0});
    FAIL() << "a gas state read as another participant's";
  } catch (const io::StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
  }
  fs::remove(f);
}

}  // namespace
}  // namespace blast::gas
