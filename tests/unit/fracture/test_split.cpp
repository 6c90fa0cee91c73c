// Node splitting on small meshes: an interior cracked edge alone opens nothing; a path from
// the boundary splits exactly the nodes it should; mass and momentum are conserved to
// round-off; the new crack faces are boundary edges with the solid on their left; the full
// mesh check passes; wetted crack faces follow the boundary-loop rule.
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/fragments/label.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::solid::fracture {
namespace {

fem::Solid make_solid(int nx, int ny) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1, 1, nx, ny);
  fem::Solid s(std::move(m),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1);
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.vx[n] = std::sin(3.0 * static_cast<double>(n) + 1);
    s.vy[n] = std::cos(5.0 * static_cast<double>(n));
  }
  return s;
}

std::int32_t node_at(const fem::Solid& s, double px, double py) {
  for (std::size_t n = 0; n < s.nodes(); ++n)
    if (std::abs(s.mesh().x[n] - px) < 1e-9 && std::abs(s.mesh().y[n] - py) < 1e-9)
      return static_cast<std::int32_t>(n);
  ADD_FAILURE() << "no node at " << px << ", " << py;
  return -1;
}

struct Totals {
  double mass = 0, px = 0, py = 0;
};
Totals totals(const fem::Solid& s) {
  Totals t;
  for (std::size_t n = 0; n < s.nodes(); ++n)
    t.mass += s.mass[n], t.px += s.mass[n] * s.vx[n], t.py += s.mass[n] * s.vy[n];
  return t;
}

TEST(Split, AnInteriorCrackedEdgeAloneSplitsNothing) {
  fem::Solid s = make_solid(4, 4);  // the unit square, cells of 0.25 m
  Fracture f(s, Params{}, mesh::boundary_edges(s.mesh(), nullptr), {});
  const double hy = 0.25;
  const std::int32_t a = node_at(s, 0.5, hy), b = node_at(s, 0.5, 2 * hy);
  ASSERT_TRUE(f.mark_edge(a, b));
  const SplitReport r = f.split_marked(0);
  EXPECT_EQ(r.new_nodes, 0u);
  EXPECT_EQ(r.new_faces, 0u);
  EXPECT_EQ(f.pending_cracked_edges(), 1u);
  EXPECT_EQ(s.nodes(), 25u);
  EXPECT_EQ(check_mesh(s, f.boundary()), "");
}

TEST(Split, APathFromTheBoundarySplitsExactlyItsNodes) {
  fem::Solid s = make_solid(4, 4);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::bottom)] = true;
  Fracture f(s, Params{}, mesh::boundary_edges(s.mesh(), nullptr), wet);
  const std::size_t wet0 = f.wetted().size();
  const Totals t0 = totals(s);
  const double hy = 0.25;
  // From the bottom boundary up: the bottom node splits, the tip does not.
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, 0), node_at(s, 0.5, hy)));
  SplitReport r = f.split_marked(0);
  EXPECT_EQ(r.new_nodes, 1u);
  EXPECT_EQ(r.new_faces, 2u);
  EXPECT_EQ(f.pending_cracked_edges(), 0u);
  EXPECT_EQ(check_mesh(s, f.boundary()), "");
  EXPECT_EQ(f.wetted().size(), wet0 + 2) << "the faces join the wetted bottom";
  // An interior edge further up, not touching the tip: nothing opens.
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, 2 * hy), node_at(s, 0.5, 3 * hy)));
  EXPECT_EQ(f.split_marked(0).new_nodes, 0u);
  // Joining the two: the old tip and the middle node split (the upper edge opens too).
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, hy), node_at(s, 0.5, 2 * hy)));
  r = f.split_marked(0);
  EXPECT_EQ(r.new_nodes, 2u);
  EXPECT_EQ(r.new_faces, 4u);
  // To the top: the body falls in two.
  ASSERT_TRUE(f.mark_edge(node_at(s, 0.5, 3 * hy), node_at(s, 0.5, 4 * hy)));
  r = f.split_marked(0);
  EXPECT_EQ(r.new_nodes, 2u);
  EXPECT_EQ(s.nodes(), 25u + 5u);
  EXPECT_EQ(f.split_nodes(), 5u);
  EXPECT_EQ(f.crack_faces(), 8u);
  EXPECT_EQ(fragments::label(s.mesh().tri, s.nodes()).count, 2);
  EXPECT_EQ(check_mesh(s, f.boundary()), "");
  const Totals t1 = totals(s);
  EXPECT_NEAR(t1.mass, t0.mass, 1e-14 * t0.mass);
  EXPECT_NEAR(t1.px, t0.px, 1e-14 * t0.mass);
  EXPECT_NEAR(t1.py, t0.py, 1e-14 * t0.mass);
  EXPECT_EQ(s.mesh().nodes(), s.nodes());
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.fex, &s.fey, &s.mass, &s.imx, &s.imy})
    EXPECT_EQ(v->size(), s.nodes());
  // Each node's mass is the lumped share of the triangles that use it now.
  std::vector<double> lumped(s.nodes(), 0.0);
  for (std::size_t e = 0; e < s.triangles(); ++e)
    for (const std::int32_t n : s.mesh().triangle(e))
      lumped[static_cast<std::size_t>(n)] += 4200 * s.volume(e) / 3;
  for (std::size_t n = 0; n < s.nodes(); ++n)
    EXPECT_NEAR(s.mass[n], lumped[n], 1e-12 * lumped[n]) << n;
  // The crack faces have the solid on their left: (dy, -dx) points away from the triangle.
  const auto& b = f.boundary();
  int faces = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.side[k] != mesh::Side::crack) continue;
    ++faces;
    const auto a = static_cast<std::size_t>(b.a[k]), c = static_cast<std::size_t>(b.b[k]);
    const auto [i, j, l] = s.mesh().triangle(static_cast<std::size_t>(b.triangle[k]));
    const double gx = (s.x[static_cast<std::size_t>(i)] + s.x[static_cast<std::size_t>(j)] +
                       s.x[static_cast<std::size_t>(l)]) /
                      3;
    const double gy = (s.y[static_cast<std::size_t>(i)] + s.y[static_cast<std::size_t>(j)] +
                       s.y[static_cast<std::size_t>(l)]) /
                      3;
    const double nx = s.y[c] - s.y[a], ny = -(s.x[c] - s.x[a]);
    EXPECT_LT(nx * (gx - s.x[a]) + ny * (gy - s.y[a]), 0) << k;
    EXPECT_NEAR(s.mesh().x[a], 0.5, 1e-12);
  }
  EXPECT_EQ(faces, 8);
}

TEST(Split, ConstraintsAreCopiedToTheNewNode) {
  fem::Solid s = make_solid(2, 2);
  const std::int32_t bottom = node_at(s, 0.5, 0);
  s.constrain(static_cast<std::size_t>(bottom), false, true);
  Fracture f(s, Params{}, mesh::boundary_edges(s.mesh(), nullptr), {});
  ASSERT_TRUE(f.mark_edge(bottom, node_at(s, 0.5, 0.5)));
  ASSERT_EQ(f.split_marked(0).new_nodes, 1u);
  const std::size_t n = s.nodes() - 1;
  EXPECT_EQ(s.imy[n], 0.0);
  EXPECT_EQ(s.vy[n], 0.0);
  EXPECT_GT(s.imx[n], 0.0);
  EXPECT_EQ(s.x[n], s.x[static_cast<std::size_t>(bottom)]);
}

TEST(Split, CheckMeshFindsAnInvertedTriangleAndADanglingNode) {
  fem::Solid s = make_solid(2, 2);
  const mesh::BoundaryEdges b = mesh::boundary_edges(s.mesh(), nullptr);
  EXPECT_EQ(check_mesh(s, b), "");
  fem::Solid t = make_solid(2, 2);
  t.x[4] = 5.0;  // the centre node far out: its triangles invert
  EXPECT_NE(check_mesh(t, b).find("inverted"), std::string::npos);
  mesh::BoundaryEdges short_b = b;
  short_b.a.pop_back(), short_b.b.pop_back(), short_b.triangle.pop_back(), short_b.side.pop_back();
  EXPECT_NE(check_mesh(s, short_b), "");
}

}  // namespace
}  // namespace blast::solid::fracture
