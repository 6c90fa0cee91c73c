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

/// One Gauss-Seidel relaxation of node n (padded index, stride w).
inline void relax(const Stencil9& A, const double* b, double* x, std::size_t n, std::size_t w) {
  const double* xs = x + n - w;
  const double* xn = x + n + w;
  const double s = b[n] - (A.a[0][n] * xs[-1] + A.a[1][n] * xs[0] + A.a[2][n] * xs[1] +
                           A.a[3][n] * x[n - 1] + A.a[5][n] * x[n + 1] + A.a[6][n] * xn[-1] +
                           A.a[7][n] * xn[0] + A.a[8][n] * xn[1]);
  x[n] = s / A.a[4][n];
}

/// One Gauss-Seidel sweep on A x = b, forward (rows ascending) or backward.
void gauss_seidel(const Stencil9& A, const double* b, double* x, bool forward) {
  const std::size_t w = A.stride();
  if (forward) {
    for (std::size_t j = 0; j <= A.ny; ++j)
      for (std::size_t n = A.at(0, j), e = n + A.nx; n <= e; ++n) relax(A, b, x, n, w);
  } else {
    for (std::size_t j = A.ny + 1; j-- > 0;)
      for (std::size_t n = A.at(A.nx, j) + 1, e = A.at(0, j); n-- > e;) relax(A, b, x, n, w);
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

/// The hat weight of the bilinear prolongation at fine offset d from a coarse node's fine
/// position: 1 at 0, 1/2 at +-1, 0 beyond.
constexpr double hat(int d) { return d == 0 ? 1.0 : (d == 1 || d == -1) ? 0.5 : 0.0; }

/// One product of P^T A P: coarse entry kc of coarse node c gains weight * A[f][k], f the fine
/// node at offset (dx, dy) from c's fine position.
struct GalerkinTerm {
  int dx, dy, k, kc;
  double weight;
};

/// The 169 nonzero terms, ordered by kc: f = 2c + d (|d| <= 1, weight hat(d)), its neighbour
/// g = f + off(k), coarse neighbour c' = c + off(kc) with weight hat(g - 2c') (13 of 27
/// combinations per axis; 49 terms for the centre entry, 21 per edge, 9 per corner).
std::vector<GalerkinTerm> galerkin_terms() {
  std::vector<GalerkinTerm> t;
  for (int kc = 0; kc < 9; ++kc)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (int k = 0; k < 9; ++k) {
          const int gx = dx + k % 3 - 1, gy = dy + k / 3 - 1;
          const double w = hat(dx) * hat(dy) * hat(gx - 2 * (kc % 3 - 1)) *
                           hat(gy - 2 * (kc / 3 - 1));
          if (w != 0.0) t.push_back({dx, dy, k, kc, w});
        }
  assert(t.size() == 169);
  return t;
}

/// Galerkin coarse operator P^T A P (bilinear P), exact for any 9-point A: per coarse node the
/// 169 products of the table (fine nodes outside the grid are the padded ring, where A is 0).
void galerkin(const Stencil9& A, Stencil9& C) {
  static const std::vector<GalerkinTerm> terms = galerkin_terms();
  if (C.nx != A.nx / 2 || C.ny != A.ny / 2) C.resize(A.nx / 2, A.ny / 2);  // ring: 0
  const auto w = static_cast<std::ptrdiff_t>(A.stride());
  std::array<const double*, 169> src{};  // A's entry k at the term's fine offset
  std::array<double, 169> weight{};
  std::array<std::size_t, 10> first{};   // terms of entry kc: first[kc] .. first[kc + 1]
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const GalerkinTerm& g = terms[t];
    src[t] = A.a[static_cast<std::size_t>(g.k)].data() + g.dx + w * g.dy;
    weight[t] = g.weight;
    first[static_cast<std::size_t>(g.kc) + 1] = t + 1;
  }
  for (std::size_t J = 0; J <= C.ny; ++J)
    for (std::size_t I = 0; I <= C.nx; ++I) {
      const std::size_t f0 = A.at(2 * I, 2 * J), cn = C.at(I, J);
      for (std::size_t kc = 0; kc < 9; ++kc) {
        double c = 0.0;
        for (std::size_t t = first[kc]; t < first[kc + 1]; ++t) c += weight[t] * src[t][f0];
        C.a[kc][cn] = c;
      }
    }
}

/// r_c = P^T r_f (full weighting of the bilinear prolongation): the hat-weighted sum of the
/// 3 x 3 fine nodes around each coarse node's fine position (the fine ring holds 0).
void restrict_to(const Stencil9& F, const double* rf, const Stencil9& C, double* bc) {
  const std::size_t w = F.stride();
  for (std::size_t J = 0; J <= C.ny; ++J)
    for (std::size_t I = 0; I <= C.nx; ++I) {
      const double* s = rf + F.at(2 * I, 2 * J) - w;
      const double* m = s + w;
      const double* n = m + w;
      bc[C.at(I, J)] = 0.25 * (s[-1] + s[1] + n[-1] + n[1]) +
                       0.5 * (s[0] + n[0] + m[-1] + m[1]) + m[0];
    }
}

/// x_f += P x_c (bilinear): even fine indices take their coarse node, odd ones the mean of
/// the two around them.
void prolong_add(const Stencil9& C, const double* xc, const Stencil9& F, double* xf) {
  for (std::size_t j = 0; j <= F.ny; ++j) {
    const double* c0 = xc + C.at(0, j / 2);
    const double* c1 = xc + C.at(0, (j + 1) / 2);
    double* f = xf + F.at(0, j);
    for (std::size_t i = 0; i <= F.nx; ++i) {
      const std::size_t i0 = i / 2, i1 = (i + 1) / 2;
      f[i] += 0.25 * (c0[i0] + c0[i1] + c1[i0] + c1[i1]);
    }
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
  // the vectors keep their zero ring from one set-up to the next of the same grid
  const auto fit = [](std::vector<double>& v, std::size_t n) {
    if (v.size() != n) v.assign(n, 0.0);
  };
  for (std::size_t l = 1; l < count; ++l) {
    galerkin(op(l - 1), ops_[l]);
    fit(x_[l], ops_[l].size());
    fit(b_[l], ops_[l].size());
  }
  for (std::size_t l = 0; l < count; ++l) fit(r_[l], op(l).size());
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

void Multigrid::cycle(std::size_t l, const double* b, double* x) {
  const Stencil9& A = op(l);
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
  cycle(l + 1, b_[l + 1].data(), x_[l + 1].data());
  prolong_add(ops_[l + 1], x_[l + 1].data(), A, x);
  gauss_seidel(A, b, x, false);  // post-smoothing (the adjoint: a symmetric V-cycle)
}

void Multigrid::vcycle(const double* b, double* x) {
  assert(fine_ != nullptr);
  // level 0 works in the caller's vectors (x from 0; the padded ring stays 0)
  std::fill(x, x + fine_->size(), 0.0);
  cycle(0, b, x);
}

PcgResult pcg(const Stencil9& A, Multigrid& mg, const std::vector<double>& b,
              std::vector<double>& x, double tol, int max_iterations) {
  PcgWork work;
  return pcg(A, mg, b, x, tol, max_iterations, work);
}

PcgResult pcg(const Stencil9& A, Multigrid& mg, const std::vector<double>& b,
              std::vector<double>& x, double tol, int max_iterations, PcgWork& work) {
  const std::size_t n = A.size();
  x.assign(n, 0.0);
  std::vector<double>&r = work.r, &z = work.z, &p = work.p, &q = work.q;
  r = b;
  z.resize(n);
  p.resize(n);
  q.assign(n, 0.0);  // A.apply leaves its padded ring untouched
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
