// bench_fdem — throughput of the whole solid step with fracture (issue 5). Run from a
// release build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_fdem
//   build/release/bin/bench_fdem [steps]
// A 1 x 1 m block with a 0.05 m circular hole, Gmsh mesh of about 1e4 triangles (Morton
// order), SVK plane strain, the hole wall under a prescribed pressure rising to 100 MPa over
// 20 us (it cracks within the run), f_t = 5 MPa, G_f = 50 N/m. Prints triangle-steps per
// second of s.step + fracture.split over the run (one thread), with fracture on and off, and
// how much cracked. Contact is not in the step yet (the lead integrates it).
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace {

using namespace blast::solid;
using Clock = std::chrono::steady_clock;

void run(bool fracture_on, int steps) {
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.05}, {"offset", {0.0, 0.0}}}}};
  mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.0155, true);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::hole)] = true;
  fem::Solid s(std::move(gen.mesh),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
  loads::UniformPressureLoad load(loads::wetted_edges(edges, wet),
                                  loads::PressurePulse{1e8, 2e-5, 0});
  s.set_load(&load);
  std::unique_ptr<fracture::Fracture> f;
  if (fracture_on) {
    f = std::make_unique<fracture::Fracture>(s, fracture::Params{5e6, 50, 1.0, true, 28e9}, edges,
                                             wet);
    f->set_load(&load);
  }
  s.compute_forces(0, false);
  const double dt = 0.9 * s.critical_time_step();
  const std::size_t nt = s.triangles();
  const auto t0 = Clock::now();
  for (int k = 1; k <= steps; ++k) {
    s.step(dt, k * dt, false);
    if (f) f->split(k * dt);
  }
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  fmt::print(
      "fracture {:3}: {} triangles, {} steps to {:.2e} s in {:.3f} s: {:.2f} M triangle-steps/s",
      fracture_on ? "on" : "off", nt, steps, steps * dt, sec,
      static_cast<double>(nt) * steps / sec * 1e-6);
  if (f)
    fmt::print("; {} cracked triangles, {} split nodes, {} crack faces, {} wetted edges",
               f->cracks().cracked_count, f->split_nodes(), f->crack_faces(), f->wetted().size());
  fmt::print("{}\n", s.finite() ? "" : " (NOT FINITE)");
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 100;
  run(true, steps);
  run(false, steps);
  return 0;
}
