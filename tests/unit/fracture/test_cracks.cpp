// The crack band's pieces: the band width formula against the explicit projection, the
// Rankine criterion without a square root against the principal stress, and a rigid
// rotation that cracks nothing (the stress measure is the material-frame S).
#include "solid_solver/fracture/fracture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace blast::solid::fracture {
namespace {

TEST(Cracks, BandWidthIsTheProjectionOfTheTriangleOnTheNormal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    mesh::Mesh m;
    for (int k = 0; k < 3; ++k) m.add_node(u(rng), u(rng));
    m.tri = {0, 1, 2};
    const double a2 = (m.x[1] - m.x[0]) * (m.y[2] - m.y[0]) - (m.x[2] - m.x[0]) * (m.y[1] - m.y[0]);
    if (std::abs(a2) < 1e-2) continue;
    mesh::make_counter_clockwise(m, "test");
    fem::Solid s(m, material::StVenantKirchhoff{material::lame(1e9, 0.2, material::Plane::strain)},
                 1, 1);
    const double th = u(rng) * M_PI, nx = std::cos(th), ny = std::sin(th);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 3; ++k)
      lo = std::min(lo, m.x[k] * nx + m.y[k] * ny), hi = std::max(hi, m.x[k] * nx + m.y[k] * ny);
    EXPECT_NEAR(band_width(s.elements(), 0, nx, ny), hi - lo, 1e-12 * (hi - lo)) << trial;
  }
}

TEST(Cracks, RankineCriterionMatchesThePrincipalStress) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int trial = 0; trial < 1000; ++trial) {
    const double S[3] = {u(rng), u(rng), u(rng)}, ft = 5;
    const double s1 = 0.5 * (S[0] + S[1]) + std::hypot(0.5 * (S[0] - S[1]), S[2]);
    if (std::abs(s1 - ft) < 1e-9) continue;
    EXPECT_EQ(rankine_reached(S, ft), s1 >= ft) << s1;
  }
}

TEST(Cracks, ARigidRotationCracksNothing) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1, 1, 4, 4);
  fem::Solid s(m, material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1);
  Fracture f(s, Params{1e3, 250, 1, false, 0}, mesh::boundary_edges(s.mesh(), nullptr), {});
  for (const double angle : {0.3, 1.0, M_PI / 2, 2.5}) {
    for (std::size_t n = 0; n < s.nodes(); ++n) {
      const double X = s.mesh().x[n], Y = s.mesh().y[n];
      s.x[n] = std::cos(angle) * X - std::sin(angle) * Y + 3.0;
      s.y[n] = std::sin(angle) * X + std::cos(angle) * Y - 1.0;
    }
    s.compute_forces(0, true);
    EXPECT_EQ(f.cracks().cracked_count, 0u) << angle;  // f_t = 1 kPa: any stress would crack
  }
}

TEST(Cracks, AStretchCracksWithTheNormalAlongIt) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1, 1, 2, 2);
  fem::Solid s(m, material::StVenantKirchhoff{material::lame(28e9, 0.0, material::Plane::strain)},
               4200, 1);
  Fracture f(s, Params{1e6, 250, 1, false, 0}, mesh::boundary_edges(s.mesh(), nullptr), {});
  const double angle = 0.7;
  for (std::size_t n = 0; n < s.nodes(); ++n) {  // stretch along y by 1e-3, then rotate
    const double X = s.mesh().x[n], Y = 1.001 * s.mesh().y[n];
    s.x[n] = std::cos(angle) * X - std::sin(angle) * Y;
    s.y[n] = std::sin(angle) * X + std::cos(angle) * Y;
  }
  s.compute_forces(0, true);
  ASSERT_EQ(f.cracks().cracked_count, s.triangles());
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    EXPECT_NEAR(std::abs(f.cracks().ny[e]), 1.0, 1e-9);  // N along Y, in the material frame
    EXPECT_NEAR(f.cracks().width[e], 0.5, 1e-12);
  }
}

}  // namespace
}  // namespace blast::solid::fracture
