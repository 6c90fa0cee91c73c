// Helpers of the gas tests: a grid, parameters and a solver in a few lines.
#pragma once

#include "gas_solver/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace blast::gas::testing {

inline grid::Grid square_grid(std::int64_t n, double side, double x0 = 0.0, double y0 = 0.0) {
  grid::Grid g;
  g.nx = g.ny = n;
  g.a = side / static_cast<double>(n);
  g.x0 = x0;
  g.y0 = y0;
  return g;
}

/// |a - b| <= tol max(|a|, |b|), printing both operands.
inline ::testing::AssertionResult near_rel(double a, double b, double tol) {
  const double scale = std::max(std::abs(a), std::abs(b));
  if (std::abs(a - b) <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << ": relative difference "
                                       << std::abs(a - b) / scale << " > " << tol;
}

inline double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace blast::gas::testing
