// blast::grid::Grid: the node and cell numbering, the node volumes, and the one bilinear
// interpolation: exact for bilinear fields inside, 0 outside (common/grid/grid.hpp).
#include "common/grid/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace blast::grid {
namespace {

// A non-square grid away from the origin, with a cell size that is not a power of two.
const Grid kGrid{5, 3, -0.7, 0.4, 0.13, 2.0};

double bilinear(double x, double y) { return 3.0 - 2.0 * x + 5.0 * y + 7.0 * x * y; }

std::vector<double> sampled(const Grid& g) {
  std::vector<double> f(g.node_count());
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) f[g.node(i, j)] = bilinear(g.x(i), g.y(j));
  return f;
}

TEST(Grid, NumbersNodesRowByRowAndKnowsItsBoundary) {
  const Grid& g = kGrid;
  EXPECT_EQ(g.node_count(), 6u * 4u);
  EXPECT_EQ(g.cell_count(), 5u * 3u);
  EXPECT_EQ(g.node(0, 0), 0u);
  EXPECT_EQ(g.node(5, 0), 5u);
  EXPECT_EQ(g.node(0, 1), 6u);
  EXPECT_EQ(g.node(5, 3), g.node_count() - 1);
  EXPECT_DOUBLE_EQ(g.x(2), -0.7 + 2 * 0.13);
  EXPECT_DOUBLE_EQ(g.y(3), 0.4 + 3 * 0.13);
  EXPECT_EQ(g.x_max(), g.x(g.nx));
  EXPECT_EQ(g.y_max(), g.y(g.ny));
  int boundary = 0;
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) boundary += g.on_boundary(i, j);
  EXPECT_EQ(boundary, 2 * (5 + 3));  // the perimeter's nodes
  EXPECT_FALSE(g.on_boundary(1, 1));
  EXPECT_TRUE(g.on_boundary(5, 2));
}

TEST(Grid, NodeVolumesAreTheShapeFunctionIntegrals) {
  const Grid& g = kGrid;
  const std::vector<double> v = node_volumes(g);
  const double cell = g.a * g.a * g.thickness;
  EXPECT_DOUBLE_EQ(v[g.node(0, 0)], 0.25 * cell);
  EXPECT_DOUBLE_EQ(v[g.node(5, 3)], 0.25 * cell);
  EXPECT_DOUBLE_EQ(v[g.node(2, 0)], 0.5 * cell);
  EXPECT_DOUBLE_EQ(v[g.node(0, 1)], 0.5 * cell);
  EXPECT_DOUBLE_EQ(v[g.node(2, 1)], cell);
  EXPECT_NEAR(std::accumulate(v.begin(), v.end(), 0.0), 15 * cell, 1e-15);
}

TEST(Grid, InterpolationIsExactForBilinearFieldsInside) {
  const Grid& g = kGrid;
  const std::vector<double> f = sampled(g);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(g.x0, g.x_max()), uy(g.y0, g.y_max());
  for (int k = 0; k < 200; ++k) {
    const double x = ux(rng), y = uy(rng);
    EXPECT_NEAR(g.interpolate(f, x, y), bilinear(x, y), 1e-13) << "at " << x << ", " << y;
  }
  // nodes, edges and corners (the last row and column of cells take the far edge)
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      EXPECT_NEAR(g.interpolate(f, g.x(i), g.y(j)), f[g.node(i, j)], 1e-13) << i << ", " << j;
  EXPECT_NEAR(g.interpolate(f, g.x_max(), 0.5 * (g.y0 + g.y_max())),
              bilinear(g.x_max(), 0.5 * (g.y0 + g.y_max())), 1e-13);
}

TEST(Grid, InterpolationIsZeroOutsideAndTheEdgeValueWithinRounding) {
  const Grid& g = kGrid;
  const std::vector<double> f = sampled(g);
  const double ym = 0.5 * (g.y0 + g.y_max()), xm = 0.5 * (g.x0 + g.x_max());
  const double beyond = 1e-6 * g.a;  // well past the rounding tolerance
  EXPECT_EQ(g.interpolate(f, g.x0 - beyond, ym), 0.0);
  EXPECT_EQ(g.interpolate(f, g.x_max() + beyond, ym), 0.0);
  EXPECT_EQ(g.interpolate(f, xm, g.y0 - beyond), 0.0);
  EXPECT_EQ(g.interpolate(f, xm, g.y_max() + beyond), 0.0);
  EXPECT_EQ(g.interpolate(f, g.x_max() + 10.0, g.y_max() + 10.0), 0.0);
  EXPECT_FALSE(g.contains(g.x_max() + beyond, ym));
  // a point on the edge up to rounding is on the grid: the value at the edge
  const double rounding = 0.1 * Grid::kEdgeTolerance * g.a;
  EXPECT_TRUE(g.contains(g.x_max() + rounding, ym));
  EXPECT_NEAR(g.interpolate(f, g.x_max() + rounding, ym), bilinear(g.x_max(), ym), 1e-13);
  EXPECT_NEAR(g.interpolate(f, xm, g.y0 - rounding), bilinear(xm, g.y0), 1e-13);
}

}  // namespace
}  // namespace blast::grid
