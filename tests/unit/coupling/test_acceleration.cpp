// Unit tests of the accelerators of implicit coupling (common/coupling/acceleration/) on
// affine fixed points x = H(x) = M x + b whose number of iterations is known: constant
// relaxation contracts by |1 - omega + omega lambda| per iteration, Aitken is the secant
// method (exact on a scalar affine map at the third evaluation), IQN-ILS solves an affine
// problem of dimension n in at most n + 1 evaluations; and the convergence measure.
#include "common/coupling/acceleration/accelerator.hpp"
#include "common/coupling/acceleration/convergence.hpp"
#include "common/coupling/acceleration/models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace blast::coupling::acceleration {
namespace {

using Matrix = std::vector<std::vector<double>>;

std::vector<double> apply(const Matrix& m, const std::vector<double>& b,
                          const std::vector<double>& x) {
  std::vector<double> y = b;
  for (std::size_t i = 0; i < m.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) y[i] += m[i][j] * x[j];
  return y;
}

double norm(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

/// Evaluations of H until |H(x) - x| <= tol (at most `limit`), starting from x = 0.
int evaluations(Accelerator& acc, const Matrix& m, const std::vector<double>& b, double tol,
                int limit) {
  std::vector<double> x(b.size(), 0.0), next(b.size());
  acc.begin_window();
  for (int i = 1; i <= limit; ++i) {
    const std::vector<double> out = apply(m, b, x);
    if (norm(out, x) <= tol) return i;
    acc.next(x, out, next);
    x = next;
  }
  return limit + 1;
}

Matrix diagonal(const std::vector<double>& d) {
  Matrix m(d.size(), std::vector<double>(d.size(), 0.0));
  for (std::size_t i = 0; i < d.size(); ++i) m[i][i] = d[i];
  return m;
}

/// A fixed, non-symmetric, non-normal 5 x 5 matrix with spectral radius above 1 (the plain
/// fixed-point iteration diverges).
Matrix dense5() {
  Matrix m(5, std::vector<double>(5));
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j)
      m[i][j] = std::sin(1.0 + 3.0 * static_cast<double>(i) + 7.0 * static_cast<double>(j)) +
                (i == j ? 0.5 : 0.0);
  return m;
}

TEST(Acceleration, ConstantRelaxationContractsByOneMinusOmegaPlusOmegaLambda) {
  // H(x) = lambda x + 1 with lambda = 0.5, omega = 0.5: each iteration multiplies the
  // residual by q = 0.75; |r_0| = 1, so |r_i| = 0.75^i <= 1e-8 first at i = 65 (66 evaluations).
  ConstantRelaxation acc(0.5);
  const int n = evaluations(acc, diagonal({0.5}), {1.0}, 1e-8, 200);
  const int expected = static_cast<int>(std::ceil(std::log(1e-8) / std::log(0.75))) + 1;
  std::printf("constant relaxation: %d evaluations (expected %d)\n", n, expected);
  EXPECT_EQ(n, expected);
}

TEST(Acceleration, AitkenIsExactOnAScalarAffineMapAtTheThirdEvaluation) {
  // The secant step through two residuals of an affine map hits its fixed point.
  AitkenRelaxation acc(0.5);
  for (const double lambda : {0.5, -0.9, 3.0}) {
    const int n = evaluations(acc, diagonal({lambda}), {1.0}, 1e-12, 50);
    std::printf("aitken, lambda %.2f: %d evaluations\n", lambda, n);
    EXPECT_EQ(n, 3) << "lambda " << lambda;
  }
}

TEST(Acceleration, AitkenNeedsFewerIterationsThanConstantRelaxation) {
  // Nodes with different contraction: Aitken's one factor is no longer exact, yet faster.
  const Matrix m = diagonal({0.3, 0.5, 0.6});
  const std::vector<double> b{1.0, -2.0, 0.5};
  ConstantRelaxation constant(0.5);
  AitkenRelaxation aitken(0.5);
  const int nc = evaluations(constant, m, b, 1e-10, 500);
  const int na = evaluations(aitken, m, b, 1e-10, 500);
  std::printf("diag(0.3, 0.5, 0.6): constant %d, aitken %d evaluations\n", nc, na);
  EXPECT_LT(na, nc);
  EXPECT_LE(nc, 500);
}

TEST(Acceleration, IqnIlsSolvesAnAffineProblemOfDimensionNInAtMostNPlusOneEvaluations) {
  const Matrix m = dense5();
  const std::vector<double> b{1.0, -1.0, 2.0, 0.5, -0.25};
  IqnIls acc(0.5, 0, 1e-12);
  const int n = evaluations(acc, m, b, 1e-9, 50);
  std::printf("iqn-ils, dense 5 x 5 with spectral radius > 1: %d evaluations\n", n);
  EXPECT_LE(n, 5 + 1);
  // The plain iteration diverges on it: constant relaxation with omega = 1 never converges.
  ConstantRelaxation plain(1.0);
  EXPECT_GT(evaluations(plain, m, b, 1e-9, 50), 50);
}

TEST(Acceleration, IqnIlsReusesTheColumnsOfEarlierWindows) {
  // Same Jacobian, new right-hand side: the first window (5 evaluations) leaves 4 columns;
  // the second window's first two evaluations add the fifth direction, so its third
  // evaluation is at the fixed point, against 5 from a fresh start.
  const Matrix m = dense5();
  IqnIls fresh(0.5, 0, 1e-12), reuse(0.5, 1, 1e-12);
  const std::vector<double> b1{1.0, -1.0, 2.0, 0.5, -0.25}, b2{0.5, 2.0, -1.0, 1.0, 0.0};
  (void)evaluations(reuse, m, b1, 1e-9, 50);
  reuse.end_window();
  const int with = evaluations(reuse, m, b2, 1e-9, 50);
  const int without = evaluations(fresh, m, b2, 1e-9, 50);
  std::printf("iqn-ils, second window: %d evaluations reusing, %d without\n", with, without);
  EXPECT_LE(with, 3);
  EXPECT_LT(with, without);
}

TEST(Acceleration, IqnIlsFiltersColumnsThatAreDependentOnNewerOnes) {
  // A scalar problem has one independent direction: from the third evaluation on, at most
  // one column survives the QR filter however many differences there are.
  IqnIls acc(0.5, 4, 1e-3);
  std::vector<double> x{0.0}, next(1);
  acc.begin_window();
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> out{0.5 * x[0] + 1.0 + 1e-3 * x[0] * x[0]};  // mildly nonlinear
    acc.next(x, out, next);
    x = next;
  }
  EXPECT_EQ(acc.columns_used(), 1u);
}

TEST(Acceleration, ConvergenceIsTheRelativeTwoNormOfTheChangeWithAnAbsoluteFloor) {
  Settings s;
  s.relative_tolerance = 1e-3;
  s.absolute_tolerance = 1e-9;
  const std::vector<double> prev{3.0, 4.0}, cur{3.0, 4.004};  // |change| 4e-3, |cur| ~5.003
  const FieldResidual r = measure(prev, cur, s);
  EXPECT_NEAR(r.change, 4e-3, 1e-15);
  EXPECT_NEAR(r.norm, std::hypot(3.0, 4.004), 1e-15);
  EXPECT_TRUE(r.converged) << r.relative();  // 8.0e-4 <= 1e-3
  s.relative_tolerance = 5e-4;
  EXPECT_FALSE(measure(prev, cur, s).converged);
  // A field that is (nearly) zero converges by the floor.
  const std::vector<double> z0{0.0, 0.0}, z1{0.0, 1e-10};
  EXPECT_TRUE(measure(z0, z1, s).converged);
  s.absolute_tolerance = 0.0;
  EXPECT_FALSE(measure(z0, z1, s).converged);
}

TEST(Acceleration, TheFactoryKnowsEveryNameTheSceneAccepts) {
  for (const std::string& name : accelerator_names()) {
    Settings s;
    s.accelerator = name;
    EXPECT_NE(make_accelerator(s), nullptr) << name;
  }
}

}  // namespace
}  // namespace blast::coupling::acceleration
