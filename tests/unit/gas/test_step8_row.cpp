// Step 8 over the grid (the row Newton of solve_pressures in SIMD lanes, AVX2 x4 / SSE2 x2 /
// scalar, warm-started at the previous pressure, with the scalar safeguarded fallback) against
// the scalar safeguarded Newton of solve_node at every node: the same pressures and states bit
// for bit and the same iteration counts, for every row kernel, including nodes at the porosity
// floor, at near-zero and zero mass, with and without the cached exp of eq. 34, and rows whose
// length is not a multiple of the lane width (the scalar tail).
#include "gas_solver/eos/exp.hpp"
#include "gas_solver/step8.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <vector>

namespace blast::gas {
namespace {

/// A 30x3-cell state whose nodes cover the cases of step 8 (see the switch below).
State mixed_state(const grid::Grid& g, const Params& prm) {
  State s(g);
  for (std::size_t n = 0; n < g.node_count(); ++n) {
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

/// a and b are the same double (bit for bit; NaN equals NaN), printing both.
::testing::AssertionResult same(double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << std::setprecision(17) << a << " vs " << b << ": relative difference "
         << std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

/// The row kernels this CPU runs.
std::vector<RowKernel> kernels() {
  std::vector<RowKernel> k{RowKernel::Scalar, RowKernel::Sse2};
  if (cpu_has_avx2()) k.push_back(RowKernel::Avx2);
  return k;
}

const char* name(RowKernel k) {
  return k == RowKernel::Avx2 ? "avx2" : k == RowKernel::Sse2 ? "sse2" : "scalar";
}

/// Step 8 on an nx x 3-cell grid of mixed_state against solve_node at every node, bit for bit.
/// Returns the worst node's iteration count.
int expect_same_with(const Params& prm, const char* what, std::size_t nx) {
  const Eos cook{CookEos(360.0, 1440.0)};
  grid::Grid gr = testing::square_grid(nx, 3.0);
  gr.ny = 3;
  State s = mixed_state(gr, prm);
  const State before = s;
  const Step8Stats st = solve_pressures(cook, gr, prm, s);
  EXPECT_TRUE(st.ok) << st.failure;
  long long its = 0;
  int max_its = 0, second = 0, beyond = 0;
  double work = 0.0;
  for (std::size_t n = 0; n < gr.node_count(); ++n) {
    const NodeInput in{before.M[n],   before.U[n], before.V[n],
                       before.Vs0[n], before.p[n], before.Vp[n]};
    const NodeResult r = solve_node(cook, prm, in);
    EXPECT_TRUE(r.converged) << "node " << n;
    its += r.iterations;
    max_its = std::max(max_its, r.iterations);
    second += r.iterations == 2;  // settled by the row's second iterate
    beyond += r.iterations > 2;   // continued by the scalar fallback from it
    work += r.dW;
    EXPECT_TRUE(same(s.p[n], r.p)) << what << " node " << n;
    EXPECT_TRUE(same(s.Vp[n], r.Vp)) << what << " node " << n;
    EXPECT_TRUE(same(s.U[n], r.U)) << what << " node " << n;
    EXPECT_TRUE(same(s.rho[n], r.rho)) << what << " node " << n;
    EXPECT_TRUE(same(s.T[n], r.T)) << what << " node " << n;
    EXPECT_TRUE(same(s.phi[n], r.phi)) << what << " node " << n;
    EXPECT_TRUE(same(s.c2[n], r.c2)) << what << " node " << n;
    if (in.M > 0.0) {
      EXPECT_TRUE(same(s.e[n], r.U / in.M)) << what << " node " << n;
    }
    EXPECT_EQ(s.p_pad[pnode(gr, n % (gr.nx + 1), n / (gr.nx + 1))], s.p[n]);
    // the cache of eq. 34 holds exp(-p/lambda) at the new pressure
    EXPECT_EQ(s.Es_p[n], s.p[n]) << what << " node " << n;
    if (prm.inv_lambda > 0.0) {
      EXPECT_TRUE(same(s.Es[n], exp_inline(-s.p[n] * prm.inv_lambda))) << what << " node " << n;
    }
  }
  EXPECT_EQ(st.iterations, its) << what;
  EXPECT_EQ(st.max_iterations, max_its) << what;
  EXPECT_TRUE(testing::near_rel(st.work, work, 1e-14)) << what;  // summed in another order
  if (prm.inv_lambda > 0.0) {  // both paths of the second iterate are exercised
    EXPECT_GT(second, 0) << what;
    EXPECT_GT(beyond, 0) << what;
  }
  std::cout << "[ figures ] " << what << ", " << gr.nx + 1 << " nodes a row, "
            << name(prm.step8.row_kernel) << ": " << st.iterations << " step-8 iterations over "
            << gr.node_count() << " nodes, worst node " << st.max_iterations << "; " << second
            << " settled at the 2nd iterate, " << beyond << " beyond\n";
  return max_its;
}

/// expect_same_with for every row kernel and for rows of 31 and 34 nodes (lane tails 3 and 2
/// of AVX2, 1 and 0 of SSE2); returns the worst node's iteration count.
int expect_same_as_scalar(const Params& prm_in, const char* what) {
  int worst = 0;
  for (const RowKernel k : kernels())
    for (const std::size_t nx : {30u, 33u}) {
      SCOPED_TRACE(name(k));
      Params prm = prm_in;
      prm.step8.row_kernel = k;
      worst = std::max(worst, expect_same_with(prm, what, nx));
    }
  return worst;
}

TEST(Step8Row, GridSolveEqualsScalarSafeguardedNewtonWithSolidCompressibility) {
  Params prm;  // Table 1 lambda, mid-point work
  EXPECT_GE(expect_same_as_scalar(prm, "eq. 34, mid-point"), 2)
      << "the large changes must need the fallback";
  prm.work = Work::FirstOrder;
  EXPECT_GE(expect_same_as_scalar(prm, "eq. 34, first-order"), 2);
}

TEST(Step8Row, GridSolveEqualsScalarSafeguardedNewtonForARigidSolid) {
  Params prm;
  prm.inv_lambda = 0.0;
  expect_same_as_scalar(prm, "rigid, mid-point");
  prm.work = Work::FirstOrder;
  expect_same_as_scalar(prm, "rigid, first-order");
}

TEST(Step8Row, AutoChoosesTheWidestKernelOfThisCpu) {
  EXPECT_EQ(resolve(RowKernel::Auto), cpu_has_avx2() ? RowKernel::Avx2 : RowKernel::Sse2);
  EXPECT_EQ(resolve(RowKernel::Scalar), RowKernel::Scalar);
  std::cout << "[ figures ] step 8 row kernel on this CPU: " << name(resolve(RowKernel::Auto))
            << "\n";
}

}  // namespace
}  // namespace blast::gas
