// The mass-weighted passing curve of hand-made sets and its percentiles by ln-linear
// interpolation, including sets where P50 is known exactly.
#include "solid_solver/fragments/passing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::solid::fragments {
namespace {

Fragment piece(std::int32_t id, double size, double mass) {
  Fragment f;
  f.id = id;
  f.size = size;
  f.area = size * size;
  f.mass = mass;
  return f;
}

TEST(PassingCurve, HandMadeSet) {
  // Sizes 8, 1, 4, 2 (unsorted) with masses 4, 1, 3, 2: total 10.
  const std::vector<Fragment> f = {piece(0, 8, 4), piece(1, 1, 1), piece(2, 4, 3), piece(3, 2, 2)};
  const PassingCurve c = passing_curve(f);
  EXPECT_EQ(c.fragments, 4u);
  EXPECT_EQ(c.left_out, 0u);
  EXPECT_DOUBLE_EQ(c.total_mass, 10);
  EXPECT_EQ(c.size, (std::vector<double>{1, 2, 4, 8}));
  ASSERT_EQ(c.classes(), 4u);
  const double p[] = {0.1, 0.3, 0.6, 1.0};
  const double share[] = {0.1, 0.2, 0.3, 0.4};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.passing[i], p[i], 1e-15) << i;
    EXPECT_NEAR(c.share[i], share[i], 1e-15) << i;
  }
  EXPECT_NEAR(c.plotting_position(0), 0.05, 1e-15);
  EXPECT_NEAR(c.plotting_position(3), 0.8, 1e-15);
  // The curve itself: 0 below, 1 above, ln-linear between.
  EXPECT_EQ(c(0.5), 0.0);
  EXPECT_EQ(c(9.0), 1.0);
  EXPECT_NEAR(c(std::sqrt(2.0)), 0.2, 1e-15);  // half way in ln x between 1 and 2
  EXPECT_NEAR(c(4.0), 0.6, 1e-15);
}

TEST(Percentile, KnownValuesOfTheHandMadeSet) {
  const std::vector<Fragment> f = {piece(0, 8, 4), piece(1, 1, 1), piece(2, 4, 3), piece(3, 2, 2)};
  const PassingCurve c = passing_curve(f);
  // P50 between (2, 0.3) and (4, 0.6): ln x = ln 2 + (0.2/0.3) ln 2, x = 2^(5/3).
  EXPECT_NEAR(percentile(c, 0.5), std::pow(2.0, 5.0 / 3.0), 1e-14);
  // P80 between (4, 0.6) and (8, 1.0): x = 4 * 2^(0.5).
  EXPECT_NEAR(percentile(c, 0.8), 4 * std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(percentile(c, 0.2), std::sqrt(2.0), 1e-14);
  EXPECT_EQ(percentile(c, 0.05), 1.0);  // below the first class: the smallest size
  EXPECT_EQ(percentile(c, 1.0), 8.0);
  EXPECT_EQ(percentile(c, 0.3), 2.0);  // on a class exactly
  for (const double q : {0.15, 0.35, 0.5, 0.77, 0.95})
    EXPECT_NEAR(c(percentile(c, q)), q, 1e-14) << "percentile inverts the curve at " << q;
}

TEST(Percentile, P50IsExactWhenHalfTheMassIsAtOrBelowASize) {
  // Equal masses at sizes 1, 2, 4, 8: P(2) = 0.5 exactly, so P50 = 2.
  const std::vector<Fragment> f = {piece(0, 1, 1), piece(1, 2, 1), piece(2, 4, 1), piece(3, 8, 1)};
  const PassingCurve c = passing_curve(f);
  EXPECT_DOUBLE_EQ(percentile(c, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile(c, 0.8), 4 * std::pow(2.0, 0.2));
}

TEST(PassingCurve, EqualSizesToRoundingFormOneClass) {
  std::vector<Fragment> f;
  for (int k = 0; k < 5; ++k) f.push_back(piece(k, 0.3 * (1 + 1e-15 * k), 2.0));
  f.push_back(piece(5, 0.0, 1.0));  // no size: left out
  f.push_back(piece(6, 0.5, 0.0));  // no mass: left out
  const PassingCurve c = passing_curve(f);
  ASSERT_EQ(c.classes(), 1u);
  EXPECT_EQ(c.fragments, 5u);
  EXPECT_EQ(c.left_out, 2u);
  EXPECT_EQ(c.passing[0], 1.0);
  EXPECT_DOUBLE_EQ(c.total_mass, 10.0);
  EXPECT_NEAR(percentile(c, 0.5), 0.3, 1e-14);
}

TEST(PassingCurve, EmptyGivesZeros) {
  const PassingCurve c = passing_curve({});
  EXPECT_EQ(c.classes(), 0u);
  EXPECT_EQ(percentile(c, 0.5), 0.0);
  EXPECT_EQ(c(1.0), 0.0);
}

}  // namespace
}  // namespace blast::solid::fragments
