// Walls push back the nodes behind them; friction is bounded by mu N and opposes the slip,
// with momentum and moment still conserved; the time-step factor; parameter checks.
#include "solid_solver/contact/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace blast::solid::contact {
namespace {

struct Two {
  std::vector<double> x, y, vx, vy, fx, fy;
  std::vector<std::int32_t> tri;
  std::vector<std::uint8_t> active;
  void run(Contact& c) {
    fx.assign(x.size(), 0.0);
    fy.assign(x.size(), 0.0);
    c.add_forces(tri, active, x, y, vx, vy, 0.5, fx, fy);
  }
};

TEST(ContactWall, PushesBackANodeBehindIt) {
  // A triangle whose lowest node is a depth d behind the wall y = 0 (normal (0, 2)).
  const double p = 3e10, th = 0.5, d = 1e-4;
  Two s{{0.0, 1.0, 0.3}, {-d, 0.2, 1.0}, {0, 0, 0}, {0, 0, 0}, {}, {}, {0, 1, 2}, {1}};
  Contact c({.penalty = p}, {Wall{5.0, 0.0, 0.0, 2.0}});
  s.run(c);
  EXPECT_NEAR(s.fy[0], p * th * d, 1e-9 * p * th * d);
  EXPECT_EQ(s.fx[0], 0.0);
  EXPECT_EQ(s.fy[1], 0.0);
  EXPECT_EQ(s.fy[2], 0.0);
  EXPECT_NEAR(c.wall_forces()[0][1], p * th * d, 1e-9 * p * th * d);
  EXPECT_NEAR(c.energy(), 0.5 * p * th * d * d, 1e-9 * p * th * d * d);
  EXPECT_EQ(c.statistics().wall_nodes, 1u);
  // Moved in front of the wall: no force.
  s.y[0] = 1e-9;
  s.run(c);
  EXPECT_EQ(s.fy[0], 0.0);
  EXPECT_EQ(c.energy(), 0.0);
}

TEST(ContactWall, FrictionIsBoundedByMuNAndOpposesTheSlip) {
  const double p = 3e10, th = 0.5, d = 1e-4, mu = 0.4, vs = 1e-3;
  Two s{{0.0, 1.0, 0.3}, {-d, 0.2, 1.0}, {0, 0, 0}, {0, 0, 0}, {}, {}, {0, 1, 2}, {1}};
  Contact c({.penalty = p, .friction = mu, .slip_velocity = vs}, {Wall{0, 0, 0, 1}});
  const double normal = p * th * d;
  for (double v : {1e-5, 1e-3, 1.0, 100.0}) {
    s.vx[0] = v;
    s.vy[0] = -0.7;  // the normal part of the velocity does not count
    s.run(c);
    EXPECT_LT(s.fx[0], 0.0);
    EXPECT_LE(std::abs(s.fx[0]), mu * normal);
    EXPECT_NEAR(s.fx[0], -mu * normal * v / std::sqrt(v * v + vs * vs), 1e-9 * mu * normal);
    EXPECT_NEAR(s.fy[0], normal, 1e-9 * normal);
    EXPECT_NEAR(c.statistics().friction_power_now, s.fx[0] * v, 1e-9 * std::abs(s.fx[0] * v));
  }
}

TEST(ContactPairFriction, BoundedByMuNOpposingTheSlipMomentumKept) {
  // Target (0,0), (2,0), (1,1) at rest; contactor (0.5,-1), (1.5,-1), (1.1,0.05) pokes 0.05
  // through the bottom edge, sliding along it.
  const double mu = 0.5, vs = 1e-3;
  for (double v : {1e-4, 1e-2, 10.0}) {
    Two s{{0, 2, 1, 0.5, 1.5, 1.1},
          {0, 0, 1, -1, -1, 0.05},
          {0, 0, 0, v, v, v},
          {0, 0, 0, 0.3, 0.3, 0.3},
          {},
          {},
          {0, 1, 2, 3, 4, 5},
          {1, 1}};
    Contact frictionless({.penalty = 1e9, .count_first_overlap = true});
    s.run(frictionless);
    std::vector<double> nx = s.fx, ny = s.fy;
    Contact c({.penalty = 1e9, .friction = mu, .slip_velocity = vs, .count_first_overlap = true});
    s.run(c);
    double tx = 0, ty = 0, n_x = 0, n_y = 0, sx = 0, sy = 0, m = 0;
    for (std::size_t i = 0; i < 6; ++i) {
      if (i >= 3) {  // friction on the contactor = with friction - without
        tx += s.fx[i] - nx[i];
        ty += s.fy[i] - ny[i];
        n_x += nx[i];
        n_y += ny[i];
      }
      sx += s.fx[i];
      sy += s.fy[i];
      m += s.x[i] * s.fy[i] - s.y[i] * s.fx[i];
    }
    const double normal = std::hypot(n_x, n_y), friction = std::hypot(tx, ty);
    std::printf("slip %.0e m/s: |f_t| / (mu N) = %.6f, f_t·n / |f_t| = %.1e\n", v,
                friction / (mu * normal), (tx * n_x + ty * n_y) / (normal * friction));
    EXPECT_LE(friction, mu * normal * (1 + 1e-12));
    EXPECT_LT(tx, 0.0);  // opposes the slip (+x)
    EXPECT_NEAR(tx * n_x + ty * n_y, 0.0, 1e-9 * normal * friction);
    EXPECT_NEAR(friction, mu * normal * v / std::hypot(v, vs), 1e-9 * mu * normal);
    EXPECT_LT(c.statistics().friction_power_now, 0.0);
    EXPECT_NEAR(sx, 0.0, 1e-12 * normal);
    EXPECT_NEAR(sy, 0.0, 1e-12 * normal);
    EXPECT_NEAR(m, 0.0, 1e-12 * normal);
  }
}

TEST(ContactTimeStep, PenaltyFactor) {
  // docs/PHYSICS.md §3: sqrt(E / (E + p)), 0.3 for p = 10 E (kappa = 1); by default kappa = 6:
  // sqrt(1 / 61) = 0.128 for p = 10 E.
  EXPECT_NEAR(stable_time_step(1.0, 28e9, 280e9, 1.0), 0.30151134457776363, 1e-15);
  EXPECT_NEAR(stable_time_step(1.0, 28e9, 280e9), 0.12803687993289598, 1e-15);
  EXPECT_NEAR(stable_time_step(2e-6, 1.0, 0.0), 2e-6, 1e-21);
}

TEST(ContactParameters, UserErrorsAreRefusedWithTheKey) {
  EXPECT_THROW(Contact({.penalty = 0}), std::invalid_argument);
  EXPECT_THROW(Contact({.penalty = 1e9, .friction = -0.1}), std::invalid_argument);
  EXPECT_THROW(Contact({.penalty = 1e9, .bin_factor = 0.5}), std::invalid_argument);
  try {
    Contact c({.penalty = 1e9}, {Wall{0, 0, 1, 0}, Wall{0, 0, 0, 0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("solid.contact.walls[1].normal"), std::string::npos);
  }
}

}  // namespace
}  // namespace blast::solid::contact
