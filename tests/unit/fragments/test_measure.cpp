// Per-fragment properties of known pieces: areas, masses, centres and mean velocities exact,
// through the span interface and through fem::Solid.
#include "solid_solver/fragments/measure.hpp"

#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace blast::solid::fragments {
namespace {

constexpr double kRho = 2500, kThick = 0.5;

/// Two rectangles side by side, sharing no node: A = [0,1]x[0,1] (3x3 cells) and
/// B = [2,5]x[0,2] (4x2 cells).
mesh::Mesh two_rectangles() {
  mesh::Mesh a = mesh::structured_rectangle(0, 0, 1, 1, 3, 3);
  const mesh::Mesh b = mesh::structured_rectangle(2, 0, 3, 2, 4, 2);
  const auto offset = static_cast<std::int32_t>(a.nodes());
  a.x.insert(a.x.end(), b.x.begin(), b.x.end());
  a.y.insert(a.y.end(), b.y.begin(), b.y.end());
  for (const std::int32_t n : b.tri) a.tri.push_back(n + offset);
  return a;
}

TEST(EquivalentSize, IsTheSideOfTheSquareOfEqualArea) {
  EXPECT_DOUBLE_EQ(equivalent_size(4.0), 2.0);
  EXPECT_DOUBLE_EQ(equivalent_size(std::numbers::pi), std::sqrt(std::numbers::pi));
  EXPECT_EQ(equivalent_size(0.0), 0.0);
  EXPECT_EQ(equivalent_size(-1e-3), 0.0);  // an inverted piece never gives NaN
}

TEST(Measure, ReferenceStateOfTwoRectangles) {
  const mesh::Mesh m = two_rectangles();
  const Labels l = label(m.tri, m.nodes());
  ASSERT_EQ(l.count, 2);
  const std::vector<double> zero(m.nodes(), 0.0);
  const auto f = measure(l, m.tri, NodalState{m.x, m.y, m.x, m.y, zero, zero}, kRho, kThick);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].id, 0);
  EXPECT_EQ(f[0].triangles, 18);
  EXPECT_NEAR(f[0].area, 1.0, 1e-14);
  EXPECT_NEAR(f[0].mass, kRho * kThick * 1.0, 1e-10);
  EXPECT_NEAR(f[0].size, 1.0, 1e-14);
  EXPECT_NEAR(f[0].x, 0.5, 1e-14);
  EXPECT_NEAR(f[0].y, 0.5, 1e-14);
  EXPECT_EQ(f[1].id, 1);
  EXPECT_EQ(f[1].triangles, 16);
  EXPECT_NEAR(f[1].area, 6.0, 1e-13);
  EXPECT_NEAR(f[1].mass, kRho * kThick * 6.0, 1e-10);
  EXPECT_NEAR(f[1].size, std::sqrt(6.0), 1e-14);
  EXPECT_NEAR(f[1].x, 3.5, 1e-14);
  EXPECT_NEAR(f[1].y, 1.0, 1e-14);
  EXPECT_EQ(f[1].vx, 0.0);
  EXPECT_EQ(f[1].vy, 0.0);
}

TEST(Measure, MovedRotatedStretchedAndSpinning) {
  // A: translated by (10, -3) and rotated by 30° about its centre, spinning at 5 rad/s about
  // its centre while moving at (3, -1): mean velocity (3, -1), area unchanged.
  // B: stretched by 1.01 along x about x = 2: area 6.06, mass unchanged (rho t A₀).
  const mesh::Mesh m = two_rectangles();
  const Labels l = label(m.tri, m.nodes());
  std::vector<double> x(m.x), y(m.y), vx(m.nodes()), vy(m.nodes());
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  const double w = 5.0;
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    if (m.x[n] <= 1.0) {
      const double dx = m.x[n] - 0.5, dy = m.y[n] - 0.5;
      x[n] = 10.5 + c * dx - s * dy;
      y[n] = -2.5 + s * dx + c * dy;
      vx[n] = 3.0 - w * (y[n] + 2.5);
      vy[n] = -1.0 + w * (x[n] - 10.5);
    } else {
      x[n] = 2 + 1.01 * (m.x[n] - 2);
      vx[n] = 0.01 * (m.x[n] - 2);  // the stretching velocity, mean 0.01 * 1.5
      vy[n] = 7.0;
    }
  }
  const auto f = measure(l, m.tri, NodalState{m.x, m.y, x, y, vx, vy}, kRho, kThick);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0].area, 1.0, 1e-13);
  EXPECT_NEAR(f[0].mass, kRho * kThick, 1e-10);
  EXPECT_NEAR(f[0].x, 10.5, 1e-13);
  EXPECT_NEAR(f[0].y, -2.5, 1e-13);
  EXPECT_NEAR(f[0].vx, 3.0, 1e-12);
  EXPECT_NEAR(f[0].vy, -1.0, 1e-12);
  EXPECT_NEAR(f[1].area, 6.06, 1e-13);
  EXPECT_NEAR(f[1].size, std::sqrt(6.06), 1e-14);
  EXPECT_NEAR(f[1].mass, kRho * kThick * 6.0, 1e-10);
  EXPECT_NEAR(f[1].x, 2 + 1.01 * 1.5, 1e-13);
  EXPECT_NEAR(f[1].vx, 0.015, 1e-14);
  EXPECT_NEAR(f[1].vy, 7.0, 1e-13);
}

TEST(Measure, ThroughTheSolidMomentumMatchesTheLumpedMasses) {
  const mesh::Mesh m = two_rectangles();
  fem::Solid s(m, material::StVenantKirchhoff{material::lame(28e9, 0.25, material::Plane::strain)},
               kRho, kThick);
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.vx[n] = std::sin(
        3.0 * static_cast<double>(n));  // any field: the fragments' momenta sum to the solid's
    s.vy[n] = std::cos(2.0 * static_cast<double>(n));
  }
  const Labels l = label(s);
  const auto f = measure(s, l);
  ASSERT_EQ(f.size(), 2u);
  double px = 0, py = 0, mass = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    px += s.mass[n] * s.vx[n];
    py += s.mass[n] * s.vy[n];
    mass += s.mass[n];
  }
  EXPECT_NEAR(f[0].mass + f[1].mass, mass, 1e-10 * mass);
  EXPECT_NEAR(f[0].mass * f[0].vx + f[1].mass * f[1].vx, px, 1e-10 * mass);
  EXPECT_NEAR(f[0].mass * f[0].vy + f[1].mass * f[1].vy, py, 1e-10 * mass);
}

}  // namespace
}  // namespace blast::solid::fragments
