// bench_solid — throughput of the solid solver (issue 4, Done-when 4). Run from a release
// build:
//   cmake --preset release && cmake --build --preset release --target bench_solid
//   build/release/bin/bench_solid [--quick] [--map-only]
// For 1e3, 1e4, 1e5 and 1e6 triangles of a Gmsh mesh of a 1 x 1 m block (elastic, no
// contact) it prints triangle-steps per second of the central-difference step (one thread),
// with and without the Morton ordering, and the time of the exact solid-volume mapping
// (once per window) on two G-grids of 24 x 24 cells:
//   ex2:   the paper's Example 2, a = 1/12 m over 2 x 2 m (the block covers 12 x 12 cells);
//   dense: a = 1/24 m over the block (twice as many triangles cross a grid line).
// The mapping is given in ns per triangle and as its share of the solid's cost of a window
// of n = 1, 2, 5 and 20 solid sub-steps (ex2 grid): map / (n step + map), where step is one
// whole solid step (forces and the central-difference update, Solid::step) and map is the
// one SolidVolumeMap::compute of the window. Times are CPU seconds of this thread (the
// machines are shared), each the median of 5 repetitions. --map-only times the mapping
// alone (no kernel, no shares) and checks it against the clipping reference.
#include "common/grid/solid_volume.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;

/// CPU seconds of this thread: what another process on the shared machine does not add to.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Median over 5 repetitions of the CPU time per call of `f`, each repetition `calls` calls.
template <class F>
double median_time(int calls, F&& f) {
  std::vector<double> t;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = cpu_seconds();
    for (int k = 0; k < calls; ++k) f();
    t.push_back((cpu_seconds() - t0) / calls);
  }
  std::nth_element(t.begin(), t.begin() + 2, t.end());
  return t[2];
}

struct Result {
  std::size_t triangles;
  double step_seconds;
  double map_ex2_seconds;
  double map_dense_seconds;
};

Result run(double target, bool reorder, bool quick, bool map_only) {
  const double h = std::sqrt(1.0 / (0.433 * target));  // equilateral area 0.433 h²
  nlohmann::json geo = {{"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}}};
  mesh::GeneratedMesh gen = mesh::make_mesh(geo, h, reorder);
  fem::Solid s(std::move(gen.mesh),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n = 0; n < s.nodes(); ++n) s.vx[n] = u(rng), s.vy[n] = u(rng);
  const double dt = 0.9 * s.critical_time_step();
  s.compute_forces(0, false);
  const double budget = quick ? 1e7 : 1e8;  // triangle-steps per repetition
  const int steps = std::max(10, static_cast<int>(budget / static_cast<double>(s.triangles())));
  for (int k = 0; k < 3; ++k) s.step(dt, 0, false);  // warm up
  const double step = map_only ? 0.0 : median_time(steps, [&] { s.step(dt, 0, false); });

  const blast::grid::Grid ex2{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0};
  const blast::grid::Grid dense{24, 24, -0.5 - 1e-3, -0.5 - 1e-3, (1.0 + 2e-3) / 24, 1.0};
  std::vector<double> v(ex2.node_count());
  const int calls =
      std::max(3, static_cast<int>((quick ? 2e5 : 2e6) / static_cast<double>(s.triangles())));
  const auto map = [&](const blast::grid::Grid& g) {
    blast::grid::SolidVolumeMap mapping(g);      // as solid_solver: one per run, once per window
    mapping.compute(s.x, s.y, s.mesh().tri, v);  // warm up
    return median_time(calls, [&] { mapping.compute(s.x, s.y, s.mesh().tri, v); });
  };
  const double map_ex2 = map(ex2);
  const double map_dense = map(dense);
  if (map_only) {  // the fast paths against the clipping of every triangle
    std::vector<double> ref(ex2.node_count());
    blast::grid::SolidVolumeMap(ex2).compute(s.x, s.y, s.mesh().tri, v);
    blast::grid::solid_volume_clipped(ex2, s.x, s.y, s.mesh().tri, ref);
    double diff = 0, sum = 0;
    for (std::size_t n = 0; n < v.size(); ++n)
      diff = std::max(diff, std::abs(v[n] - ref[n])), sum += ref[n];
    fmt::print("  (max |fast - clipped| / sum: {:.2e})\n", diff / sum);
  }
  return {s.triangles(), step, map_ex2, map_dense};
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, map_only = false;
  for (int k = 1; k < argc; ++k) {
    quick = quick || std::strcmp(argv[k], "--quick") == 0;
    map_only = map_only || std::strcmp(argv[k], "--map-only") == 0;
  }
  fmt::print(
      "bench_solid: SVK plane strain, central differences, one thread; mapping on the\n"
      "Example 2 G-grid (24 x 24, a = 1/12 m) and a dense one (24 x 24 over the block);\n"
      "CPU time of this thread, medians of 5. /n st: the mapping's share of the solid's cost\n"
      "of a window of n steps, map / (n step + map), step = one whole Solid::step\n");
  fmt::print("{:>10} {:>7} {:>10} {:>8} | {:>8} {:>7} {:>6} {:>6} {:>6} {:>6} | {:>8} {:>7}\n",
             "triangles", "order", "M tri-st/s", "step ms", "map ms", "ns/tri", "/1 st", "/2 st",
             "/5 st", "/20 st", "dense ms", "ns/tri");
  for (double n : {1e3, 1e4, 1e5, 1e6}) {
    for (bool reorder : {true, false}) {
      if (!reorder && n != 1e5 && n != 1e6) continue;
      const Result r = run(n, reorder, quick, map_only);
      const auto tri = static_cast<double>(r.triangles);
      const auto share = [&](int steps) {
        return 100 * r.map_ex2_seconds / (steps * r.step_seconds + r.map_ex2_seconds);
      };
      fmt::print(
          "{:>10} {:>7} {:>10.1f} {:>8.3f} | {:>8.3f} {:>7.2f} {:>5.1f}% {:>5.1f}% "
          "{:>5.1f}% {:>5.1f}% | {:>8.3f} {:>7.2f}\n",
          r.triangles, reorder ? "morton" : "gmsh", map_only ? 0.0 : tri / r.step_seconds / 1e6,
          1e3 * r.step_seconds, 1e3 * r.map_ex2_seconds, 1e9 * r.map_ex2_seconds / tri, share(1),
          share(2), share(5), share(20), 1e3 * r.map_dense_seconds,
          1e9 * r.map_dense_seconds / tri);
      std::fflush(stdout);
    }
  }
  return 0;
}
