// Tests of blast::grid::crack_permeability (common/grid/crack_permeability.hpp): the cubic law
// w³ l / (12 a²) t tᵀ of each segment summed over the cells it crosses.
#include "common/grid/crack_permeability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using blast::grid::CrackSegment;
using blast::grid::Grid;

Grid grid_10x8() { return Grid{10, 8, -0.5, -0.2, 0.1, 1.0}; }

struct Tensor {
  std::vector<double> xx, yy, xy;
  explicit Tensor(const Grid& g) : xx(g.node_count()), yy(g.node_count()), xy(g.node_count()) {}
};

Tensor of(const Grid& g, const std::vector<CrackSegment>& s) {
  Tensor k(g);
  blast::grid::crack_permeability(g, s, k.xx, k.yy, k.xy);
  return k;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

TEST(CrackPermeability, AHorizontalCrackGivesEachCellOfItsRowTheCubicLawOverTheCell) {
  const Grid g = grid_10x8();
  const double w = 1e-4, w3 = w * w * w;
  // y = 0.13: inside cell row j = 3 (y from 0.1 to 0.2); from x = -0.5 to 0.5: all 10 cells
  const Tensor k = of(g, {{-0.5, 0.13, 0.5, 0.13, w3}});
  const double expected = w3 * g.a / (12 * g.a * g.a);  // w³ l / (12 A), l = a
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      const double want = (j == 3 && i < g.nx) ? expected : 0.0;
      EXPECT_NEAR(k.xx[n], want, 1e-14 * expected) << i << ", " << j;
      EXPECT_EQ(k.yy[n], 0.0);
      EXPECT_EQ(k.xy[n], 0.0);
    }
}

TEST(CrackPermeability, SumsOverTheCellsGiveTheWholeSegmentsTensorAtAnyAngle) {
  const Grid g = grid_10x8();
  const double w3 = 8e-12;
  for (double deg : {0.0, 17.0, 30.0, 45.0, 60.0, 90.0, 133.0}) {
    const double th = deg * std::numbers::pi / 180, L = 0.55;
    const double cx = 0.03, cy = 0.21;  // well inside the grid
    const CrackSegment s{cx - 0.5 * L * std::cos(th), cy - 0.5 * L * std::sin(th),
                         cx + 0.5 * L * std::cos(th), cy + 0.5 * L * std::sin(th), w3};
    const Tensor k = of(g, {s});
    const double f = w3 * L / (12 * g.a * g.a);
    const double tol = 1e-13 * f;
    EXPECT_NEAR(sum(k.xx), f * std::cos(th) * std::cos(th), tol) << deg;
    EXPECT_NEAR(sum(k.yy), f * std::sin(th) * std::sin(th), tol) << deg;
    EXPECT_NEAR(sum(k.xy), f * std::cos(th) * std::sin(th), tol) << deg;
    // every cell's tensor is the segment's direction times its length there
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const double l = blast::grid::length_in_cell(g, s, i, j);
        EXPECT_NEAR(k.xx[g.node(i, j)] + k.yy[g.node(i, j)], w3 * l / (12 * g.a * g.a), tol);
      }
  }
}

TEST(CrackPermeability, ADiagonalThroughCornersGivesEachCellItsDiagonal) {
  const Grid g{4, 4, 0.0, 0.0, 0.25, 1.0};
  const CrackSegment s{0.0, 0.0, 1.0, 1.0, 1.0};
  for (std::int64_t j = 0; j < 4; ++j)
    for (std::int64_t i = 0; i < 4; ++i)
      EXPECT_NEAR(blast::grid::length_in_cell(g, s, i, j), i == j ? 0.25 * std::sqrt(2.0) : 0.0,
                  1e-15)
          << i << ", " << j;
}

TEST(CrackPermeability, PartsOutsideTheGridAreDropped) {
  const Grid g = grid_10x8();
  // from x = -1 to 1 at y = 0.05: 1 m of it inside (x from -0.5 to 0.5)
  const Tensor k = of(g, {{-1.0, 0.05, 1.0, 0.05, 1.0}});
  EXPECT_NEAR(sum(k.xx), 1.0 / (12 * g.a * g.a), 1e-13 / (g.a * g.a));
  const Tensor none = of(g, {{2.0, 2.0, 3.0, 3.0, 1.0}});  // entirely outside
  EXPECT_EQ(sum(none.xx) + sum(none.yy) + sum(none.xy), 0.0);
}

TEST(CrackPermeability, ClosedOrEmptyCracksGiveNothing) {
  const Grid g = grid_10x8();
  const Tensor k = of(g, {{-0.3, 0.0, 0.3, 0.1, 0.0},     // touching faces: w = 0
                          {-0.3, 0.0, 0.3, 0.1, -1e-12},  // overlapping faces (contact)
                          {0.1, 0.1, 0.1, 0.1, 1e-9}});   // no length
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    EXPECT_EQ(k.xx[n], 0.0);
    EXPECT_EQ(k.yy[n], 0.0);
    EXPECT_EQ(k.xy[n], 0.0);
  }
}

TEST(CrackPermeability, EveryCellTensorIsPositiveSemiDefinite) {
  const Grid g = grid_10x8();
  std::vector<CrackSegment> s;
  for (int m = 0; m < 40; ++m) {  // a fan of cracks of different apertures
    const double th = 0.37 * m, r = 0.05 + 0.01 * m;
    s.push_back({0.0, 0.2, r * std::cos(th), 0.2 + r * std::sin(th), 1e-12 * (1 + m)});
  }
  const Tensor k = of(g, s);
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    EXPECT_GE(k.xx[n], 0.0);
    EXPECT_GE(k.yy[n], 0.0);
    EXPECT_LE(k.xy[n] * k.xy[n], k.xx[n] * k.yy[n] * (1 + 1e-12) + 1e-300);
  }
}

}  // namespace
