// The solid volume per G-node (docs/DESIGN.md §4): conservation to round-off on random meshes
// and grids, each node's share against brute-force quadrature.
#include "common/grid/solid_volume.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>

namespace blast::grid {
namespace {

struct TriMesh {
  std::vector<double> x, y;
  std::vector<std::int32_t> tri;
};

/// A structured mesh of [x0, x0+lx] x [y0, y0+ly] with interior nodes jittered (the union of
/// the triangles stays the rectangle) and random orientation of each triangle.
TriMesh jittered_rectangle(double x0, double y0, double lx, double ly, int nx, int ny,
                           std::mt19937& rng) {
  std::uniform_real_distribution<double> jit(-0.3, 0.3);
  TriMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool interior = i > 0 && i < nx && j > 0 && j < ny;
      m.x.push_back(x0 + lx * (i + (interior ? jit(rng) : 0.0)) / nx);
      m.y.push_back(y0 + ly * (j + (interior ? jit(rng) : 0.0)) / ny);
    }
  std::bernoulli_distribution flip(0.5);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int32_t a = i + (nx + 1) * j, b = a + 1, c = a + nx + 1, d = c + 1;
      for (auto t : {std::array<std::int32_t, 3>{a, b, d}, std::array<std::int32_t, 3>{a, d, c}}) {
        if (flip(rng)) std::swap(t[1], t[2]);
        m.tri.insert(m.tri.end(), t.begin(), t.end());
      }
    }
  return m;
}

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

TEST(SolidVolume, SumEqualsSolidAreaInsideGridForRandomMeshesAndGrids) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // Triangles from 1/10 to 5 cells across: cells cut by several triangles, triangles
    // spanning several cells, and the mesh sticking out of the grid on some sides.
    Grid g;
    g.nx = 3 + static_cast<std::int64_t>(u(rng) * 10);
    g.ny = 3 + static_cast<std::int64_t>(u(rng) * 10);
    g.a = 0.05 + u(rng);
    g.x0 = -u(rng) * g.a * static_cast<double>(g.nx);
    g.y0 = -u(rng) * g.a * static_cast<double>(g.ny);
    g.thickness = 0.5 + u(rng);
    const double lx = g.a * static_cast<double>(g.nx) * (0.3 + 1.2 * u(rng));
    const double ly = g.a * static_cast<double>(g.ny) * (0.3 + 1.2 * u(rng));
    const double mx0 = g.x0 + g.a * static_cast<double>(g.nx) * (u(rng) - 0.3);
    const double my0 = g.y0 + g.a * static_cast<double>(g.ny) * (u(rng) - 0.3);
    const int n = 1 + static_cast<int>(u(rng) * 40);
    const TriMesh m = jittered_rectangle(mx0, my0, lx, ly, n, n, rng);
    std::vector<double> v(g.node_count());
    solid_volume(g, m.x, m.y, m.tri, v);
    const double sum = std::accumulate(v.begin(), v.end(), 0.0);
    const double exact = overlap(mx0, mx0 + lx, g.x0, g.x_max()) *
                         overlap(my0, my0 + ly, g.y0, g.y_max()) * g.thickness;
    const double scale = lx * ly * g.thickness;
    EXPECT_NEAR(sum, exact, 1e-12 * scale)
        << "trial " << trial << ": sum " << sum << " exact " << exact;
    for (double vn : v) EXPECT_GE(vn, -1e-15 * scale);
  }
}

TEST(SolidVolume, FullCoverGivesNodeVolumes) {
  Grid g{4, 3, 0.0, 0.0, 0.25, 2.0};
  std::mt19937 rng(7);
  const TriMesh m = jittered_rectangle(-0.1, -0.2, 1.3, 1.1, 17, 13, rng);
  std::vector<double> v(g.node_count());
  solid_volume(g, m.x, m.y, m.tri, v);
  const std::vector<double> vn = node_volumes(g);
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_NEAR(v[k], vn[k], 1e-13) << "node " << k;
  EXPECT_NEAR(std::accumulate(vn.begin(), vn.end(), 0.0), 1.0 * 0.75 * 2.0, 1e-14);
}

/// ∫_T N_n over a triangle by brute force: split T recursively into 4 similar triangles,
/// `depth` levels everywhere and `extra` more where a sub-triangle straddles the edge of the
/// grid (where the integrand jumps), and apply the centroid rule on each leaf, with N_n
/// evaluated from its definition (eq. 28).
struct BruteForce {
  const Grid& g;
  std::vector<double> out;
  int depth, extra;

  void add_point(double x, double y, double w) {
    if (!g.contains(x, y)) return;
    auto hat = [](double s) { return std::max(0.0, 1.0 - std::abs(s)); };
    const double s = (x - g.x0) / g.a, t = (y - g.y0) / g.a;
    const auto i0 = static_cast<std::int64_t>(std::floor(s)),
               j0 = static_cast<std::int64_t>(std::floor(t));
    for (std::int64_t j = std::max<std::int64_t>(0, j0); j <= std::min(g.ny, j0 + 1); ++j)
      for (std::int64_t i = std::max<std::int64_t>(0, i0); i <= std::min(g.nx, i0 + 1); ++i)
        out[g.node(i, j)] += w * hat(s - static_cast<double>(i)) * hat(t - static_cast<double>(j));
  }
  bool straddles(const double p[3][2]) const {
    auto cross = [&](int c, double v) {
      const bool lo = p[0][c] < v || p[1][c] < v || p[2][c] < v;
      const bool hi = p[0][c] > v || p[1][c] > v || p[2][c] > v;
      return lo && hi;
    };
    return cross(0, g.x0) || cross(0, g.x_max()) || cross(1, g.y0) || cross(1, g.y_max());
  }
  void integrate(const double p[3][2], double area, int level) {
    const bool leaf = level >= depth + extra || (level >= depth && !straddles(p));
    if (leaf) {
      add_point((p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3,
                area * g.thickness);
      return;
    }
    double m[3][2];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 2; ++c) m[k][c] = 0.5 * (p[k][c] + p[(k + 1) % 3][c]);
    const double c0[3][2] = {{p[0][0], p[0][1]}, {m[0][0], m[0][1]}, {m[2][0], m[2][1]}};
    const double c1[3][2] = {{m[0][0], m[0][1]}, {p[1][0], p[1][1]}, {m[1][0], m[1][1]}};
    const double c2[3][2] = {{m[2][0], m[2][1]}, {m[1][0], m[1][1]}, {p[2][0], p[2][1]}};
    const double c3[3][2] = {{m[0][0], m[0][1]}, {m[1][0], m[1][1]}, {m[2][0], m[2][1]}};
    for (const auto* c : {&c0, &c1, &c2, &c3}) integrate(*c, area / 4, level + 1);
  }
};

std::vector<double> brute_force(const Grid& g, const double p[3][2]) {
  BruteForce bf{g, std::vector<double>(g.node_count(), 0.0), 10, 10};
  const double area = 0.5 * std::abs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                                     (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]));
  bf.integrate(p, area, 0);
  return bf.out;
}

TEST(SolidVolume, EachNodeMatchesBruteForceQuadrature) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 3.5);
  const Grid g{3, 3, 0.0, 0.0, 1.0, 1.0};
  for (int trial = 0; trial < 12; ++trial) {
    // Triangles spanning several cells, some partly outside the grid.
    const double p[3][2] = {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}};
    const std::vector<double> x{p[0][0], p[1][0], p[2][0]}, y{p[0][1], p[1][1], p[2][1]};
    const std::vector<std::int32_t> tri{0, 1, 2};
    std::vector<double> v(g.node_count());
    solid_volume(g, x, y, tri, v);
    const std::vector<double> ref = brute_force(g, p);
    for (std::size_t n = 0; n < v.size(); ++n)
      EXPECT_NEAR(v[n], ref[n], 1e-6) << "trial " << trial << " node " << n << " (node volume 1)";
  }
}

// Small triangles (a third of a cell) placed across one grid line, on a corner, with
// vertices exactly on a line and partly outside the grid: the one-cut and strip paths of
// solid_volume against brute force, node by node, and each triangle's total against its area.
TEST(SolidVolume, SmallTrianglesAcrossGridLinesMatchBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.17, 0.17);
  const Grid g{3, 3, 0.0, 0.0, 1.0, 1.0};
  const double centres[][2] = {{1.0, 1.5}, {1.5, 2.0},  {1.0, 1.0},  {0.0, 1.5},
                               {3.0, 3.0}, {2.05, 0.5}, {0.5, 0.95}, {1.5, 1.5}};
  int checked = 0;
  for (const auto& c : centres)
    for (int trial = 0; trial < 3; ++trial) {
      double p[3][2] = {{c[0] + u(rng), c[1] + u(rng)},
                        {c[0] + u(rng), c[1] + u(rng)},
                        {c[0] + u(rng), c[1] + u(rng)}};
      if (trial == 2) p[0][0] = std::round(c[0]);  // a vertex exactly on the line x = i
      const std::vector<double> x{p[0][0], p[1][0], p[2][0]}, y{p[0][1], p[1][1], p[2][1]};
      std::vector<double> v(g.node_count());
      solid_volume(g, x, y, std::vector<std::int32_t>{0, 1, 2}, v);
      const std::vector<double> ref = brute_force(g, p);
      for (std::size_t n = 0; n < v.size(); ++n)
        EXPECT_NEAR(v[n], ref[n], 1e-6) << "centre " << c[0] << "," << c[1] << " node " << n;
      const double in = std::accumulate(ref.begin(), ref.end(), 0.0);
      EXPECT_NEAR(std::accumulate(v.begin(), v.end(), 0.0), in, 1e-6);
      ++checked;
    }
  EXPECT_EQ(checked, 24);
}

// Consecutive triangles in one cell are summed before they reach the nodes; a mesh whose
// triangles go back and forth between cells gives the same volumes as one at a time.
TEST(SolidVolume, OrderOfTrianglesDoesNotMatter) {
  std::mt19937 rng(5);
  const Grid g{4, 4, 0.0, 0.0, 0.25, 1.0};
  const TriMesh m = jittered_rectangle(0.0, 0.0, 1.0, 1.0, 24, 24, rng);
  std::vector<double> v(g.node_count()), w(g.node_count()), one(g.node_count());
  solid_volume(g, m.x, m.y, m.tri, v);
  std::vector<std::size_t> order(m.tri.size() / 3);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<std::int32_t> shuffled;
  for (std::size_t e : order)
    shuffled.insert(shuffled.end(), m.tri.begin() + 3 * e, m.tri.begin() + 3 * e + 3);
  solid_volume(g, m.x, m.y, shuffled, w);
  std::fill(one.begin(), one.end(), 0.0);
  for (std::size_t e = 0; e < m.tri.size() / 3; ++e) {
    std::vector<double> ve(g.node_count());
    solid_volume(g, m.x, m.y, std::span<const std::int32_t>(m.tri).subspan(3 * e, 3), ve);
    for (std::size_t n = 0; n < ve.size(); ++n) one[n] += ve[n];
  }
  for (std::size_t n = 0; n < v.size(); ++n) {
    EXPECT_NEAR(w[n], v[n], 1e-14) << "node " << n;
    EXPECT_NEAR(one[n], v[n], 1e-14) << "node " << n;
  }
}

// The fast paths (closed form inside one cell, one cut across one line) against the clipping
// of every triangle (strips, then cells), node by node, on random meshes and grids with the
// mesh sticking out of the grid, to round-off.
TEST(SolidVolume, FastPathsAgreeWithClippingEveryTriangle) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Grid g;
    g.nx = 2 + static_cast<std::int64_t>(u(rng) * 12);
    g.ny = 2 + static_cast<std::int64_t>(u(rng) * 12);
    g.a = 0.1 + u(rng);
    g.x0 = -u(rng);
    g.y0 = -u(rng);
    g.thickness = 0.5 + u(rng);
    const double lx = g.a * static_cast<double>(g.nx) * (0.5 + u(rng));
    const double ly = g.a * static_cast<double>(g.ny) * (0.5 + u(rng));
    const double mx0 = g.x0 + g.a * static_cast<double>(g.nx) * (u(rng) - 0.25);
    const double my0 = g.y0 + g.a * static_cast<double>(g.ny) * (u(rng) - 0.25);
    const int n = 4 + static_cast<int>(u(rng) * 60);  // 0.05 to 5 triangles a cell side
    const TriMesh m = jittered_rectangle(mx0, my0, lx, ly, n, n, rng);
    std::vector<double> fast(g.node_count()), ref(g.node_count());
    solid_volume(g, m.x, m.y, m.tri, fast);
    solid_volume_clipped(g, m.x, m.y, m.tri, ref);
    const double cell = g.a * g.a * g.thickness;
    for (std::size_t k = 0; k < fast.size(); ++k) {
      EXPECT_NEAR(fast[k], ref[k], 1e-13 * cell) << "trial " << trial << " node " << k;
      worst = std::max(worst, std::abs(fast[k] - ref[k]) / cell);
    }
  }
  std::printf("max |fast - clipped| / cell volume: %.2e\n", worst);
}

// Vertices exactly on grid lines and corners: a mesh aligned with the grid (each cell
// split into 2 x 2 squares of two triangles, nodes on the lines and at the corners) and the
// same shifted by half a cell; every triangle is then inside one cell though its nodes lie on
// lines (the floor puts them in different cells). Against the clipping and the exact node
// volumes of the covered cells.
// The passes in SIMD lanes run as AVX2 where the CPU has it and as SSE2 elsewhere: the same
// operations in the same order, so the same result bit for bit, also for the last
// triangles and nodes that do not fill four lanes and for triangles in random order (the
// current cell changes inside a group of four).
TEST(SolidVolume, LanesGiveTheSameResultOnEveryCpu) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Grid g{3 + trial % 7, 4 + trial % 5, -u(rng), -u(rng), 0.2 + u(rng), 1.0};
    const int n = 3 + trial * 3;
    TriMesh m = jittered_rectangle(g.x0 - 0.3, g.y0 - 0.2, 1.5 * g.a * static_cast<double>(g.nx),
                                   1.2 * g.a * static_cast<double>(g.ny), n, n + 1, rng);
    m.tri.resize(m.tri.size() - 3 * static_cast<std::size_t>(trial % 4));  // not groups of 4
    if (trial % 2 == 1) {  // random order of the triangles
      std::vector<std::array<std::int32_t, 3>> t(m.tri.size() / 3);
      std::memcpy(t.data(), m.tri.data(), m.tri.size() * sizeof(std::int32_t));
      std::shuffle(t.begin(), t.end(), rng);
      std::memcpy(m.tri.data(), t.data(), m.tri.size() * sizeof(std::int32_t));
    }
    std::vector<double> best(g.node_count()), sse2(g.node_count()), ref(g.node_count());
    SolidVolumeMap(g).compute(m.x, m.y, m.tri, best);
    SolidVolumeMap(g, SolidVolumeMap::Lanes::sse2).compute(m.x, m.y, m.tri, sse2);
    solid_volume_clipped(g, m.x, m.y, m.tri, ref);
    const double cell = g.a * g.a * g.thickness;
    for (std::size_t k = 0; k < best.size(); ++k) {
      EXPECT_EQ(best[k], sse2[k]) << "trial " << trial << " node " << k;
      EXPECT_NEAR(best[k], ref[k], 1e-13 * cell) << "trial " << trial << " node " << k;
    }
  }
}

TEST(SolidVolume, VerticesOnGridLinesAndCorners) {
  const Grid g{4, 3, -0.5, 0.25, 0.5, 1.5};
  for (double shift : {0.0, 0.25}) {
    TriMesh m;
    const int nx = 8, ny = 6;  // two triangle squares per cell side
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.x.push_back(g.x0 + shift + 0.25 * i);
        m.y.push_back(g.y0 + 0.25 * j);
      }
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::int32_t a = i + (nx + 1) * j, b = a + 1, c = a + nx + 1, d = c + 1;
        m.tri.insert(m.tri.end(), {a, b, d, a, d, c});
      }
    std::vector<double> fast(g.node_count()), ref(g.node_count());
    solid_volume(g, m.x, m.y, m.tri, fast);
    solid_volume_clipped(g, m.x, m.y, m.tri, ref);
    for (std::size_t k = 0; k < fast.size(); ++k)
      EXPECT_NEAR(fast[k], ref[k], 1e-15) << "shift " << shift << " node " << k;
    if (shift == 0.0) {  // the mesh covers the grid exactly: the node volumes
      const std::vector<double> vn = node_volumes(g);
      for (std::size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], vn[k], 1e-15) << k;
    }
    const double sum = std::accumulate(fast.begin(), fast.end(), 0.0);
    EXPECT_NEAR(sum, (2.0 - shift) * 1.5 * 1.5, 1e-14) << "shift " << shift;
  }
}

// Triangles wholly outside the grid (in one outside cell, or across outside cells) add
// nothing; one exactly on the grid's edge adds nothing either.
TEST(SolidVolume, TrianglesOutsideTheGridAddNothing) {
  const Grid g{3, 3, 0.0, 0.0, 1.0, 1.0};
  const std::vector<double> x{-0.9, -0.2, -0.5, 3.5, 5.5, 4.0, 0.5, 2.5, 1.0};
  const std::vector<double> y{0.5, 0.6, 1.4, -2.0, -0.5, 7.0, 3.0, 3.0, 4.0};
  const std::vector<std::int32_t> tri{0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<double> v(g.node_count(), 1.0);
  solid_volume(g, x, y, tri, v);
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], 0.0) << "node " << k;
}

// The map keeps its workspace between calls; nothing in it may assume the previous call's
// connectivity. Nodes appended (as node splitting does) and triangles moved onto them give
// what a fresh computation gives, and so does a call with fewer nodes again.
TEST(SolidVolume, WorkspaceSurvivesChangesOfTheMesh) {
  std::mt19937 rng(23);
  const Grid g{5, 5, 0.0, 0.0, 0.2, 1.0};
  TriMesh m = jittered_rectangle(0.05, 0.05, 0.9, 0.9, 12, 12, rng);
  SolidVolumeMap map(g);
  std::vector<double> v(g.node_count()), ref(g.node_count());
  map.compute(m.x, m.y, m.tri, v);
  const TriMesh before = m;
  // Split: every third triangle gets a copy of its first node, moved a little.
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  for (std::size_t e = 0; e < m.tri.size() / 3; e += 3) {
    const auto n = static_cast<std::size_t>(m.tri[3 * e]);
    m.x.push_back(m.x[n] + d(rng));
    m.y.push_back(m.y[n] + d(rng));
    m.tri[3 * e] = static_cast<std::int32_t>(m.x.size() - 1);
  }
  map.compute(m.x, m.y, m.tri, v);
  solid_volume(g, m.x, m.y, m.tri, ref);
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], ref[k]) << "node " << k;
  map.compute(before.x, before.y, before.tri, v);
  solid_volume(g, before.x, before.y, before.tri, ref);
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], ref[k]) << "node " << k;
}

}  // namespace
}  // namespace blast::grid
