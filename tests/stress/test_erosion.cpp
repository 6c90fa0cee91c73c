// Erosion of collapsed triangles (solid_solver/fem/erosion.hpp, docs/STRESS.md), one concept
// at a time: the strain energy an eroded triangle held is booked exactly (strain before =
// strain after + eroded), its forces leave the nodes, it no longer bounds the step, the load
// follows the boundary of the triangles left, and with erosion off the run stops naming the
// triangle and the keys.
#include "solid_solver/fem/erosion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace blast::solid::fem {
namespace {

/// A 20 x 10 block of 400 triangles (0.05 m), St. Venant-Kirchhoff rock.
Solid block() {
  return Solid(mesh::structured_rectangle(0, 0, 1.0, 0.5, 20, 10),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
}

/// The triangle of `s` with node 0 at the corner (0, 0), and moves that node toward the
/// triangle's opposite edge until its altitude is `fraction` of what it was.
std::size_t squash_corner(Solid& s, double fraction) {
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    const auto [i, j, k] = s.mesh().triangle(e);
    if (i != 0 && j != 0 && k != 0) continue;
    // Node 0 towards the midpoint of the other two: the altitude through it shrinks.
    const auto a = static_cast<std::size_t>(i == 0 ? j : i);
    const auto b = static_cast<std::size_t>(k == 0 ? j : k);
    const double mx = 0.5 * (s.x[a] + s.x[b]), my = 0.5 * (s.y[a] + s.y[b]);
    s.x[0] = mx + fraction * (s.x[0] - mx);
    s.y[0] = my + fraction * (s.y[0] - my);
    return e;
  }
  ADD_FAILURE() << "no triangle at node 0";
  return 0;
}

TEST(Erosion, BooksTheStrainEnergyOfTheErodedTriangleExactly) {
  Solid s = block();
  Erosion erosion(s, ErosionParams{});
  const std::size_t e = squash_corner(s, 0.05);
  s.compute_forces(0.0, true);
  const double before = s.diagnostics().strain;
  ASSERT_GT(before, 0.0);
  EXPECT_GE(erosion.apply(s, 0.0, 1), 1u);  // and a neighbour at node 0 if it inverted
  EXPECT_EQ(s.eroded()[e], 1);
  const double fx0 = s.fx[0], fy0 = s.fy[0];  // after erode() took the triangle's share out
  s.compute_forces(0.0, true);
  const Diagnostics d = s.diagnostics();
  std::printf("strain before %.6e J, after %.6e J + eroded %.6e J\n", before, d.strain, d.eroded);
  EXPECT_NEAR(d.strain + d.eroded, before, 1e-12 * before);
  EXPECT_GT(d.eroded, 0.25 * before) << "the squashed triangle held a large share";
  // The forces erode() left are those of the live triangles, evaluated afresh.
  EXPECT_NEAR(fx0, s.fx[0], 1e-9 * std::abs(s.fx[0]) + 1e-6);
  EXPECT_NEAR(fy0, s.fy[0], 1e-9 * std::abs(s.fy[0]) + 1e-6);
}

TEST(Erosion, AnErodedTriangleNoLongerBoundsTheStep) {
  Solid s = block();
  const double dt0 = s.cfl_time_step();
  Erosion erosion(s, ErosionParams{});
  squash_corner(s, 0.05);
  EXPECT_LT(s.cfl_time_step(), 0.1 * dt0);
  erosion.apply(s, 0.0, 1);
  std::printf("dt_cfl: initial %.4e s, after erosion %.4e s\n", dt0, s.cfl_time_step());
  EXPECT_GT(s.cfl_time_step(), 0.5 * dt0);  // node 0 moved: its neighbours are distorted
  EXPECT_LT(erosion.weakest().triangle, s.triangles());
  EXPECT_GE(erosion.weakest().ratio, ErosionParams{}.time_step_ratio);
}

TEST(Erosion, TheLoadedBoundaryIsThatOfTheTrianglesLeft) {
  Solid s = block();
  std::vector<std::int32_t> a, b;
  live_boundary(s, a, b);
  EXPECT_EQ(a.size(), 60u) << "2 (20 + 10) boundary edges";
  s.erode(s.triangles() / 2 + 10);  // an interior triangle: its three edges become boundary
  live_boundary(s, a, b);
  EXPECT_EQ(a.size(), 63u);
}

TEST(Erosion, OffStopsNamingTheTriangleTheTimeAndTheKeys) {
  Solid s = block();
  Erosion erosion(s, ErosionParams{.erode = false});
  const std::size_t e = squash_corner(s, 0.05);
  try {
    erosion.apply(s, 1.25e-4, 77);
    ADD_FAILURE() << "a collapsed triangle with erosion off did not stop the run";
  } catch (const std::runtime_error& error) {
    const std::string m = error.what();
    for (const std::string& part : {"triangle " + std::to_string(e), std::string("1.250000e-04 s"),
                                    std::string("sub-step 77"), std::string("solid.erosion.model"),
                                    std::string("solid.erosion.time_step_ratio = 0.1")})
      EXPECT_NE(m.find(part), std::string::npos) << "no '" << part << "' in: " << m;
  }
  EXPECT_EQ(s.eroded()[e], 0);
}

TEST(Erosion, BalanceErrorIsRelativeToTheEnergyPutInWithAMicrostrainFloor) {
  Solid s = block();
  const Diagnostics d = s.diagnostics();
  const material::Lame l = s.lame();
  EXPECT_NEAR(d.energy_floor, 0.5 * (l.lambda + 2 * l.mu) * 1e-12 * 0.5, 1e-9 * d.energy_floor);
  Diagnostics r = d;
  r.kinetic_midstep = 1e-20;  // round-off of a rock not loaded yet: far below the floor
  EXPECT_LT(std::abs(energy_balance_error(r, 0.0)), 1e-15);
  r.external_work = 100.0;  // 1 J missing out of 100 J put in
  r.kinetic_midstep = 99.0;
  EXPECT_NEAR(energy_balance_error(r, 0.0), -0.01, 1e-12);
}

}  // namespace
}  // namespace blast::solid::fem
