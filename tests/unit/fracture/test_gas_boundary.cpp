// The gas boundary after splits (docs/FDEM.md, "Gas boundary"; docs/FRACTURE.md, wetted rule):
// a uniform pressure on a closed wetted loop has no resultant, and stays so when a dry crack
// opens at it (the mouth closes the loop); a crack that starts from a dry boundary is not
// wetted because that boundary's loop also holds a wetted edge.
#include "solid_solver/fracture/fracture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::solid::fracture {
namespace {

fem::Solid make_solid() {
  fem::Solid s(mesh::structured_rectangle(0, 0, 1, 1, 4, 4),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1);
  return s;
}

std::int32_t node_at(const fem::Solid& s, double px, double py) {
  for (std::size_t n = 0; n < s.nodes(); ++n)
    if (std::abs(s.mesh().x[n] - px) < 1e-9 && std::abs(s.mesh().y[n] - py) < 1e-9)
      return static_cast<std::int32_t>(n);
  ADD_FAILURE() << "no node at " << px << ", " << py;
  return -1;
}

struct Resultant {
  double fx = 0, fy = 0, moment = 0;
};

/// Resultant and moment about the origin of the pressure p on the edges w.
Resultant resultant(const fem::Solid& s, const loads::WettedEdges& w, double p) {
  std::vector<double> fx(s.nodes(), 0.0), fy(s.nodes(), 0.0);
  loads::add_pressure_forces(
      w, s.x.data(), s.y.data(), [p](double, double) { return p; }, s.thickness(), fx.data(),
      fy.data());
  Resultant r;
  for (std::size_t n = 0; n < s.nodes(); ++n)
    r.fx += fx[n], r.fy += fy[n], r.moment += s.x[n] * fy[n] - s.y[n] * fx[n];
  return r;
}

TEST(GasBoundary, AnOpeningDryCrackLeavesAClosedLoopWithoutResultant) {
  fem::Solid s = make_solid();
  std::array<bool, mesh::kSides> wet{};
  for (const mesh::Side side :
       {mesh::Side::left, mesh::Side::right, mesh::Side::bottom, mesh::Side::top})
    wet[static_cast<std::size_t>(side)] = true;  // a closed wetted loop, as a hole wall
  Params params;
  params.wet_cracks = false;
  Fracture f(s, params, mesh::boundary_edges(s.mesh(), nullptr), wet);
  const std::int32_t mouth = node_at(s, 0.5, 0), tip = node_at(s, 0.5, 0.25);
  ASSERT_TRUE(f.mark_edge(mouth, tip));
  ASSERT_EQ(f.split_marked(0).new_nodes, 1u);
  // Open the mouth: the copy (the last node) moves 1 cm to the right, the original stays.
  const double gap = 0.01, p = 1e8;
  s.x.back() += gap;
  const Resultant open = resultant(s, f.wetted(), p);
  const Resultant closed = resultant(s, f.gas_boundary(), p);
  std::printf(
      "dry crack opened by %.2g m: wetted edges alone (%.6g, %.6g) N, moment %.6g N m; with "
      "the mouth (%.3g, %.3g) N, moment %.3g N m (p th gap = %.6g N)\n",
      gap, open.fx, open.fy, open.moment, closed.fx, closed.fy, closed.moment, p * gap);
  EXPECT_NEAR(std::abs(open.fy), p * gap, 1e-9 * p * gap) << "the open chain pushes the body";
  ASSERT_EQ(f.mouths().size(), 1u);
  const auto copy = static_cast<std::int32_t>(s.nodes() - 1);
  EXPECT_TRUE((f.mouths().a[0] == mouth && f.mouths().b[0] == copy) ||
              (f.mouths().a[0] == copy && f.mouths().b[0] == mouth))
      << "the mouth joins the two copies of the split node";
  EXPECT_NEAR(closed.fx, 0.0, 1e-12 * p);
  EXPECT_NEAR(closed.fy, 0.0, 1e-12 * p);
  EXPECT_NEAR(closed.moment, 0.0, 1e-12 * p);
}

TEST(GasBoundary, AWettedSideKeepsItsOwnEndsAndItsResultant) {
  // The wetted bottom alone is an open chain by the scene's choice: a dry crack at it gets a
  // mouth, the corners get none, and the resultant is the uncracked side's, p th × 1 m.
  fem::Solid s = make_solid();
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::bottom)] = true;
  Params params;
  params.wet_cracks = false;
  Fracture f(s, params, mesh::boundary_edges(s.mesh(), nullptr), wet);
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, 0), node_at(s, 0.5, 0.25)));
  ASSERT_EQ(f.split_marked(0).new_nodes, 1u);
  s.x.back() += 0.01;
  const double p = 1e8;
  const Resultant r = resultant(s, f.gas_boundary(), p);
  EXPECT_EQ(f.mouths().size(), 1u);
  EXPECT_NEAR(r.fx, 0.0, 1e-12 * p);
  EXPECT_NEAR(r.fy, p * 1.0, 1e-12 * p);
}

TEST(GasBoundary, ACrackFromADryBoundaryIsNotWettedThroughThatBoundary) {
  // The bottom is wetted; a crack from the dry top shares the square's one boundary loop with
  // it, but gas cannot reach it: only crack faces and wetted edges join (the old rule joined
  // the whole loop and wetted it, which is how cracks from the borehole block's outer
  // boundary were loaded with the hole pressure once any crack ran through).
  fem::Solid s = make_solid();
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::bottom)] = true;
  Fracture f(s, Params{}, mesh::boundary_edges(s.mesh(), nullptr), wet);
  const std::size_t wet0 = f.wetted().size();
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, 1), node_at(s, 0.5, 0.75)));
  ASSERT_EQ(f.split_marked(0).new_faces, 2u);
  EXPECT_EQ(f.wetted().size(), wet0) << "the faces from the dry top stay dry";
  EXPECT_EQ(f.mouths().size(), 0u);
  // A crack from the wetted bottom is wetted.
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.25, 0), node_at(s, 0.25, 0.25)));
  ASSERT_EQ(f.split_marked(0).new_faces, 2u);
  EXPECT_EQ(f.wetted().size(), wet0 + 2);
}

}  // namespace
}  // namespace blast::solid::fracture
