// bench_fdem — throughput of the whole solid step with fracture (issue 5). Run from a
// release build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_fdem
//   build/release/bin/bench_fdem [steps=800]
// A 1 x 1 m block with a 0.05 m circular hole, Gmsh mesh of about 1e4 triangles (Morton
// order), SVK plane strain, the hole wall under a prescribed pressure rising to 100 MPa over
// 20 us (it cracks within the run), f_t = 5 MPa, G_f = 50 N/m. Prints triangle-steps per
// second of s.step + fracture.split over the run (one thread), with fracture and contact on
// (penalty 10 E, switched on by the first split, the step then honouring its stiffness),
// fracture only, and both off, and how much cracked. Issue 5's target: >= 8 M/s with both on.
#include "solid_solver/contact/contact.hpp"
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

void run(bool fracture_on, bool contact_on, int steps) {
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
  loads::EdgeLoad* edge_load = s.set_load(std::make_unique<loads::UniformPressureLoad>(
      loads::wetted_edges(edges, wet), loads::PressurePulse{1e8, 2e-5, 0}));
  std::unique_ptr<fracture::Fracture> f;
  if (fracture_on) {
    f = std::make_unique<fracture::Fracture>(s, fracture::Params{5e6, 50, 1.0, true, 28e9}, edges,
                                             wet);
    f->set_load(edge_load);
  }
  if (contact_on) {
    s.set_contact(std::make_unique<contact::Contact>(contact::Parameters{.penalty = 10 * 28e9}),
                  28e9, false);  // one intact body: no search before a split
  }
  s.compute_forces(0, false);
  // The same time step in every run (the contact-stable one when contact may switch on),
  // so that each run covers the same physical time and cracks alike.
  const double dt = 0.9 * contact::stable_time_step(s.cfl_time_step(), 28e9, 10 * 28e9);
  const std::size_t nt = s.triangles();
  std::size_t split_ns = 0;
  const auto t0 = Clock::now();
  for (int k = 1; k <= steps; ++k) {
    s.step(dt, k * dt, false);
    if (f) {
      const auto a = Clock::now();
      f->split(k * dt);
      split_ns += static_cast<std::size_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - a).count());
    }
  }
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  fmt::print(
      "fracture {:3}, contact {:3}: {} triangles, {} steps to {:.2e} s in {:.3f} s: {:.2f} M "
      "triangle-steps/s",
      fracture_on ? "on" : "off", contact_on ? "on" : "off", nt, steps, steps * dt, sec,
      static_cast<double>(nt) * steps / sec * 1e-6);
  if (f)
    fmt::print(
        "; split passes {:.1f} % of the time; {} cracked triangles, {} split nodes, {} "
        "crack faces, {} wetted edges",
        100.0 * static_cast<double>(split_ns) * 1e-9 / sec, f->cracks().cracked_count,
        f->split_nodes(), f->crack_faces(), f->wetted().size());
  if (const contact::Contact* c = s.contact())
    fmt::print("; contact {}: {} triangles, {} candidates, {} in contact, {} rebuilds",
               s.contact_searching() ? "searching" : "never searched", c->statistics().triangles,
               c->statistics().candidates, c->statistics().in_contact, c->statistics().rebuilds);
  fmt::print("{}\n", s.finite() ? "" : " (NOT FINITE)");
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 800;  // ~2e-4 s at the contact step
  run(true, true, steps);
  run(true, false, steps);
  run(false, false, steps);
  return 0;
}
