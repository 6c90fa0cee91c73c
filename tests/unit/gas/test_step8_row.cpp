// Step 8 over the grid (the branch-light row Newton of solve_pressures, warm-started at the
// previous pressure, with the scalar safeguarded fallback) against the scalar safeguarded
// Newton of solve_node at every node: the same pressures and states to 1e-12 relative and the
// same iteration counts, including nodes at the porosity floor, at near-zero and zero mass,
// with and without the cached exp of eq. 34.
#include "gas_solver/eos/exp.hpp"
#include "gas_solver/step8.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <limits>

namespace blast::gas {
namespace {

using testing::near_rel;

/// A 30x3-cell state whose nodes cover the cases of step 8 (see the switch below).
State mixed_state(const Grid& g, const Params& prm) {
  State s(g);
  for (std::size_t n = 0; n < g.nodes(); ++n) {
    const double V = s.V[n];
    const double k = static_cast<double>(n % 7);
    double phi0 = 0.05 + 0.1 * k;            // zero-pressure porosity
    double rho = 100.0 + 120.0 * k;          // gas density in the pores
    double p_old = 1e5 + 3e8 * k;            // previous pressure
    double change = 1.0 + 1e-7 * (k - 3.0);  // the step's relative change of M and U
    switch (n % 11) {
      case 0:
        phi0 = 0.5e-3;
        break;  // below the floor: Vp = floor V
      case 1:
        rho = 1e-25;
        p_old = 1e-15;
        break;  // near-zero mass
      case 2:
        rho = 0.0;
        break;  // no gas
      case 3:
        change = 1.3;
        break;  // a large change: several iterations
      case 4:
        phi0 = 1.2e-3;
        change = 1.05;
        break;  // near the floor, leaving it or not
      default:
        break;
    }
    s.Vs0[n] = (1.0 - phi0) * V;
    s.p[n] = p_old;
    s.Vp[n] = std::max(V - s.Vs0[n] * std::exp(-p_old * prm.inv_lambda), prm.porosity_floor * V);
    s.M[n] = change * rho * s.Vp[n];
    s.U[n] = change * 2.5e6 * s.M[n];
    // the cache of eq. 34 at the previous pressure on most nodes, stale on every fifth
    s.Es[n] = exp_inline(-p_old * prm.inv_lambda);
    s.Es_p[n] = n % 5 == 4 ? -1.0 : p_old;
  }
  return s;
}

void expect_same_as_scalar(const Params& prm, const char* what) {
  const Eos cook{CookEos(360.0, 1440.0)};
  const Grid g = testing::square_grid(30, 3.0);
  Grid gr = g;
  gr.ny = 3;
  State s = mixed_state(gr, prm);
  const State before = s;
  const Step8Stats st = solve_pressures(cook, gr, prm, s);
  ASSERT_TRUE(st.ok) << st.failure;
  long long its = 0;
  int max_its = 0;
  for (std::size_t n = 0; n < gr.nodes(); ++n) {
    const NodeInput in{before.M[n],   before.U[n], before.V[n],
                       before.Vs0[n], before.p[n], before.Vp[n]};
    const NodeResult r = solve_node(cook, prm, in);
    ASSERT_TRUE(r.converged) << "node " << n;
    its += r.iterations;
    max_its = std::max(max_its, r.iterations);
    EXPECT_TRUE(near_rel(s.p[n], r.p, 1e-12)) << what << " node " << n;
    EXPECT_TRUE(near_rel(s.Vp[n], r.Vp, 1e-12)) << what << " node " << n;
    EXPECT_TRUE(near_rel(s.U[n], r.U, 1e-12)) << what << " node " << n;
    EXPECT_TRUE(near_rel(s.rho[n], r.rho, 1e-12)) << what << " node " << n;
    EXPECT_TRUE(near_rel(s.T[n], r.T, 1e-12)) << what << " node " << n;
    EXPECT_EQ(s.p_pad[gr.pnode(n % (gr.nx + 1), n / (gr.nx + 1))], s.p[n]);
  }
  EXPECT_EQ(st.iterations, its) << what;
  EXPECT_EQ(st.max_iterations, max_its) << what;
  EXPECT_GE(max_its, 2) << what << ": the large changes must need the fallback";
  std::cout << "[ figures ] " << what << ": " << st.iterations << " step-8 iterations over "
            << gr.nodes() << " nodes, worst node " << st.max_iterations << "\n";
}

TEST(Step8Row, GridSolveEqualsScalarSafeguardedNewtonWithSolidCompressibility) {
  Params prm;  // Table 1 lambda, mid-point work
  expect_same_as_scalar(prm, "eq. 34, mid-point");
  prm.work = Work::FirstOrder;
  expect_same_as_scalar(prm, "eq. 34, first-order");
}

TEST(Step8Row, GridSolveEqualsScalarSafeguardedNewtonForARigidSolid) {
  Params prm;
  prm.inv_lambda = 0.0;
  const Eos cook{CookEos(360.0, 1440.0)};
  const Grid g = testing::square_grid(30, 3.0);
  State s = mixed_state(g, prm);
  const State before = s;
  const Step8Stats st = solve_pressures(cook, g, prm, s);
  ASSERT_TRUE(st.ok) << st.failure;
  long long its = 0;
  for (std::size_t n = 0; n < g.nodes(); ++n) {
    const NodeResult r = solve_node(
        cook, prm,
        {before.M[n], before.U[n], before.V[n], before.Vs0[n], before.p[n], before.Vp[n]});
    its += r.iterations;
    EXPECT_TRUE(near_rel(s.p[n], r.p, 1e-12)) << "node " << n;
    EXPECT_TRUE(near_rel(s.T[n], r.T, 1e-12)) << "node " << n;
  }
  EXPECT_EQ(st.iterations, its);
}

}  // namespace
}  // namespace blast::gas
