// G4 (docs/PHYSICS.md §4): the Barenblatt solution of rho_tau = Laplacian(rho²) through the whole
// solver (isothermal ideal gas, explicit integrator, element-mean density in H).
#include "gas_solver/integrators/explicit.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace blast::gas {
namespace {

// M = 1, K R T t / (2 phi) = 1/2: tau = t/2
const double kC = std::sqrt(1.0 / (8 * std::numbers::pi));
double barenblatt(double r, double tau) {
  return std::max(0.0, kC - r * r / (16 * std::sqrt(tau))) / std::sqrt(tau);
}
double front(double tau) { return 4 * std::sqrt(kC) * std::pow(tau, 0.25); }

struct Result {
  double l1, front_error, a;
};

Result run(std::size_t n) {
  const double L = 1.1;
  const grid::Grid g = testing::square_grid(n, 2 * L, -L, -L);
  Params prm;
  prm.permeability_max = 1.0;
  prm.ambient_pressure = 0.0;
  prm.inv_lambda = 0.0;
  GasSolver gas(g, prm, Eos{IsothermalEos(1.0, 1.0)}, std::nullopt);
  gas.initialise(std::vector<double>(g.node_count(), 0.0), 0.0);
  const double tau0 = 0.01, tau1 = 0.04;
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      gas.s.M[g.node(i, j)] = barenblatt(std::hypot(g.x(i), g.y(j)), tau0) * gas.s.V[g.node(i, j)];
  gas.finish_step(2 * tau0);
  ExplicitIntegrator(0.9, 10000000).advance(gas, 2 * (tau1 - tau0));
  double l1 = 0.0, r_num = 0.0;
  const double threshold = 1e-3 * barenblatt(0.0, tau1);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t k = g.node(i, j);
      const double r = std::hypot(g.x(i), g.y(j));
      l1 += gas.s.V[k] * std::abs(gas.s.rho[k] - barenblatt(r, tau1));
      if (gas.s.rho[k] > threshold) r_num = std::max(r_num, r);
    }
  return {l1, std::abs(r_num - front(tau1)), g.a};
}

TEST(G4, BarenblattConvergesInL1AndTheFrontIsWithinTwoCells) {
  std::vector<Result> res;
  for (std::size_t n : {22u, 44u, 88u, 176u}) res.push_back(run(n));
  for (std::size_t k = 0; k < res.size(); ++k) {
    std::cout << "[ figures ] G4 a = " << res[k].a << ": L1 " << res[k].l1 << ", front error "
              << res[k].front_error / res[k].a << " cells";
    EXPECT_LE(res[k].front_error, 2.0 * res[k].a);
    if (k > 0) {
      const double order = std::log2(res[k - 1].l1 / res[k].l1);
      std::cout << ", observed order " << order;
      EXPECT_GE(order, 0.8);
    }
    std::cout << "\n";
  }
}

}  // namespace
}  // namespace blast::gas
