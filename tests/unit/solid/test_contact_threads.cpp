// Contact on OpenMP threads (docs/CONTACT.md §12): loose fragments pressed together
// and sliding (friction on), moved over calls so that the candidate list is rebuilt, give
// the same bits run twice at two threads, and the same bits at one thread as at two (the
// tolerance is 0: each pair's forces go to its own slot and are gathered to the nodes in the
// pairs' order at every thread count).
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;

/// Square pieces of 2 x 2 cells (side a = 1 cm) on a lattice of pitch 0.98 a (neighbours
/// overlap by up to 2 % of a), shifted by up to 1 % and turned by up to ±2°; about `target`
/// triangles.
mesh::Mesh pressed_pieces(std::size_t target) {
  const double a = 0.01;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(target) / 8.0)));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  mesh::Mesh m;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const mesh::Mesh p = mesh::structured_rectangle(-a / 2, -a / 2, a, a, 2, 2);
      const double cx = (i + 0.5) * 0.98 * a + 0.01 * a * u(rng);
      const double cy = (j + 0.5) * 0.98 * a + 0.01 * a * u(rng);
      const double t = 2.0 * M_PI / 180 * u(rng), c = std::cos(t), s = std::sin(t);
      const auto offset = static_cast<std::int32_t>(m.nodes());
      for (std::size_t n = 0; n < p.nodes(); ++n)
        m.add_node(cx + c * p.x[n] - s * p.y[n], cy + s * p.x[n] + c * p.y[n]);
      for (const std::int32_t k : p.tri) m.tri.push_back(k + offset);
    }
  mesh::reorder_morton(m);
  return m;
}

/// Everything the calls leave, as bits: forces, energies, friction power, counts.
struct Outcome {
  std::vector<double> values;
  std::size_t in_contact = 0, candidates = 0, rebuilds = 0;
};

Outcome run_with(int threads) {
  omp_set_num_threads(threads);
  mesh::Mesh m = pressed_pieces(6000);
  const std::size_t nn = m.nodes(), nt = m.triangles();
  const std::vector<std::uint8_t> active(nt, 1);
  std::vector<double> vx(nn), vy(nn), fx(nn), fy(nn);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n = 0; n < nn; ++n) vx[n] = u(rng), vy[n] = u(rng);
  // A skin of 0.2 mm: the moves below (0.1 mm per call at most) rebuild the list often.
  contact::Contact c({.penalty = 10 * 28e9, .friction = 0.3, .skin = 2e-4});
  Outcome o;
  for (int call = 0; call < 12; ++call) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    c.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, fx, fy);
    o.values.insert(o.values.end(), fx.begin(), fx.end());
    o.values.insert(o.values.end(), fy.begin(), fy.end());
    const contact::Statistics& st = c.statistics();
    o.values.insert(o.values.end(), {c.energy(), st.friction_power, st.friction_power_now});
    o.in_contact += st.in_contact;
    o.candidates = st.candidates;
    for (std::size_t n = 0; n < nn; ++n) m.x[n] += 1e-4 * vx[n], m.y[n] += 1e-4 * vy[n];
  }
  o.rebuilds = c.statistics().rebuilds;
  omp_set_num_threads(1);
  return o;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ContactThreads, SameBitsRepeatedAndAcrossThreadCounts) {
  const Outcome one = run_with(1);
  const Outcome two = run_with(2);
  const Outcome again = run_with(2);
  // The scene is what it should be: many candidates (the threaded loops run), pairs in contact
  // in every call, friction working, the list rebuilt.
  EXPECT_GT(one.candidates, 20000u);
  EXPECT_GT(one.in_contact, 12u * 500u);
  EXPECT_GT(one.rebuilds, 3u);
  EXPECT_LT(one.values.back(), 0.0);  // friction power of the last call
  EXPECT_TRUE(same_bits(two.values, again.values)) << "two threads, run twice";
  EXPECT_TRUE(same_bits(one.values, two.values)) << "one thread against two";
  EXPECT_EQ(one.in_contact, two.in_contact);
  EXPECT_EQ(one.rebuilds, two.rebuilds);
}

}  // namespace
