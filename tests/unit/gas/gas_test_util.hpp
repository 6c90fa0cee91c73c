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

/// A 6x6 closed box at porosity 0.5, Cook gas at 50 kg/m³ and 2000 K, with one node (3, 3)
/// squeezed to porosity `squeezed` holding gas at `rho_dense` (kg/m³); step 8 done, so p, rho
/// and c_e² are set at every node (the dense-gas tests of the explicit bound and the implicit
/// storage coefficient).
inline GasSolver box_with_dense_node(double rho_dense, double squeezed) {
  const grid::Grid g = square_grid(6, 0.6);
  Params prm;
  prm.ambient_pressure = 1e5;
  prm.permeability_max = 3e-8;
  prm.inv_lambda = 0.0;  // a rigid solid: the pore volumes stay as set (Example 2's scenes)
  prm.open_boundary = false;
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)}, std::nullopt);
  const std::vector<double> V = grid::node_volumes(g);
  const std::size_t c = g.node(3, 3);
  std::vector<double> vs(g.node_count());
  for (std::size_t k = 0; k < vs.size(); ++k) vs[k] = (k == c ? 1.0 - squeezed : 0.5) * V[k];
  gas.initialise(vs, 0.0);
  for (std::size_t k = 0; k < vs.size(); ++k) {
    gas.s.M[k] = (k == c ? rho_dense : 50.0) * gas.s.Vp[k];
    gas.s.U[k] = 1440.0 * 2000.0 * gas.s.M[k];  // c_v T
  }
  gas.finish_step(0.0);  // step 8: p, rho, c_e² at every node
  return gas;
}

}  // namespace blast::gas::testing
