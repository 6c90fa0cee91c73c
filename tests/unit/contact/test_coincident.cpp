// Contact across a freshly split crack (docs/CONTACT.md §2, "Coincident edges and vertices"):
// after node splitting the triangles on the two sides of a cut edge no longer share a node
// index, but their edges and vertices coincide exactly in space. The true overlap is zero,
// so the contact energy and every force must be zero (to round-off), also with the copies
// moved by round-off (1e-15..1e-12 of the size); a genuine small overlap must still give
// the reference force.
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/contact/pair_kernel.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include "reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace blast::solid::contact {
namespace {

using test::Polygon;

constexpr double kPenalty = 2.8e11, kThickness = 1.0;  // Example 2: p = 10 E, th = 1 m

TriangleGeometry geometry(const Polygon& p) {
  double x[3], y[3];
  for (int k = 0; k < 3; ++k) x[k] = p[k][0], y[k] = p[k][1];
  return triangle_geometry(x, y);
}

double area_of(const Polygon& p) {
  return 0.5 *
         ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]));
}

/// Energy and largest nodal force of the pair, 0 when pair_forces finds no overlap.
std::pair<double, double> pair_figures(const Polygon& c, const Polygon& t) {
  PairForces f;
  if (!pair_forces(geometry(c), geometry(t), kPenalty * kThickness, f)) return {0.0, 0.0};
  double fmax = 0;
  for (int i = 0; i < 6; ++i) fmax = std::max(fmax, std::hypot(f.fx[i], f.fy[i]));
  return {std::abs(f.energy), fmax};
}

/// p moved by a rotation `ang` about (ox, oy) and a translation (tx, ty).
std::array<double, 2> moved(std::array<double, 2> p, double ox, double oy, double ang, double tx,
                            double ty) {
  const double cs = std::cos(ang), sn = std::sin(ang), dx = p[0] - ox, dy = p[1] - oy;
  return {ox + cs * dx - sn * dy + tx, oy + sn * dx + cs * dy + ty};
}

TEST(ContactCoincident, TrianglesSharingAnEdgeGeometricallyDoNotInteract) {
  // c = (P, Q, R) and t = (Q, P, S) on the two sides of the cut edge PQ, with distinct
  // nodes (as after a split); both orders (c, t) and (t, c); t's copies of P and Q moved
  // by a rotation and a translation of eps (relative) as round-off would.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_e = 0, worst_f = 0;
  int cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double h = 7e-3 * (1 + 0.5 * u(rng));  // Example 2's element size
    const double ox = 3.0 * u(rng), oy = 2.0 * u(rng);
    const double ang0 = 3.2 * u(rng), len = h * (1 + 0.3 * u(rng));
    const std::array<double, 2> P = {ox, oy},
                                Q = {ox + len * std::cos(ang0), oy + len * std::sin(ang0)};
    const double nx = -std::sin(ang0), ny = std::cos(ang0);  // left of P -> Q
    const double sr = 0.2 + 0.8 * (0.5 + 0.5 * u(rng)), ss = 0.2 + 0.8 * (0.5 + 0.5 * u(rng));
    const double ar = 0.5 + 0.7 * u(rng), as = 0.5 + 0.7 * u(rng);
    const std::array<double, 2> R = {P[0] + ar * (Q[0] - P[0]) + sr * len * nx,
                                     P[1] + ar * (Q[1] - P[1]) + sr * len * ny};
    const std::array<double, 2> S = {P[0] + as * (Q[0] - P[0]) - ss * len * nx,
                                     P[1] + as * (Q[1] - P[1]) - ss * len * ny};
    const Polygon c = {P, Q, R};
    const double scale = kPenalty * kThickness * area_of(c);  // p th A, J
    for (const double eps : {0.0, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12}) {
      const double ang = eps * u(rng), tx = eps * h * u(rng), ty = eps * h * u(rng);
      const double mx = 0.5 * (P[0] + Q[0]), my = 0.5 * (P[1] + Q[1]);
      // Moved away from c (never into it by more than eps h): the true overlap is O(eps² A).
      const Polygon t = {moved(Q, mx, my, ang, tx, ty), moved(P, mx, my, ang, tx, ty), S};
      for (int order = 0; order < 2; ++order) {
        const auto [e, f] = order == 0 ? pair_figures(c, t) : pair_figures(t, c);
        worst_e = std::max(worst_e, e / scale);
        worst_f = std::max(worst_f, f * h / scale);
        ++cases;
        EXPECT_LT(e, 1e-9 * scale) << "trial " << trial << " eps " << eps << " order " << order;
        EXPECT_LT(f * h, 1e-9 * scale) << "trial " << trial << " eps " << eps;
      }
    }
  }
  std::printf("%d shared-edge pairs: worst energy / (p th A) %.3e, force h / (p th A) %.3e\n",
              cases, worst_e, worst_f);
}

TEST(ContactCoincident, GenuineOverlapAcrossTheCutStillGivesTheReference) {
  // The same pairs with t pushed into c by d = 1e-3 .. 1e-1 of the size: the force and the
  // energy of the area-clipping reference (near the origin: the reference works in absolute
  // coordinates, and at 1 m its round-off is 3e-5 of an energy that scales with d²).
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double h = 7e-3, len = h * (1 + 0.3 * u(rng)), ang0 = 3.2 * u(rng);
    const std::array<double, 2> P = {0.01 * u(rng), 0.01 * u(rng)},
                                Q = {P[0] + len * std::cos(ang0), P[1] + len * std::sin(ang0)};
    const double nx = -std::sin(ang0), ny = std::cos(ang0);
    const std::array<double, 2> R = {P[0] + 0.5 * (Q[0] - P[0]) + 0.8 * len * nx,
                                     P[1] + 0.5 * (Q[1] - P[1]) + 0.8 * len * ny};
    const double as = 0.5 + 0.4 * u(rng);
    const std::array<double, 2> S = {P[0] + as * (Q[0] - P[0]) - 0.7 * len * nx,
                                     P[1] + as * (Q[1] - P[1]) - 0.7 * len * ny};
    const double d = h * std::pow(10.0, -3 + 2 * (0.5 + 0.5 * u(rng)));
    const double ang = 0.01 * u(rng), mx = 0.5 * (P[0] + Q[0]), my = 0.5 * (P[1] + Q[1]);
    const Polygon c = {P, Q, R};
    Polygon t = {moved(Q, mx, my, ang, d * nx, d * ny), moved(P, mx, my, ang, d * nx, d * ny),
                 moved(S, mx, my, ang, d * nx, d * ny)};
    const test::Reference r = test::reference(c, t, kPenalty * kThickness);
    PairForces f;
    ASSERT_TRUE(pair_forces(geometry(c), geometry(t), kPenalty * kThickness, f)) << trial;
    const double fs = std::hypot(r.fx, r.fy);
    worst = std::max(
        {worst, std::abs(f.energy - r.energy) / r.energy,
         std::hypot(f.fx[0] + f.fx[1] + f.fx[2] - r.fx, f.fy[0] + f.fy[1] + f.fy[2] - r.fy) / fs});
  }
  std::printf("200 overlapping pairs across a cut: worst relative difference %.3e\n", worst);
  EXPECT_LT(worst, 1e-9);
}

/// A structured mesh patch, interior nodes jittered by `jitter` of the cell size.
mesh::Mesh jittered_patch(int n, double h, double jitter, std::uint64_t seed) {
  mesh::Mesh m = mesh::structured_rectangle(0.37, -1.21, n * h, n * h, n, n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t k = 0; k < m.nodes(); ++k) {
    const double i = (m.x[k] - 0.37) / h, j = (m.y[k] + 1.21) / h;
    if (std::min(i, j) < 0.5 || std::max(i, j) > n - 0.5) continue;
    m.x[k] += jitter * h * u(rng);
    m.y[k] += jitter * h * u(rng);
  }
  return m;
}

/// Splits the mesh along the edges `cut` (node pairs) as the fracture module does: every
/// node's fan falls into groups joined by uncut edges; each group but the first gets a copy
/// of the node at the same position. Returns the number of new nodes.
std::size_t split_along(mesh::Mesh& m, const std::set<std::pair<int, int>>& cut) {
  const std::size_t nn = m.nodes();
  std::vector<std::vector<int>> fan(nn);
  for (std::size_t e = 0; e < m.triangles(); ++e)
    for (int k = 0; k < 3; ++k) fan[static_cast<std::size_t>(m.tri[3 * e + k])].push_back(int(e));
  auto is_cut = [&](int a, int b) { return cut.count({std::min(a, b), std::max(a, b)}) > 0; };
  std::size_t added = 0;
  for (std::size_t n = 0; n < nn; ++n) {
    const auto& f = fan[n];
    std::vector<int> root(f.size());
    std::iota(root.begin(), root.end(), 0);
    std::function<int(int)> find = [&](int i) {
      return root[i] == i ? i : root[i] = find(root[i]);
    };
    for (std::size_t i = 0; i < f.size(); ++i)
      for (std::size_t j = i + 1; j < f.size(); ++j)
        for (int a = 0; a < 3; ++a) {
          const int o = m.tri[3 * f[i] + a];
          if (o == int(n) || is_cut(int(n), o)) continue;
          for (int b = 0; b < 3; ++b)
            if (m.tri[3 * f[j] + b] == o) root[find(int(i))] = find(int(j));
        }
    std::vector<int> copy_of(f.size(), -1);
    const int first = find(0);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const int r = find(int(i));
      if (r == first) continue;
      if (copy_of[r] < 0) copy_of[r] = m.add_node(m.x[n], m.y[n]), ++added;
      for (int k = 0; k < 3; ++k)
        if (m.tri[3 * f[i] + k] == int(n)) m.tri[3 * f[i] + k] = copy_of[r];
    }
  }
  return added;
}

struct Figures {
  double energy = 0, fmax = 0;
  std::size_t in_contact = 0;
};

/// Contact::add_forces over all triangles of the mesh (all taking part: stricter than the
/// free-edge mask), at positions (x, y).
Figures contact_figures(const mesh::Mesh& m, const std::vector<double>& x,
                        const std::vector<double>& y) {
  Contact c(Parameters{.penalty = kPenalty});
  const std::vector<std::uint8_t> active(m.triangles(), 1);
  const std::vector<double> v(x.size(), 0.0);
  std::vector<double> fx(x.size(), 0.0), fy(x.size(), 0.0);
  c.add_forces(m.tri, active, x, y, v, v, kThickness, fx, fy);
  Figures r;
  r.energy = c.energy();
  r.in_contact = c.statistics().in_contact;
  for (std::size_t k = 0; k < x.size(); ++k) r.fmax = std::max(r.fmax, std::hypot(fx[k], fy[k]));
  return r;
}

/// Node index of grid point (i, j) in the unjittered patch (by nearest reference position).
int grid_node(const mesh::Mesh& ref, int i, int j, double h) {
  for (std::size_t k = 0; k < ref.nodes(); ++k)
    if (std::abs(ref.x[k] - 0.37 - i * h) < 1e-6 * h &&
        std::abs(ref.y[k] + 1.21 - j * h) < 1e-6 * h)
      return int(k);
  return -1;
}

/// The cut edges of a path of grid points.
void add_path(std::set<std::pair<int, int>>& cut, const mesh::Mesh& ref, double h,
              const std::vector<std::array<int, 2>>& path) {
  for (std::size_t q = 0; q + 1 < path.size(); ++q) {
    const int a = grid_node(ref, path[q][0], path[q][1], h);
    const int b = grid_node(ref, path[q + 1][0], path[q + 1][1], h);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    cut.insert({std::min(a, b), std::max(a, b)});
  }
}

TEST(ContactCoincident, SplitMeshesHaveNoContactEnergyOrForce) {
  // Structured patches (jittered), split along: a straight line through the body, a bent
  // path to the boundary (its corner node split in two), a T (the centre node split into
  // three copies touching at one point), and a star (four). All triangles take part.
  const int n = 8;
  const double h = 7e-3;
  const mesh::Mesh ref = mesh::structured_rectangle(0.37, -1.21, n * h, n * h, n, n);
  std::vector<std::vector<std::vector<std::array<int, 2>>>> crack_sets = {
      {{{0, 4}, {1, 4}, {2, 4}, {3, 4}, {4, 4}, {5, 4}, {6, 4}, {7, 4}, {8, 4}}},
      {{{0, 4}, {1, 4}, {2, 4}, {3, 4}, {4, 4}, {4, 5}, {4, 6}, {4, 7}, {4, 8}}},
      {{{0, 4}, {1, 4}, {2, 4}, {3, 4}, {4, 4}, {5, 4}, {6, 4}, {7, 4}, {8, 4}},
       {{4, 4}, {4, 5}, {4, 6}, {4, 7}, {4, 8}}},
      {{{0, 4}, {1, 4}, {2, 4}, {3, 4}, {4, 4}, {5, 4}, {6, 4}, {7, 4}, {8, 4}},
       {{4, 0}, {4, 1}, {4, 2}, {4, 3}, {4, 4}, {4, 5}, {4, 6}, {4, 7}, {4, 8}}}};
  double worst_e = 0, worst_f = 0;
  for (std::size_t s = 0; s < crack_sets.size(); ++s)
    for (const double jitter : {0.0, 0.15, 0.3})
      for (const double eps : {0.0, 1e-15, 1e-13, 1e-12})
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
          mesh::Mesh m = jittered_patch(n, h, jitter, seed);
          std::set<std::pair<int, int>> cut;
          for (const auto& path : crack_sets[s]) add_path(cut, ref, h, path);
          const std::size_t before = m.nodes();
          const std::size_t added = split_along(m, cut);
          ASSERT_GT(added, 0u);
          // Deformed a little (a uniform strain and a rotation keep the mesh valid) and the
          // copies moved by round-off eps h.
          std::mt19937_64 rng(seed + 100);
          std::uniform_real_distribution<double> u(-1, 1);
          std::vector<double> x(m.nodes()), y(m.nodes());
          const double a = 0.01 * u(rng), b = 0.01 * u(rng), c = 0.01 * u(rng), d = 0.01 * u(rng);
          for (std::size_t k = 0; k < m.nodes(); ++k) {
            x[k] = m.x[k] + a * m.x[k] + b * m.y[k];
            y[k] = m.y[k] + c * m.x[k] + d * m.y[k];
            if (k >= before) x[k] += eps * h * u(rng), y[k] += eps * h * u(rng);
          }
          const Figures f = contact_figures(m, x, y);
          const double scale = kPenalty * kThickness * 0.5 * h * h;  // p th A
          worst_e = std::max(worst_e, f.energy / scale);
          worst_f = std::max(worst_f, f.fmax * h / scale);
          EXPECT_LT(f.energy, 1e-9 * scale) << "crack " << s << " jitter " << jitter << " eps "
                                            << eps << " seed " << seed << " pairs " << f.in_contact;
          EXPECT_LT(f.fmax * h, 1e-9 * scale)
              << "crack " << s << " jitter " << jitter << " eps " << eps << " seed " << seed;
        }
  std::printf("split patches: worst energy / (p th A) %.3e, force h / (p th A) %.3e\n", worst_e,
              worst_f);
}

}  // namespace
}  // namespace blast::solid::contact
