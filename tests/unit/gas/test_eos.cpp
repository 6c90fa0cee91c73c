// The equation of state: the Cook law's units (docs/PHYSICS.md §1.6) and its derivatives.
#include "gas_solver/eos/eos.hpp"
#include "gas_solver/eos/exp.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <type_traits>

namespace blast::gas {
namespace {

using testing::near_rel;

// A density in kg/m³ (or a bare double) cannot reach the co-volume term, which is written in
// g/cm³: the types refuse it at compile time; the only way across is to_g_cm3().
static_assert(!std::is_convertible_v<double, Density_g_cm3>);
static_assert(!std::is_convertible_v<double, Density_kg_m3>);
static_assert(!std::is_convertible_v<Density_kg_m3, Density_g_cm3>);
static_assert(!std::is_constructible_v<Density_g_cm3, Density_kg_m3>);
static_assert(!std::is_invocable_v<decltype(&CookEos::covolume_denominator), Density_kg_m3>);
static_assert(!std::is_invocable_v<decltype(&CookEos::covolume_denominator), double>);
static_assert(std::is_invocable_v<decltype(&CookEos::covolume_denominator), Density_g_cm3>);
static_assert(!std::is_invocable_v<decltype(&CookEos::pressure), CookEos, Density_g_cm3, double>);
static_assert(!std::is_invocable_v<decltype(&CookEos::pressure), CookEos, double, double>);

TEST(Eos, CookAt850KgPerM3IsTwoGPaNotTheSilentIdealGas) {
  const CookEos cook(360.0, 1440.0);
  const double T = 3.7e6 / 1440.0;  // Q_e / c_v, docs/PHYSICS.md §1.6
  const double p = cook.pressure(Density_kg_m3{850.0}, T);
  // independently: rho = 0.85 g/cm³, alpha = exp(-0.34)
  const double expected = 360.0 * 850.0 * T / (1.0 - 0.85 * std::exp(-0.4 * 0.85));
  EXPECT_TRUE(near_rel(p, expected, 1e-14));
  EXPECT_NEAR(p, 2.0e9, 0.05e9);
  // what the mistake would give: 850 read as g/cm³ makes the co-volume vanish
  const double mistaken = 360.0 * 850.0 * T / CookEos::covolume_denominator(Density_g_cm3{850.0});
  EXPECT_NEAR(mistaken, 786e6, 1e6);
  EXPECT_GT(p / mistaken, 2.5);
}

TEST(Eos, CovolumeDenominatorNeverBelow0080) {
  double lowest = 1.0;
  for (int k = 0; k <= 10000; ++k)
    lowest = std::min(lowest, CookEos::covolume_denominator(Density_g_cm3{k * 1e-3}));
  EXPECT_NEAR(lowest, 1.0 - 2.5 * std::exp(-1.0), 1e-12);  // 0.0803 at 2.5 g/cm³ (docs/PHYSICS.md §1.6)
}

TEST(Eos, DerivativesMatchFiniteDifferences) {
  const CookEos cook(360.0, 1440.0);
  for (double rho : {1.0, 300.0, 850.0, 2000.0}) {
    const double T = 2500.0;
    const EosPoint e = cook.evaluate(Density_kg_m3{rho}, T);
    const double h = 1e-5 * rho;
    const double fd = (cook.pressure(Density_kg_m3{rho + h}, T) - cook.pressure(Density_kg_m3{rho - h}, T)) / (2 * h);
    EXPECT_TRUE(near_rel(e.dp_drho, fd, 1e-8)) << "rho " << rho;
    EXPECT_TRUE(near_rel(e.dp_dT, e.p / T, 1e-14));
    // docs/PHYSICS.md §3: c_e² = (gamma-1) e (1 - 0.4 rho² alpha)/(1 - rho alpha)², rho in g/cm³
    const double r = rho * 1e-3, al = std::exp(-0.4 * r);
    EXPECT_TRUE(near_rel(e.dp_drho, 360.0 * T * (1 - 0.4 * r * r * al) / ((1 - r * al) * (1 - r * al)), 1e-13));
  }
}

TEST(Eos, FactoryByNameAndAmbientDensity) {
  const Eos cook = make_eos({{"type", "cook"}, {"gas_constant", 360.0}, {"cv", 1440.0}});
  const Eos iso = make_eos({{"type", "isothermal"}, {"gas_constant", 1.0}, {"temperature", 1.0}});
  EXPECT_EQ(cook.index(), 0u);
  EXPECT_EQ(iso.index(), 2u);
  EXPECT_THROW(make_eos({{"type", "jwl"}}), std::invalid_argument);
  const double rho = density_at(cook, 101325.0, 293.15);
  EXPECT_TRUE(near_rel(std::get<CookEos>(cook).pressure(Density_kg_m3{rho}, 293.15), 101325.0, 1e-13));
}

}  // namespace
}  // namespace blast::gas

namespace blast::gas {
namespace {

TEST(Eos, InlineExpMatchesStdExp) {
  // exp_inline replaces std::exp in eq. 33 and eq. 34 (vectorisable): within 2 ulp of libm
  // over its range, and NaN propagates (step 8 reports non-finite states, never hides them)
  double worst = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    const double x = -708.0 + 1417.0 * static_cast<double>(k) / 200000.0;
    for (const double y : {x, x * 1e-3, x * 1e-9}) {
      const double ref = std::exp(y);
      const double ulp = std::nextafter(ref, INFINITY) - ref;
      worst = std::max(worst, std::abs(exp_inline(y) - ref) / ulp);
    }
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(exp_inline(0.0), 1.0);
  EXPECT_TRUE(std::isnan(exp_inline(std::numeric_limits<double>::quiet_NaN())));
  std::cout << "[ figures ] exp_inline: worst " << worst << " ulp from std::exp\n";
}

}  // namespace
}  // namespace blast::gas
