// A node the rock sweeps over (docs/GAS.md, "A node the rock sweeps over"): the rock compresses a
// node's gas no denser than the gas around it; what it would squeeze beyond is displaced to the
// node's neighbours with its internal energy and the flow work p dVp the rock does on it. Driven
// here on a closed 6 x 6 box, the node (3, 3) swept to the porosity floor (500 times less pore
// volume) or compressed 10, 100 and 1000 times in one step: the mass and the energy identity
// U_new + dW = U hold to round-off, the work is the flow work at the node's pressure, and the
// node's density stays below the densest of its neighbourhood's, so its pressure stays bounded
// where the isentrope alone gave hundreds of times the explosion pressure.
#include "gas_solver/step8.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace blast::gas {
namespace {

using testing::near_rel;
using testing::sum;

/// The closed box at porosity 0.5 with Cook gas at 50 kg/m³ and 2000 K, node (3, 3) at
/// `rho_centre` (kg/m³) and node (4, 3) at `rho_east`; step 8 done.
GasSolver box(double rho_centre, double rho_east) {
  GasSolver gas = testing::box_with_dense_node(rho_centre, 0.5);
  const std::size_t e = gas.grid.node(4, 3);
  gas.s.M[e] = rho_east * gas.s.Vp[e];
  gas.s.U[e] = 1440.0 * 2000.0 * gas.s.M[e];
  gas.finish_step(0.0);
  return gas;
}

/// The sums of a step: what it started with and what it ended with, and step 8's figures.
struct Sums {
  double M0, U0, W0, M1, U1, W1;
  Step8Stats st;
};

/// Node (3, 3)'s pore volume cut to Vp_old / f at zero pressure (f = inf: all rock, the floor),
/// then step 8 (no flux: only the rock moved); W1 is the work of the gas in it.
Sums sweep(GasSolver& gas, double f) {
  const std::size_t c = gas.grid.node(3, 3);
  std::vector<double> vs(gas.s.Vs0.begin(), gas.s.Vs0.end());
  vs[c] = std::isinf(f) ? gas.s.V[c] : gas.s.V[c] - gas.s.Vp[c] / f;
  gas.set_solid_volume(vs);
  const double M0 = sum(gas.s.M), U0 = sum(gas.s.U);
  const Step8Stats st = solve_pressures(gas.eos, gas.grid, gas.prm, gas.s);  // steps 2-4 and 8
  EXPECT_TRUE(st.ok) << st.failure;
  return {M0, U0, 0.0, sum(gas.s.M), sum(gas.s.U), st.work, st};
}

TEST(Step8Sweep, ANodeSweptToTheFloorKeepsItsDensityAndPressureAndConservesMassAndEnergy) {
  GasSolver gas = box(50.0, 50.0);
  const std::size_t c = gas.grid.node(3, 3), e = gas.grid.node(4, 3);
  const double p0 = gas.s.p[c], rho0 = gas.s.rho[c], Vp0 = gas.s.Vp[c], U0c = gas.s.U[c];
  const double M0c = gas.s.M[c], Me0 = gas.s.M[e], Ue0 = gas.s.U[e];
  // what the node would have done alone (step 8 with the isentrope, no neighbours)
  const double Vfloor = gas.prm.porosity_floor * gas.s.V[c];
  const NodeResult alone =
      solve_node(gas.eos, gas.prm, {M0c, U0c, gas.s.V[c], gas.s.V[c], p0, Vp0, 0.0});
  const Sums s = sweep(gas, INFINITY);
  std::printf(
      "[ figures ] swept to the floor (Vp/V %.3g -> %.3g): p %.6e Pa (before %.6e, "
      "alone along the isentrope %.6e), work %.6e J\n",
      Vp0 / gas.s.V[c], Vfloor / gas.s.V[c], gas.s.p[c], p0, alone.p, s.W1 - s.W0);
  EXPECT_TRUE(near_rel(s.M1, s.M0, 1e-14)) << "mass";
  EXPECT_TRUE(near_rel(s.U1 + (s.W1 - s.W0), s.U0, 1e-14)) << "U_new + dW = U";
  // the uniform neighbourhood: the node keeps its density and specific energy, hence p
  EXPECT_DOUBLE_EQ(gas.s.Vp[c], Vfloor);
  EXPECT_TRUE(near_rel(gas.s.rho[c], rho0, 1e-13));
  EXPECT_TRUE(near_rel(gas.s.p[c], p0, 1e-12));
  // the work is the flow work at that pressure, p (V_floor - Vp_old), and went to the eight
  // neighbours (equal pore volumes: an eighth each) with the displaced gas's energy
  EXPECT_TRUE(near_rel(s.W1 - s.W0, p0 * (Vfloor - Vp0), 1e-12));
  const double dM = rho0 * (Vp0 - Vfloor);
  EXPECT_TRUE(near_rel(gas.s.M[e], Me0 + dM / 8, 1e-14));
  EXPECT_TRUE(near_rel(gas.s.U[e], Ue0 + (U0c / M0c * dM + p0 * (Vp0 - Vfloor)) / 8, 1e-14));
  EXPECT_EQ(s.st.displaced_nodes, 1);
  EXPECT_TRUE(near_rel(s.st.displaced_mass, dM, 1e-14));
  EXPECT_GT(alone.p, 100.0 * p0) << "the case is one the isentrope alone could not bound";
}

TEST(Step8Sweep, ACompressionOf10To1000TimesStaysBelowTheDensestNeighbourAndBooksItsWork) {
  for (const double f : {10.0, 100.0, 1000.0}) {
    // the neighbour east is denser: the node compresses up to its density, then displaces
    GasSolver gas = box(50.0, 200.0);
    const std::size_t c = gas.grid.node(3, 3);
    const double rho_t = 200.0;
    const Sums s = sweep(gas, f);
    std::printf("[ figures ] compression %g: rho %.6g kg/m³ (bound %g), p %.6e Pa\n", f,
                gas.s.rho[c], rho_t, gas.s.p[c]);
    EXPECT_TRUE(near_rel(s.M1, s.M0, 1e-14)) << f;
    EXPECT_TRUE(near_rel(s.U1 + (s.W1 - s.W0), s.U0, 1e-14)) << f;
    EXPECT_LE(gas.s.rho[c], rho_t * (1 + 1e-12)) << f;
    EXPECT_TRUE(near_rel(gas.s.rho[c], rho_t, 1e-12)) << f << ": compressed up to rho_t";
    // Cook: P = Gamma rho e with Gamma <= (R/c_v)/(1 - 2.5/e) (docs/GAS.md)
    const double gamma_max = 0.25 / (1.0 - 2.5 * std::exp(-1.0));
    EXPECT_LE(gas.s.p[c], gamma_max * gas.s.U[c] / gas.s.Vp[c]) << f;
    EXPECT_TRUE(std::isfinite(gas.s.p[c]) && gas.s.T[c] > 0.0) << f;
  }
}

TEST(Step8Sweep, AGentleCompressionBelowTheNeighboursDensityIsStep8AsBefore) {
  // 1.5 times at 50 kg/m³ beside 200: nothing displaced, the mid-point work of docs/GAS.md
  GasSolver gas = box(50.0, 200.0);
  const std::size_t c = gas.grid.node(3, 3);
  const double M0c = gas.s.M[c];
  const NodeResult alone = solve_node(
      gas.eos, gas.prm,
      {M0c, gas.s.U[c], gas.s.V[c], gas.s.V[c] - gas.s.Vp[c] / 1.5, gas.s.p[c], gas.s.Vp[c], 0.0});
  const Sums s = sweep(gas, 1.5);
  EXPECT_EQ(s.st.displaced_nodes, 0);
  EXPECT_EQ(gas.s.M[c], M0c);
  EXPECT_EQ(gas.s.p[c], alone.p);
  EXPECT_TRUE(near_rel(s.W1 - s.W0, alone.dW, 1e-12));
}

}  // namespace
}  // namespace blast::gas
