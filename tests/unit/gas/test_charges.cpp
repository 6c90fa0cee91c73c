// Several charges with their own initiation points and times (docs/CHARGES.md): a charge
// does not burn before its time; its front is a circle of radius VOD (t - t0) to within a
// cell; two charges burn independently; the mass-weighted burn time converges to the exact
// t0 + 2R/(3 VOD) at second order; the scene's gas.charges is read and checked.
#include "gas_solver/detonation.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"
#include "tests/unit/gas/gas_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace blast::gas {
namespace {

using nlohmann::json;
using testing::near_rel;

constexpr double kVod = 1725.0;  // m/s

Charge disc(double cx, double cy, double r, double t0) {
  return Charge{Circle{{cx, cy}, r}, 850.0, kVod, 3.7e6, {cx, cy}, t0};
}

/// The explosive mass released into s up to t, by the charge index of each burn.
std::vector<double> released_by_charge(const Detonation& d, double t) {
  std::vector<double> out(d.charges(), 0.0);
  for (const Detonation::Burn& b : d.burns())
    if (b.time <= t) out[b.charge] += b.mass;
  return out;
}

TEST(Charges, AChargeDoesNotBurnBeforeItsInitiationTime) {
  const grid::Grid g = testing::square_grid(40, 2.0, -1.0, -1.0);
  const double t0 = 2.5e-4;
  Detonation d(g, disc(0.3, -0.2, 0.25, t0));
  State s(g);
  EXPECT_EQ(d.release_until(t0 * (1.0 - 1e-12), s).nodes, 0u);
  EXPECT_EQ(testing::sum(s.M), 0.0);
  EXPECT_EQ(d.burnt(), 0u);
  // at t0 the node nearest to the initiation point (if any is on it) and nothing farther
  const Detonation::Released r = d.release_until(t0 + 0.5 * g.a / kVod, s);
  EXPECT_GT(r.nodes, 0u);
  for (const Detonation::Burn& b : d.burns()) EXPECT_GE(b.time, t0);
}

TEST(Charges, TheBurnFrontRadiusIsVodTimesTheTimeSinceInitiationWithinACell) {
  const grid::Grid g = testing::square_grid(64, 2.0, -1.0, -1.0);
  const double t0 = 1e-4, R = 0.8;
  const Charge c{Circle{{0.013, -0.021}, R}, 850.0, kVod, 3.7e6, {0.013, -0.021}, t0};
  Detonation d(g, c);
  State s(g);
  for (const double radius : {0.1, 0.3, 0.55}) {
    const double t = t0 + radius / kVod;
    d.release_until(t, s);
    // every node with mass holds charge released iff its distance is within VOD (t - t0)
    double front = 0.0;
    for (std::int64_t j = 0; j <= g.ny; ++j)
      for (std::int64_t i = 0; i <= g.nx; ++i) {
        const std::size_t n = g.node(i, j);
        if (d.node_mass()[n] <= 0.0) continue;
        const double dist = std::hypot(g.x(i) - c.initiation[0], g.y(j) - c.initiation[1]);
        const bool burnt = s.M[n] > 0.0;
        EXPECT_EQ(burnt, dist <= radius * (1.0 + 1e-12)) << "node " << i << "," << j;
        if (burnt) front = std::max(front, dist);
      }
    EXPECT_LE(radius - front, g.a) << "front " << front << " m at radius " << radius << " m";
    EXPECT_GE(radius - front, 0.0);
  }
}

TEST(Charges, TwoChargesBurnIndependently) {
  const grid::Grid g = testing::square_grid(48, 2.0, -1.0, -1.0);
  const Charge a = disc(-0.5, 0.1, 0.2, 0.0), b = disc(0.45, -0.05, 0.25, 3e-4);
  const std::vector<Charge> both{a, b};
  Detonation ab(g, both), da(g, a), db(g, b);
  ASSERT_EQ(ab.charges(), 2u);
  EXPECT_EQ(ab.charge_nodes(), da.charge_nodes() + db.charge_nodes());
  EXPECT_TRUE(near_rel(ab.charge_mass(0), da.total_mass(), 1e-14));
  EXPECT_TRUE(near_rel(ab.charge_mass(1), db.total_mass(), 1e-14));
  State s_ab(g), s_a(g), s_b(g);
  for (double t = 0.0; t <= 6e-4; t += 2.5e-5) {
    ab.release_until(t, s_ab);
    da.release_until(t, s_a);
    db.release_until(t, s_b);
    const std::vector<double> by = released_by_charge(ab, t);
    EXPECT_DOUBLE_EQ(by[0], testing::sum(s_a.M)) << "t = " << t;
    EXPECT_DOUBLE_EQ(by[1], testing::sum(s_b.M)) << "t = " << t;
    for (std::size_t n = 0; n < s_ab.M.size(); ++n)
      ASSERT_NEAR(s_ab.M[n], s_a.M[n] + s_b.M[n], 1e-15) << "node " << n << ", t = " << t;
  }
  EXPECT_EQ(released_by_charge(ab, 3e-4 * (1.0 - 1e-12))[1], 0.0);  // b waits for its time
}

/// Mass-weighted burn time of a disc initiated at its centre: exactly t0 + 2R / (3 VOD).
double mean_burn_time_error(std::int64_t cells) {
  const grid::Grid g = testing::square_grid(cells, 2.0, -1.0, -1.0);
  const double t0 = 1e-4, R = 0.61;
  Detonation d(g, disc(0.0371, -0.0213, R, t0));
  double mt = 0.0;
  for (const Detonation::Burn& b : d.burns()) mt += b.mass * b.time;
  return std::abs(mt / d.total_mass() - (t0 + 2.0 * R / (3.0 * kVod)));
}

TEST(Charges, TheMassWeightedBurnTimeConvergesAtSecondOrder) {
  const double e1 = mean_burn_time_error(20), e2 = mean_burn_time_error(40),
               e3 = mean_burn_time_error(80);
  const double p12 = std::log2(e1 / e2), p23 = std::log2(e2 / e3);
  std::printf("mean burn time errors %.3e, %.3e, %.3e s: observed orders %.2f, %.2f\n", e1, e2,
              e3, p12, p23);
  EXPECT_GT(p12, 1.7) << "errors " << e1 << ", " << e2 << " s";
  EXPECT_GT(p23, 1.7) << "errors " << e2 << ", " << e3 << " s";
}

json charge_json(double cx, double t0) {
  return {{"region", {{"type", "circle"}, {"centre", {cx, 0.5}}, {"radius", 0.05}}},
          {"initiation", {cx, 0.5}},
          {"initiation_time", t0}};
}

std::string refusal(const json& input) {
  try {
    read_gas_scene(porous_flow_schema().resolve(input, "gas"), testing::square_grid(20, 1.0));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Charges, TheSceneReadsEachChargeWithItsOwnTime) {
  const json input = {
      {"charges", {charge_json(0.2, 0.0), charge_json(0.5, 1e-4), charge_json(0.8, 2e-4)}}};
  const GasScene sc =
      read_gas_scene(porous_flow_schema().resolve(input, "gas"), testing::square_grid(20, 1.0));
  ASSERT_EQ(sc.charges.size(), 3u);
  EXPECT_EQ(sc.charges[2].initiation_time, 2e-4);
  EXPECT_EQ(sc.charges[1].initiation[0], 0.5);
  // the one-charge form is one item
  const json one = {{"explosive", charge_json(0.5, 0.0)}};
  EXPECT_EQ(read_gas_scene(porous_flow_schema().resolve(one, "gas"), testing::square_grid(20, 1.0))
                .charges.size(),
            1u);
}

TEST(Charges, OverlappingChargesAndBothFormsAreRefused) {
  const std::string m = refusal({{"charges", {charge_json(0.2, 0.0), charge_json(0.25, 1e-4)}}});
  EXPECT_NE(m.find("gas.charges[0].region and gas.charges[1].region overlap"), std::string::npos)
      << m;
  const std::string both =
      refusal({{"explosive", charge_json(0.5, 0.0)}, {"charges", {charge_json(0.2, 0.0)}}});
  EXPECT_NE(both.find("gas.explosive and gas.charges"), std::string::npos) << both;
  const std::string off = refusal({{"charges", {charge_json(0.2, 0.0), charge_json(7.0, 0.0)}}});
  EXPECT_NE(off.find("gas.charges[1].region"), std::string::npos) << off;
}

TEST(Charges, RegionsOverlapOnlyWhenTheyShareAnArea) {
  EXPECT_TRUE(overlap(Circle{{0, 0}, 1}, Circle{{1.9, 0}, 1}));
  EXPECT_FALSE(overlap(Circle{{0, 0}, 1}, Circle{{2.0, 0}, 1}));  // touching
  EXPECT_TRUE(overlap(Rectangle{{0, 0}, {2, 2}}, Rectangle{{1.9, 1.9}, {2, 2}}));
  EXPECT_FALSE(overlap(Rectangle{{0, 0}, {2, 2}}, Rectangle{{2.0, 0}, {2, 2}}));
  // a circle near the rectangle's corner: the corner is at distance sqrt(2) 0.1
  EXPECT_FALSE(overlap(Rectangle{{0, 0}, {2, 2}}, Circle{{1.1, 1.1}, 0.14}));
  EXPECT_TRUE(overlap(Circle{{1.1, 1.1}, 0.15}, Rectangle{{0, 0}, {2, 2}}));
}

}  // namespace
}  // namespace blast::gas
