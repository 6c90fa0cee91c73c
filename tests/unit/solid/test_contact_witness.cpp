// The witnesses of pairs proven apart (docs/CONTACT.md §3): apart_distance is the distance of
// two disjoint triangles (0 when they touch or overlap), a pair whose vertices each move by
// less than half of it (together less than it) is still rejected by pair_forces, and one moved
// by a little more than it can overlap (so a witness twice too long would be caught); through
// Contact, pairs vibrating and carried by a common translation (the witness's frame follows
// the slots' anchors) give the same bits as a fresh Contact at every call, with fewer pairs
// tested, also across rebuilds by the skin rule (the witnesses are carried).
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/contact/pair_kernel.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;

/// Distance of point (x, y) to segment a -> b.
double point_segment(double x, double y, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay;
  const double s = std::clamp(((x - ax) * ux + (y - ay) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  return std::hypot(x - ax - s * ux, y - ay - s * uy);
}

/// Distance between the boundaries of the two triangles sampled at n points per edge: an
/// upper bound of their distance within (edge length) / n.
double sampled_distance(const double px[6], const double py[6], int n) {
  double d = 1e300;
  for (int side = 0; side < 2; ++side)
    for (int e = 0; e < 3; ++e) {
      const int i = 3 * side + e, j = 3 * side + (e + 1) % 3;
      for (int q = 0; q <= n; ++q) {
        const double s = static_cast<double>(q) / n;
        const double x = px[i] + s * (px[j] - px[i]), y = py[i] + s * (py[j] - py[i]);
        for (int f = 0; f < 3; ++f) {
          const int a = 3 * (1 - side) + f, b = 3 * (1 - side) + (f + 1) % 3;
          d = std::min(d, point_segment(x, y, px[a], py[a], px[b], py[b]));
        }
      }
    }
  return d;
}

/// A counter-clockwise triangle of size about 1 cm about (cx, cy).
void random_triangle(std::mt19937_64& rng, double cx, double cy, double* x, double* y) {
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  do {
    for (int k = 0; k < 3; ++k) x[k] = cx + u(rng), y[k] = cy + u(rng);
  } while (std::abs((x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0])) < 2e-5);
  if ((x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]) < 0) {
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
  }
}

/// Two such triangles, the second's centre within 3 cm of the first's: apart, touching or
/// overlapping.
void random_pair(std::mt19937_64& rng, double px[6], double py[6]) {
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  random_triangle(rng, 0.3, 0.2, px, py);
  const double dy = u(rng), dx = u(rng);
  random_triangle(rng, 0.3 + dx, 0.2 + dy, px + 3, py + 3);
}

bool rejected(const double px[6], const double py[6]) {
  const contact::TriangleGeometry c = contact::triangle_geometry(px, py);
  const contact::TriangleGeometry t = contact::triangle_geometry(px + 3, py + 3);
  contact::PairForces out;
  return !contact::pair_forces(c, t, 1e10, out);
}

TEST(ContactWitness, DistanceOfDisjointTrianglesAndZeroWhenTheyMeet) {
  std::mt19937_64 rng(21);
  int apart = 0, met = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double px[6], py[6];
    random_pair(rng, px, py);
    const double d = contact::apart_distance(px, py);
    if (!rejected(px, py)) {  // overlapping: no witness
      EXPECT_EQ(d, 0.0);
      ++met;
      continue;
    }
    if (d == 0) continue;  // rejected but no margin (touching within round-off)
    ++apart;
    const double sampled = sampled_distance(px, py, 400);
    EXPECT_LE(d, sampled * (1 + 1e-12));
    EXPECT_GE(d, sampled - 0.02 * std::sqrt(2.0) / 400);
  }
  EXPECT_GT(apart, 500);
  EXPECT_GT(met, 100);  // both branches exercised
  // Touching at a common vertex (one node): no distance witness.
  double px[6] = {0, 1, 0, 0, 0, -1}, py[6] = {0, 0, 1, 0, -1, 0};
  EXPECT_EQ(contact::apart_distance(px, py), 0.0);
}

TEST(ContactWitness, VerticesMovedByLessThanTheDistanceKeepThePairRejected) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> unit(-1, 1), turn(0, 2 * M_PI);
  int checked = 0, closed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    double px[6], py[6];
    random_pair(rng, px, py);
    const double d = contact::apart_distance(px, py);
    if (!(d > 0)) continue;
    ++checked;
    // Every vertex moved by just under d / 2, each its own way (the two slots' travels
    // summing to d): still rejected.
    for (int rep = 0; rep < 20; ++rep) {
      double qx[6], qy[6];
      for (int v = 0; v < 6; ++v) {
        const double a = turn(rng), r = 0.4999 * d * std::sqrt(std::abs(unit(rng)));
        qx[v] = px[v] + r * std::cos(a), qy[v] = py[v] + r * std::sin(a);
      }
      ASSERT_TRUE(rejected(qx, qy)) << "trial " << trial << " d " << d;
    }
    // The contactor translated towards the target by 0.999 d along the closest direction:
    // still rejected; by d + 10 % of its size: they overlap (the witness is not too long by
    // more than that).
    double best = 1e300, dx = 0, dy = 0;
    for (int side = 0; side < 2; ++side)
      for (int v = 0; v < 3; ++v)
        for (int e = 0; e < 3; ++e) {
          const int p = 3 * side + v, a = 3 * (1 - side) + e, b = 3 * (1 - side) + (e + 1) % 3;
          const double ux = px[b] - px[a], uy = py[b] - py[a];
          const double s = std::clamp(
              ((px[p] - px[a]) * ux + (py[p] - py[a]) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
          const double wx = px[a] + s * ux - px[p], wy = py[a] + s * uy - py[p];
          if (std::hypot(wx, wy) < best) {
            best = std::hypot(wx, wy);
            const double sign = side == 0 ? 1.0 : -1.0;  // move the contactor (vertices 0..2)
            dx = sign * wx / best, dy = sign * wy / best;
          }
        }
    double qx[6], qy[6];
    std::memcpy(qx, px, sizeof qx);
    std::memcpy(qy, py, sizeof qy);
    for (int v = 0; v < 3; ++v) qx[v] += 0.999 * d * dx, qy[v] += 0.999 * d * dy;
    ASSERT_TRUE(rejected(qx, qy)) << "trial " << trial;
    for (int v = 0; v < 3; ++v) qx[v] = px[v] + (d + 1e-3) * dx, qy[v] = py[v] + (d + 1e-3) * dy;
    closed += rejected(qx, qy) ? 0 : 1;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(closed, checked / 2);  // most pairs pushed 1 mm past their distance overlap
}

/// Squares of 2 x 2 cells in a row, `gap` (m) between them, on a grid 30 cm from the origin.
mesh::Mesh row_of_pieces(int pieces, double gap) {
  const double a = 0.01;
  mesh::Mesh m;
  for (int i = 0; i < pieces; ++i) {
    const mesh::Mesh p = mesh::structured_rectangle(0.3 + i * (a + gap), 0.2, a, a, 2, 2);
    const auto offset = static_cast<std::int32_t>(m.nodes());
    for (std::size_t n = 0; n < p.nodes(); ++n) m.add_node(p.x[n], p.y[n]);
    for (const std::int32_t k : p.tri) m.tri.push_back(k + offset);
  }
  return m;
}

/// What a kept Contact did over the calls of vibrating_pieces.
struct Calls {
  std::size_t tested = 0, fresh_tested = 0, touching = 0, rebuilds = 0;
  std::size_t tested_at_rebuild = 0, fresh_at_rebuild = 0;  ///< at the calls that rebuilt
  std::size_t rejected = 0, searches = 0;  ///< kept: tested less in contact; witness searches
};

/// Pieces `gap` apart (20 µm by default) vibrating by 2 µm and carried by `carry` along x
/// over 400 calls, the odd ones closing on the even ones by 30 µm (they meet near the end),
/// through one Contact of the given skin and a fresh one at every call: the same pairs in
/// contact, the same forces and energy to the round-off of another order (asserted at every
/// call).
Calls vibrating_pieces(double skin, double carry, double gap = 2e-5) {
  mesh::Mesh m = row_of_pieces(12, gap);
  const std::size_t nn = m.nodes(), nt = m.triangles();
  const std::vector<std::uint8_t> active(nt, 1);
  const std::vector<double> x0 = m.x, y0 = m.y;
  std::vector<double> vx(nn, 0.0), vy(nn, 0.0), fx(nn), fy(nn), gx(nn), gy(nn);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> phase(0, 2 * M_PI);
  std::vector<double> ph(nn);
  for (double& p : ph) p = phase(rng);
  const contact::Parameters params{.penalty = 1e11, .skin = skin, .count_first_overlap = true};
  contact::Contact kept(params);
  Calls out;
  for (int call = 0; call < 400; ++call) {
    const double t = call / 400.0;
    for (std::size_t n = 0; n < nn; ++n) {
      const bool odd = (n / 9) % 2 == 1;  // 9 nodes a piece
      m.x[n] = x0[n] + carry * t + 2e-6 * std::sin(0.7 * call + ph[n]) - (odd ? 3e-5 * t : 0.0);
      m.y[n] = y0[n] + 2e-6 * std::cos(0.9 * call + ph[n]);
    }
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    std::fill(gx.begin(), gx.end(), 0.0);
    std::fill(gy.begin(), gy.end(), 0.0);
    const std::size_t rebuilds = kept.statistics().rebuilds;
    kept.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, fx, fy);
    contact::Contact fresh(params);
    fresh.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, gx, gy);
    EXPECT_EQ(kept.statistics().in_contact, fresh.statistics().in_contact) << "call " << call;
    EXPECT_NEAR(kept.energy(), fresh.energy(), 1e-12 * fresh.energy()) << "call " << call;
    double scale = 0;
    for (std::size_t n = 0; n < nn; ++n) scale = std::max({scale, std::abs(gx[n]), std::abs(gy[n])});
    for (std::size_t n = 0; n < nn; ++n) {
      EXPECT_NEAR(fx[n], gx[n], 1e-12 * scale) << "call " << call << " node " << n;
      EXPECT_NEAR(fy[n], gy[n], 1e-12 * scale) << "call " << call << " node " << n;
    }
    if (call > 0 && kept.statistics().rebuilds > rebuilds) {
      out.tested_at_rebuild += kept.statistics().tested;
      out.fresh_at_rebuild += fresh.statistics().tested;
    }
    out.tested += kept.statistics().tested;
    out.rejected += kept.statistics().tested - kept.statistics().in_contact;
    out.searches += kept.statistics().witness_searches;
    out.fresh_tested += fresh.statistics().tested;
    out.touching += kept.statistics().in_contact;
  }
  out.rebuilds = kept.statistics().rebuilds;
  std::printf("skin %g m, carried %g m, gap %g m: narrow-phase tests %zu kept, %zu fresh (at "
              "the %zu rebuilds: %zu kept, %zu fresh); %zu pairs in contact; %zu rejections, "
              "%zu witness searches\n",
              skin, carry, gap, out.tested, out.fresh_tested, out.rebuilds,
              out.tested_at_rebuild, out.fresh_at_rebuild, out.touching, out.rejected,
              out.searches);
  return out;
}

TEST(ContactWitness, VibratingTranslatedPiecesGiveTheForcesOfAFreshContact) {
  const Calls c = vibrating_pieces(4e-3, 1e-3);
  EXPECT_EQ(c.rebuilds, 1u);                 // one list, its witnesses kept throughout
  EXPECT_GT(c.touching, 100u);               // the pieces met
  EXPECT_LT(c.tested, c.fresh_tested / 3);   // and the witnesses skipped most tests before that
}

TEST(ContactWitness, PairsAHairApartStopLookingForWitnessesThatDoNotLast) {
  // Gaps of 1 µm against a vibration of 2 µm: a witness (0.9 of the distance) rarely outlasts
  // the next call, so a pair whose witness lasted kWitnessShort calls or fewer waits
  // kWitnessRetry rejections before it looks again (docs/CONTACT.md §3). Looking at every
  // rejection would search about as often as pairs are rejected. The forces stay a fresh
  // Contact's at every call (vibrating_pieces).
  const Calls c = vibrating_pieces(4e-3, 1e-3, 1e-6);
  EXPECT_GT(c.rejected, 2000u);
  EXPECT_GT(c.searches, 0u);
  EXPECT_LT(c.searches, c.rejected / 3);
}

TEST(ContactWitness, WitnessesOutliveARebuildByTheSkinRule) {
  // A skin of 0.4 mm against a carry of 2 mm: a rebuild every 0.2 mm. The slots' nodes stay
  // the same, so the rebuilt list keeps the pairs' witnesses and the slots' travels
  // (docs/CONTACT.md §3): at a rebuild the kept Contact tests fewer pairs than a fresh one (it
  // tested as many when a rebuild dropped them), and the forces are still a fresh Contact's.
  const Calls c = vibrating_pieces(4e-4, 2e-3);
  EXPECT_GE(c.rebuilds, 8u);
  EXPECT_GT(c.touching, 100u);
  EXPECT_LT(c.tested_at_rebuild, c.fresh_at_rebuild / 3);
  EXPECT_LT(c.tested, c.fresh_tested / 3);
}

}  // namespace
