// Regression of the paper's Example 2 on G-mesh 3 (configs/examples/example2-gmesh3.json, the
// shipped scene, only end_time and the output overridden): the coupler's histories.csv at
// every coupling window up to 0.2 ms against the reference values stored in
// tests/regression/data/example2_gmesh3_histories.csv. The 0.2 ms span holds the gas release
// (the charge reaches the G-nodes at 5e-5 s), the elastic response of the rock, the first
// cracked elements (8e-5 s), the first crack edges (1e-4 s) and the first fragments (1.4e-4 s).
//
// The tolerances, per column and per phase, are in kColumns below, with their reasons. The
// phase of a row is the reference's: "elastic" while the reference has no cracked element,
// "fracture" from the first one on.
//
// Two more cases prove the comparison is sensitive: the same scene with the tensile strength
// 5 % higher (same elastic phase, different fracture) and with the charge 5 % denser
// (different everything) must NOT match the reference.
//
// When a physics change is intended, regenerate the reference (and commit it):
//   /usr/bin/python3 scripts/update_regression_reference.py
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The scene and its overrides; scripts/update_regression_reference.py must use the same.
constexpr const char* kScene = "configs/examples/example2-gmesh3.json";
constexpr double kEndTime = 2e-4;  // s: 20 coupling windows of 1e-5 s
constexpr const char* kReference = "tests/regression/data/example2_gmesh3_histories.csv";
constexpr const char* kRegenerate = "/usr/bin/python3 scripts/update_regression_reference.py";

/// |value - reference| <= max(rel |reference|, abs).
struct Tolerance {
  double rel, abs;
};

struct Column {
  const char* name;
  Tolerance elastic, fracture;
  const char* why;
};

// The tolerances come from measurements (at commits 7f78757 and 415665a, GCC 12.2, x86-64):
// * the dev build (-O2 -g, asserts), the release build (-O3, NDEBUG) and a debug build (-O0)
//   give bit-identical histories, and so do two runs of one build;
// * the mapping's new summation order (415665a) moved elastic-phase values by at most
//   2.3e-10 relative and fracture-phase values by at most 7.3e-9, and flipped no element;
// * round-off: E, f_t or the charge density times 1 + 1e-13 moves elastic-phase values by at
//   most 5e-12 relative and fracture-phase values by at most 6e-9 (the cracking amplifies
//   differences ~1e4-fold by 0.2 ms), and flips no element;
// * elements flip only from input changes of ~1e-4: f_t times 1 + 1e-4 flips 7 of 7295
//   cracked elements and 3 of 115 fragments, and moves the energies by up to 4.3e-3;
// * f_t times 1.05 moves the energies by 1-2 %, the cracked elements by up to 12 %, the crack
//   edges by up to 75 %; the charge density times 1.05 moves everything by 5-35 %.
// * after the gas load on crack faces (ffbbeb4), at 102439e: dev, release and -O0 still
//   bit-identical; round-off moves values by <= 3e-10; f_t times 1 + 1e-4 flips 2 elements and
//   moves the energies by <= 2.4e-4.
// So: 1e-6 relative in the elastic phase, far above round-off (a change of E by 1e-6 already
// moves the energies by 5.5e-7). In the fracture phase, room for a few flipped elements (another
// compiler, libm or -march could flip them), about twice the 1e-4 experiment, and no more.
constexpr Tolerance kTight{1e-6, 0};
// clang-format off
const Column kColumns[] = {
    {"gas.released_mass", {1e-6, 1e-12}, {1e-6, 1e-12},
     "the charge released into the gas: program burn, independent of the rock (6e-16 even when "
     "f_t changes by 5 %)"},
    {"gas.mass", {1e-6, 1e-12}, {1e-4, 1e-12},
     "the released charge less what escapes, which after fracture may depend on the cracks"},
    {"gas.internal_energy", kTight, {1e-3, 0},
     "mostly the released charge; the work on the rock is ~1e-2 of it after fracture"},
    {"gas.work", {1e-6, 1e-6}, {1e-2, 0}, "work of the gas on the rock: follows the rock's motion"},
    {"gas.peak_pressure", kTight, {1e-3, 0},
     "the gas in the hole: the hole's volume changes with the cracking rock by ~1e-4"},
    {"gas.probe_centre", kTight, {1e-3, 0}, "as gas.peak_pressure"},
    {"gas.probe_hole_wall", kTight, {1e-2, 0}, "at the wall, which the cracks open"},
    {"gas.probe_rock", {1e-6, 1e-3}, {5e-2, 1e2},
     "in the rock, ambient until the rock dilates there: the most sensitive to the cracks"},
    {"solid.kinetic_energy", {1e-6, 1e-9}, {1e-2, 0}, "the rock's elastic, then cracking, response"},
    {"solid.strain_energy", {1e-6, 1e-9}, {1e-2, 0}, "as solid.kinetic_energy"},
    {"solid.external_work", {1e-6, 1e-9}, {1e-2, 0}, "the work of the gas load on the rock"},
    {"solid.dissipated_energy", {0, 1e-9}, {2e-2, 1e-6},
     "fracture energy: zero before the first crack, then a sum over the cracked elements"},
    {"solid.cracked_elements", {0, 0}, {2e-2, 2},
     "threshold-driven counts: none before the reference's first crack; then a few may flip"},
    {"solid.crack_edges", {0, 0}, {2e-2, 2}, "as solid.cracked_elements"},
    {"solid.fragments", {0, 0}, {5e-2, 2}, "as solid.cracked_elements; 1 until 1.4e-4 s"},
};
// clang-format on

/// Runs the shipped scene to kEndTime, `perturb` applied to it first; its histories.
Histories run_example(const std::string& name, const std::function<void(json&)>& perturb) {
  const SceneRun run =
      run_scene(fs::path(BLAST_SOURCE_DIR) / kScene, "example2-regression-" + name, [&](json& s) {
        s["scene"]["end_time"] = kEndTime;
        s["scene"]["output"]["every"] = kEndTime;
        perturb(s);
      });
  return read_histories(run.results / "histories.csv");
}

struct Comparison {
  std::size_t checks = 0;             ///< values compared
  std::size_t elastic_failures = 0;   ///< out of tolerance in the elastic phase
  std::size_t fracture_failures = 0;  ///< ... in the fracture phase
  std::vector<std::string> messages;  ///< one per value out of tolerance
  std::string setup_error;            ///< not comparable at all (columns, times)
};

/// Every column of kColumns at every time of the reference.
Comparison compare(const Histories& run, const Histories& ref) {
  Comparison c;
  const std::string regenerate =
      std::string("; if a physics change is intended, regenerate the reference: ") + kRegenerate;
  const std::size_t ref_time = ref.index("time"), run_time = run.index("time");
  const std::size_t ref_cracks = ref.index("solid.cracked_elements");
  if (ref_time == ref.columns.size() || ref_cracks == ref.columns.size() || ref.rows.empty()) {
    c.setup_error = std::string("the reference ") + kReference +
                    " has no rows or lacks the time or solid.cracked_elements column" + regenerate;
    return c;
  }
  if (run_time == run.columns.size() || run.rows.size() != ref.rows.size()) {
    c.setup_error = "the run has " + std::to_string(run.rows.size()) + " history rows, the " +
                    "reference " + std::to_string(ref.rows.size()) + regenerate;
    return c;
  }
  for (const Column& col : kColumns) {
    const std::size_t i = run.index(col.name), j = ref.index(col.name);
    if (i == run.columns.size() || j == ref.columns.size()) {
      c.setup_error = std::string("column ") + col.name + " missing from the " +
                      (i == run.columns.size() ? "run's histories.csv" : "reference") + regenerate;
      return c;
    }
    for (std::size_t k = 0; k < ref.rows.size(); ++k) {
      const double t = ref.rows[k][ref_time];
      if (std::abs(run.rows[k][run_time] - t) > 1e-9 * kEndTime) {
        c.setup_error = "row " + std::to_string(k) +
                        " of the run is at t = " + std::to_string(run.rows[k][run_time]) +
                        " s, the reference's at " + std::to_string(t) + " s" + regenerate;
        return c;
      }
      const bool elastic = ref.rows[k][ref_cracks] == 0;
      const Tolerance tol = elastic ? col.elastic : col.fracture;
      const double v = run.rows[k][i], r = ref.rows[k][j];
      const double allowed = std::max(tol.rel * std::abs(r), tol.abs);
      ++c.checks;
      if (std::abs(v - r) <= allowed) continue;
      ++(elastic ? c.elastic_failures : c.fracture_failures);
      std::ostringstream m;
      m.precision(10);
      m << col.name << " at t = " << t << " s (" << (elastic ? "elastic" : "fracture")
        << " phase): got " << v << ", reference " << r << ", |difference| " << std::abs(v - r)
        << " > tolerance " << allowed << " (rel " << tol.rel << ", abs " << tol.abs << ": "
        << col.why << ")";
      c.messages.push_back(m.str());
    }
  }
  return c;
}

const Histories& reference() {
  static const Histories ref = read_histories(fs::path(BLAST_SOURCE_DIR) / kReference);
  return ref;
}

constexpr std::size_t kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

TEST(Example2Regression, HistoriesMatchTheStoredReference) {
  const Histories& ref = reference();
  ASSERT_FALSE(ref.rows.empty()) << "cannot read " << kReference
                                 << "; generate it: " << kRegenerate;
  ASSERT_NEAR(ref.rows.back()[ref.index("time")], kEndTime, 1e-9 * kEndTime)
      << kReference << " does not end at the test's end time; regenerate it: " << kRegenerate;
  const Comparison c = compare(run_example("head", [](json&) {}), ref);
  ASSERT_TRUE(c.setup_error.empty()) << c.setup_error;
  for (const std::string& m : c.messages) ADD_FAILURE() << m;
  if (!c.messages.empty())
    ADD_FAILURE() << c.messages.size() << " of " << c.checks
                  << " values out of tolerance. If the change of the physics is intended, "
                     "regenerate the reference and commit it: "
                  << kRegenerate;
  // Every check ran: each column at each time.
  EXPECT_EQ(c.checks, kColumnCount * ref.rows.size());
}

TEST(Example2Regression, FivePercentHigherTensileStrengthDoesNotMatchAfterTheFirstCrack) {
  const auto stronger = [](json& s) {
    json& f_t = s["solid"]["fracture"]["tensile_strength"];
    f_t = 1.05 * f_t.get<double>();
  };
  const Comparison c = compare(run_example("tensile-strength", stronger), reference());
  ASSERT_TRUE(c.setup_error.empty()) << c.setup_error;
  EXPECT_EQ(c.checks, kColumnCount * reference().rows.size());
  // f_t plays no part before the first crack: the elastic phase still matches, ...
  EXPECT_EQ(c.elastic_failures, 0u);
  // ... the fracture phase must not.
  EXPECT_GT(c.fracture_failures, 0u) << "the comparison cannot tell f_t from 1.05 f_t";
  std::cout << "f_t x 1.05: " << c.fracture_failures << " of " << c.checks
            << " values out of tolerance, e.g. " << (c.messages.empty() ? "" : c.messages[0])
            << "\n";
}

TEST(Example2Regression, FivePercentDenserChargeDoesNotMatchFromTheRelease) {
  const auto denser = [](json& s) {
    json& rho = s["gas"]["explosive"]["density"];
    rho = 1.05 * rho.get<double>();
  };
  const Comparison c = compare(run_example("charge-density", denser), reference());
  ASSERT_TRUE(c.setup_error.empty()) << c.setup_error;
  EXPECT_EQ(c.checks, kColumnCount * reference().rows.size());
  EXPECT_GT(c.elastic_failures, 0u) << "the comparison cannot tell the charge from 1.05 times it";
  EXPECT_GT(c.fracture_failures, 0u) << "the comparison cannot tell the charge from 1.05 times it";
  std::cout << "charge density x 1.05: " << c.elastic_failures + c.fracture_failures << " of "
            << c.checks << " values out of tolerance, e.g. "
            << (c.messages.empty() ? "" : c.messages[0]) << "\n";
}

}  // namespace
}  // namespace blast::testing
