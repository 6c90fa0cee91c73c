// bench_threads — what the OpenMP threads of the solid buy (docs/SOLID.md, "Threads"). Run
// from a release build:
//   cmake --build build/release --target bench_threads && build/release/bin/bench_threads [--quick]
// Each part runs at 1 and at 2 threads in turn, in this one process (pairs, alternating,
// the median of each side), and prints the wall times and the speed-up with the load
// average before and after (the machines are shared: a ratio means something only when
// the load was below the core count):
//   * the cost of one parallel loop (waking the team) and one triangle of the elastic
//     kernel, and the size where the two threads start to gain (the thresholds of
//     solid_solver/fem/triangle_kernel.hpp);
//   * the elastic step (Solid::step, SVK, Gmsh mesh of a 1 x 1 m block) at 1e3..1e6
//     triangles;
//   * the fracturing borehole block: 1 x 1 m, a 0.1 m hole under a 100 MPa pulse (rise
//     20 us, decay 100 us), E 50 GPa, nu 0.25, f_t 10 MPa, G_f 50 N/m, mesh 0.0155 m, to
//     0.5 ms (--quick: 0.1 ms), with contact (penalty 10 E) and without, the split passes
//     included; the whole run once per side;
//   * the solid-volume mapping (SolidVolumeMap::compute) on the Example 2 G-grid;
//   * the G-grid gas load (loads::add_grid_pressure_forces) on every edge of a mesh, the gas
//     in a disc and exactly at ambient outside it: every edge integrated (1e-300 Pa in place
//     of the zeros, the cost before the skip) against the skip, and the skip at 1 and 2.
#include "common/grid/solid_volume.hpp"
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/loads/grid_traction.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace blast::solid;
using Clock = std::chrono::steady_clock;

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double seconds_of(const auto& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Medians of `reps` wall times of f() at 1 and at 2 threads, alternating.
std::pair<double, double> one_and_two(int reps, const auto& f) {
  std::vector<double> t1, t2;
  for (int r = 0; r < reps; ++r)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      (threads == 1 ? t1 : t2).push_back(seconds_of(f));
    }
  omp_set_num_threads(1);
  return {median(t1), median(t2)};
}

void print_pair(const std::string& what, std::pair<double, double> t, const std::string& unit,
                double scale) {
  fmt::print("{:<44} {:>10.4g} {:>10.4g} {:>7.2f}x  {}\n", what, scale * t.first, scale * t.second,
             t.first / t.second, unit);
  std::fflush(stdout);
}

fem::Solid elastic_block(double triangles) {
  const double h = std::sqrt(1.0 / (0.433 * triangles));  // equilateral area 0.433 h²
  const nlohmann::json geo = {{"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}}};
  fem::Solid s(mesh::make_mesh(geo, h, true).mesh,
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n = 0; n < s.nodes(); ++n) s.vx[n] = u(rng), s.vy[n] = u(rng);
  s.compute_forces(0, false);
  return s;
}

/// The cost of waking the team for one empty loop, and of one triangle of the elastic
/// kernel on one thread: two threads gain once half the work exceeds the wake-up.
void thresholds() {
  constexpr int kLoops = 20000;
  std::vector<double> sink(2, 0.0);
  const auto empty = [&] {
    for (int k = 0; k < kLoops; ++k) {
#pragma omp parallel for schedule(static)
      for (int i = 0; i < 2; ++i) sink[static_cast<std::size_t>(i)] += 1.0;
    }
  };
  const auto [w1, w2] = one_and_two(5, empty);
  fem::Solid s = elastic_block(2e4);
  const double dt = 0.9 * s.critical_time_step();
  omp_set_num_threads(1);
  const int steps = 200;
  const double step = seconds_of([&] {
                        for (int k = 0; k < steps; ++k) s.step(dt, 0, false);
                      }) /
                      steps;
  const double per_triangle = step / static_cast<double>(s.triangles());
  const double wake = w2 / kLoops - w1 / kLoops;
  fmt::print(
      "one parallel loop at 2 threads costs {:.2f} us more than at 1; a whole step costs {:.2f} "
      "ns a triangle at 1 thread: 2 threads gain above ~{:.0f} triangles a loop (2 wake / "
      "per triangle; the code's threshold: {})\n",
      1e6 * wake, 1e9 * per_triangle, 2 * wake / per_triangle, fem::kThreadTriangles);
}

void elastic(bool quick) {
  for (double n : {1e3, 4e3, 1e4, 1e5, 1e6}) {
    if (quick && n > 1e5) continue;
    fem::Solid s = elastic_block(n);
    const double dt = 0.9 * s.critical_time_step();
    const int steps =
        std::max(5, static_cast<int>((quick ? 3e6 : 2e7) / static_cast<double>(s.triangles())));
    const auto t = one_and_two(5, [&] {
      for (int k = 0; k < steps; ++k) s.step(dt, 0, false);
    });
    print_pair(fmt::format("elastic step, {} triangles", s.triangles()),
               {t.first / steps, t.second / steps}, "ms a step", 1e3);
  }
}

/// The borehole block to `end` seconds: steps and split passes.
double borehole(bool contact_on, double end) {
  constexpr double kYoung = 50e9;
  const nlohmann::json geo = {
      {"type", "block_with_hole"},
      {"size", {1.0, 1.0}},
      {"centre", {0.0, 0.0}},
      {"hole", {{"shape", "circle"}, {"size", 0.1}, {"offset", {0.0, 0.0}}}}};
  mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.0155, true);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::hole)] = true;
  fem::Solid s(std::move(gen.mesh),
               material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)},
               4200, 1.0);
  loads::EdgeLoad* load = s.set_load(std::make_unique<loads::UniformPressureLoad>(
      loads::wetted_edges(edges, wet), loads::PressurePulse{1e8, 2e-5, 1e-4}));
  fracture::Fracture f(
      s, fracture::Params{.tensile_strength = 10e6, .fracture_energy = 50, .young = kYoung}, edges,
      wet);
  f.set_load(load);
  if (contact_on)
    s.set_contact(std::make_unique<contact::Contact>(contact::Parameters{.penalty = 10 * kYoung}),
                  kYoung, false);
  const double dt = 0.9 * contact::stable_time_step(s.cfl_time_step(), kYoung, 10 * kYoung);
  const int steps = static_cast<int>(std::ceil(end / dt));
  return seconds_of([&] {
    s.compute_forces(0, false);
    for (int k = 1; k <= steps; ++k) {
      s.step(dt, k * dt, false);
      f.split(k * dt);
    }
  });
}

void mapping(bool quick) {
  const blast::grid::Grid ex2{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0};
  std::vector<double> v(ex2.node_count());
  for (double n : {1e4, 1e5, 1e6}) {
    if (quick && n > 1e5) continue;
    fem::Solid s = elastic_block(n);
    blast::grid::SolidVolumeMap map(ex2);
    const int calls = std::max(3, static_cast<int>(2e6 / static_cast<double>(s.triangles())));
    const auto t = one_and_two(5, [&] {
      for (int k = 0; k < calls; ++k) map.compute(s.x, s.y, s.mesh().tri, v);
    });
    print_pair(fmt::format("mapping, Example 2 grid, {} triangles", s.triangles()),
               {t.first / calls, t.second / calls}, "ms a call", 1e3);
  }
}

/// The gas load on every edge of every triangle of a block (3 per triangle): as the crack
/// faces of a rock in pieces, and as many as kThreadEdges and more.
void gas_load(bool quick) {
  const blast::grid::Grid ex2{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0};
  for (double n : {1e4, 1e5}) {
    if (quick && n > 1e4) continue;
    fem::Solid s = elastic_block(n);
    loads::WettedEdges w;
    for (std::size_t e = 0; e < s.triangles(); ++e)
      for (std::size_t c = 0; c < 3; ++c) {
        w.a.push_back(s.mesh().tri[3 * e + c]);
        w.b.push_back(s.mesh().tri[3 * e + (c + 1) % 3]);
      }
    std::vector<double> zero(ex2.node_count(), 0.0), tiny(ex2.node_count(), 1e-300);
    for (std::int64_t j = 0; j <= ex2.ny; ++j)
      for (std::int64_t i = 0; i <= ex2.nx; ++i)
        if (std::hypot(ex2.x(i), ex2.y(j)) < 0.3) zero[ex2.node(i, j)] = tiny[ex2.node(i, j)] = 1e8;
    std::vector<double> f(2 * s.nodes());
    loads::TractionWork work;
    const int calls = std::max(3, static_cast<int>(3e6 / static_cast<double>(w.size())));
    const auto time = [&](const std::vector<double>& p) {
      return [&] {
        for (int k = 0; k < calls; ++k)
          loads::add_grid_pressure_forces(w, s.x.data(), s.y.data(), ex2, p, 1.0, f.data(),
                                          f.data() + s.nodes(), work);
      };
    };
    omp_set_num_threads(1);
    std::vector<double> all, skip;
    for (int r = 0; r < 5; ++r) {
      all.push_back(seconds_of(time(tiny)));
      skip.push_back(seconds_of(time(zero)));
    }
    print_pair(fmt::format("gas load, {} edges, all / skip, 1 thread", w.size()),
               {median(all) / calls, median(skip) / calls}, "ms a call", 1e3);
    const auto t = one_and_two(5, time(zero));
    print_pair(fmt::format("gas load, {} edges, skip", w.size()),
               {t.first / calls, t.second / calls}, "ms a call", 1e3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  fmt::print(
      "bench_threads: wall times at 1 and 2 threads, alternating, in one run; load "
      "average {} at the start\n",
      load_average());
  fmt::print("{:<44} {:>10} {:>10} {:>8}\n", "", "1 thread", "2 threads", "speed-up");
  thresholds();
  elastic(quick);
  mapping(quick);
  gas_load(quick);
  const double end = quick ? 1e-4 : 5e-4;
  for (bool contact_on : {false, true}) {
    std::pair<double, double> t;
    omp_set_num_threads(1);
    t.first = borehole(contact_on, end);
    omp_set_num_threads(2);
    t.second = borehole(contact_on, end);
    omp_set_num_threads(1);
    print_pair(fmt::format("borehole to {} ms, contact {}", 1e3 * end, contact_on ? "on" : "off"),
               t, "s the run", 1.0);
  }
  fmt::print("load average {} at the end\n", load_average());
  return 0;
}
