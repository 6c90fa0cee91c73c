// Step 8: G1 (closed chamber, docs/PHYSICS.md §4) and the divergence of the paper's fixed-point
// iteration at low porosity (docs/PHYSICS.md §1.4).
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/step8.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

namespace blast::gas {
namespace {

using testing::near_rel;

TEST(Step8, G1ClosedChamberPressureIsTheEosOfMOverVAndConvergesAtOnce) {
  // a closed 6x6 chamber, uniform charge burnt at t = 0, rigid walls: nothing flows
  const grid::Grid g = testing::square_grid(6, 0.6);
  Params prm;
  prm.ambient_pressure = 0.0;
  prm.inv_lambda = 0.0;
  const CookEos cook(360.0, 1440.0);
  Charge c{Rectangle{{0.3, 0.3}, {0.6, 0.6}}, 850.0, 1e30, 3.7e6, {0.3, 0.3}, 0.0};
  GasSolver gas(g, prm, Eos{cook}, c);
  const std::vector<double> vs(g.node_count(), 0.0);
  gas.initialise(vs, 1.0);  // initiated at t = 0 < t0: every node burnt at the start
  ASSERT_EQ(gas.detonation.burnt(), g.node_count());
  ExplicitIntegrator ex(0.9, 1000000);
  gas.counters = {};
  ex.advance(gas, 1e-4);
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    const double rho = gas.s.M[n] / gas.s.V[n];
    const double T = gas.s.U[n] / (1440.0 * gas.s.M[n]);
    EXPECT_TRUE(near_rel(gas.s.p[n], cook.pressure(Density_kg_m3{rho}, T), 1e-12));
    EXPECT_TRUE(near_rel(rho, 850.0, 1e-12));
  }
  EXPECT_TRUE(near_rel(gas.s.p[0], 360.0 * 850.0 * (3.7e6 / 1440.0) /
                                       (1.0 - 0.85 * std::exp(-0.34)), 1e-12));
  // no flux, no porosity change: step 8 has nothing to iterate (0 iterations per node)
  EXPECT_EQ(gas.counters.step8_max_iterations, 0) << "sub-steps " << gas.counters.substeps;
}

NodeInput table1_node(double porosity) {
  // one node of volume 1 m³, zero-pressure porosity `porosity`, whose pores (at 2 GPa) are
  // filled with detonation products at the charge density 850 kg/m³ and Q_e per kg (Table
  // 1): gas from the charge reaching a node partly in rock. (With only 850 phi0 V of gas the
  // fixed point still converges at phi0 = 0.1, slowly: 54 iterations against Newton's 5;
  // docs/GAS.md.)
  const double V = 1.0, Vs0 = (1.0 - porosity) * V;
  const double p_old = 101325.0;
  const double Vp_old = V - Vs0 * std::exp(-p_old / 1.2e10);
  const double M = 850.0 * (V - Vs0 * std::exp(-2e9 / 1.2e10));
  return {M, 3.7e6 * M, V, Vs0, p_old, Vp_old};
}

TEST(Step8, PaperFixedPointDivergesAtPorosity01WhereNewtonConverges) {
  const Eos cook{CookEos(360.0, 1440.0)};
  Params prm;
  prm.inv_lambda = 1.0 / 1.2e10;  // Table 1
  prm.work = Work::FirstOrder;    // the paper's step 8 exactly
  prm.step8.max_iterations = 200;
  const NodeInput in = table1_node(0.1);
  prm.step8.solver = Step8Solver::FixedPoint;
  const NodeResult fp = solve_node(cook, prm, in);
  EXPECT_FALSE(fp.converged) << "fixed point gave p = " << fp.p << " after " << fp.iterations;
  EXPECT_EQ(fp.iterations, 200);
  prm.step8.solver = Step8Solver::Newton;
  const NodeResult nw = solve_node(cook, prm, in);
  ASSERT_TRUE(nw.converged);
  EXPECT_LT(nw.iterations, 20);
  // it is a root of g(p) = p - P(rho(p), T(p)), checked here from the formulas
  const double Vp = 1.0 - in.Vs0 * std::exp(-nw.p / 1.2e10);
  const double U = in.U - in.p_old * (Vp - in.Vp_old);
  const double P = CookEos(360.0, 1440.0).pressure(Density_kg_m3{in.M / Vp}, U / (1440.0 * in.M));
  EXPECT_TRUE(near_rel(nw.p, P, 1e-11));
  std::cout << "[ figures ] porosity 0.1: Newton p = " << nw.p << " Pa in " << nw.iterations
            << " iterations; fixed point not converged after " << fp.iterations << "\n";
}

TEST(Step8, FixedPointAndNewtonAgreeWhereTheFixedPointContracts) {
  const Eos cook{CookEos(360.0, 1440.0)};
  Params prm;
  prm.work = Work::FirstOrder;
  const NodeInput in = table1_node(0.3);
  prm.step8.solver = Step8Solver::FixedPoint;
  const NodeResult fp = solve_node(cook, prm, in);
  prm.step8.solver = Step8Solver::Newton;
  const NodeResult nw = solve_node(cook, prm, in);
  ASSERT_TRUE(fp.converged);
  ASSERT_TRUE(nw.converged);
  EXPECT_TRUE(near_rel(fp.p, nw.p, 1e-10));
  EXPECT_LT(nw.iterations, fp.iterations);
}

TEST(Step8, MidPointWorkIsSecondOrderInTheVolumeChange) {
  // an adiabatic expansion of an ideal gas from V0 to V0 + 1 in n steps of step 8: the
  // mid-point work converges at O(1/n²), the paper's first-order work at O(1/n), to the
  // exact adiabat p V^gamma = const (docs/PHYSICS.md §4, C2)
  const double R = 360.0, cv = 1440.0, gamma = 1.0 + R / cv;
  const Eos ideal{IdealEos(R, cv)};
  const double V = 4.0, V0 = 1.0, M = 1.0, U0 = 1e6;
  const double p_start = R * (M / V0) * U0 / (cv * M);
  auto error = [&](Work w, int steps) {
    Params prm;
    prm.inv_lambda = 0.0;
    prm.porosity_floor = 1e-6;
    prm.work = w;
    double U = U0, Vp = V0, p = p_start;
    for (int k = 1; k <= steps; ++k) {
      const double target = V0 + static_cast<double>(k) / steps;
      const NodeResult r = solve_node(ideal, prm, {M, U, V, V - target, p, Vp});
      p = r.p;
      U = r.U;
      Vp = r.Vp;
    }
    return std::abs(p - p_start * std::pow(V0 / Vp, gamma)) / p;
  };
  const double mid = std::log2(error(Work::MidPoint, 20) / error(Work::MidPoint, 40));
  const double first = std::log2(error(Work::FirstOrder, 20) / error(Work::FirstOrder, 40));
  EXPECT_NEAR(mid, 2.0, 0.2);
  EXPECT_NEAR(first, 1.0, 0.2);
  // the fallback (gas_solver/params.hpp): the work along the isentrope, exact for an ideal gas
  EXPECT_LT(error(Work::Isentropic, 1), 1e-13);
  EXPECT_LT(error(Work::Isentropic, 40), 1e-13);
}

TEST(Step8, IsentropicWorkHasARootWhereTheMidPointWorkHasNone) {
  // An ideal gas whose pore volume grows 100-fold in one step: (p_old/2) dVp = 1.2e7 J
  // exceeds U = 1e6 J, so no pressure gives the mid-point work a positive temperature. The
  // work along the isentrope gives U_new = U (Vp_old / Vp)^(R/c_v) and p = (R/c_v) U_new / Vp,
  // which step 8 takes (gas_solver/step8.hpp).
  const double R = 360.0, cv = 1440.0, M = 1.0, U = 1e6, Vp_old = 1e-3, Vp = 0.1;
  const double p_old = R * (M / Vp_old) * U / (cv * M);
  const Eos ideal{IdealEos(R, cv)};
  Params prm;
  prm.inv_lambda = 0.0;
  prm.porosity_floor = 1e-6;
  const NodeInput in{M, U, Vp, 0.0, p_old, Vp_old};
  prm.step8.solver = Step8Solver::FixedPoint;  // no fallback: the mid-point work alone
  const NodeResult mid = solve_node(ideal, prm, in);
  EXPECT_FALSE(mid.converged && mid.T > 0.0) << "p = " << mid.p << ", T = " << mid.T;
  prm.step8.solver = Step8Solver::Newton;  // falls back to the isentrope
  const NodeResult iso = solve_node(ideal, prm, in);
  ASSERT_TRUE(iso.converged);
  EXPECT_TRUE(iso.isentropic);
  const double U_new = U * std::pow(Vp_old / Vp, R / cv);
  EXPECT_TRUE(near_rel(iso.p, R / cv * U_new / Vp, 1e-13)) << iso.p;
  EXPECT_GT(iso.T, 0.0);
  EXPECT_TRUE(near_rel(iso.U + iso.dW, U, 1e-14)) << "energy: U_new + dW = U";
  EXPECT_TRUE(near_rel(iso.U, U_new, 1e-13));
}

}  // namespace
}  // namespace blast::gas
