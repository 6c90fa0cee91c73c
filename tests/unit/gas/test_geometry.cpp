// Node integrals of regions (prescribed solid volumes, charge masses).
#include "gas_solver/geometry.hpp"
#include "gas_solver/scene.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace blast::gas {
namespace {

using testing::near_rel;

TEST(Geometry, RectangleIntegralsSumToItsAreaAndAreExact) {
  const grid::Grid g = testing::square_grid(24, 2.0, -1.0, -1.0);
  const auto v = node_integrals(g, Rectangle{{0.0, 0.0}, {0.33, 0.33}});
  EXPECT_TRUE(near_rel(testing::sum(v), 0.33 * 0.33, 1e-14));
  // the centre node: (∫ hat over [-0.165, 0.165])², a = 1/12
  const double a = 1.0 / 12, h = 0.165 - a;  // beyond the hat's support
  (void)h;
  const double one_d = a;  // the whole hat lies inside: integral a
  EXPECT_TRUE(near_rel(v[g.node(12, 12)], one_d * one_d, 1e-13));
  // a node whose hat is cut: (1/12, 0): in x from 0 to 0.165 of the hat at 1/12
  const double cut = hat_integral(a, a, -0.165, 0.165);
  EXPECT_TRUE(near_rel(cut, a - 0.5 * (2 * a - 0.165) * (2 * a - 0.165) / a, 1e-13));
}

TEST(Geometry, CircleIntegralsSumToPiRSquared) {
  const grid::Grid g = testing::square_grid(20, 2.0, -1.0, -1.0);
  const auto v = node_integrals(g, Circle{{0.03, -0.02}, 0.41});
  EXPECT_TRUE(near_rel(testing::sum(v), std::numbers::pi * 0.41 * 0.41, 1e-12));
  for (double x : v) EXPECT_GE(x, 0.0);
  // a node well inside gets its full volume a²
  EXPECT_TRUE(near_rel(v[g.node(10, 10)], 0.01, 1e-12));
}

TEST(Geometry, BlockWithHoleLeavesTheHoleAndTheOutsideToTheGas) {
  const grid::Grid g = testing::square_grid(24, 2.0, -1.0, -1.0);
  const auto vs = prescribed_solid_volume(
      {{"type", "block-with-hole"}, {"centre", {0.0, 0.0}}, {"size", {1.0, 1.0}},
       {"hole_shape", "square"}, {"hole_size", 0.33}}, g);
  EXPECT_TRUE(near_rel(testing::sum(vs), 1.0 - 0.33 * 0.33, 1e-13));
  EXPECT_EQ(vs[g.node(12, 12)], 0.0);              // centre: in the hole
  EXPECT_TRUE(near_rel(vs[g.node(15, 15)], g.a * g.a, 1e-13));  // (0.25, 0.25): rock
  EXPECT_EQ(vs[g.node(0, 0)], 0.0);                 // outside the block
}

}  // namespace
}  // namespace blast::gas
