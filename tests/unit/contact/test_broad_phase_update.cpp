// The broad phase's update after a split pass (docs/CONTACT.md §3) against a fresh build:
// the same pairs, every row's old pairs first and in their order, the new ones where `added`
// says; and spread, which moves the pairs' records past the new ones, against a plain merge.
#include "solid_solver/contact/broad_phase.hpp"
#include "solid_solver/contact/spread.hpp"
#include "solid_solver/restart/stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <random>
#include <set>
#include <string>

namespace blast::solid::contact {
namespace {

using PairSet = std::set<std::array<std::int32_t, 2>>;

/// Random boxes of sides up to 1 in a square of side `side`, 3 node ids each, with one in
/// four sharing a node with an earlier box.
struct Layout {
  std::vector<Box> boxes;
  std::vector<std::int32_t> nodes;
  std::int32_t next_node = 0;
};

Layout random_layout(std::size_t n, double side, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Layout l;
  for (std::size_t a = 0; a < n; ++a) {
    const double x = side * u(rng), y = side * u(rng);
    l.boxes.push_back({x, y, x + u(rng), y + u(rng)});
    for (int k = 0; k < 3; ++k) {
      const bool share = k == 0 && a > 0 && u(rng) < 0.25;
      l.nodes.push_back(share ? l.nodes[static_cast<std::size_t>(u(rng) * static_cast<double>(3 * a))]
                              : l.next_node++);
    }
  }
  return l;
}

/// Every pair p < q of overlapping boxes with fewer than two common nodes (no vertex flags).
PairSet brute_force(const std::vector<Box>& boxes, const std::vector<std::int32_t>& nodes) {
  PairSet out;
  for (std::size_t p = 0; p < boxes.size(); ++p)
    for (std::size_t q = p + 1; q < boxes.size(); ++q) {
      if (!overlap(boxes[p], boxes[q])) continue;
      int common = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) common += nodes[3 * p + static_cast<std::size_t>(i)] == nodes[3 * q + static_cast<std::size_t>(j)];
      if (common < 2) out.insert({static_cast<std::int32_t>(p), static_cast<std::int32_t>(q)});
    }
  return out;
}

PairSet pairs_of(const BroadPhase& b) {
  PairSet out;
  for (std::size_t k = 0; k < b.size(); ++k) out.insert({b.first()[k], b.second()[k]});
  return out;
}

TEST(ContactBroadPhaseUpdate, GivesTheBuildsPairsWithTheOldOnesFirstInEachRow) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Layout l = random_layout(800, 25.0, rng);
    BroadPhase b;
    b.build(l.boxes, l.nodes, 1.0, {});
    // In the build's position order, as update() takes them.
    std::vector<Box> boxes(b.boxes().begin(), b.boxes().end());
    std::vector<std::int32_t> nodes(3 * boxes.size());
    for (std::size_t q = 0; q < boxes.size(); ++q)
      for (std::size_t k = 0; k < 3; ++k)
        nodes[3 * q + k] = l.nodes[3 * static_cast<std::size_t>(b.permutation()[q]) + k];
    ASSERT_EQ(pairs_of(b), brute_force(boxes, nodes));
    const std::vector<std::int32_t> first0(b.first().begin(), b.first().end());
    const std::vector<std::int32_t> second0(b.second().begin(), b.second().end());
    // A split pass: some shared nodes copied (a position re-pointed to a new node), and a
    // few new positions inside the grid, no wider than its bins.
    std::vector<std::uint8_t> touched(boxes.size(), 0);
    for (std::size_t c = 0; c < nodes.size(); ++c)
      if (u(rng) < 0.05) nodes[c] = l.next_node++, touched[c / 3] = 1;
    std::vector<Box> appended;
    for (int a = 0; a < 40; ++a) {
      const Box& near = boxes[static_cast<std::size_t>(u(rng) * static_cast<double>(boxes.size()))];
      appended.push_back({near.xmin + 0.1, near.ymin + 0.1, near.xmin + 0.6, near.ymin + 0.5});
      for (int k = 0; k < 3; ++k) nodes.push_back(k == 0 ? nodes[3 * static_cast<std::size_t>(a)] : l.next_node++);
      touched.push_back(1);
    }
    std::vector<std::int32_t> list;
    for (std::size_t s = 0; s < touched.size(); ++s)
      if (touched[s]) list.push_back(static_cast<std::int32_t>(s));
    std::vector<std::int32_t> added;
    ASSERT_TRUE(b.update(appended, nodes, list, {}, added));
    boxes.insert(boxes.end(), appended.begin(), appended.end());
    const PairSet expect = brute_force(boxes, nodes);
    EXPECT_EQ(pairs_of(b), expect) << "seed " << seed;
    EXPECT_EQ(b.size(), expect.size()) << "a pair listed twice";
    ASSERT_EQ(b.size(), first0.size() + added.size());
    EXPECT_GT(added.size(), 10u);
    // The rows: offsets agree with first, every row's old pairs first, in their order.
    ASSERT_EQ(b.offsets().size(), boxes.size() + 1);
    std::vector<std::uint8_t> is_new(b.size(), 0);
    for (const std::int32_t k : added) is_new[static_cast<std::size_t>(k)] = 1;
    std::size_t old = 0;
    for (std::size_t p = 0; p < boxes.size(); ++p) {
      bool seen_new = false;
      for (auto k = static_cast<std::size_t>(b.offsets()[p]); k < static_cast<std::size_t>(b.offsets()[p + 1]); ++k) {
        EXPECT_EQ(b.first()[k], static_cast<std::int32_t>(p));
        if (is_new[k]) {
          seen_new = true;
          continue;
        }
        EXPECT_FALSE(seen_new) << "an old pair after a new one in row " << p;
        ASSERT_LT(old, first0.size());
        EXPECT_EQ(b.first()[k], first0[old]);
        EXPECT_EQ(b.second()[k], second0[old]);
        ++old;
      }
    }
    EXPECT_EQ(old, first0.size());
  }
}

/// As random_layout, with one box in 150 (3 to 12 times larger) stretched across its
/// neighbours, and with `flung` boxes thrown far apart (hashed bins).
Layout graded_layout(std::size_t n, double side, std::size_t flung, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Layout l = random_layout(n, side, rng);
  for (std::size_t a = 0; a < n; a += 150) {
    Box& b = l.boxes[a];
    b.xmax = b.xmin + (3 + 9 * u(rng));
    b.ymax = b.ymin + (3 + 9 * u(rng)) * u(rng);
  }
  for (std::size_t a = 0; a < flung; ++a) {
    const double x = 1e5 * static_cast<double>(a % 3), y = 3e4 * static_cast<double>(a % 5);
    l.boxes.push_back({x, y, x + (a % 2 == 0 ? 20.0 : 0.5), y + 0.5});  // half of them large
    for (int k = 0; k < 3; ++k) l.nodes.push_back(l.next_node++);
  }
  return l;
}

TEST(ContactBroadPhaseUpdate, LargeBoxesAreKeptOutOfTheBinsAndFindTheirPairs) {
  for (std::size_t flung : {0u, 6u}) {
    std::mt19937_64 rng(11 + flung);
    std::uniform_real_distribution<double> u(0, 1);
    Layout l = graded_layout(1200, 25.0, flung, rng);
    BroadPhase b;
    b.build(l.boxes, l.nodes, 1.0, {});
    EXPECT_EQ(b.dense(), flung == 0);
    EXPECT_LT(b.bin_size(), 1.5) << "the bins are sized for the bulk of the boxes";
    std::vector<Box> boxes(b.boxes().begin(), b.boxes().end());
    std::vector<std::int32_t> nodes(3 * boxes.size());
    for (std::size_t q = 0; q < boxes.size(); ++q)
      for (std::size_t k = 0; k < 3; ++k)
        nodes[3 * q + k] = l.nodes[3 * static_cast<std::size_t>(b.permutation()[q]) + k];
    const PairSet built = brute_force(boxes, nodes);
    ASSERT_EQ(pairs_of(b), built) << "flung " << flung;
    ASSERT_EQ(b.size(), built.size());
    // A split pass touching some positions (large ones among them: the last ones) and
    // appending large and small boxes.
    std::vector<std::uint8_t> touched(boxes.size(), 0);
    for (std::size_t q = 0; q < boxes.size(); ++q)
      if (u(rng) < 0.05 || q + 10 >= boxes.size()) nodes[3 * q + 1] = l.next_node++, touched[q] = 1;
    std::vector<Box> appended;
    for (int a = 0; a < 12; ++a) {
      const Box& near = boxes[static_cast<std::size_t>(u(rng) * static_cast<double>(boxes.size()))];
      const double w = a % 3 == 0 ? 6.0 : 0.4;
      appended.push_back({near.xmin, near.ymin, near.xmin + w, near.ymin + 0.4});
      for (int k = 0; k < 3; ++k) nodes.push_back(l.next_node++);
      touched.push_back(1);
    }
    std::vector<std::int32_t> list, added;
    for (std::size_t q = 0; q < touched.size(); ++q)
      if (touched[q]) list.push_back(static_cast<std::int32_t>(q));
    ASSERT_TRUE(b.update(appended, nodes, list, {}, added));
    boxes.insert(boxes.end(), appended.begin(), appended.end());
    const PairSet expect = brute_force(boxes, nodes);
    EXPECT_EQ(pairs_of(b), expect) << "flung " << flung;
    EXPECT_EQ(b.size(), expect.size()) << "a pair listed twice";
    EXPECT_GT(added.size(), 0u);
  }
}

TEST(ContactBroadPhaseUpdate, ARestartsBinnedBoxOutsideItsBinIsRefused) {
  // The bins are not state: a load bins the saved boxes again, and a box that does not fit
  // them (a damaged file) is refused by name instead of asserting or missing pairs.
  std::mt19937_64 rng(5);
  Layout l = random_layout(300, 25.0, rng);
  BroadPhase b;
  b.build(l.boxes, l.nodes, 1.0, {});
  restart::Writer w;
  b.save(w);
  const std::string good = w.bytes();
  BroadPhase loaded;
  restart::Reader ok("good", good, 0, good.size());
  loaded.load(ok, l.boxes.size());
  EXPECT_EQ(pairs_of(loaded), pairs_of(b));
  // The first binned box moved 100 m to the right: outside the dense grid.
  std::string bad = good;
  const std::string name = "contact.broad.boxes";
  const std::size_t at = bad.find(name);
  ASSERT_NE(at, std::string::npos);
  const std::size_t values = at + name.size() + 1 + sizeof(std::uint64_t);
  double box[4];
  std::memcpy(box, bad.data() + values, sizeof box);
  box[0] += 100;
  box[2] += 100;
  std::memcpy(bad.data() + values, box, sizeof box);
  restart::Reader damaged("bad", bad, 0, bad.size());
  BroadPhase refused;
  try {
    refused.load(damaged, l.boxes.size());
    FAIL() << "a box outside its bins was loaded";
  } catch (const restart::Error& e) {
    EXPECT_NE(std::string(e.what()).find("contact.broad.boxes"), std::string::npos) << e.what();
  }
}

TEST(ContactSpread, MovesTheOldEntriesPastTheNewOnesInOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const auto old = static_cast<std::size_t>(u(rng) * 30);
    const auto more = static_cast<std::size_t>(u(rng) * 10);
    std::vector<int> v(old);
    for (std::size_t k = 0; k < old; ++k) v[k] = static_cast<int>(k);
    // The places of the new entries among old + more, and the merge they stand for.
    std::vector<std::uint8_t> is_new(old + more, 0);
    std::vector<std::size_t> places(old + more);
    for (std::size_t k = 0; k < places.size(); ++k) places[k] = k;
    std::shuffle(places.begin(), places.end(), rng);
    std::vector<std::int32_t> added;
    for (std::size_t j = 0; j < more; ++j) is_new[places[j]] = 1;
    std::vector<int> expect;
    int next = 0;
    for (std::size_t k = 0; k < is_new.size(); ++k) {
      if (is_new[k]) added.push_back(static_cast<std::int32_t>(k));
      expect.push_back(is_new[k] ? -1 : next++);
    }
    spread(v, added, -1);
    EXPECT_EQ(v, expect) << "trial " << trial;
  }
}

}  // namespace
}  // namespace blast::solid::contact
