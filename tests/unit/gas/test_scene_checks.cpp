// What read_gas_scene refuses before the gas runs (issue 12): a charge or an initiation point
// off the grid, two probes of one name, and values whose derived quantities overflow; and the
// explicit integrator's gas.time_integration.max_substeps, counted per coupling window.
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <string>

namespace blast::gas {
namespace {

using nlohmann::json;

/// The resolved gas section of `input` (every default filled in by the model's schema).
json resolved(const json& input) { return porous_flow_schema().resolve(input, "gas"); }

json with_charge(const json& centre, const json& initiation) {
  return {{"explosive",
           {{"region", {{"type", "circle"}, {"centre", centre}, {"radius", 0.1}}},
            {"initiation", initiation}}}};
}

/// The message of the std::invalid_argument that read_gas_scene throws ("" if none).
std::string refusal(const json& input, const grid::Grid& g) {
  try {
    read_gas_scene(resolved(input), g);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const grid::Grid kGrid = testing::square_grid(10, 1.0);  // [0, 1] x [0, 1] m

TEST(GasSceneChecks, AChargeInsideTheGridIsAccepted) {
  EXPECT_EQ(refusal(with_charge({0.5, 0.5}, {0.5, 0.5}), kGrid), "");
  // initiated outside the charge but on the grid: a front coming from outside, legitimate
  EXPECT_EQ(refusal(with_charge({0.5, 0.5}, {0.0, 0.0}), kGrid), "");
}

TEST(GasSceneChecks, AChargeWithNoNodeOnTheGridIsRefused) {
  const std::string m = refusal(with_charge({5.0, 5.0}, {5.0, 5.0}), kGrid);
  EXPECT_NE(m.find("gas.explosive.region"), std::string::npos) << m;
  EXPECT_NE(m.find("outside the G-mesh"), std::string::npos) << m;
}

TEST(GasSceneChecks, AnInitiationPointOffTheGridIsRefused) {
  const std::string m = refusal(with_charge({0.5, 0.5}, {100.0, 0.5}), kGrid);
  EXPECT_NE(m.find("gas.explosive.initiation = [100, 0.5]"), std::string::npos) << m;
  EXPECT_NE(m.find("gas.explosive.initiation_time"), std::string::npos) << m;
}

TEST(GasSceneChecks, DuplicateProbeNamesAreRefusedNamingBothIndices) {
  const json input = {{"probes",
                       {{{"name", "hole"}, {"position", {0.5, 0.5}}},
                        {{"name", "wall"}, {"position", {0.2, 0.5}}},
                        {{"name", "hole"}, {"position", {0.8, 0.5}}}}}};
  const std::string m = refusal(input, kGrid);
  EXPECT_NE(m.find("gas.probes[0].name and gas.probes[2].name"), std::string::npos) << m;
  EXPECT_NE(m.find("\"hole\""), std::string::npos) << m;
}

TEST(GasSceneChecks, AnOverflowingChargeEnergyIsRefusedNamingTheKeys) {
  json heat = with_charge({0.5, 0.5}, {0.5, 0.5});
  heat["explosive"]["heat"] = 1e308;
  const std::string m = refusal(heat, kGrid);
  EXPECT_NE(m.find("gas.explosive.heat = 1e+308"), std::string::npos) << m;
}

TEST(GasSceneChecks, AnOverflowingCellVolumeIsRefusedNamingTheCellSize) {
  grid::Grid huge = testing::square_grid(2, 1.0);
  huge.a = 1e308;
  const std::string m = refusal(json::object(), huge);
  EXPECT_NE(m.find("grid.cell_size = 1e+308"), std::string::npos) << m;
}

TEST(GasSceneChecks, MaxSubstepsIsEnforcedPerWindowNamingTheKey) {
  const grid::Grid g = testing::square_grid(8, 1.0);
  Params prm;
  prm.permeability_max = 1e10;  // very stiff: a tiny explicit bound
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)}, std::nullopt);
  gas.initialise(std::vector<double>(g.node_count(), 0.0), 0.0);
  ExplicitIntegrator ex(0.9, 5);
  gas.counters = {};  // the window starts (main resets the counters there)
  // as the coupler drives it: one sub-step of the integrator's own size per advance()
  for (int k = 0; k < 5; ++k) ex.advance(gas, ex.max_step(gas));
  try {
    ex.advance(gas, ex.max_step(gas));
    ADD_FAILURE() << "a 6th sub-step in the window was taken with max_substeps = 5";
  } catch (const GasError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gas.time_integration.max_substeps = 5"), std::string::npos) << m;
    EXPECT_NE(m.find("window from t = 0.000000e+00 s"), std::string::npos) << m;
    EXPECT_NE(m.find("explicit bound"), std::string::npos) << m;
    EXPECT_NE(m.find("\"implicit\""), std::string::npos) << m;
  }
  gas.counters = {};  // the next window has its own 5
  EXPECT_NO_THROW(ex.advance(gas, ex.max_step(gas)));
}

TEST(GasSceneChecks, ALoadingDensityThatIsNoChargeIsRefusedByTheSchema) {
  // 1e-300 kg/m^3 was accepted (issue 12): a slip, not an explosive.
  for (const double rho : {1e-300, 1.0, 9.99}) {
    json input = with_charge({0.5, 0.5}, {0.5, 0.5});
    input["explosive"]["density"] = rho;
    try {
      (void)resolved(input);
      ADD_FAILURE() << "density " << rho << " accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("gas.explosive.density"), std::string::npos)
          << e.what();
    }
  }
  json light = with_charge({0.5, 0.5}, {0.5, 0.5});
  light["explosive"]["density"] = 240.0;  // Example 1's chamber
  EXPECT_NO_THROW((void)resolved(light));
}

}  // namespace
}  // namespace blast::gas
