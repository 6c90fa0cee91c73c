// The fits recover the parameters of samples drawn exactly from Rosin-Rammler and Swebrec
// (sizes at the quantiles of their mass), and degenerate sets give statuses, never NaN.
#include "solid_solver/fragments/distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace blast::solid::fragments {
namespace {

/// Kuz-Ram Rosin-Rammler quantile: P = 1 - exp(-ln2 (x/x50)^n) solved for x.
double rosin_rammler_size(double p, double x50, double n) {
  return x50 * std::pow(-std::log1p(-p) / std::numbers::ln2, 1 / n);
}

/// Swebrec quantile: P = 1/(1 + [ln(x_max/x)/ln(x_max/x50)]^b) solved for x.
double swebrec_size(double p, double x50, double x_max, double b) {
  return x_max * std::exp(-std::log(x_max / x50) * std::pow(1 / p - 1, 1 / b));
}

/// N fragments with masses m_k (equal or not) whose sizes sit at the quantile of the middle
/// of their mass on the cumulative curve: the sample a distribution gives "exactly".
template <class Quantile>
std::vector<Fragment> sample(std::size_t n, bool equal_masses, const Quantile& quantile) {
  std::vector<double> m(n);
  double total = 0;
  for (std::size_t k = 0; k < n; ++k)
    total += m[k] = equal_masses ? 1.0 : 1.0 + 0.7 * std::sin(1.3 * static_cast<double>(k));
  std::vector<Fragment> f(n);
  double below = 0;
  for (std::size_t k = 0; k < n; ++k) {
    f[k].id = static_cast<std::int32_t>(k);
    f[k].mass = m[k];
    f[k].size = quantile((below + 0.5 * m[k]) / total);
    f[k].area = f[k].size * f[k].size;
    below += m[k];
  }
  return f;
}

void expect_relative(double got, double want, double tol, const char* what) {
  EXPECT_LE(std::abs(got - want), tol * std::abs(want))
      << what << ": got " << got << ", want " << want;
}

void expect_finite(const Distribution& d) {
  for (const double v :
       {d.p20, d.p50, d.p80, d.curve.total_mass, d.rosin_rammler.x50, d.rosin_rammler.n,
        d.rosin_rammler.rms, d.swebrec.x50, d.swebrec.x_max, d.swebrec.b, d.swebrec.rms})
    EXPECT_TRUE(std::isfinite(v)) << summary(d);
  for (const double p : d.curve.passing) EXPECT_TRUE(std::isfinite(p));
  const std::string json = to_json(d).dump();
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_EQ(json.find("null"), std::string::npos) << json;
}

TEST(RosinRammlerFit, RecoversTheParametersOfAnExactSample) {
  const double x50 = 0.35, n = 1.3;
  for (const bool equal : {true, false}) {
    const auto f = sample(2000, equal, [&](double p) { return rosin_rammler_size(p, x50, n); });
    const Distribution d = distribution(f);
    ASSERT_EQ(d.rosin_rammler.status, FitStatus::ok) << d.rosin_rammler.why;
    expect_relative(d.rosin_rammler.x50, x50, 1e-6, "x50");
    expect_relative(d.rosin_rammler.n, n, 1e-6, "n");
    EXPECT_LT(d.rosin_rammler.rms, 1e-8);
    expect_relative(d.p50, x50, 1e-3, "P50 from the curve");  // steps of 1/2000 in P
    expect_relative(d.p80, rosin_rammler_size(0.8, x50, n), 2e-3, "P80 from the curve");
    expect_finite(d);
    std::printf("  %s masses: %s\n", equal ? "equal" : "unequal", summary(d).c_str());
  }
}

TEST(SwebrecFit, RecoversTheParametersOfAnExactSample) {
  struct Case {
    double x50, x_max, b;
  };
  for (const Case k : {Case{0.3, 1.2, 2.2}, Case{0.2, 2.0, 1.5}, Case{0.05, 0.4, 3.5}}) {
    for (const bool equal : {true, false}) {
      const auto f =
          sample(2000, equal, [&](double p) { return swebrec_size(p, k.x50, k.x_max, k.b); });
      const Distribution d = distribution(f);
      const Swebrec& s = d.swebrec;
      ASSERT_EQ(s.status, FitStatus::ok) << s.why;
      expect_relative(s.x50, k.x50, 1e-6, "x50");
      expect_relative(s.x_max, k.x_max, 1e-6, "x_max");
      expect_relative(s.b, k.b, 1e-6, "b");
      EXPECT_LT(s.rms, 1e-8);
      EXPECT_GT(d.rosin_rammler.rms, 10 * s.rms) << "the other law fits worse";
      expect_finite(d);
      std::printf("  %s masses: %s (%d iterations)\n", equal ? "equal" : "unequal",
                  summary(d).c_str(), s.iterations);
    }
  }
}

TEST(SwebrecFit, XmaxLiesAboveTheLargestFragmentOnAnyCurve) {
  // A Rosin-Rammler sample has no largest size; the Swebrec fit must still keep x_max above
  // the largest fragment and stay finite.
  const auto f = sample(500, true, [](double p) { return rosin_rammler_size(p, 0.2, 0.9); });
  const Distribution d = distribution(f);
  ASSERT_TRUE(d.swebrec.status == FitStatus::ok || d.swebrec.status == FitStatus::not_converged)
      << d.swebrec.why;
  EXPECT_GT(d.swebrec.x_max, d.curve.size.back());
  expect_finite(d);
}

TEST(Degenerate, NoFragment) {
  const Distribution d = distribution({});
  EXPECT_EQ(d.fragments, 0u);
  EXPECT_EQ(d.p50, 0.0);
  EXPECT_EQ(d.rosin_rammler.status, FitStatus::no_fragments);
  EXPECT_EQ(d.swebrec.status, FitStatus::no_fragments);
  expect_finite(d);
}

TEST(Degenerate, OneFragmentHasNoFitAndSaysWhy) {
  Fragment one;
  one.size = 0.7;
  one.mass = 3;
  const Distribution d = distribution(std::vector<Fragment>{one});
  EXPECT_EQ(d.p20, 0.7);
  EXPECT_EQ(d.p50, 0.7);
  EXPECT_EQ(d.p80, 0.7);
  EXPECT_EQ(d.rosin_rammler.status, FitStatus::one_size);
  EXPECT_NE(d.rosin_rammler.why.find("same size"), std::string::npos);
  EXPECT_EQ(d.swebrec.status, FitStatus::one_size);
  EXPECT_EQ(d.rosin_rammler(0.5), 0.0);
  expect_finite(d);
}

TEST(Degenerate, AllFragmentsOfEqualSize) {
  std::vector<Fragment> f(50);
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k].size = std::sqrt(0.01 * (1 + 1e-16 * static_cast<double>(k)) * 3) /
                std::sqrt(3.0);  // equal to rounding
    f[k].mass = 1;
  }
  const Distribution d = distribution(f);
  EXPECT_EQ(d.curve.classes(), 1u);
  EXPECT_EQ(d.rosin_rammler.status, FitStatus::one_size);
  EXPECT_EQ(d.swebrec.status, FitStatus::one_size);
  EXPECT_NEAR(d.p50, 0.1, 1e-14);
  expect_finite(d);
}

TEST(Degenerate, TwoFragmentsFitRosinRammlerExactlyButNotSwebrec) {
  std::vector<Fragment> f(2);
  f[0].size = 0.1;
  f[0].mass = 1;
  f[1].size = 0.4;
  f[1].mass = 3;
  const Distribution d = distribution(f);
  ASSERT_EQ(d.rosin_rammler.status, FitStatus::ok);
  EXPECT_LT(d.rosin_rammler.rms, 1e-14);            // two points, two parameters
  EXPECT_NEAR(d.rosin_rammler(0.1), 0.125, 1e-14);  // plotting positions 1/8 and 5/8
  EXPECT_NEAR(d.rosin_rammler(0.4), 0.625, 1e-14);
  EXPECT_EQ(d.swebrec.status, FitStatus::too_few_sizes);
  expect_finite(d);
}

TEST(Degenerate, ThreeFragmentsAndZeroMassPiecesStayFinite) {
  std::vector<Fragment> f(5);
  const double size[] = {0.1, 0.2, 0.5, 0.3, 0.0}, mass[] = {1, 1, 2, 0, 1};
  for (std::size_t k = 0; k < 5; ++k) {
    f[k].size = size[k];
    f[k].mass = mass[k];
  }
  const Distribution d = distribution(f);
  EXPECT_EQ(d.curve.classes(), 3u);
  EXPECT_EQ(d.curve.left_out, 2u);
  EXPECT_NE(d.swebrec.status, FitStatus::too_few_sizes);
  expect_finite(d);
}

}  // namespace
}  // namespace blast::solid::fragments
