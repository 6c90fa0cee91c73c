// The broad phase finds exactly the pairs brute force finds; pairs sharing a node are
// excluded; the Verlet skin rule rebuilds exactly when it must, and a stale list gives the
// same forces as a fresh one.
#include "solid_solver/contact/contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

namespace blast::solid::contact {
namespace {

/// Random triangles of sizes from 0.2 to 1 (times `size`) in a square of side 30 size; one
/// in five reuses a node of an earlier triangle (a mesh-like neighbour).
struct Cloud {
  std::vector<double> x, y, vx, vy;
  std::vector<std::int32_t> tri;
  std::vector<std::uint8_t> active;
  std::size_t triangles() const { return active.size(); }
};

Cloud random_cloud(std::size_t n, double size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud c;
  const double side = 30 * size;
  for (std::size_t e = 0; e < n; ++e) {
    const double h = size * (0.2 + 0.8 * u(rng) * u(rng));
    double cx = side * u(rng), cy = side * u(rng);
    std::int32_t shared = -1;
    if (e > 0 && u(rng) < 0.2) {
      shared = c.tri[3 * static_cast<std::size_t>(u(rng) * static_cast<double>(e))];
      cx = c.x[static_cast<std::size_t>(shared)];
      cy = c.y[static_cast<std::size_t>(shared)];
    }
    std::int32_t ids[3];
    for (int k = 0; k < 3; ++k) {
      if (k == 0 && shared >= 0) {
        ids[k] = shared;
        continue;
      }
      const double a = 2 * M_PI * (k + u(rng) * 0.5) / 3;
      ids[k] = static_cast<std::int32_t>(c.x.size());
      c.x.push_back(cx + h * std::cos(a));
      c.y.push_back(cy + h * std::sin(a));
    }
    auto X = [&](int k) { return c.x[static_cast<std::size_t>(ids[k])]; };
    auto Y = [&](int k) { return c.y[static_cast<std::size_t>(ids[k])]; };
    const double a2 = (X(1) - X(0)) * (Y(2) - Y(0)) - (X(2) - X(0)) * (Y(1) - Y(0));
    if (a2 < 0) std::swap(ids[1], ids[2]);
    c.tri.insert(c.tri.end(), ids, ids + 3);
    c.active.push_back(1);
  }
  c.vx.assign(c.x.size(), 0.0);
  c.vy.assign(c.x.size(), 0.0);
  return c;
}

std::set<std::array<std::int32_t, 2>> brute_force(const Cloud& c, double skin) {
  std::set<std::array<std::int32_t, 2>> out;
  const std::size_t n = c.triangles();
  std::vector<Box> box(n);
  for (std::size_t e = 0; e < n; ++e) {
    Box b{1e300, 1e300, -1e300, -1e300};
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(c.tri[3 * e + static_cast<std::size_t>(k)]);
      b = {std::min(b.xmin, c.x[i]), std::min(b.ymin, c.y[i]), std::max(b.xmax, c.x[i]),
           std::max(b.ymax, c.y[i])};
    }
    box[e] = {b.xmin - skin / 2, b.ymin - skin / 2, b.xmax + skin / 2, b.ymax + skin / 2};
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!c.active[a] || !c.active[b] || !overlap(box[a], box[b])) continue;
      int shared = 0;  // common nodes; two (an edge): mesh neighbours, never candidates
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          shared += c.tri[3 * a + static_cast<std::size_t>(i)] ==
                    c.tri[3 * b + static_cast<std::size_t>(j)];
      if (shared < 2) out.insert({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b)});
    }
  return out;
}

void add(Contact& contact, const Cloud& c, std::vector<double>& fx, std::vector<double>& fy) {
  fx.assign(c.x.size(), 0.0);
  fy.assign(c.x.size(), 0.0);
  contact.add_forces(c.tri, c.active, c.x, c.y, c.vx, c.vy, 1.0, fx, fy);
}

TEST(ContactBroadPhase, FindsExactlyTheBruteForcePairs) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u})
    for (double bin_factor : {1.0, 1.7, 4.0})
      for (double skin : {0.05, 0.5}) {
        Cloud c = random_cloud(1000, 1.0, seed);
        if (seed == 3)  // half of the triangles inactive
          for (std::size_t e = 0; e < c.triangles(); e += 2) c.active[e] = 0;
        if (seed == 4)  // a few triangles flung far away: hashed bins
          for (int e = 0; e < 20; ++e) {
            const double X = 1e5 * (e % 3), Y = 3e4 * (e % 5) + 0.1 * e;
            const auto n0 = static_cast<std::int32_t>(c.x.size());
            c.x.insert(c.x.end(), {X, X + 0.5, X + 0.1});
            c.y.insert(c.y.end(), {Y, Y, Y + 0.5});
            c.tri.insert(c.tri.end(), {n0, n0 + 1, n0 + 2});
            c.active.push_back(1);
            c.vx.resize(c.x.size(), 0.0);
            c.vy.resize(c.x.size(), 0.0);
          }
        Contact contact({.penalty = 1e9, .skin = skin, .bin_factor = bin_factor});
        std::vector<double> fx, fy;
        add(contact, c, fx, fy);
        const auto got = contact.candidate_pairs();
        const std::set<std::array<std::int32_t, 2>> unique(got.begin(), got.end());
        const auto expect = brute_force(c, skin);
        EXPECT_EQ(contact.broad_phase().dense(), seed != 4);
        EXPECT_EQ(unique.size(), got.size()) << "a pair was found twice";
        EXPECT_EQ(unique, expect) << "seed " << seed << " bin_factor " << bin_factor << " skin "
                                  << skin;
        if (seed == 1 && skin == 0.05)
          std::printf("seed %d, bin factor %.1f: %zu candidate pairs (brute force %zu)\n",
                      static_cast<int>(seed), bin_factor, got.size(), expect.size());
      }
}

TEST(ContactBroadPhase, PairsSharingAnEdgeAreExcludedPairsSharingOneNodeAreNot) {
  // Two triangles folded over their common node (the faces of a crack closing about its tip)
  // overlap: they are a candidate and push each other apart.
  {
    Cloud c;
    c.x = {0, 1, 0, 0.9, 0.2};
    c.y = {0, 0, 1, 0.8, 0.9};
    c.tri = {0, 1, 2, 0, 3, 4};
    c.active = {1, 1};
    c.vx.assign(5, 0.0);
    c.vy.assign(5, 0.0);
    Contact contact({.penalty = 1e9, .skin = 0.1, .count_first_overlap = true});
    std::vector<double> fx, fy;
    add(contact, c, fx, fy);
    EXPECT_EQ(contact.statistics().candidates, 1u);
    EXPECT_GT(contact.energy(), 0.0);
  }
  // Two overlapping triangles with a common edge (mesh neighbours, one folded over the
  // other): no candidate, no force.
  Cloud c;
  c.x = {0, 1, 0, 0.3};
  c.y = {0, 0, 1, 0.4};
  c.tri = {0, 1, 2, 0, 1, 3};
  c.active = {1, 1};
  c.vx.assign(4, 0.0);
  c.vy.assign(4, 0.0);
  Contact contact({.penalty = 1e9, .skin = 0.1, .count_first_overlap = true});
  std::vector<double> fx, fy;
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().candidates, 0u);
  EXPECT_EQ(contact.energy(), 0.0);
  for (double f : fx) EXPECT_EQ(f, 0.0);
  // The same triangles with separate nodes (the edge split) do push each other.
  for (const std::size_t n : {0u, 1u}) {
    c.x.push_back(c.x[n]);
    c.y.push_back(c.y[n]);
    c.vx.push_back(0);
    c.vy.push_back(0);
  }
  c.tri[3] = 4;
  c.tri[4] = 5;
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().in_contact, 1u);
  EXPECT_GT(contact.energy(), 0.0);
}

TEST(ContactBroadPhase, PairsSharingOneNodeAreKeptOnlyAtFlaggedNodes) {
  // The folded pair of the test above: with vertex-pair flags (the crack nodes) it is a
  // candidate when its common node 0 is flagged, and not when only others are.
  Cloud c;
  c.x = {0, 1, 0, 0.9, 0.2};
  c.y = {0, 0, 1, 0.8, 0.9};
  c.tri = {0, 1, 2, 0, 3, 4};
  c.active = {1, 1};
  c.vx.assign(5, 0.0);
  c.vy.assign(5, 0.0);
  for (const bool flagged : {true, false}) {
    Contact contact({.penalty = 1e9, .skin = 0.1, .count_first_overlap = true});
    contact.set_vertex_pair_nodes({static_cast<std::uint8_t>(flagged), 1, 1, 1, 1});
    std::vector<double> fx, fy;
    add(contact, c, fx, fy);
    EXPECT_EQ(contact.statistics().candidates, flagged ? 1u : 0u);
    EXPECT_EQ(contact.energy() > 0.0, flagged);
  }
}

TEST(ContactBroadPhase, SkinRuleRebuildsWhenANodeMovedMoreThanHalfTheSkin) {
  Cloud c = random_cloud(500, 1.0, 5);
  const double skin = 0.2;
  Contact contact({.penalty = 1e9, .skin = skin});
  std::vector<double> fx, fy;
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 1u);
  const double x0 = c.x[17];
  c.x[17] = x0 + 0.49 * skin;  // within skin/2 of the build: no rebuild
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 1u);
  c.x[17] = x0 + 0.51 * skin;  // beyond: rebuild
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 2u);
  c.y[3] += 0.3 * skin;  // the displacement counts from the last build
  c.x[3] += 0.3 * skin;  // sqrt(0.18) skin = 0.42 skin < skin/2
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 2u);
  contact.invalidate();
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 3u);
  // Node splitting: a node appended, a triangle re-pointed to it.
  c.x.push_back(c.x[c.tri[0]]);
  c.y.push_back(c.y[c.tri[0]]);
  c.vx.push_back(0);
  c.vy.push_back(0);
  c.tri[0] = static_cast<std::int32_t>(c.x.size() - 1);
  add(contact, c, fx, fy);  // a split pass's change: the list is updated, not rebuilt
  EXPECT_EQ(contact.statistics().rebuilds, 3u);
  EXPECT_EQ(contact.statistics().updates, 1u);
  add(contact, c, fx, fy);
  EXPECT_EQ(contact.statistics().rebuilds, 3u);
  EXPECT_EQ(contact.statistics().updates, 1u);
}

TEST(ContactBroadPhase, StaleListGivesTheForcesOfAFreshOne) {
  // Random walks of every node, each step below the rule: the kept list must find every
  // contact a list built on the spot finds.
  Cloud c = random_cloud(1000, 1.0, 9);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  const double skin = 0.1;
  Contact kept({.penalty = 1e9, .skin = skin, .count_first_overlap = true});
  std::vector<double> fx, fy, gx, gy;
  std::size_t contacts = 0;
  for (int step = 0; step < 60; ++step) {
    for (std::size_t n = 0; n < c.x.size(); ++n) {
      c.x[n] += 0.005 * u(rng);
      c.y[n] += 0.005 * u(rng);
    }
    add(kept, c, fx, fy);
    Contact fresh({.penalty = 1e9, .skin = skin, .count_first_overlap = true});
    add(fresh, c, gx, gy);
    ASSERT_EQ(kept.statistics().in_contact, fresh.statistics().in_contact) << step;
    contacts += kept.statistics().in_contact;
    EXPECT_NEAR(kept.energy(), fresh.energy(), 1e-12 * fresh.energy());
    double scale = 0;  // the pairs are summed in another order: round-off of the largest
    for (std::size_t n = 0; n < c.x.size(); ++n)
      scale = std::max({scale, std::abs(gx[n]), std::abs(gy[n])});
    for (std::size_t n = 0; n < c.x.size(); ++n) {
      ASSERT_NEAR(fx[n], gx[n], 1e-12 * scale);
      ASSERT_NEAR(fy[n], gy[n], 1e-12 * scale);
    }
  }
  std::printf("60 steps: %zu rebuilds, %zu pair contacts in all\n", kept.statistics().rebuilds,
              contacts);
  EXPECT_GT(kept.statistics().rebuilds, 2u);
  EXPECT_LT(kept.statistics().rebuilds, 40u);
  EXPECT_GT(contacts, 100u);
}

}  // namespace
}  // namespace blast::solid::contact
