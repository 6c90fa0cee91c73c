// The candidate list updated in place after split passes (docs/CONTACT.md §3): pieces of
// 4 x 4 cells pressed together, split passes emulated as fracture makes them (a node copied,
// the triangles on one side of it re-pointed to the copy, the triangles with a free edge
// taking part, both nodes flagged for vertex pairs), then the nodes moved within the skin:
// the kept list (updated, never rebuilt) gives the energy and forces of a list built on the
// spot, to round-off (the same pairs in contact, in another order; the candidates differ:
// the kept list's boxes are grown about the positions of its build).
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/contact/contact_load.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;

/// Pieces of 4 x 4 cells (side 2 cm) on a lattice of pitch 0.99 of a piece (neighbours
/// overlap by up to 1 %), turned by up to ±1°.
mesh::Mesh pieces(int side) {
  const double a = 0.02;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  mesh::Mesh m;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const mesh::Mesh p = mesh::structured_rectangle(-a / 2, -a / 2, a, a, 4, 4);
      const double cx = (i + 0.5) * 0.99 * a, cy = (j + 0.5) * 0.99 * a;
      const double t = M_PI / 180 * u(rng), c = std::cos(t), s = std::sin(t);
      const auto offset = static_cast<std::int32_t>(m.nodes());
      for (std::size_t n = 0; n < p.nodes(); ++n)
        m.add_node(cx + c * p.x[n] - s * p.y[n], cy + s * p.x[n] + c * p.y[n]);
      for (const std::int32_t k : p.tri) m.tri.push_back(k + offset);
    }
  return m;
}

/// A split of node v: a copy at its position, the triangles of v whose centroid lies above
/// it re-pointed to the copy; both flagged.
void split(mesh::Mesh& m, std::int32_t v, std::vector<std::uint8_t>& flags) {
  const auto uv = static_cast<std::size_t>(v);
  const std::int32_t copy = m.add_node(m.x[uv], m.y[uv]);
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    double cy = 0;
    int at = -1;
    for (int k = 0; k < 3; ++k) {
      const std::int32_t n = m.tri[3 * e + static_cast<std::size_t>(k)];
      cy += m.y[static_cast<std::size_t>(n)] / 3;
      if (n == v) at = k;
    }
    if (at >= 0 && cy > m.y[uv]) m.tri[3 * e + static_cast<std::size_t>(at)] = copy;
  }
  flags.resize(m.nodes(), 0);
  flags[uv] = flags[static_cast<std::size_t>(copy)] = 1;
}

TEST(ContactUpdate, UpdatedListGivesTheForcesOfAFreshOne) {
  mesh::Mesh m = pieces(12);
  std::vector<std::uint8_t> flags(m.nodes(), 0);
  contact::Contact kept({.penalty = 1e10, .skin = 2e-3, .count_first_overlap = true});
  {  // the first build, on the unsplit pieces
    const std::vector<std::uint8_t> active = contact::triangles_with_free_edge(m);
    const std::vector<double> v(m.nodes(), 0.0);
    std::vector<double> fx(m.nodes(), 0.0), fy(m.nodes(), 0.0);
    kept.set_vertex_pair_nodes(flags);
    kept.add_forces(m.tri, active, m.x, m.y, v, v, 1.0, fx, fy);
  }
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_force = 0, worst_energy = 0;
  std::size_t in_contact = 0;
  for (int pass = 0; pass < 6; ++pass) {
    // 1. A split pass: 4 nodes of the original mesh copied (interior ones too; few enough
    //    that the appended slots stay below the update's bound, docs/CONTACT.md §3).
    const std::size_t original = 25 * 144;
    for (int k = 0; k < 4; ++k)
      split(m, static_cast<std::int32_t>(rng() % original), flags);
    kept.set_vertex_pair_nodes(flags);
    kept.invalidate();
    const std::vector<std::uint8_t> active = contact::triangles_with_free_edge(m);
    // 2. Nodes moved by up to 0.2 mm (below skin/2 = 1 mm since the first build).
    for (std::size_t n = 0; n < m.nodes(); ++n) m.x[n] += 3e-5 * u(rng), m.y[n] += 3e-5 * u(rng);
    const std::vector<double> v(m.nodes(), 0.0);
    std::vector<double> fx(m.nodes(), 0.0), fy(m.nodes(), 0.0), gx = fx, gy = fy;
    kept.add_forces(m.tri, active, m.x, m.y, v, v, 1.0, fx, fy);
    contact::Contact fresh({.penalty = 1e10, .skin = 2e-3, .count_first_overlap = true});
    fresh.set_vertex_pair_nodes(flags);
    fresh.add_forces(m.tri, active, m.x, m.y, v, v, 1.0, gx, gy);
    EXPECT_EQ(kept.statistics().in_contact, fresh.statistics().in_contact) << "pass " << pass;
    double scale = 0;
    for (std::size_t n = 0; n < m.nodes(); ++n) scale = std::max(scale, std::hypot(gx[n], gy[n]));
    for (std::size_t n = 0; n < m.nodes(); ++n)
      worst_force = std::max(worst_force, std::hypot(fx[n] - gx[n], fy[n] - gy[n]) / scale);
    worst_energy = std::max(worst_energy, std::abs(kept.energy() - fresh.energy()) / fresh.energy());
    in_contact += kept.statistics().in_contact;
  }
  std::printf("updated list against fresh: worst force difference %.3e of the largest, energy "
              "%.3e, %zu pairs in contact over the passes\n",
              worst_force, worst_energy, in_contact);
  EXPECT_EQ(kept.statistics().rebuilds, 1u) << "the list was rebuilt: the update did not run";
  EXPECT_EQ(kept.statistics().updates, 6u);
  EXPECT_GT(in_contact, 6u * 2000u);
  EXPECT_LT(worst_force, 1e-12);
  EXPECT_LT(worst_energy, 1e-12);
}

/// Max |a - b| over the nodes, relative to max |b|.
double worst_difference(const std::vector<double>& ax, const std::vector<double>& ay,
                        const std::vector<double>& bx, const std::vector<double>& by) {
  double scale = 0, worst = 0;
  for (std::size_t n = 0; n < bx.size(); ++n) scale = std::max(scale, std::hypot(bx[n], by[n]));
  for (std::size_t n = 0; n < bx.size(); ++n)
    worst = std::max(worst, std::hypot(ax[n] - bx[n], ay[n] - by[n]));
  return worst / scale;
}

// After a split pass at the positions of the last evaluation the forces are moved with the
// re-pointed corners (Contact::repoint_after_split, docs/CONTACT.md §13): against a twin that
// evaluates everything again after each pass, the forces, energy, friction power and the
// first-seen energies (the same bits: the same kernel on the same coordinates) agree, and so do
// the evaluations of the steps after. The pieces are pressed beyond their first-seen overlap
// and slide (friction on), as in a run.
TEST(ContactUpdate, RepointedForcesAreThoseOfAWholeEvaluation) {
  mesh::Mesh m = pieces(12);
  std::vector<std::uint8_t> flags(m.nodes(), 0);
  const contact::Parameters params{.penalty = 1e10, .friction = 0.5, .skin = 2e-3};
  contact::Contact kept(params), twin(params);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> vx(m.nodes()), vy(m.nodes());
  for (std::size_t n = 0; n < m.nodes(); ++n) vx[n] = 0.5 * u(rng), vy[n] = 0.5 * u(rng);
  std::vector<std::size_t> piece(m.nodes());  // each node's piece (25 nodes a piece)
  for (std::size_t n = 0; n < m.nodes(); ++n) piece[n] = n / 25;
  std::vector<double> fx, fy, gx, gy;
  const auto evaluate = [&] {  // both, from zero
    const std::vector<std::uint8_t> active = contact::triangles_with_free_edge(m);
    fx.assign(m.nodes(), 0.0), fy = fx, gx = fx, gy = fx;
    kept.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, fx, fy);
    twin.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, gx, gy);
  };
  kept.set_vertex_pair_nodes(flags);
  twin.set_vertex_pair_nodes(flags);
  evaluate();  // first seen: the lattice's overlaps are not energy
  double worst_split = 0, worst_after = 0, worst_energy = 0, worst_power = 0;
  std::size_t repointed = 0;
  for (int pass = 0; pass < 6; ++pass) {
    // The pieces moved rigidly towards the centre by 1e-4 of their distance from it (the
    // neighbours by 2 um more into each other), then evaluated.
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      const double cx = (static_cast<double>(piece[n] % 12) + 0.5) * 0.99 * 0.02;
      const double cy = (static_cast<double>(piece[n] / 12) + 0.5) * 0.99 * 0.02;
      m.x[n] -= 1e-4 * (cx - 0.119), m.y[n] -= 1e-4 * (cy - 0.119);
    }
    evaluate();
    ASSERT_GT(kept.energy(), 0.0);
    // A split pass: 4 nodes copied with their velocity.
    for (int k = 0; k < 4; ++k) {
      const auto v = static_cast<std::int32_t>(rng() % (25 * 144));
      split(m, v, flags);
      piece.push_back(piece[static_cast<std::size_t>(v)]);
      vx.push_back(vx[static_cast<std::size_t>(v)]);
      vy.push_back(vy[static_cast<std::size_t>(v)]);
    }
    kept.set_vertex_pair_nodes(flags);
    twin.set_vertex_pair_nodes(flags);
    kept.invalidate();
    twin.invalidate();
    const std::vector<std::uint8_t> active = contact::triangles_with_free_edge(m);
    fx.resize(m.nodes(), 0.0), fy.resize(m.nodes(), 0.0);
    ASSERT_TRUE(kept.repoint_after_split(m.tri, active, m.x, m.y, vx, vy, 1.0, fx, fy));
    ++repointed;
    gx.assign(m.nodes(), 0.0), gy = gx;
    twin.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, gx, gy);
    worst_split = std::max(worst_split, worst_difference(fx, fy, gx, gy));
    worst_energy = std::max(worst_energy, std::abs(kept.energy() - twin.energy()) / twin.energy());
    worst_power = std::max(worst_power, std::abs(kept.statistics().friction_power -
                                                 twin.statistics().friction_power) /
                                            std::abs(twin.statistics().friction_power));
    EXPECT_EQ(kept.statistics().candidates, twin.statistics().candidates);
    const auto e0 = kept.first_seen_energy(), t0 = twin.first_seen_energy();
    ASSERT_EQ(e0.size(), t0.size());
    EXPECT_TRUE(std::equal(e0.begin(), e0.end(), t0.begin())) << "pass " << pass;
    // The step after: both evaluate.
    for (std::size_t n = 0; n < m.nodes(); ++n) m.x[n] += 1e-7 * vx[n], m.y[n] += 1e-7 * vy[n];
    evaluate();
    EXPECT_EQ(kept.statistics().in_contact, twin.statistics().in_contact) << "pass " << pass;
    worst_after = std::max(worst_after, worst_difference(fx, fy, gx, gy));
  }
  std::printf("repointed against evaluated again: forces %.3e at the split passes and %.3e the "
              "step after (of the largest), energy %.3e, friction power %.3e\n",
              worst_split, worst_after, worst_energy, worst_power);
  EXPECT_EQ(repointed, 6u);
  EXPECT_EQ(kept.statistics().updates, 6u);
  EXPECT_LT(worst_split, 1e-12);
  EXPECT_LT(worst_after, 1e-12);
  EXPECT_LT(worst_energy, 1e-12);
  EXPECT_LT(worst_power, 1e-12);
}

// Where the shortcut does not hold, it changes nothing and says so: walls (they push each
// copy of a node on its own), a node moved since the last evaluation, no evaluation yet.
TEST(ContactUpdate, RepointRefusesWhatItCannotKeep) {
  mesh::Mesh m = pieces(3);
  std::vector<std::uint8_t> flags(m.nodes(), 0);
  const contact::Parameters params{.penalty = 1e10, .skin = 2e-3};
  const std::vector<double> v0(m.nodes(), 0.0);
  contact::Contact fresh(params);
  std::vector<double> fx(m.nodes() + 1, 0.0), fy = fx, v(m.nodes() + 1, 0.0);
  std::vector<std::uint8_t> active = contact::triangles_with_free_edge(m);
  mesh::Mesh s = m;
  split(s, 7, flags);
  const std::vector<std::uint8_t> split_active = contact::triangles_with_free_edge(s);
  EXPECT_FALSE(fresh.repoint_after_split(s.tri, split_active, s.x, s.y, v, v, 1.0, fx, fy));
  contact::Contact walled(params, {contact::Wall{0, -1, 0, 1}});
  std::vector<double> f0(m.nodes(), 0.0), g0 = f0;
  walled.add_forces(m.tri, active, m.x, m.y, v0, v0, 1.0, f0, g0);
  EXPECT_FALSE(walled.repoint_after_split(s.tri, split_active, s.x, s.y, v, v, 1.0, fx, fy));
  contact::Contact moved(params);
  moved.add_forces(m.tri, active, m.x, m.y, v0, v0, 1.0, f0, g0);
  s.x[3] += 1e-9;
  EXPECT_FALSE(moved.repoint_after_split(s.tri, split_active, s.x, s.y, v, v, 1.0, fx, fy));
  EXPECT_EQ(moved.statistics().updates, 0u) << "a refusal changed the list";
  s.x[3] -= 1e-9;
  s.x[3] = m.x[3];
  EXPECT_TRUE(moved.repoint_after_split(s.tri, split_active, s.x, s.y, v, v, 1.0, fx, fy));
}

}  // namespace
