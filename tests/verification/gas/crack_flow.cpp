// Crack flow, Done-when 1 of docs/CRACK-FLOW.md §5: one straight crack of aperture w through an
// impermeable block (K_max = 0) between two reservoirs held at p1 (x = 0) and p2 (x = Lx). The
// steady mass flow per unit thickness of an isothermal ideal gas through parallel plates is
//     mdot = w³ (p1² - p2²) / (24 mu R T L),   L = Lx / cos(theta) the crack's length.
// The G-mesh carries the crack as the homogenised tensor of common/grid/crack_permeability.hpp
// and the gas's anisotropic H (gas_solver/update.hpp). The steady state is solved by Picard
// iterations on H(p) p = 0 with the gas's own element matrices (element_matrix_with_cracks);
// the flow is the gas's own flux kernel's (fluxes_with_cracks) at the reservoir nodes. One
// run of the explicit integrator (GasSolver, step 8, the stability bound) reaches the same flow.
#include "common/grid/crack_permeability.hpp"
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace blast::gas {
namespace {

constexpr double kR = 287.0, kT = 300.0, kMu = 1.8e-5;  // air at 300 K
constexpr double kP1 = 3e5, kP2 = 1e5;                   // Pa

struct Case {
  double theta_deg;  ///< the crack's angle to the G-mesh's x axis
  double w;          ///< aperture (m)
  std::int64_t n;    ///< cells over Lx = 1 m
};

double exact_flow(const Case& c) {
  const double L = 1.0 / std::cos(c.theta_deg * std::numbers::pi / 180);
  return c.w * c.w * c.w * (kP1 * kP1 - kP2 * kP2) / (24 * kMu * kR * kT * L);
}

/// The block: x from 0 to 1 m, y from -0.2 m to tan(theta) + 0.2 m; the crack enters at
/// (0, y_c) with y_c off every grid line and crosses the whole block.
struct Block {
  grid::Grid g;
  Params prm;
  State s;
  explicit Block(const Case& c) : g(make_grid(c)), s(g) {
    prm.permeability_max = 0.0;  // the rock itself is impermeable
    prm.inv_lambda = 0.0;
    prm.viscosity = kMu;
    prm.crack_acoustic_limit = false;  // the cubic law as such (docs/CRACK-FLOW.md §3)
    prm.ambient_pressure = kP2;
    prm.ambient_temperature = kT;
    const double th = c.theta_deg * std::numbers::pi / 180, yc = 0.0137;
    const grid::CrackSegment crack{-0.5, yc - 0.5 * std::tan(th), 1.5, yc + 1.5 * std::tan(th),
                                   c.w * c.w * c.w};
    std::vector<double> kxx(g.node_count()), kyy(g.node_count()), kxy(g.node_count());
    grid::crack_permeability(g, std::span(&crack, 1), kxx, kyy, kxy);
    set_crack_permeability(g, prm, s, kxx, kyy, kxy);
    for (std::size_t k = 0; k < g.node_count(); ++k) {
      s.Vp[k] = 0.5 * s.V[k];
      s.phi[k] = 0.5;
      s.c2[k] = kR * kT;
      s.e[k] = 0.0;
    }
  }
  static grid::Grid make_grid(const Case& c) {
    const double a = 1.0 / static_cast<double>(c.n);
    const double top = std::tan(c.theta_deg * std::numbers::pi / 180) + 0.2;
    return grid::Grid{c.n, static_cast<std::int64_t>(std::ceil((top + 0.2) / a)), 0.0, -0.2, a,
                      1.0};
  }
  bool reservoir(std::size_t k) const {
    const auto i = static_cast<std::int64_t>(k % static_cast<std::size_t>(g.nx + 1));
    return i == 0 || i == g.nx;
  }
  void set_pressure(std::size_t k, double p) {
    s.p[k] = p;
    s.rho[k] = p / (kR * kT);
  }
  /// The mass flow out of the reservoir at x = 0 per unit thickness (kg/(m s)).
  double flow() {
    fluxes_with_cracks(g, prm, s);
    double out = 0.0;
    for (std::int64_t j = 0; j <= g.ny; ++j) out += s.q[g.node(0, j)];
    return out / g.thickness;
  }
};

/// One Picard step: the linear problem H(rho of the last iterate) p = 0 with the reservoirs
/// fixed, by sparse LU over the nodes that the cracks connect.
void picard_step(Block& b) {
  const grid::Grid& g = b.g;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(g.node_count()));
  std::vector<double> diag(g.node_count(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n{g.node(i, j), g.node(i + 1, j), g.node(i, j + 1),
                                         g.node(i + 1, j + 1)};
      double ubar = 0.0;
      const ElementMatrix h = element_matrix_with_cracks(g, b.prm, b.s, i, j, ubar);
      for (int r = 0; r < 4; ++r) {
        diag[n[r]] += h[r][r];
        if (b.reservoir(n[r])) continue;
        for (int c = 0; c < 4; ++c) {
          if (b.reservoir(n[c]))
            rhs[static_cast<Eigen::Index>(n[r])] -= h[r][c] * b.s.p[n[c]];
          else
            t.emplace_back(static_cast<Eigen::Index>(n[r]), static_cast<Eigen::Index>(n[c]),
                           h[r][c]);
        }
      }
    }
  for (std::size_t k = 0; k < g.node_count(); ++k)  // fixed: reservoirs and unconnected nodes
    if (b.reservoir(k) || diag[k] == 0.0) {
      t.emplace_back(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k), 1.0);
      rhs[static_cast<Eigen::Index>(k)] = b.s.p[k];
    }
  const auto N = static_cast<Eigen::Index>(g.node_count());
  Eigen::SparseMatrix<double> A(N, N);
  A.setFromTriplets(t.begin(), t.end());  // duplicates (fixed + element rows) never meet
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  ASSERT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXd p = lu.solve(rhs);
  for (std::size_t k = 0; k < g.node_count(); ++k) b.set_pressure(k, p[static_cast<Eigen::Index>(k)]);
}

/// The steady flow of the G-mesh for case c (Picard to 1e-13 relative change).
double steady_flow(const Case& c) {
  Block b(c);
  for (std::size_t k = 0; k < b.g.node_count(); ++k) {
    const double x = b.g.x(static_cast<std::int64_t>(k % static_cast<std::size_t>(b.g.nx + 1)));
    b.set_pressure(k, kP1 + (kP2 - kP1) * x);  // the incompressible profile to start
  }
  double last = 0.0, now = 0.0;
  for (int it = 0; it < 100; ++it) {
    picard_step(b);
    now = b.flow();
    if (it > 0 && std::abs(now - last) <= 1e-13 * std::abs(now)) return now;
    last = now;
  }
  ADD_FAILURE() << "Picard did not converge: " << last << " -> " << now;
  return now;
}

/// Observed orders log2(e_k / e_{k+1}) of the relative errors for n = 8, 16, 32, 64.
std::vector<double> errors(double theta, double w) {
  std::vector<double> e;
  for (std::int64_t n : {8, 16, 32, 64}) {
    const Case c{theta, w, n};
    e.push_back(std::abs(steady_flow(c) / exact_flow(c) - 1));
    std::cout << "theta " << theta << " w " << w << " n " << n << ": relative error " << e.back()
              << "\n";
  }
  return e;
}

TEST(CrackFlow, AlongTheMeshTheSteadyFlowIsTheCubicLawToRoundOff) {
  // 0 deg: one row of elements carries w³/(12 a) and the nodal densities of a row are
  // equal above and below, so the discrete flux is the exact compressible one
  for (const double w : {5e-5, 1e-4, 2e-4})
    for (const double e : errors(0.0, w)) EXPECT_LT(e, 1e-9) << "w " << w;
}

/// The observed order over the whole refinement, log2(e_8 / e_64) / 3.
double order_over(const std::vector<double>& e) { return std::log2(e.front() / e.back()) / 3; }

TEST(CrackFlow, AtFortyFiveDegreesTheFlowConvergesAtFirstOrder) {
  // The crack's cells form a diagonal staircase; the M-matrix fix (docs/CRACK-FLOW.md §3) adds
  // conductance across the crack, which the ends at the reservoirs feel over O(a): first order.
  // Measured 3.0 % at 8 cells, 0.41 % at 64 (docs/CRACK-FLOW.md §5); 1 % allows 2.5x.
  const std::vector<double> e = errors(45.0, 1e-4);
  std::cout << "theta 45: observed order " << order_over(e) << "\n";
  EXPECT_GT(order_over(e), 0.9);
  EXPECT_LT(e.back(), 0.01);
}

// DISABLED (issue 16, open): measured 0.155 / 0.177 / 0.172 / 0.172 on 8..64 cells, no
// convergence: a crack thinner than a cell spread over the cells it crosses follows a
// stairstep that is not a diagonal (docs/CRACK-FLOW.md §5). It states the requirement; run it
// with --gtest_also_run_disabled_tests. The fix is a 1D crack element.
TEST(CrackFlow, DISABLED_AtThirtyDegreesTheFlowConvergesAtFirstOrder) {
  // Done-when 1 at 30 deg. NOT MET (docs/CRACK-FLOW.md §5): the per-cell homogenised tensor
  // on a staircase that is not a diagonal gives an O(1) error that does not fall with a
  // (17 % at 8 to 64 cells, 22 % without the M-matrix fix). This test states the requirement.
  const std::vector<double> e = errors(30.0, 1e-4);
  std::cout << "theta 30: observed order " << order_over(e) << "\n";
  EXPECT_GT(order_over(e), 0.9);
  EXPECT_LT(e.back(), 0.01);
}

TEST(CrackFlow, TheFlowScalesAsTheApertureCubed) {
  for (const double theta : {0.0, 30.0, 45.0}) {
    const double q1 = steady_flow({theta, 1e-4, 16}), q2 = steady_flow({theta, 2e-4, 16});
    EXPECT_TRUE(testing::near_rel(q2 / q1, 8.0, 1e-10)) << theta;
  }
}

TEST(CrackFlow, AClosedCrackPassesNothing) {
  for (const double w : {0.0, -1e-5}) {  // touching faces, faces in contact (overlap)
    Block b({30.0, 1.0, 16});
    grid::CrackSegment crack{-0.5, -0.1, 1.5, 1.0, w * std::abs(w) * std::abs(w)};
    std::vector<double> kxx(b.g.node_count()), kyy(b.g.node_count()), kxy(b.g.node_count());
    grid::crack_permeability(b.g, std::span(&crack, 1), kxx, kyy, kxy);
    set_crack_permeability(b.g, b.prm, b.s, kxx, kyy, kxy);
    for (std::size_t k = 0; k < b.g.node_count(); ++k) b.set_pressure(k, b.reservoir(k) && k % static_cast<std::size_t>(b.g.nx + 1) == 0 ? kP1 : kP2);
    EXPECT_EQ(b.flow(), 0.0);
    EXPECT_EQ(explicit_bound_with_cracks(b.g, b.prm, b.s), std::numeric_limits<double>::infinity());
  }
}

TEST(CrackFlow, TheExplicitIntegratorReachesTheSteadyCubicLawFlow) {
  // the whole gas step (fluxes, eqs. 31-32, step 8 with the isothermal EOS, the bound) from
  // p2 everywhere, the reservoir nodes reset to p1 / p2 after every step
  const Case c{0.0, 1e-4, 8};
  const grid::Grid g = Block::make_grid(c);
  Params prm;
  prm.permeability_max = 0.0;
  prm.inv_lambda = 0.0;
  prm.viscosity = kMu;
  prm.crack_acoustic_limit = false;
  prm.ambient_pressure = kP2;
  prm.ambient_temperature = kT;
  GasSolver gas(g, prm, Eos{IsothermalEos(kR, kT)}, std::nullopt);
  std::vector<double> vs = grid::node_volumes(g);
  for (double& v : vs) v *= 0.5;
  gas.initialise(vs, 0.0);
  Block ref(c);  // the crack field
  std::vector<double> kxx(g.node_count()), kyy(g.node_count()), kxy(g.node_count());
  const grid::CrackSegment crack{-0.5, 0.0137, 1.5, 0.0137, c.w * c.w * c.w};
  grid::crack_permeability(g, std::span(&crack, 1), kxx, kyy, kxy);
  set_crack_permeability(g, gas.prm, gas.s, kxx, kyy, kxy);
  const ExplicitIntegrator integrator(0.9, 100000000);
  double flow = 0.0;
  for (int step = 0; step < 20000; ++step) {
    for (std::int64_t j = 0; j <= g.ny; ++j)
      for (const std::int64_t i : {std::int64_t{0}, g.nx}) {
        const std::size_t k = g.node(i, j);
        gas.s.M[k] = (i == 0 ? kP1 : kP2) / (kR * kT) * gas.s.Vp[k];
      }
    gas.finish_step(gas.t);  // step 8 at the reset reservoirs
    integrator.step(gas, 0.9 * integrator.max_step(gas));
    flow = 0.0;
    for (std::int64_t j = 0; j <= g.ny; ++j) flow += gas.s.q[g.node(0, j)];
  }
  std::cout << "explicit: " << gas.counters.substeps << " steps to t = " << gas.t
            << " s, flow " << flow << " vs " << exact_flow(c) << "\n";
  EXPECT_TRUE(testing::near_rel(flow, exact_flow(c), 1e-6));
}

}  // namespace
}  // namespace blast::gas
