// Pressure on wetted edges: consistent nodal forces, and no net force from a uniform
// pressure on a closed contour.
#include "common/grid/grid.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"
#include "tests/unit/solid/net_force.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace blast::solid::loads {
namespace {

TEST(PressureLoad, ConsistentForcesOfALinearPressureOnOneEdge) {
  // Edge from (0,0) to (2,0), solid above (on its left: a -> b runs in +x, outward normal -y).
  // p = 1 + x: ∫ N_a p ds = ∫ (1 - s/2)(1 + s) ds over [0,2] = 8/3 - 4/3... exact values:
  //   f_a = -∫ N_a p n ds,  ∫ N_a p = 5/3, ∫ N_b p = 7/3, n = (0, -1).
  WettedEdges w;
  w.a = {0};
  w.b = {1};
  const double x[2] = {0, 2}, y[2] = {0, 0};
  double fx[2] = {0, 0}, fy[2] = {0, 0};
  add_pressure_forces(
      w, x, y, [](double px, double) { return 1 + px; }, 1.0, fx, fy);
  EXPECT_NEAR(fy[0], 5.0 / 3, 1e-14);
  EXPECT_NEAR(fy[1], 7.0 / 3, 1e-14);
  EXPECT_NEAR(fx[0], 0.0, 1e-15);
  EXPECT_NEAR(fx[1], 0.0, 1e-15);
}

TEST(PressureLoad, UniformPressureOnClosedContoursGivesNoNetForce) {
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.3}, {"offset", {0.1, -0.05}}}}};
  const mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.05, true);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides> hole_only{}, outer_only{};
  hole_only[static_cast<std::size_t>(mesh::Side::hole)] = true;
  for (auto s : {mesh::Side::left, mesh::Side::right, mesh::Side::bottom, mesh::Side::top})
    outer_only[static_cast<std::size_t>(s)] = true;
  // A G-grid covering the block, with a uniform nodal pressure: bilinear is exact.
  const grid::Grid g{12, 12, -0.6, -0.6, 0.1, 1.0};
  const std::vector<double> p(g.node_count(), 3.7e8);
  const std::span<const double> ps = p;
  for (const auto& wet : {hole_only, outer_only}) {
    const WettedEdges w = wetted_edges(edges, wet);
    ASSERT_GT(w.size(), 10u);
    std::vector<double> fx(gen.mesh.nodes(), 0.0), fy(gen.mesh.nodes(), 0.0);
    add_pressure_forces(
        w, gen.mesh.x.data(), gen.mesh.y.data(),
        [&](double px, double py) { return g.interpolate(ps, px, py); }, 1.0, fx.data(), fy.data());
    testing::expect_no_net_force(fx, fy);
  }
  EXPECT_GT(std::count(edges.side.begin(), edges.side.end(), mesh::Side::hole), 10);
}

TEST(PressureLoad, HoleWallPressurePushesOutward) {
  // Net force on the half of a circular hole wall with x > 0 is p d t in +x (d: diameter).
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.2}, {"offset", {0.0, 0.0}}}}};
  const mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.01, false);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::hole)] = true;
  const WettedEdges w = wetted_edges(edges, wet);
  std::vector<double> fx(gen.mesh.nodes(), 0.0), fy(gen.mesh.nodes(), 0.0);
  add_pressure_forces(
      w, gen.mesh.x.data(), gen.mesh.y.data(), [](double, double) { return 1.0; }, 2.0, fx.data(),
      fy.data());
  double right = 0;
  for (std::size_t n = 0; n < fx.size(); ++n)
    if (gen.mesh.x[n] > 1e-9) right += fx[n];
  EXPECT_NEAR(right, 1.0 * 0.2 * 2.0, 2e-3 * 0.4);  // chord polygon: O(h²)
}

}  // namespace
}  // namespace blast::solid::loads
