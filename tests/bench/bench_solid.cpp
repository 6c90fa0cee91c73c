// bench_solid — throughput of the solid solver (issue 4, Done-when 4). Run from a release
// build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_solid
//   build/release/bin/bench_solid [--quick]
// For 1e3, 1e4, 1e5 and 1e6 triangles of a Gmsh mesh of a 1 x 1 m block (elastic, no
// contact) it prints triangle-steps per second of the central-difference step (one thread),
// with and without the Morton ordering, and the time of the exact solid-volume mapping on a
// 24 x 24 G-grid over the block, as a fraction of a window of 1, 10 and 20 sub-steps.
#include "common/grid/solid_volume.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>

namespace {

using namespace blast::solid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Result {
  std::size_t triangles;
  double step_rate;  ///< triangle-steps per second
  double step_seconds;
  double map_seconds;
};

Result run(double target, bool reorder, bool quick) {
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
  const double budget = quick ? 2e7 : 2e8;  // triangle-steps per measurement
  const int steps = std::max(10, static_cast<int>(budget / static_cast<double>(s.triangles())));
  for (int k = 0; k < 3; ++k) s.step(dt, 0, false);  // warm up
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    for (int k = 0; k < steps; ++k) s.step(dt, 0, false);
    best = std::min(best, seconds_since(t0) / steps);
  }
  blast::grid::Grid g{24, 24, -0.5 - 1e-3, -0.5 - 1e-3, (1.0 + 2e-3) / 24, 1.0};
  std::vector<double> v(g.node_count());
  double map_best = 1e300;
  const int reps = std::max(3, static_cast<int>(2e6 / static_cast<double>(s.triangles())));
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    for (int k = 0; k < reps; ++k) blast::grid::solid_volume(g, s.x, s.y, s.mesh().tri, v);
    map_best = std::min(map_best, seconds_since(t0) / reps);
  }
  return {s.triangles(), static_cast<double>(s.triangles()) / best, best, map_best};
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  fmt::print("bench_solid: SVK plane strain, central differences, one thread; G-grid 24 x 24\n");
  fmt::print("{:>10} {:>8} {:>14} {:>12} {:>12} {:>10} {:>10} {:>10}\n", "triangles", "order",
             "M tri-steps/s", "step (ms)", "map (ms)", "map/1 st", "map/10 st", "map/20 st");
  for (double n : {1e3, 1e4, 1e5, 1e6}) {
    for (bool reorder : {true, false}) {
      if (!reorder && n != 1e5 && n != 1e6) continue;
      const Result r = run(n, reorder, quick);
      fmt::print("{:>10} {:>8} {:>14.1f} {:>12.3f} {:>12.3f} {:>9.1f}% {:>9.1f}% {:>9.1f}%\n",
                 r.triangles, reorder ? "morton" : "gmsh", r.step_rate / 1e6, 1e3 * r.step_seconds,
                 1e3 * r.map_seconds, 100 * r.map_seconds / (r.step_seconds + r.map_seconds),
                 100 * r.map_seconds / (10 * r.step_seconds + r.map_seconds),
                 100 * r.map_seconds / (20 * r.step_seconds + r.map_seconds));
    }
  }
  return 0;
}
