// blast::gas::Multigrid — a geometric multigrid V-cycle for the 9-point systems of the
// implicit gas step (the SPD matrix C^-1 + h H of gas_solver/integrators/implicit.hpp, H the Q1
// stencil of eq. 30 with variable element coefficients), used as the preconditioner of a
// conjugate gradient (pcg below), so that the iteration count hardly depends on the grid.
//
// Levels: the G-mesh, then grids of half as many cells while both counts are even and the
// level has more than kCoarsestNodes nodes. Operators: Galerkin, A_c = P^T A P with the
// bilinear prolongation P (coarse node (I, J) on fine node (2I, 2J)); each level a general
// symmetric 9-point stencil, stored per node in the padded node layout (gas_solver/padded.hpp:
// a ring of zeros, so the stencil loops need no boundary branches). Smoothing: one forward
// Gauss-Seidel sweep before and one backward sweep after the coarse correction (so the
// V-cycle is a symmetric positive-definite operator, as CG needs); the coarsest level is
// solved directly (Eigen's sparse Cholesky).
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace blast::gas {

/// A 9-point stencil on an (nx+1) x (ny+1)-node grid, padded layout (stride nx+3): entry
/// k = (dj+1)*3 + (di+1) couples node (i, j) to (i+di, j+dj); zero where that is outside.
struct Stencil9 {
  std::size_t nx = 0, ny = 0;
  std::array<std::vector<double>, 9> a;

  void resize(std::size_t nx_, std::size_t ny_);
  std::size_t stride() const { return nx + 3; }
  std::size_t size() const { return (nx + 3) * (ny + 3); }
  std::size_t at(std::size_t i, std::size_t j) const { return (i + 1) + (nx + 3) * (j + 1); }
  /// y = A x on the nodes (padded vectors; the ring of y is left untouched).
  void apply(const double* x, double* y) const;
};

class Multigrid {
 public:
  static constexpr std::size_t kCoarsestNodes = 100;

  /// Builds the levels below `fine` (Galerkin) and factorises the coarsest one. `fine` must
  /// stay alive and unchanged until the next setup.
  void setup(const Stencil9& fine);
  /// x = B b, one V-cycle from x = 0 (padded vectors of the fine level).
  void vcycle(const double* b, double* x);
  std::size_t levels() const { return ops_.size(); }
  /// Nodes of the coarsest level (solved directly).
  std::size_t coarsest_nodes() const;

 private:
  /// x = V-cycle of level l applied to b (x from 0 on entry).
  void cycle(std::size_t l, const double* b, double* x);
  const Stencil9& op(std::size_t l) const { return l == 0 ? *fine_ : ops_[l]; }

  const Stencil9* fine_ = nullptr;
  std::vector<Stencil9> ops_;  ///< ops_[0] unused (the fine level is *fine_)
  std::vector<std::vector<double>> x_, b_, r_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct_;
  Eigen::VectorXd rhs_, sol_;
};

/// Result of pcg.
struct PcgResult {
  int iterations = 0;
  double relative_residual = 0.0;
};

/// The work vectors of pcg, kept by a caller that solves many systems of one size.
struct PcgWork {
  std::vector<double> r, z, p, q;
};

/// Conjugate gradient on A x = b preconditioned by one V-cycle of `mg` (set up for A, or for
/// an earlier A of the same grid: any SPD preconditioner keeps CG exact, only its count
/// changes), from x = 0, until |r| <= tol |b| or max_iterations; padded vectors of A's layout.
PcgResult pcg(const Stencil9& A, Multigrid& mg, const std::vector<double>& b,
              std::vector<double>& x, double tol, int max_iterations, PcgWork& work);
/// The same with its own work vectors.
PcgResult pcg(const Stencil9& A, Multigrid& mg, const std::vector<double>& b,
              std::vector<double>& x, double tol, int max_iterations);

}  // namespace blast::gas
