// The motion bound (fem::Solid::motion_time_step) at its exact values, and under another load
// (motion_time_step with extra forces): the step bound of solid_solver/main.cpp takes it with
// the window end's load in place of the current one, so that a window which starts at rest
// while the gas front arrives in it is not taken in one long step (the soft rock,
// docs/STRESS.md, "The motion bound"). Exact values: the bound is the root of
// |v| dt + |a| dt² / 2 = b h with a = (f + df) / m.
#include "solid_solver/fem/solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace blast::solid {
namespace {

fem::Solid one_triangle() {
  // legs 0.01 m: altitude on the hypotenuse h = 0.01 / sqrt(2)
  mesh::Mesh m;
  m.x = {0.0, 0.01, 0.0};
  m.y = {0.0, 0.0, 0.01};
  m.tri = {0, 1, 2};
  fem::Solid s(std::move(m),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
  s.compute_forces(0.0, false);
  return s;
}

TEST(MotionBound, TheStepMovesNoNodeMoreThanItsFractionOfTheAltitude) {
  fem::Solid s = one_triangle();  // altitude on the hypotenuse h = 0.01 / sqrt(2)
  EXPECT_TRUE(std::isinf(s.motion_time_step())) << "at rest nothing bounds it";
  const double h = 0.01 / std::sqrt(2.0), b = fem::kMotionFraction;
  s.vx[1] = 3e3, s.vy[1] = 4e3;  // 5 km/s, no force
  EXPECT_DOUBLE_EQ(s.motion_time_step(), b * h / 5e3);
  s.vx[1] = s.vy[1] = 0;
  s.fy[2] = 6e8 / s.imy[2];  // a = 6e8 m/s² at node 2 (a force, no velocity)
  EXPECT_DOUBLE_EQ(s.motion_time_step(), std::sqrt(2 * b * h / 6e8));
  s.vx[0] = -5e3;  // both: |v| dt + |a| dt² / 2 = b h (the largest of each over the nodes)
  const double dt = s.motion_time_step();
  EXPECT_NEAR(5e3 * dt + 0.5 * 6e8 * dt * dt, b * h, 1e-15 * h);
  std::printf("motion bound %.6e s, CFL %.6e s\n", dt, s.cfl_time_step());
  EXPECT_LT(dt, s.cfl_time_step());
  EXPECT_EQ(s.critical_time_step(), dt) << "the solver's step honours it";
}

TEST(MotionBoundLoad, AtRestTheBoundSeesTheForceOfTheOtherLoad) {
  fem::Solid s = one_triangle();
  const double h = 0.01 / std::sqrt(2.0), b = fem::kMotionFraction;
  ASSERT_TRUE(std::isinf(s.motion_time_step())) << "at rest and unloaded nothing bounds it";
  std::vector<double> dfx(3, 0.0), dfy(3, 0.0);
  EXPECT_TRUE(std::isinf(s.motion_time_step(dfx, dfy))) << "no extra force: the same";
  dfy[2] = 6e8 / s.imy[2];  // the other load accelerates node 2 at 6e8 m/s²
  EXPECT_DOUBLE_EQ(s.motion_time_step(dfx, dfy), std::sqrt(2 * b * h / 6e8));
  EXPECT_TRUE(std::isinf(s.motion_time_step())) << "the current forces are unchanged";
}

TEST(MotionBoundLoad, TheExtraForceReplacesPartOfTheCurrentOne) {
  fem::Solid s = one_triangle();
  const double h = 0.01 / std::sqrt(2.0), b = fem::kMotionFraction;
  s.fy[2] = 6e8 / s.imy[2];  // current load: 6e8 m/s²
  std::vector<double> dfx(3, 0.0), dfy(3, 0.0);
  dfy[2] = -4e8 / s.imy[2];  // the other load: 2e8 m/s² (df = f_other - f_current)
  EXPECT_DOUBLE_EQ(s.motion_time_step(dfx, dfy), std::sqrt(2 * b * h / 2e8));
  s.vx[0] = -5e3;  // with a velocity: |v| dt + |a| dt² / 2 = b h
  const double dt = s.motion_time_step(dfx, dfy);
  EXPECT_NEAR(5e3 * dt + 0.5 * 2e8 * dt * dt, b * h, 1e-15 * h);
}

}  // namespace
}  // namespace blast::solid
