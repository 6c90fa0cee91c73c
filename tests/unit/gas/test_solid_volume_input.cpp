// The solid volume the gas receives (step 2): fragments in penalty contact overlap a little,
// so a node's mapped solid volume can exceed the node's volume; it is clamped and recorded.
// Gross excess (interpenetration) and bad values are refused with the G-node named.
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace blast::gas {
namespace {

GasSolver box() {
  const grid::Grid g = testing::square_grid(4, 1.0);
  Params prm;
  prm.ambient_pressure = 1e5;
  return GasSolver(g, prm, Eos{CookEos(360.0, 1440.0)}, std::nullopt);
}

TEST(SolidVolumeInput, OverlapOfContactIsClampedToTheNodeVolumeAndRecorded) {
  GasSolver gas = box();
  std::vector<double> vs = grid::node_volumes(gas.grid);
  for (double& v : vs) v *= 0.5;
  gas.initialise(vs, 0.0);
  EXPECT_EQ(gas.max_overlap(), 0.0);
  const std::vector<double> V = grid::node_volumes(gas.grid);
  vs[7] = V[7] * 1.002;  // 0.2 % overlap at one node
  gas.set_solid_volume(vs);
  EXPECT_NEAR(gas.max_overlap(), 0.002, 1e-12);
  EXPECT_EQ(gas.s.Vs0[7], V[7]);
}

TEST(SolidVolumeInput, InterpenetrationAndBadValuesAreRefusedNamingTheNode) {
  GasSolver gas = box();
  std::vector<double> vs = grid::node_volumes(gas.grid);
  for (double& v : vs) v *= 0.5;
  gas.initialise(vs, 0.0);
  const std::vector<double> V = grid::node_volumes(gas.grid);
  for (const double bad : {V[6] * 1.6, -0.1 * V[6], std::numeric_limits<double>::quiet_NaN()}) {
    std::vector<double> w = vs;
    w[6] = bad;  // node (1, 1) of the 5x5 nodes
    try {
      gas.set_solid_volume(w);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const GasError& e) {
      EXPECT_NE(std::string(e.what()).find("G-node (1, 1)"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"solid_volume\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("the other participant (the solid) wrote it"),
                std::string::npos)
          << e.what();
      if (bad > V[6]) {
        EXPECT_NE(std::string(e.what()).find("interpenetrate"), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace blast::gas
