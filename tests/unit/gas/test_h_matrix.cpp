// Two code paths checked against each other (STYLE.md rule 11): the closed-form H of eq. 30
// without the a² (PHYSICS.md §1.1) and the Gauss-integrated eq. 27.
#include "gas_solver/element/h_matrix.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

namespace blast::gas {
namespace {

TEST(HMatrix, ClosedFormEqualsGaussForUniformDensityAndPermeability) {
  for (double a : {1e-3, 1.0 / 12, 0.25, 7.0}) {  // independent of the size: no a²
    const double t = 0.7, rho = 850.0, K = 3e-8;
    const ElementMatrix hc = h_closed_form(t, rho, K);
    const ElementMatrix hg = h_gauss(t, a, {rho, rho, rho, rho}, {K, K, K, K});
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(hc[i][j], hg[i][j], 4e-16 * t * rho * K) << "a " << a << " (" << i << "," << j << ")";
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
  const Grid g = testing::square_grid(7, 1.0);
  Params prm;
  prm.permeability_max = 2.0;
  State s(g);
  for (std::size_t n = 0; n < g.nodes(); ++n) {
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
  for (std::size_t n = 0; n < g.nodes(); ++n) {
    EXPECT_NEAR(q[n], s.q[n], 1e-14 * 20);
    EXPECT_NEAR(r[n], s.r[n], 1e-14 * 30);
  }
  EXPECT_NEAR(testing::sum(q), 0.0, 1e-13);
}

}  // namespace
}  // namespace blast::gas
