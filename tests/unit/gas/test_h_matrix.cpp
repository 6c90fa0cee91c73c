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


// --- the anisotropic H of crack flow (docs/CRACK-FLOW.md §2) ------------------------------

TEST(HMatrix, TensorClosedFormEqualsGaussForEachPatternAndTheirSum) {
  const double t = 0.7, rho = 2.5;
  for (double a : {1e-3, 1.0 / 12, 7.0})
    for (const Tensor2 K : {Tensor2{3e-8, 0, 0}, Tensor2{0, 3e-8, 0}, Tensor2{0, 0, 3e-8},
                            Tensor2{2e-8, 5e-8, -3e-8}}) {
      const ElementMatrix hc = h_closed_form_tensor(t, rho, K);
      const ElementMatrix hg = h_gauss_tensor(t, a, {rho, rho, rho, rho}, {0, 0, 0, 0}, K);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          EXPECT_NEAR(hc[i][j], hg[i][j], 1e-15 * t * rho * 1e-7)
              << "a " << a << " K " << K.xx << "," << K.yy << "," << K.xy << " (" << i << ","
              << j << ")";
    }
}

TEST(HMatrix, AnIsotropicTensorIsTheClosedFormOfEq30) {
  const ElementMatrix hi = h_closed_form(0.7, 850.0, 3e-8);
  const ElementMatrix ht = h_closed_form_tensor(0.7, 850.0, {3e-8, 3e-8, 0.0});
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(hi[i][j], ht[i][j], 1e-16 * 0.7 * 850 * 3e-8);
  // and the patterns: xx + yy is eq. 30's; every pattern's rows sum to zero
  for (int i = 0; i < 4; ++i) {
    double sx = 0, sy = 0, sxy = 0;
    for (int j = 0; j < 4; ++j) {
      EXPECT_DOUBLE_EQ(kPatternXX[i][j] + kPatternYY[i][j], kClosedFormPattern[i][j]);
      sx += kPatternXX[i][j];
      sy += kPatternYY[i][j];
      sxy += kPatternXY[i][j];
    }
    EXPECT_NEAR(sx, 0.0, 1e-16);
    EXPECT_NEAR(sy, 0.0, 1e-16);
    EXPECT_NEAR(sxy, 0.0, 1e-16);
  }
}

TEST(HMatrix, ATensorAlongADirectionConductsOnlyAlongIt) {
  // K = k t tᵀ: a pressure field constant along t's normal (p = n . x) gives no flux
  for (double deg : {0.0, 30.0, 45.0, 71.0}) {
    const double th = deg * std::acos(-1.0) / 180, c = std::cos(th), s = std::sin(th);
    const ElementMatrix h = h_closed_form_tensor(1.0, 1.0, {c * c, s * s, c * s});
    const std::array<double, 4> x{-1, 1, -1, 1}, y{-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) {
      double hp = 0.0;
      for (int j = 0; j < 4; ++j) hp += h[i][j] * (-s * x[j] + c * y[j]);
      EXPECT_NEAR(hp, 0.0, 1e-15) << deg << " row " << i;
    }
  }
}

/// A 7x5 grid with varying fields (the isotropic kernels' inputs).
State varying_state(const grid::Grid& g) {
  State s(g);
  for (std::size_t k = 0; k < g.node_count(); ++k) {
    const double x = static_cast<double>(k);
    s.rho[k] = 50.0 + 40.0 * std::cos(0.3 * x);
    s.phi[k] = k % 13 == 5 ? 0.0 : 0.2 + 0.1 * std::sin(0.7 * x);
    s.e[k] = 1e6 * (2.0 + std::sin(1.3 * x));
    s.p[k] = 1e6 * (2.0 + std::sin(0.37 * x));
    s.Vp[k] = s.V[k] * std::max(s.phi[k], 1e-3);
    s.c2[k] = 1e5 * (1.0 + 0.5 * std::sin(x));
  }
  return s;
}

TEST(HMatrix, AZeroCrackFieldGivesTheIsotropicFluxesAndBound) {
  for (const HForm form : {HForm::ClosedForm, HForm::Gauss})
    for (const EnergyFlux ef : {EnergyFlux::Upwind, EnergyFlux::ElementMean}) {
      grid::Grid g = testing::square_grid(7, 1.0);
      g.ny = 5;
      Params prm;
      prm.h_form = form;
      prm.energy_flux = ef;
      State s = varying_state(g);
      pad_pressure(g, s);
      element_coefficients(g, prm, s);
      fluxes(g, prm, s);
      const std::vector<double> q = s.q, r = s.r;
      const double bound = explicit_bound(g, prm, s);
      const std::vector<double> zero(g.node_count(), 0.0);
      set_crack_permeability(g, prm, s, zero, zero, zero);
      fluxes(g, prm, s);  // now the crack path
      for (std::size_t k = 0; k < g.node_count(); ++k) {
        EXPECT_NEAR(s.q[k], q[k], 1e-13 * 1e6 * 3e-8 * 90);
        EXPECT_NEAR(s.r[k], r[k], 1e-13 * 3e12 * 3e-8 * 90);
      }
      // The crack path weighs each element by its largest nodal c_e² (as the Gauss bound
      // does): the same bound as the Gauss form's, and never above the closed form's, whose
      // nodal c_e² suffices because its min-porosity K_e seals a sealed node's elements.
      const double with_cracks = explicit_bound(g, prm, s);
      if (form == HForm::Gauss)
        EXPECT_TRUE(testing::near_rel(with_cracks, bound, 1e-13)) << with_cracks << " " << bound;
      else
        EXPECT_LE(with_cracks, bound * (1 + 1e-13));
    }
}

TEST(HMatrix, AStrongShearTermBreaksTheMMatrixAndTheBoundFollowsGershgorin) {
  // Kxy = 0.9 with Kxx = Kyy = 1 (> (Kxx + Kyy) / 3): the anti-diagonal entry of H_e,
  // -(Kxx + Kyy) / 6 + Kxy / 2, turns positive; the bound is 2 Vp / (c² sum |H|) of that row,
  // below Vp / (c² H_nn)
  const Tensor2 K{1.0, 1.0, 0.9};
  const ElementMatrix h = h_closed_form_tensor(1.0, 1.0, K);
  EXPECT_GT(h[1][2], 0.0);
  double diag = h[1][1], abs_sum = 0.0;
  for (int j = 0; j < 4; ++j) abs_sum += std::abs(h[1][j]);
  EXPECT_GT(abs_sum, 2 * diag);
  grid::Grid g = testing::square_grid(1, 1.0);
  Params prm;
  prm.permeability_max = 0.0;
  prm.viscosity = 1.0;
  prm.crack_acoustic_limit = false;
  prm.crack_m_matrix = false;  // the raw Galerkin matrix
  State s(g);
  for (std::size_t k = 0; k < 4; ++k) {
    s.rho[k] = 1.0;
    s.c2[k] = 1.0;
    s.Vp[k] = s.V[k];
  }
  const std::vector<double> xx{1.0, 0, 0, 0}, yy{1.0, 0, 0, 0}, xy{0.9, 0, 0, 0};
  set_crack_permeability(g, prm, s, xx, yy, xy);
  double widest = 0.0;  // Gershgorin: the row of largest sum |H_nm| (equal node volumes)
  for (int i = 0; i < 4; ++i) {
    double row = 0.0;
    for (int j = 0; j < 4; ++j) row += std::abs(h[i][j]);
    widest = std::max(widest, row);
  }
  EXPECT_TRUE(testing::near_rel(explicit_bound_with_cracks(g, prm, s), 2 * s.V[0] / widest, 1e-14));
}

TEST(HMatrix, TheAcousticCapLimitsTheCrackMobility) {
  grid::Grid g = testing::square_grid(1, 0.1);
  Params prm;
  prm.permeability_max = 0.0;
  prm.viscosity = 1.0;
  prm.crack_m_matrix = false;  // the cap alone
  State s(g);
  for (std::size_t k = 0; k < 4; ++k) {
    s.rho[k] = 2.0;
    s.c2[k] = 400.0 * 400.0;
    s.Vp[k] = 0.25 * s.V[k];
  }
  const double cap = 0.25 * g.a / (2.0 * 400.0);  // (Vp/V) a / (rho c)
  for (const double k : {0.1 * cap, 10 * cap}) {
    const std::vector<double> xx{k, 0, 0, 0}, zero(4, 0.0);
    set_crack_permeability(g, prm, s, xx, zero, zero);
    double ubar = 0.0;
    const ElementMatrix h = element_matrix_with_cracks(g, prm, s, 0, 0, ubar);
    const ElementMatrix want = h_closed_form_tensor(g.thickness, 2.0, {std::min(k, cap), 0, 0});
    // (with the M-matrix fix off: the cap alone)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(h[i][j], want[i][j], 1e-15 * std::abs(want[0][0]));
  }
}

TEST(HMatrix, ACrackFieldThatIsNotATensorIsRefusedNamingTheCell) {
  grid::Grid g = testing::square_grid(2, 1.0);
  Params prm;
  State s(g);
  std::vector<double> xx(g.node_count(), 0.0), yy = xx, xy = xx;
  xx[g.node(1, 1)] = 1e-12;
  xy[g.node(1, 1)] = 1e-12;  // xy² > xx yy = 0
  try {
    set_crack_permeability(g, prm, s, xx, yy, xy);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("G-cell (1, 1)"), std::string::npos) << e.what();
  }
}

TEST(HMatrix, TheLimiterSplitsOffThePositiveLinksAndKeepsTheRowSums) {
  // a lone crack at 0, 30, 45, 71 deg (docs/CRACK-FLOW.md §3): the low order has the M-matrix
  // signs and the same zero row sums, and low - H is the Laplacian of the links d_ij >= 0
  grid::Grid g = testing::square_grid(1, 0.1);
  Params prm;
  prm.permeability_max = 0.0;
  prm.viscosity = 1.0;
  prm.crack_acoustic_limit = false;
  State s(g);
  for (std::size_t k = 0; k < 4; ++k) {
    s.rho[k] = 1.0;
    s.c2[k] = 1.0;
    s.Vp[k] = s.V[k];
  }
  for (const double deg : {0.0, 30.0, 45.0, 71.0}) {
    const double th = deg * std::acos(-1.0) / 180, c = std::cos(th), sn = std::sin(th);
    const std::vector<double> xx{c * c, 0, 0, 0}, yy{sn * sn, 0, 0, 0}, xy{c * sn, 0, 0, 0};
    set_crack_permeability(g, prm, s, xx, yy, xy);
    double ubar = 0.0;
    const ElementMatrix h = element_matrix_with_cracks(g, prm, s, 0, 0, ubar);
    const SplitMatrix sp = split_positive_links(h);
    EXPECT_TRUE(sp.anti) << deg << ": a lone crack breaks the M-matrix signs at any angle";
    for (int i = 0; i < 4; ++i) {
      double low_sum = 0.0, h_sum = 0.0;
      for (int j = 0; j < 4; ++j) {
        low_sum += sp.low[i][j];
        h_sum += h[i][j];
        if (i == j) continue;
        EXPECT_LE(sp.low[i][j], 0.0) << deg << " (" << i << "," << j << ")";
        EXPECT_GE(sp.d[i][j], 0.0);
        EXPECT_EQ(h[i][j], sp.low[i][j] + sp.d[i][j]);  // off the diagonal: H = low + d
      }
      EXPECT_NEAR(low_sum, h_sum, 1e-15) << deg;
      EXPECT_NEAR(h_sum, 0.0, 1e-15) << deg;
    }
  }
}

}  // namespace
}  // namespace blast::gas
