// Crack flow, Done-when 1 of docs/CRACK-FLOW.md §5: one straight crack of aperture w through an
// impermeable block (K_max = 0) between two reservoirs held at p1 (x = 0) and p2 (x = Lx). The
// steady mass flow per unit thickness of an isothermal ideal gas through parallel plates is
//     mdot = w³ (p1² - p2²) / (24 mu R T L),   L = Lx / cos(theta) the crack's length.
// The G-mesh carries the crack on its own line: the six line moments per cell of
// common/grid/crack_permeability.hpp and the gas's line element h_line (gas_solver/update.hpp,
// docs/CRACK-FLOW.md §2). The steady state is solved by Picard
// iterations on H(p) p = 0 with the gas's own element matrices (element_matrix_with_cracks);
// the flow is the gas's own flux kernel's (fluxes_with_cracks) at the reservoir nodes. One
// run of the explicit integrator (GasSolver, step 8, the stability bound) reaches the same flow.
#include "common/grid/crack_permeability.hpp"
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/update.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

/// The rock's own mobility K_max (eq. 16, phi = 0.5 everywhere): K_max phi = 0.1 w³ / (12 mu
/// 1 m), so the rock carries about a tenth of the crack's flow and the flow stays ∝ w³. Without
/// it the nodes beside a crack along the mesh are coupled only through the crack's trace, and
/// the pressures above and below it are left free (a null space of the line element).
double rock_mobility(const Case& c) { return 0.2 * c.w * c.w * c.w / (12 * kMu * 1.0); }

/// The exact steady mass flow per unit thickness through the block of height `height`: p² is
/// linear in x, which solves both the crack's cubic law (p² linear along it, L = 1 m / cos) and
/// the rock's Darcy flow (div(K rho grad p) = K / (2 R T) lap p² = 0), so the flows add.
double exact_flow(const Case& c, double height) {
  const double L = 1.0 / std::cos(c.theta_deg * std::numbers::pi / 180);
  const double crack = c.w * c.w * c.w * (kP1 * kP1 - kP2 * kP2) / (24 * kMu * kR * kT * L);
  const double rock = 0.5 * rock_mobility(c) * height * (kP1 * kP1 - kP2 * kP2) / (2 * kR * kT);
  return crack + rock;
}

/// The six line-moment fields of one segment on g (common/grid/crack_permeability.hpp) into s.
void set_crack(const grid::Grid& g, const Params& prm, State& s, const grid::CrackSegment& crack) {
  std::array<std::vector<double>, 6> k;
  for (std::vector<double>& f : k) f.resize(g.node_count());
  grid::crack_moments(g, std::span(&crack, 1), {k[0], k[1], k[2], k[3], k[4], k[5]});
  set_crack_moments(g, prm, s, {k[0], k[1], k[2], k[3], k[4], k[5]});
}

/// The block: x from 0 to 1 m, y from -0.2 m to tan(theta) + 0.2 m; the crack enters at
/// (0, y_c) with y_c off every grid line and crosses the whole block.
struct Block {
  grid::Grid g;
  Params prm;
  State s;
  explicit Block(const Case& c) : g(make_grid(c)), s(g) {
    prm.permeability_max = rock_mobility(c);
    prm.inv_lambda = 0.0;
    prm.viscosity = kMu;
    prm.crack_acoustic_limit = false;  // the cubic law as such (docs/CRACK-FLOW.md §3)
    prm.ambient_pressure = kP2;
    prm.ambient_temperature = kT;
    const double th = c.theta_deg * std::numbers::pi / 180, yc = 0.0137;
    const grid::CrackSegment crack{-0.5, yc - 0.5 * std::tan(th), 1.5, yc + 1.5 * std::tan(th),
                                   c.w * c.w * c.w};
    set_crack(g, prm, s, crack);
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
  for (std::size_t k = 0; k < g.node_count(); ++k)
    b.set_pressure(k, p[static_cast<Eigen::Index>(k)]);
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
    const double height = static_cast<double>(Block::make_grid(c).ny) / static_cast<double>(n);
    e.push_back(std::abs(steady_flow(c) / exact_flow(c, height) - 1));
    std::cout << "theta " << theta << " w " << w << " n " << n << ": relative error " << e.back()
              << "\n";
  }
  return e;
}

/// t ∫ k (B t)(B t)ᵀ ds along the part of `c` inside cell (i, j), by 5-point Gauss-Legendre on
/// the segment (exact: the integrand is quadratic in s), k = w³/12 (mu = 1, rho = 1).
ElementMatrix line_integral(const grid::Grid& g, const grid::CrackSegment& c, std::int64_t i,
                            std::int64_t j) {
  const double len = std::hypot(c.x1 - c.x0, c.y1 - c.y0);
  const double tx = (c.x1 - c.x0) / len, ty = (c.y1 - c.y0) / len;
  const std::array<double, 5> pt{-0.9061798459386640, -0.5384693101056831, 0.0,
                                 0.5384693101056831, 0.9061798459386640};
  const std::array<double, 5> wt{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                 0.4786286704993665, 0.2369268850561891};
  const std::array<double, 4> xs{-1, 1, -1, 1}, es{-1, -1, 1, 1};  // eq. 28 order
  // the segment's parameters inside the cell: its slabs in x and y intersected
  double lo = 0.0, hi = 1.0;
  const double box[2][2] = {{g.x(i), g.x(i + 1)}, {g.y(j), g.y(j + 1)}};
  const double p0[2] = {c.x0, c.y0}, d[2] = {c.x1 - c.x0, c.y1 - c.y0};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p0[k] < box[k][0] || p0[k] >= box[k][1]) hi = lo;  // parallel, outside the slab
      continue;
    }
    double s0 = (box[k][0] - p0[k]) / d[k], s1 = (box[k][1] - p0[k]) / d[k];
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  ElementMatrix h{};
  if (!(hi > lo)) return h;
  for (int q = 0; q < 5; ++q) {
    const double sq = 0.5 * (lo + hi) + 0.5 * (hi - lo) * pt[q];
    const double xi = 2 * (c.x0 + sq * d[0] - 0.5 * (box[0][0] + box[0][1])) / g.a;
    const double eta = 2 * (c.y0 + sq * d[1] - 0.5 * (box[1][0] + box[1][1])) / g.a;
    std::array<double, 4> bt{};
    for (int k = 0; k < 4; ++k)
      bt[k] = (tx * xs[k] * (1 + es[k] * eta) + ty * es[k] * (1 + xs[k] * xi)) / (2 * g.a);
    const double w = wt[q] * 0.5 * (hi - lo) * len * g.thickness * c.aperture_cubed / 12;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) h[a][b] += w * bt[a] * bt[b];
  }
  return h;
}

TEST(CrackFlow, TheSixMomentsGiveTheLineIntegralAlongTheSegment) {
  // docs/CRACK-FLOW.md §2: h_line of a cell's moments is ∫ k (B t)(B t)ᵀ ds with B sampled on
  // the segment, at any angle and offset (checked against Gauss points along it)
  const grid::Grid g{6, 5, -0.3, -0.2, 0.1, 0.7};
  for (const grid::CrackSegment c : {grid::CrackSegment{-0.31, -0.137, 0.33, 0.29, 1e-9},
                                     grid::CrackSegment{0.2, -0.25, -0.05, 0.31, 3e-9},
                                     grid::CrackSegment{-0.4, 0.0123, 0.4, 0.0123, 1e-9}}) {
    Params prm;
    prm.viscosity = 1.0;
    State s(g);
    set_crack(g, prm, s, c);
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const auto e = static_cast<std::size_t>(i + g.nx * j);
        const ElementMatrix h = h_line(g.thickness, 1.0,
                                       {s.kc_xx[e], s.kc_yy[e], s.kc_xy[e], s.kc_px[e],
                                        s.kc_py[e], s.kc_ss[e]});
        const ElementMatrix want = line_integral(g, c, i, j);
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b)
            EXPECT_NEAR(h[a][b], want[a][b], 1e-13 * c.aperture_cubed / 12 / g.a)
                << "cell (" << i << ", " << j << ") entry " << a << b;
      }
  }
}

TEST(CrackFlow, ATensorSpreadOverTheCellGivesTheClosedFormOfTheTensor) {
  // px = py = 0, ss = (Kxx + Kyy)/3 (docs/CRACK-FLOW.md §2): the area integral of §2's patterns
  for (const Tensor2 K :
       {Tensor2{1.0, 0.0, 0.0}, Tensor2{0.25, 0.75, 0.4330127}, Tensor2{2, 3, -1}}) {
    const ElementMatrix a = h_line(0.7, 1.3, spread(K)), b = h_closed_form_tensor(0.7, 1.3, K);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-15 * 4) << i << j;
  }
}

// The line element (docs/CRACK-FLOW.md §5): the Galerkin minimiser along the crack is exact at
// any angle and offset for the incompressible flow (Q1 reproduces p linear in x, which is linear
// along the crack and meets both reservoirs), and the compressible flow of the element-mean
// density comes out the same: measured to round-off at 8 to 64 cells, at every angle below.
// "Round-off": 1e-9, far below the first-order 4e-3 of the former tensor fix at 64 cells.
void expect_exact(double theta) {
  for (const double w : {5e-5, 1e-4, 2e-4}) {
    const std::vector<double> e = errors(theta, w);
    for (const double x : e) EXPECT_LT(x, 1e-9) << "theta " << theta << " w " << w;
  }
}

TEST(CrackFlow, AlongTheMeshTheSteadyFlowIsTheCubicLawToRoundOff) { expect_exact(0.0); }

TEST(CrackFlow, AtThirtyDegreesTheSteadyFlowIsTheCubicLawToRoundOff) { expect_exact(30.0); }

TEST(CrackFlow, AtFortyFiveDegreesTheSteadyFlowIsTheCubicLawToRoundOff) { expect_exact(45.0); }

TEST(CrackFlow, AtSeventeenDegreesTheSteadyFlowIsTheCubicLawToRoundOff) { expect_exact(17.0); }

TEST(CrackFlow, TheFlowScalesAsTheApertureCubed) {
  for (const double theta : {0.0, 17.0, 30.0, 45.0}) {
    const double q1 = steady_flow({theta, 1e-4, 16}), q2 = steady_flow({theta, 2e-4, 16});
    EXPECT_TRUE(testing::near_rel(q2 / q1, 8.0, 1e-10)) << theta;
  }
}

TEST(CrackFlow, AClosedCrackPassesNothing) {
  for (const double w : {0.0, -1e-5}) {  // touching faces, faces in contact (overlap)
    Block b({30.0, 1.0, 16});
    b.prm.permeability_max = 0.0;  // the rock impermeable: the crack alone
    set_crack(b.g, b.prm, b.s, {-0.5, -0.1, 1.5, 1.0, w * std::abs(w) * std::abs(w)});
    for (std::size_t k = 0; k < b.g.node_count(); ++k)
      b.set_pressure(k,
                     b.reservoir(k) && k % static_cast<std::size_t>(b.g.nx + 1) == 0 ? kP1 : kP2);
    EXPECT_EQ(b.flow(), 0.0);
    EXPECT_EQ(explicit_bound_with_cracks(b.g, b.prm, b.s), std::numeric_limits<double>::infinity());
  }
}

/// One explicit step at the bound of explicit_bound_with_cracks from a state where a crack's
/// line element has a positive link (0 deg, off the cell's centre: the y-neighbours) across a
/// pressure ratio of 1e4; the least nodal mass after the step over M before it.
double least_mass_after_one_step(bool limiter) {
  const grid::Grid g{1, 1, 0.0, 0.0, 0.1, 1.0};
  Params prm;
  prm.permeability_max = 0.0;
  prm.viscosity = 1.0;
  prm.crack_acoustic_limit = false;
  prm.crack_m_matrix = limiter;
  State s(g);
  // node 2 (above node 0, its positive link) high, the rest low
  const std::array<double, 4> p{1e3, 1e3, 1e7, 1e3};
  for (std::size_t k = 0; k < 4; ++k) {
    s.p[k] = p[k];
    s.c2[k] = kR * kT;
    s.rho[k] = p[k] / s.c2[k];
    s.Vp[k] = 0.5 * s.V[k];
    s.M[k] = s.rho[k] * s.Vp[k];
    s.e[k] = 1e5;
    s.U[k] = s.e[k] * s.M[k];
  }
  set_crack(g, prm, s, {-0.1, 0.08, 0.2, 0.08, 1e-12});  // eta = 0.6 in the cell
  double ubar = 0.0;
  EXPECT_TRUE(split_positive_links(element_matrix_with_cracks(g, prm, s, 0, 0, ubar)).anti);
  const double dt = explicit_bound_with_cracks(g, prm, s);
  fluxes_with_cracks(g, prm, s);
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 4; ++k) least = std::min(least, (s.M[k] - dt * s.q[k]) / s.M[k]);
  return least;
}

TEST(CrackFlow, TheLimiterKeepsTheMassPositiveWhereTheRawLineElementDoesNot) {
  // docs/CRACK-FLOW.md §3: the raw line element at its Gershgorin bound drains the low node
  // below zero (a positive link takes mass out of it in proportion to its neighbour's 1e4 times
  // higher pressure); the limited one at its own bound keeps every node's mass >= 0
  EXPECT_LT(least_mass_after_one_step(false), 0.0);
  EXPECT_GE(least_mass_after_one_step(true), 0.0);
}

TEST(CrackFlow, TheExplicitIntegratorReachesTheSteadyCubicLawFlow) {
  // the whole gas step (fluxes, eqs. 31-32, step 8 with the isothermal EOS, the bound) from
  // p2 everywhere, the reservoir nodes reset to p1 / p2 after every step
  const Case c{0.0, 1e-4, 8};
  const grid::Grid g = Block::make_grid(c);
  const double exact = exact_flow(c, static_cast<double>(g.ny) * g.a);
  Params prm;
  prm.permeability_max = rock_mobility(c);
  prm.inv_lambda = 0.0;
  prm.viscosity = kMu;
  prm.crack_acoustic_limit = false;
  prm.ambient_pressure = kP2;
  prm.ambient_temperature = kT;
  GasSolver gas(g, prm, Eos{IsothermalEos(kR, kT)}, std::nullopt);
  std::vector<double> vs = grid::node_volumes(g);
  for (double& v : vs) v *= 0.5;
  gas.initialise(vs, 0.0);
  set_crack(g, gas.prm, gas.s, {-0.5, 0.0137, 1.5, 0.0137, c.w * c.w * c.w});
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
            << " s, flow " << flow << " vs " << exact << "\n";
  EXPECT_TRUE(testing::near_rel(flow, exact, 1e-6));
}

}  // namespace
}  // namespace blast::gas
