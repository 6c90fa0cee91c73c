// Step 8 for any change of pore volume (docs/GAS.md): the work along the isentrope
// (gas_solver/eos/isentrope.hpp) against its exact solutions, and step 8 driven through
// compressions and expansions of 10, 100 and 1000 times in one step for every equation of state:
// a finite pressure below the bound of docs/GAS.md, and U_new + dW = U to round-off.
#include "gas_solver/eos/isentrope.hpp"
#include "gas_solver/step8.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace blast::gas {
namespace {

using testing::near_rel;

constexpr double kR = 360.0, kCv = 1440.0;  // the products (docs/PHYSICS.md §2)

TEST(Isentrope, IdealGasIsExactForAnyNumberOfPanels) {
  // p V^gamma = const: U1 = U0 (V0 / V1)^(gamma - 1), whatever the quadrature
  const IdealEos ideal(kR, kCv);
  for (const double f : {1e-3, 1e-2, 0.1, 0.7, 1.3, 10.0, 100.0, 1000.0})
    for (const int panels : {1, 7}) {
      const double U0 = 3.7e6, V0 = 0.5, V1 = V0 / f;
      const double exact = U0 - U0 * std::pow(f, kR / kCv);
      EXPECT_TRUE(near_rel(isentropic_work(ideal, 1.0, U0, V0, V1, panels), exact, 1e-13))
          << "compression " << f << ", panels " << panels;
    }
}

TEST(Isentrope, IsothermalWorkIsMRTLogOfTheVolumeRatio) {
  const IsothermalEos iso(kR, 293.15);
  for (const double f : {1e-3, 0.5, 1000.0}) {
    const double exact = 2.0 * kR * 293.15 * std::log(1.0 / f);  // M R T0 ln(V1/V0), V1 = V0/f
    EXPECT_TRUE(near_rel(isentropic_work(iso, 2.0, 0.0, 0.3, 0.3 / f, 1), exact, 1e-13)) << f;
  }
}

TEST(Isentrope, CookQuadratureConvergesAtSixthOrder) {
  // 3-point Gauss-Legendre per panel: error O(h^6) in the panel width h; reference 512 panels.
  // The compressions cross the co-volume's peak at 2.5 g/cm³ (850 kg/m³ -> 8.5 g/cm³).
  const CookEos cook(kR, kCv);
  const double M = 850.0, U0 = 3.7e6 * M, V0 = 1.0;
  for (const auto& [f, n] : {std::pair{2.0, 8}, std::pair{10.0, 32}}) {
    const double ref = isentropic_work(cook, M, U0, V0, V0 / f, 1024);
    const double e1 = std::abs(isentropic_work(cook, M, U0, V0, V0 / f, n) - ref);
    const double e2 = std::abs(isentropic_work(cook, M, U0, V0, V0 / f, 2 * n) - ref);
    const double order = std::log2(e1 / e2);
    std::cout << "[ figures ] Cook isentrope, compression " << f << ": errors " << e1 << ", "
              << e2 << " J (" << n << ", " << 2 * n << " panels; of " << ref
              << "), observed order " << order << "\n";
    EXPECT_GT(order, 5.5);
    EXPECT_LT(order, 6.5);
  }
}

/// A node of 1000 m³ whose pores held M = 1 kg at 3.7 MJ (p_old from the law) in Vp_old = 0.5 m³
/// and now have Vp_old / f at zero pressure.
NodeInput node(const Eos& eos, double f) {
  const double V = 1000.0, Vp_old = 0.5, M = 1.0, U = 3.7e6;
  const double p_old = std::visit(
      [&](const auto& law) { return law.evaluate(Density_kg_m3{M / Vp_old}, U / (kCv * M)).p; },
      eos);
  const double Vs0 = V - Vp_old / f;  // solid volume at zero pressure: Vp(0) = Vp_old / f
  return {M, U, V, Vs0, p_old, Vp_old};
}

/// The bound of docs/GAS.md: p <= Gamma_max U_iso(Vp(0)) / Vp(0) (cv > 0), M R T0 / Vp(0)
/// (isothermal), with Vp(0) the smallest pore volume any p allows.
double bound(const Eos& eos, const Params& prm, const NodeInput& in) {
  const double Vp0 = std::max(in.V - in.Vs0, prm.porosity_floor * in.V);
  return std::visit(
      [&](const auto& law) {
        if (law.cv() == 0.0) return law.pressure(Density_kg_m3{in.M / Vp0}, 0.0);
        const double U = in.U - isentropic_work(law, in.M, in.U, in.Vp_old, Vp0, 4096);
        return max_gruneisen(law) * U / Vp0;
      },
      eos);
}

TEST(Step8Isentrope, AnyCompressionOrExpansionHasAFiniteBoundedRootForEveryEos) {
  const std::vector<std::pair<const char*, Eos>> laws{{"cook", Eos{CookEos(kR, kCv)}},
                                                      {"ideal", Eos{IdealEos(kR, kCv)}},
                                                      {"isothermal", Eos{IsothermalEos(kR, 2569.0)}}};
  for (const auto& [name, eos] : laws)
    for (const double lambda_inv : {0.0, 1.0 / 1.2e10})  // rigid solid, eq. 34
      for (const double f : {10.0, 100.0, 1000.0, 0.1, 0.01, 0.002}) {
        Params prm;
        prm.inv_lambda = lambda_inv;
        prm.porosity_floor = 1e-9;
        const NodeInput in = node(eos, f);
        const NodeResult r = solve_node(eos, prm, in);
        const std::string what = std::string(name) + ", compression " + std::to_string(f) +
                                 (lambda_inv > 0.0 ? ", eq. 34" : ", rigid");
        ASSERT_TRUE(r.converged) << what << ": p = " << r.p << " after " << r.iterations;
        EXPECT_TRUE(std::isfinite(r.p) && r.p > 0.0) << what << ": p = " << r.p;
        if (cv_of(eos) > 0.0) {
          EXPECT_GT(r.T, 0.0) << what;
        }
        EXPECT_LE(r.p, bound(eos, prm, in) * (1.0 + 1e-12)) << what;
        EXPECT_TRUE(near_rel(r.U + r.dW, in.U, 1e-14)) << what << ": U_new + dW = U";
        // the root: p = P(M / Vp, U_new / (c_v M)), checked from the law
        const double P = std::visit(
            [&](const auto& law) {
              return law.evaluate(Density_kg_m3{in.M / r.Vp}, law.temperature(r.U, in.M)).p;
            },
            eos);
        EXPECT_TRUE(near_rel(r.p, P, 1e-11)) << what;
        // large changes take the isentrope, except where p dVp keeps a slope >= 1/2 (the
        // isothermal law's g does not depend on the work; compressions with eq. 34, where the
        // solid gives way)
        if (cv_of(eos) > 0.0 && lambda_inv == 0.0 && f > 1.0) {
          EXPECT_TRUE(r.isentropic) << what;
        }
      }
}

TEST(Step8Isentrope, RigidCompressionOfAnIdealGasIsTheExactAdiabat) {
  // 1000 times in one step: p = p_old f^gamma exactly (the mid-point work has no root: its slope
  // 1 - (gamma - 1)(f - 1)/2 is -124)
  const Eos ideal{IdealEos(kR, kCv)};
  Params prm;
  prm.inv_lambda = 0.0;
  prm.porosity_floor = 1e-9;
  for (const double f : {10.0, 100.0, 1000.0}) {
    const NodeInput in = node(ideal, f);
    const NodeResult r = solve_node(ideal, prm, in);
    ASSERT_TRUE(r.converged);
    // (against the pore volume solved for: V - Vs0 = 1000 - (1000 - 0.5/f) m³ rounds)
    EXPECT_TRUE(near_rel(r.p, in.p_old * std::pow(in.Vp_old / r.Vp, 1.0 + kR / kCv), 1e-13)) << f;
    EXPECT_EQ(r.iterations, 1) << "rigid: nothing depends on p, the root is P";
  }
}

TEST(Step8Isentrope, SmallChangesKeepTheMidPointWork) {
  const Eos cook{CookEos(kR, kCv)};
  Params prm;
  prm.inv_lambda = 0.0;
  for (const double f : {1.2, 0.5}) {
    const NodeInput in = node(cook, f);
    const NodeResult r = solve_node(cook, prm, in);
    ASSERT_TRUE(r.converged);
    EXPECT_FALSE(r.isentropic) << f;
    EXPECT_TRUE(near_rel(r.dW, 0.5 * (in.p_old + r.p) * (r.Vp - in.Vp_old), 1e-13)) << f;
  }
}

TEST(Step8Isentrope, RockSweepingOverANodeKeepsItsGasAtTheFloor) {
  // the solid covers every node (Vs0 = V): the pore volume is the floor and no neighbour can take
  // the gas (docs/GAS.md, "A node the rock sweeps over"), so mass and energy stay at the node,
  // compressed along the isentrope; solve_pressures counts the nodes and the peak
  const grid::Grid g = testing::square_grid(1, 1.0);
  const CookEos cook(kR, kCv);
  Params prm;
  prm.inv_lambda = 0.0;
  State s(g);
  for (std::size_t n = 0; n < 4; ++n) {
    s.Vp[n] = 0.5 * s.V[n];
    s.M[n] = 850.0 * s.Vp[n];
    s.U[n] = 3.7e6 * s.M[n];
    s.p[n] = s.Es_p[n] = cook.pressure(Density_kg_m3{850.0}, 3.7e6 / kCv);
    s.Vs0[n] = s.V[n];  // every node swept over
  }
  const double M0 = s.M[0], U0 = s.U[0], p_old = s.p[0];
  const Step8Stats st = solve_pressures(Eos{cook}, g, prm, s);
  ASSERT_TRUE(st.ok) << st.failure;
  EXPECT_EQ(st.isentropic_work_nodes, 4);
  EXPECT_EQ(st.displaced_nodes, 0);
  EXPECT_EQ(st.first_isentropic_node, 0u);
  EXPECT_EQ(s.M[0], M0);
  EXPECT_TRUE(near_rel(s.Vp[0], prm.porosity_floor * s.V[0], 1e-15));
  const double W = isentropic_work(cook, M0, U0, 0.5 * s.V[0], s.Vp[0], 1000);
  EXPECT_TRUE(near_rel(s.U[0], U0 - W, 1e-9)) << "the isentrope to the floor";
  EXPECT_TRUE(near_rel(st.work, -4 * (s.U[0] - U0), 1e-12))
      << "the work counted is the energy gained (four nodes alike)";
  EXPECT_GT(s.p[0], 100.0 * p_old);
  EXPECT_EQ(s.peak_pressure, s.p[0]);
  std::cout << "[ figures ] swept node: " << p_old << " Pa -> " << s.p[0]
            << " Pa at the floor (500-fold compression)\n";
}

}  // namespace
}  // namespace blast::gas
