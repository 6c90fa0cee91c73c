// bench_contact — cost of contact per participating triangle per step (issue 5). Run from a
// release build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_contact
//   build/release/bin/bench_contact [--quick]
// Loose fragments: square pieces of 2 x 2 cells (8 triangles, every one on the surface, so
// all take part) on a square lattice with a pitch of 1.04 pieces, each piece shifted by up to
// 3 % of its size and turned by up to ±2°, so that neighbours press on each other a little
// (the fraction of triangles in contact is printed). Morton-ordered like the solver's meshes.
// For 1e3, 1e4, 1e5 and 1e6 triangles it prints the time of Contact::add_forces per
// triangle: in steady state (the candidate list kept: boxes, skin check, narrow phase,
// forces) and with a rebuild every step (invalidate() before each call), and the ratio of the
// largest to the smallest figure across the sizes (linear scaling: close to 1). Every time
// is the median of 5 repetitions.
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;
using Clock = std::chrono::steady_clock;

/// Median over 5 repetitions of the time per call of `f`, each repetition `calls` calls.
template <class F>
double median_time(int calls, F&& f) {
  std::vector<double> t;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
    for (int k = 0; k < calls; ++k) f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / calls);
  }
  std::nth_element(t.begin(), t.begin() + 2, t.end());
  return t[2];
}

constexpr double kPitch = 1.04;  ///< lattice pitch over the piece size

/// About `target` triangles in pieces of 8, a = 1 cm, jittered on a lattice.
mesh::Mesh fragments(std::size_t target) {
  const double a = 0.01;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(target) / 8.0)));
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  mesh::Mesh m;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const mesh::Mesh p = mesh::structured_rectangle(-a / 2, -a / 2, a, a, 2, 2);
      const double cx = (i + 0.5) * kPitch * a + 0.03 * a * u(rng);
      const double cy = (j + 0.5) * kPitch * a + 0.03 * a * u(rng);
      const double t = 2.0 * M_PI / 180 * u(rng), c = std::cos(t), s = std::sin(t);
      const auto offset = static_cast<std::int32_t>(m.nodes());
      for (std::size_t n = 0; n < p.nodes(); ++n)
        m.add_node(cx + c * p.x[n] - s * p.y[n], cy + s * p.x[n] + c * p.y[n]);
      for (const std::int32_t k : p.tri) m.tri.push_back(k + offset);
    }
  mesh::reorder_morton(m);
  return m;
}

struct Row {
  std::size_t triangles;
  double steady_ns, rebuild_ns;
  double pairs_per_triangle, tested_per_triangle, contact_fraction;
};

Row run(std::size_t target, bool quick) {
  const mesh::Mesh m = fragments(target);
  const std::size_t nt = m.triangles(), nn = m.nodes();
  const std::vector<std::uint8_t> active(nt, 1);
  const std::vector<double> vx(nn, 0.0), vy(nn, 0.0);
  std::vector<double> fx(nn, 0.0), fy(nn, 0.0);
  contact::Contact c({.penalty = 10 * 28e9, .friction = 0.3});
  auto call = [&] { c.add_forces(m.tri, active, m.x, m.y, vx, vy, 1.0, fx, fy); };
  call();
  const contact::Statistics st = c.statistics();
  // Triangles in contact: those of a pair in contact (counted once each).
  const double work = quick ? 2e6 : 2e7;  // triangle-steps per repetition
  const int calls = std::max(1, static_cast<int>(work / static_cast<double>(nt)));
  const double steady = median_time(calls, call);
  const double rebuild = median_time(std::max(1, calls / 4), [&] {
    c.invalidate();
    call();
  });
  const auto n = static_cast<double>(nt);
  return {nt,
          1e9 * steady / n,
          1e9 * rebuild / n,
          static_cast<double>(st.candidates) / n,
          static_cast<double>(st.tested) / n,
          2.0 * static_cast<double>(st.in_contact) / n};
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<double> sizes = {1e3, 1e4, 1e5, 1e6};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--size") == 0 && i + 1 < argc) sizes = {std::atof(argv[++i])};
  }
  std::printf(
      "bench_contact: loose fragments of 8 triangles, all taking part; friction on; "
      "one thread; medians of 5\n");
  std::printf(
      "| triangles | steady (ns/tri/step) | rebuild every step (ns/tri/step) | "
      "candidates / tri | narrow-phase tests / tri | 2 x pairs in contact / tri |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  std::vector<Row> rows;
  for (const double target : sizes) {
    const Row r = run(static_cast<std::size_t>(target), quick);
    rows.push_back(r);
    std::printf("| %zu | %.1f | %.1f | %.2f | %.2f | %.2f |\n", r.triangles, r.steady_ns,
                r.rebuild_ns, r.pairs_per_triangle, r.tested_per_triangle, r.contact_fraction);
    std::fflush(stdout);
  }
  auto ratio = [&](double Row::*field) {
    double lo = 1e300, hi = 0;
    for (const Row& r : rows) lo = std::min(lo, r.*field), hi = std::max(hi, r.*field);
    return hi / lo;
  };
  std::printf("max/min across 1e3..1e6: steady %.2f, with rebuild %.2f (target: within 2)\n",
              ratio(&Row::steady_ns), ratio(&Row::rebuild_ns));
  return 0;
}
