// The G-grid pressure on the rock's boundary edges (solid_solver/loads/grid_traction.hpp): exact
// along edges that cross grid lines, and the exact work-conjugate of the solid-volume mapping, so
// that the work the gas does at its nodes is the work the rock receives.
#include "common/grid/solid_volume.hpp"
#include "solid_solver/loads/grid_traction.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"
#include "tests/unit/solid/net_force.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace blast::solid::loads {
namespace {

/// Nodal values of f(x, y) on the grid.
template <class F>
std::vector<double> sample(const grid::Grid& g, F f) {
  std::vector<double> p(g.node_count());
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      p[g.node(i, j)] = f(g.x0 + g.a * static_cast<double>(i), g.y0 + g.a * static_cast<double>(j));
  return p;
}

TEST(GridTraction, ExactForABilinearPressureOnAnEdgeAcrossManyCells) {
  // p = 2 + x - 3 y + 5 x y is bilinear, so its interpolant is itself on every cell. The edge
  // crosses 9 grid lines. Reference: ∫ (1 - λ) p and ∫ λ p by 40-point composite Simpson
  // (exact for the cubic integrand).
  const grid::Grid g{10, 10, -0.1, -0.2, 0.25, 1.0};
  const auto field = [](double x, double y) { return 2 + x - 3 * y + 5 * x * y; };
  const std::vector<double> p = sample(g, field);
  const double x[2] = {0.05, 1.93}, y[2] = {0.1, 1.41};
  WettedEdges w;
  w.a = {0};
  w.b = {1};
  double fx[2] = {0, 0}, fy[2] = {0, 0};
  add_grid_pressure_forces(w, x, y, g, p, 0.7, fx, fy);
  double ia = 0, ib = 0;
  const int n = 40;
  for (int k = 0; k <= n; ++k) {
    const double l = static_cast<double>(k) / n, wk = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    const double v = field(x[0] + l * (x[1] - x[0]), y[0] + l * (y[1] - y[0]));
    ia += wk * (1 - l) * v / (3.0 * n);
    ib += wk * l * v / (3.0 * n);
  }
  const double dx = x[1] - x[0], dy = y[1] - y[0], t = 0.7;
  EXPECT_NEAR(fx[0], -t * ia * dy, 1e-13);
  EXPECT_NEAR(fy[0], t * ia * dx, 1e-13);
  EXPECT_NEAR(fx[1], -t * ib * dy, 1e-13);
  EXPECT_NEAR(fy[1], t * ib * dx, 1e-13);
}

TEST(GridTraction, NothingOutsideTheGrid) {
  // The edge runs from inside the grid to far outside: only the inside piece is loaded.
  const grid::Grid g{4, 4, 0.0, 0.0, 0.25, 1.0};
  const std::vector<double> p(g.node_count(), 3.0);
  const double x[2] = {0.5, 3.0}, y[2] = {0.5, 0.5};  // inside up to x = 1: 0.2 of the edge
  WettedEdges w;
  w.a = {0};
  w.b = {1};
  double fx[2] = {0, 0}, fy[2] = {0, 0};
  add_grid_pressure_forces(w, x, y, g, p, 1.0, fx, fy);
  // ∫_0^0.2 (1 - λ) 3 dλ = 0.54, ∫_0^0.2 λ 3 dλ = 0.06; the normal (dy, -dx) = (0, -2.5).
  EXPECT_NEAR(fy[0], 0.54 * 2.5, 1e-13);
  EXPECT_NEAR(fy[1], 0.06 * 2.5, 1e-13);
  EXPECT_EQ(fx[0], 0.0);
}

TEST(GridTraction, UniformPressureOnEveryBoundaryEdgeGivesNoNetForce) {
  // The load of a coupled run (every boundary edge, hole and outer contour) under a uniform
  // gas pressure, with edges crossing grid lines: the net force vanishes to round-off.
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.3}, {"offset", {0.1, -0.05}}}}};
  const mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.05, true);
  const mesh::BoundaryEdges b = mesh::boundary_edges(gen.mesh, gen.is_hole);
  WettedEdges w;
  w.a = b.a;
  w.b = b.b;
  const grid::Grid g{13, 13, -0.61, -0.63, 0.0973, 1.0};  // covers the block, lines cut edges
  const std::vector<double> p(g.node_count(), 3.7e8);
  std::vector<double> fx(gen.mesh.nodes(), 0.0), fy(gen.mesh.nodes(), 0.0);
  add_grid_pressure_forces(w, gen.mesh.x.data(), gen.mesh.y.data(), g, p, 1.0, fx.data(),
                           fy.data());
  testing::expect_no_net_force(fx, fy);
}

/// Σ_n p_n dVs,n/dε along the nodal motion δ, by a fourth-order central difference.
double mapping_rate(const grid::Grid& g, const mesh::Mesh& m, std::span<const double> p,
                    const std::vector<double>& dx, const std::vector<double>& dy, double eps) {
  const auto work = [&](double e) {
    std::vector<double> x = m.x, y = m.y, v(g.node_count());
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] += e * dx[k];
      y[k] += e * dy[k];
    }
    grid::solid_volume(g, x, y, m.tri, v);
    double s = 0;
    for (std::size_t n = 0; n < v.size(); ++n) s += p[n] * v[n];
    return s;
  };
  return (8 * (work(eps) - work(-eps)) - (work(2 * eps) - work(-2 * eps))) / (12 * eps);
}

/// Σ_a f_a · δ_a for the forces on every boundary edge of `m`.
double virtual_work(const grid::Grid& g, const mesh::Mesh& m, std::span<const double> p,
                    const std::vector<double>& dx, const std::vector<double>& dy, bool exact) {
  const mesh::BoundaryEdges b = mesh::boundary_edges(m, nullptr);
  WettedEdges w;
  w.a = b.a;
  w.b = b.b;
  std::vector<double> fx(m.nodes(), 0.0), fy(m.nodes(), 0.0);
  if (exact)
    add_grid_pressure_forces(w, m.x.data(), m.y.data(), g, p, g.thickness, fx.data(), fy.data());
  else  // the plain 2-point Gauss rule over the whole edge
    add_pressure_forces(
        w, m.x.data(), m.y.data(), [&](double px, double py) { return g.interpolate(p, px, py); },
        g.thickness, fx.data(), fy.data());
  double s = 0;
  for (std::size_t k = 0; k < m.nodes(); ++k) s += fx[k] * dx[k] + fy[k] * dy[k];
  return s;
}

/// A random nodal pressure, a random motion, and the relative mismatch between the virtual
/// work of the forces and -Σ p δVs (the gas's work) for the exact and the plain rule.
struct Conjugacy {
  double exact, plain;
};
Conjugacy conjugacy(const grid::Grid& g, const mesh::Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p(g.node_count());
  for (double& v : p) v = 1e9 * (1.2 + u(rng));
  std::vector<double> dx(m.nodes()), dy(m.nodes());
  for (std::size_t k = 0; k < m.nodes(); ++k) {
    dx[k] = u(rng);
    dy[k] = u(rng);
  }
  const double gas = -mapping_rate(g, m, p, dx, dy, 1e-6 * g.a);
  const double rock = virtual_work(g, m, p, dx, dy, true);
  const double plain = virtual_work(g, m, p, dx, dy, false);
  return {std::abs(rock - gas) / std::abs(gas), std::abs(plain - gas) / std::abs(gas)};
}

TEST(GridTraction, IsTheWorkConjugateOfTheMappingOnAHolePlateStickingOutOfTheGrid) {
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.3}, {"offset", {0.07, -0.05}}}}};
  const mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.06, true);
  // Cells of 0.11 m, the grid covering the block except strips on the left and at the top.
  const grid::Grid g{9, 10, -0.43, -0.57, 0.11, 0.3};
  for (unsigned seed : {1u, 2u, 3u}) {
    const Conjugacy c = conjugacy(g, gen.mesh, seed);
    std::printf("seed %u: |f.d - (-sum p dVs)| / |sum p dVs| = %.2e exact, %.2e plain Gauss\n",
                seed, c.exact, c.plain);
    EXPECT_LT(c.exact, 1e-8);
    EXPECT_GT(c.plain, 100 * c.exact) << "the plain rule should not be conjugate";
  }
}

TEST(GridTraction, SkippingTheCellsAtAmbientChangesNothing) {
  // The left columns of G-nodes at p = 0 exactly: the edges whose cells have only such nodes
  // are not integrated (solid_solver/loads/grid_traction.hpp). The forces must be those of
  // the same field with 1e-300 Pa there (every edge integrated), to the 1e-300 relative that
  // this changes.
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.3}, {"offset", {0.07, -0.05}}}}};
  const mesh::Mesh m = mesh::make_mesh(geo, 0.06, true).mesh;
  const grid::Grid g{9, 10, -0.43, -0.57, 0.11, 0.3};
  const mesh::BoundaryEdges b = mesh::boundary_edges(m, nullptr);
  WettedEdges w;
  w.a = b.a;
  w.b = b.b;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p(g.node_count());
  for (double& v : p) v = 1e9 * (1.2 + u(rng));
  const std::size_t nn = m.nodes();
  for (std::int64_t columns : {3, 5}) {
    std::vector<double> zero = p, tiny = p;
    for (std::int64_t j = 0; j <= g.ny; ++j)
      for (std::int64_t i = 0; i < columns; ++i) {
        zero[g.node(i, j)] = 0;
        tiny[g.node(i, j)] = 1e-300;
      }
    std::vector<double> f0(2 * nn, 0.0), f1(2 * nn, 0.0);
    add_grid_pressure_forces(w, m.x.data(), m.y.data(), g, zero, g.thickness, f0.data(),
                             f0.data() + nn);
    add_grid_pressure_forces(w, m.x.data(), m.y.data(), g, tiny, g.thickness, f1.data(),
                             f1.data() + nn);
    double err = 0, scale = 0;
    std::size_t unloaded = 0;
    for (std::size_t k = 0; k < f0.size(); ++k) {
      err = std::max(err, std::abs(f0[k] - f1[k]));
      scale = std::max(scale, std::abs(f1[k]));
    }
    for (const std::int32_t a : w.a) {  // boundary nodes that carry nothing
      const auto n = static_cast<std::size_t>(a);
      unloaded += f0[n] == 0 && f0[n + nn] == 0;
    }
    EXPECT_GT(unloaded, 4u) << columns << " columns: no boundary node in the cells at ambient";
    EXPECT_LT(unloaded, w.size() / 2) << columns << " columns";
    EXPECT_LE(err, 1e-290 * scale) << columns << " columns: " << err << " N of " << scale << " N";
  }
}

TEST(GridTraction, IsTheWorkConjugateOfTheMappingAcrossACrack) {
  // Two blocks that touch along x = 0.5 without sharing nodes (the two faces of a crack):
  // each face carries the pressure of its side; the balance holds as for one body.
  mesh::Mesh m = mesh::structured_rectangle(0.0, 0.0, 0.5, 1.0, 7, 13);
  const mesh::Mesh right = mesh::structured_rectangle(0.5, 0.0, 0.5, 1.0, 6, 11);
  const auto offset = static_cast<std::int32_t>(m.nodes());
  m.x.insert(m.x.end(), right.x.begin(), right.x.end());
  m.y.insert(m.y.end(), right.y.begin(), right.y.end());
  for (const std::int32_t n : right.tri) m.tri.push_back(n + offset);
  const grid::Grid g{7, 7, -0.05, -0.08, 0.17, 1.0};
  const Conjugacy c = conjugacy(g, m, 7);
  std::printf("crack: %.2e exact, %.2e plain Gauss\n", c.exact, c.plain);
  EXPECT_LT(c.exact, 1e-8);
}

}  // namespace
}  // namespace blast::solid::loads
