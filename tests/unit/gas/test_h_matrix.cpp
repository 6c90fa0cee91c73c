// Two code paths checked against each other (docs/CONTRIBUTING.md rule 11): the closed-form H of eq. 30
// without the a² (docs/PHYSICS.md §1.1) and the Gauss-integrated eq. 27.
#include "gas_solver/element/h_matrix.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <array>
#include <iostream>
#include <vector>

namespace blast::gas {
namespace {

TEST(HMatrix, ClosedFormEqualsGaussForUniformDensityAndPermeability) {
  for (double a : {1e-3, 1.0 / 12, 0.25, 7.0}) {  // independent of the size: no a²
    const double t = 0.7, rho = 850.0, K = 3e-8;
    const ElementMatrix hc = h_closed_form(t, rho, K);
    const ElementMatrix hg = h_gauss(t, a, {rho, rho, rho, rho}, {K, K, K, K});
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(hc[i][j], hg[i][j], 4e-16 * t * rho * K)
            << "a " << a << " (" << i << "," << j << ")";
  }
}

TEST(HMatrix, RowsSumToZeroAndSymmetricForVaryingFields) {
  const ElementMatrix h = h_gauss(1.0, 0.1, {1.0, 5.0, 2.0, 9.0}, {1.0, 0.1, 0.5, 2.0});
  for (int i = 0; i < 4; ++i) {
    double s = 0.0;
    for (int j = 0; j < 4; ++j) {
      s += h[i][j];
      EXPECT_DOUBLE_EQ(h[i][j], h[j][i]);
    }
    EXPECT_NEAR(s, 0.0, 1e-14);
  }
}

TEST(HMatrix, StencilGatherEqualsElementScatter) {
  // the per-node 9-point gather (fluxes_closed_form) against element-by-element Gauss H
  // with uniform porosity and density: same (H p) to round-off
  const grid::Grid g = testing::square_grid(7, 1.0);
  Params prm;
  prm.permeability_max = 2.0;
  State s(g);
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    s.rho[n] = 3.0;
    s.phi[n] = 0.4;
    s.e[n] = 1.5;
    s.p[n] = std::sin(0.37 * static_cast<double>(n)) + 2.0;
  }
  pad_pressure(g, s);
  element_coefficients(g, prm, s);
  fluxes_closed_form(g, s);
  const std::vector<double> q = s.q, r = s.r;
  prm.h_form = HForm::Gauss;
  fluxes_gauss(g, prm, s);
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    EXPECT_NEAR(q[n], s.q[n], 1e-14 * 20);
    EXPECT_NEAR(r[n], s.r[n], 1e-14 * 30);
  }
  EXPECT_NEAR(testing::sum(q), 0.0, 1e-13);
}

/// The upwind energy flux element by element (docs/GAS.md: nodes losing mass lose energy at
/// their own specific energy, nodes gaining it gain the outflow's mean), scattered.
std::vector<double> upwind_scatter(const grid::Grid& g, const State& s) {
  std::vector<double> r(g.node_count(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n{g.node(i, j), g.node(i + 1, j), g.node(i, j + 1),
                                         g.node(i + 1, j + 1)};
      const double c = s.coef[pelem(g, i, j)];
      if (c == 0.0) continue;
      std::array<double, 4> hp{};
      double out_m = 0.0, out_u = 0.0;
      for (int a = 0; a < 4; ++a) {
        double v = 0.0;
        for (int b = 0; b < 4; ++b) v += kClosedFormPattern[a][b] * s.p[n[b]];
        hp[a] = c * v;
        if (hp[a] > 0.0) {
          out_m += hp[a];
          out_u += hp[a] * s.e[n[a]];
        }
      }
      if (out_m <= 0.0) continue;
      for (int k = 0; k < 4; ++k) r[n[k]] += hp[k] * (hp[k] > 0.0 ? s.e[n[k]] : out_u / out_m);
    }
  return r;
}

TEST(HMatrix, UpwindEnergyStencilEqualsElementScatterBitForBit) {
  // the per-row stencil of energy_fluxes_upwind (SIMD lanes, two element rows kept) against
  // the element scatter, with varying fields, sealed nodes (phi = 0: c_e = 0) and uniform
  // patches (no flow), rows of 9 and 10 elements (lane tails)
  for (const std::size_t n : {9u, 10u}) {
    grid::Grid g = testing::square_grid(n, 1.0);
    g.ny = 5;
    Params prm;
    State s(g);
    for (std::size_t k = 0; k < g.node_count(); ++k) {
      const double x = static_cast<double>(k);
      s.rho[k] = 50.0 + 40.0 * std::cos(0.3 * x);
      s.phi[k] = k % 13 == 5 ? 0.0 : 0.2 + 0.1 * std::sin(0.7 * x);
      s.e[k] = 1e6 * (2.0 + std::sin(1.3 * x));
      const bool bottom = k < static_cast<std::size_t>(2 * (g.nx + 1));  // flat bottom
      s.p[k] = bottom ? 1e6 : 1e6 * (2.0 + std::sin(0.37 * x));
    }
    pad_pressure(g, s);
    element_coefficients(g, prm, s);
    energy_fluxes_upwind(g, prm, s);
    const std::vector<double> ref = upwind_scatter(g, s);
    int flowing = 0;
    for (std::size_t k = 0; k < g.node_count(); ++k) {
      EXPECT_EQ(s.r[k], ref[k]) << "node " << k << ", " << n << " elements a row";
      flowing += ref[k] != 0.0;
    }
    EXPECT_GT(flowing, static_cast<int>(g.node_count() / 2));
    std::cout << "[ figures ] upwind stencil = scatter at all " << g.node_count() << " nodes ("
              << flowing << " with flow)\n";
  }
}

}  // namespace
}  // namespace blast::gas
