// The multigrid preconditioner of the implicit gas step (gas_solver/integrators/multigrid.hpp): the
// levels; one V-cycle (Galerkin coarse operators) reduces the residual of A x = b by a
// factor that does not grow with the grid; the preconditioned CG
// needs nearly the same iteration count from 32² to 256² cells, with variable coefficients.
#include "gas_solver/integrators/multigrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace blast::gas {
namespace {

/// C^-1 + h H on an n x n grid: H the Q1 stencil of eq. 30 with element coefficients varying
/// by a factor 100 (a smooth field and a checkerboard of 1 and 3), a mass term `m`.
Stencil9 model(std::size_t n, double m) {
  Stencil9 A;
  A.resize(n, n);
  auto coef = [&](long i, long j) {
    if (i < 0 || j < 0 || i >= static_cast<long>(n) || j >= static_cast<long>(n)) return 0.0;
    const double x = (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double y = (static_cast<double>(j) + 0.5) / static_cast<double>(n);
    return (1.0 + 99.0 * std::exp(-10.0 * ((x - 0.4) * (x - 0.4) + (y - 0.6) * (y - 0.6)))) *
           ((i + j) % 2 == 0 ? 1.0 : 3.0);
  };
  constexpr double k6 = 1.0 / 6.0;
  for (std::size_t j = 0; j <= n; ++j)
    for (std::size_t i = 0; i <= n; ++i) {
      const long a = static_cast<long>(i), b = static_cast<long>(j);
      const double NE = coef(a, b), NW = coef(a - 1, b), SE = coef(a, b - 1),
                   SW = coef(a - 1, b - 1);
      const std::array<double, 9> H{-2 * k6 * SW,
                                    -k6 * (SE + SW),
                                    -2 * k6 * SE,
                                    -k6 * (NW + SW),
                                    4 * k6 * (NE + NW + SE + SW),
                                    -k6 * (NE + SE),
                                    -2 * k6 * NW,
                                    -k6 * (NE + NW),
                                    -2 * k6 * NE};
      for (std::size_t k = 0; k < 9; ++k) A.a[k][A.at(i, j)] = H[k] + (k == 4 ? m : 0.0);
    }
  return A;
}

std::vector<double> rhs(const Stencil9& A) {
  std::vector<double> b(A.size(), 0.0);
  for (std::size_t j = 0; j <= A.ny; ++j)
    for (std::size_t i = 0; i <= A.nx; ++i)
      b[A.at(i, j)] = std::sin(0.37 * static_cast<double>(i * i + 3 * j)) + 0.1;
  return b;
}

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

/// Residual reduction of one stationary iteration x <- x + B (b - A x), the worst of 8.
double vcycle_factor(std::size_t n) {
  const Stencil9 A = model(n, 1e-3);
  Multigrid mg;
  mg.setup(A);
  const std::vector<double> b = rhs(A);
  std::vector<double> x(A.size(), 0.0), r = b, Ax(A.size(), 0.0), c(A.size(), 0.0);
  double worst = 0.0, rn = norm(r);
  for (int it = 0; it < 8; ++it) {
    mg.vcycle(r.data(), c.data());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += c[k];
    A.apply(x.data(), Ax.data());
    for (std::size_t k = 0; k < x.size(); ++k) r[k] = b[k] - Ax[k];
    for (std::size_t j = 0; j < r.size(); ++j)
      if (Ax[j] == 0.0 && b[j] == 0.0) r[j] = 0.0;  // the padded ring
    const double rn_new = norm(r);
    worst = std::max(worst, rn_new / rn);
    rn = rn_new;
  }
  return worst;
}

TEST(Multigrid, LevelsHalveEvenGridsDownToTheDirectSolve) {
  auto levels = [](std::size_t n) {
    Multigrid mg;
    mg.setup(model(n, 0.5));
    return std::pair{mg.levels(), mg.coarsest_nodes()};
  };
  EXPECT_EQ(levels(8), std::pair(std::size_t{1}, std::size_t{81}));   // small: direct
  EXPECT_EQ(levels(64), std::pair(std::size_t{4}, std::size_t{81}));  // 65² -> 33² -> 17² -> 9²
  EXPECT_EQ(levels(256), std::pair(std::size_t{6}, std::size_t{81}));
  EXPECT_EQ(levels(100), std::pair(std::size_t{3}, std::size_t{26 * 26}));  // 25: odd
  EXPECT_EQ(levels(65), std::pair(std::size_t{1}, std::size_t{66 * 66}));   // odd: direct
}

TEST(Multigrid, VCycleReducesTheResidualByAGridIndependentFactor) {
  const double f64 = vcycle_factor(64), f128 = vcycle_factor(128), f256 = vcycle_factor(256);
  std::cout << "[ figures ] V-cycle residual factor 64²: " << f64 << ", 128²: " << f128
            << ", 256²: " << f256 << "\n";
  EXPECT_LT(f256, 0.5);
  EXPECT_LT(f256, 1.3 * f64) << "the factor grows with the grid";
}

TEST(Multigrid, PreconditionedCgCountHardlyGrowsWithTheGrid) {
  std::array<int, 3> its{};
  std::array<std::size_t, 3> sizes{64, 128, 256};
  for (std::size_t s = 0; s < 3; ++s) {
    const Stencil9 A = model(sizes[s], 1e-4);
    Multigrid mg;
    mg.setup(A);
    std::vector<double> x;
    const PcgResult r = pcg(A, mg, rhs(A), x, 1e-8, 500);
    EXPECT_LE(r.relative_residual, 1e-8);
    // the solution solves A x = b
    std::vector<double> Ax(A.size(), 0.0);
    A.apply(x.data(), Ax.data());
    const std::vector<double> b = rhs(A);
    double e = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) e += (Ax[k] - b[k]) * (Ax[k] - b[k]);
    EXPECT_LE(std::sqrt(e), 1.01e-8 * norm(b));
    its[s] = r.iterations;
  }
  std::cout << "[ figures ] MG-PCG iterations to 1e-8 at 64², 128², 256²: " << its[0] << ", "
            << its[1] << ", " << its[2] << "\n";
  EXPECT_LE(its[2], its[0] + 3);
}

}  // namespace
}  // namespace blast::gas
