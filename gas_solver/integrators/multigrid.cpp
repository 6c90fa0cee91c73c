#include "gas_solver/integrators/multigrid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace blast::gas {
namespace {

/// Padded offset of stencil entry k (stride w).
inline std::ptrdiff_t offset(int k, std::size_t w) {
  const int di = k % 3 - 1, dj = k / 3 - 1;
  return di + static_cast<std::ptrdiff_t>(w) * dj;
}

/// One Gauss-Seidel sweep on A x = b, forward (rows ascending) or backward.
void gauss_seidel(const Stencil9& A, const double* b, double* x, bool forward) {
  const std::size_t w = A.stride();
  std::array<std::ptrdiff_t, 9> off{};
  for (int k = 0; k < 9; ++k) off[static_cast<std::size_t>(k)] = offset(k, w);
  auto relax = [&](std::size_t n) {
    double s = b[n];
    for (std::size_t k = 0; k < 9; ++k)
      if (k != 4) s -= A.a[k][n] * x[static_cast<std::ptrdiff_t>(n) + off[k]];
    x[n] = s / A.a[4][n];
  };
  if (forward) {
    for (std::size_t j = 0; j <= A.ny; ++j)
      for (std::size_t i = 0; i <= A.nx; ++i) relax(A.at(i, j));
  } else {
    for (std::size_t j = A.ny + 1; j-- > 0;)
      for (std::size_t i = A.nx + 1; i-- > 0;) relax(A.at(i, j));
  }
}

/// r = b - A x on the nodes.
void residual(const Stencil9& A, const double* b, const double* x, double* r) {
  A.apply(x, r);
  for (std::size_t j = 0; j <= A.ny; ++j) {
    const std::size_t n0 = A.at(0, j);
    for (std::size_t i = 0; i <= A.nx; ++i) r[n0 + i] = b[n0 + i] - r[n0 + i];
  }
}

/// The bilinear prolongation weights of fine index f onto coarse indices: f even -> f/2
/// (weight 1); f odd -> (f-1)/2 and (f+1)/2 (1/2 each). Returns the count (1 or 2).
inline int parents(std::size_t f, std::array<std::size_t, 2>& c, std::array<double, 2>& w) {
  if (f % 2 == 0) {
    c[0] = f / 2;
    w[0] = 1.0;
    return 1;
  }
  c = {(f - 1) / 2, (f + 1) / 2};
  w = {0.5, 0.5};
  return 2;
}

/// Galerkin coarse operator P^T A P (bilinear P), exact for any 9-point A.
void galerkin(const Stencil9& A, Stencil9& C) {
  C.resize(A.nx / 2, A.ny / 2);
  for (std::size_t j = 0; j <= A.ny; ++j)
    for (std::size_t i = 0; i <= A.nx; ++i) {
      const std::size_t n = A.at(i, j);
      std::array<std::size_t, 2> ci{}, cj{};
      std::array<double, 2> wi{}, wj{};
      const int ni = parents(i, ci, wi), nj = parents(j, cj, wj);
      for (int k = 0; k < 9; ++k) {
        const double v = A.a[static_cast<std::size_t>(k)][n];
        if (v == 0.0) continue;
        const std::size_t mi = i + static_cast<std::size_t>(k % 3) - 1;  // the neighbour
        const std::size_t mj = j + static_cast<std::size_t>(k / 3) - 1;
        std::array<std::size_t, 2> di{}, dj{};
        std::array<double, 2> vi{}, vj{};
        const int mi_n = parents(mi, di, vi), mj_n = parents(mj, dj, vj);
        // row parents (I, J) of (i, j), column parents (I', J') of (mi, mj)
        for (int a = 0; a < nj; ++a)
          for (int b = 0; b < ni; ++b) {
            const double wr = wj[static_cast<std::size_t>(a)] * wi[static_cast<std::size_t>(b)] * v;
            const std::size_t I = ci[static_cast<std::size_t>(b)],
                              J = cj[static_cast<std::size_t>(a)];
            const std::size_t cn = C.at(I, J);
            for (int c = 0; c < mj_n; ++c)
              for (int d = 0; d < mi_n; ++d) {
                const std::size_t I2 = di[static_cast<std::size_t>(d)],
                                  J2 = dj[static_cast<std::size_t>(c)];
                const int kk = static_cast<int>((J2 + 1 - J) * 3 + (I2 + 1 - I));
                assert(I2 + 1 >= I && I2 <= I + 1 && J2 + 1 >= J && J2 <= J + 1);
                C.a[static_cast<std::size_t>(kk)][cn] +=
                    wr * vj[static_cast<std::size_t>(c)] * vi[static_cast<std::size_t>(d)];
              }
          }
      }
    }
}

/// r_c = P^T r_f (full weighting of the bilinear prolongation).
void restrict_to(const Stencil9& F, const double* rf, const Stencil9& C, double* bc) {
  std::fill(bc, bc + C.size(), 0.0);
  for (std::size_t j = 0; j <= F.ny; ++j)
    for (std::size_t i = 0; i <= F.nx; ++i) {
      std::array<std::size_t, 2> ci{}, cj{};
      std::array<double, 2> wi{}, wj{};
      const int ni = parents(i, ci, wi), nj = parents(j, cj, wj);
      const double v = rf[F.at(i, j)];
      for (int a = 0; a < nj; ++a)
        for (int b = 0; b < ni; ++b)
          bc[C.at(ci[static_cast<std::size_t>(b)], cj[static_cast<std::size_t>(a)])] +=
              wi[static_cast<std::size_t>(b)] * wj[static_cast<std::size_t>(a)] * v;
    }
}

/// x_f += P x_c (bilinear).
void prolong_add(const Stencil9& C, const double* xc, const Stencil9& F, double* xf) {
  for (std::size_t j = 0; j <= F.ny; ++j)
    for (std::size_t i = 0; i <= F.nx; ++i) {
      std::array<std::size_t, 2> ci{}, cj{};
      std::array<double, 2> wi{}, wj{};
      const int ni = parents(i, ci, wi), nj = parents(j, cj, wj);
      double s = 0.0;
      for (int a = 0; a < nj; ++a)
        for (int b = 0; b < ni; ++b)
          s += wi[static_cast<std::size_t>(b)] * wj[static_cast<std::size_t>(a)] *
               xc[C.at(ci[static_cast<std::size_t>(b)], cj[static_cast<std::size_t>(a)])];
      xf[F.at(i, j)] += s;
    }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

}  // namespace

void Stencil9::resize(std::size_t nx_, std::size_t ny_) {
  nx = nx_;
  ny = ny_;
  for (auto& v : a) v.assign(size(), 0.0);
}

void Stencil9::apply(const double* x, double* y) const {
  const std::size_t w = stride();
  for (std::size_t j = 0; j <= ny; ++j) {
    const std::size_t n0 = at(0, j);
    const double *xs = x + n0 - w, *xc = x + n0, *xn = x + n0 + w;
    const double *a0 = &a[0][n0], *a1 = &a[1][n0], *a2 = &a[2][n0], *a3 = &a[3][n0];
    const double *a4 = &a[4][n0], *a5 = &a[5][n0], *a6 = &a[6][n0], *a7 = &a[7][n0];
    const double* a8 = &a[8][n0];
    double* yr = y + n0;
    for (std::size_t i = 0; i <= nx; ++i)
      yr[i] = a0[i] * xs[i - 1] + a1[i] * xs[i] + a2[i] * xs[i + 1] + a3[i] * xc[i - 1] +
              a4[i] * xc[i] + a5[i] * xc[i + 1] + a6[i] * xn[i - 1] + a7[i] * xn[i] +
              a8[i] * xn[i + 1];
  }
}

void Multigrid::setup(const Stencil9& fine) {
  fine_ = &fine;
  std::size_t count = 1;
  {
    std::size_t nx = fine.nx, ny = fine.ny;
    while (nx % 2 == 0 && ny % 2 == 0 && nx >= 4 && ny >= 4 &&
           (nx + 1) * (ny + 1) > kCoarsestNodes) {
      nx /= 2;
      ny /= 2;
      ++count;
    }
  }
  ops_.resize(count);
  x_.resize(count);
  b_.resize(count);
  r_.resize(count);
  for (std::size_t l = 1; l < count; ++l) {
    galerkin(op(l - 1), ops_[l]);
    x_[l].assign(ops_[l].size(), 0.0);
    b_[l].assign(ops_[l].size(), 0.0);
  }
  for (std::size_t l = 0; l < count; ++l) r_[l].assign(op(l).size(), 0.0);
  // the coarsest level, assembled (node order i + (nx+1) j) and factorised
  const Stencil9& Z = op(count - 1);
  const auto N = static_cast<Eigen::Index>((Z.nx + 1) * (Z.ny + 1));
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(N) * 9);
  for (std::size_t j = 0; j <= Z.ny; ++j)
    for (std::size_t i = 0; i <= Z.nx; ++i)
      for (int k = 0; k < 9; ++k) {
        const double v = Z.a[static_cast<std::size_t>(k)][Z.at(i, j)];
        if (v == 0.0) continue;
        const std::size_t mi = i + static_cast<std::size_t>(k % 3) - 1;
        const std::size_t mj = j + static_cast<std::size_t>(k / 3) - 1;
        t.emplace_back(static_cast<Eigen::Index>(i + (Z.nx + 1) * j),
                       static_cast<Eigen::Index>(mi + (Z.nx + 1) * mj), v);
      }
  Eigen::SparseMatrix<double> A(N, N);
  A.setFromTriplets(t.begin(), t.end());
  direct_.compute(A);
  if (direct_.info() != Eigen::Success)
    throw std::runtime_error("multigrid: the coarsest gas matrix is not positive definite");
  rhs_.resize(N);
  sol_.resize(N);
}

std::size_t Multigrid::coarsest_nodes() const {
  const Stencil9& Z = op(ops_.size() - 1);
  return (Z.nx + 1) * (Z.ny + 1);
}

void Multigrid::cycle(std::size_t l) {
  const Stencil9& A = op(l);
  double* x = x_[l].data();
  const double* b = b_[l].data();
  if (l + 1 == ops_.size()) {  // coarsest: direct
    for (std::size_t j = 0; j <= A.ny; ++j)
      for (std::size_t i = 0; i <= A.nx; ++i)
        rhs_[static_cast<Eigen::Index>(i + (A.nx + 1) * j)] = b[A.at(i, j)];
    sol_ = direct_.solve(rhs_);
    for (std::size_t j = 0; j <= A.ny; ++j)
      for (std::size_t i = 0; i <= A.nx; ++i)
        x[A.at(i, j)] = sol_[static_cast<Eigen::Index>(i + (A.nx + 1) * j)];
    return;
  }
  gauss_seidel(A, b, x, true);  // pre-smoothing
  residual(A, b, x, r_[l].data());
  std::fill(x_[l + 1].begin(), x_[l + 1].end(), 0.0);
  restrict_to(A, r_[l].data(), ops_[l + 1], b_[l + 1].data());
  cycle(l + 1);
  prolong_add(ops_[l + 1], x_[l + 1].data(), A, x);
  gauss_seidel(A, b, x, false);  // post-smoothing (the adjoint: a symmetric V-cycle)
}

void Multigrid::vcycle(const double* b, double* x) {
  assert(fine_ != nullptr);
  // level 0 works in the caller's vectors
  const std::size_t n = fine_->size();
  x_[0].assign(n, 0.0);
  b_[0].assign(b, b + n);
  cycle(0);
  std::copy_n(x_[0].data(), n, x);
}

PcgResult pcg(const Stencil9& A, Multigrid& mg, const std::vector<double>& b,
              std::vector<double>& x, double tol, int max_iterations) {
  const std::size_t n = A.size();
  x.assign(n, 0.0);
  std::vector<double> r = b, z(n, 0.0), p(n, 0.0), q(n, 0.0);
  const double bnorm = std::sqrt(dot(b, b));
  PcgResult res;
  if (bnorm == 0.0) return res;
  mg.vcycle(r.data(), z.data());
  p = z;
  double rz = dot(r, z);
  double rnorm = bnorm;
  while (res.iterations < max_iterations) {
    A.apply(p.data(), q.data());
    const double alpha = rz / dot(p, q);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] += alpha * p[k];
      r[k] -= alpha * q[k];
    }
    ++res.iterations;
    rnorm = std::sqrt(dot(r, r));
    if (rnorm <= tol * bnorm) break;
    mg.vcycle(r.data(), z.data());
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t k = 0; k < n; ++k) p[k] = z[k] + beta * p[k];
  }
  res.relative_residual = rnorm / bnorm;
  return res;
}

}  // namespace blast::gas
