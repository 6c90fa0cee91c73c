// An undamped elastic run conserves total energy (Done-when 3 of issue 4): kinetic plus strain
// energy within 0.1 % over 10^4 central-difference steps at the CFL bound times 0.9. The kinetic
// energy is the scheme's own, (1/2) v^{n-1/2} M v^{n+1/2} (solid_solver/fem/solid.hpp); the
// whole-step one is printed beside it (it fluctuates by O((w dt)²) in the highest modes, about
// 0.3 % here: docs/SOLID.md).
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/loads/pressure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blast::solid::fem {
namespace {

struct Drift {
  double midstep = 0;    ///< of the scheme's invariant (mid-step kinetic energy)
  double wholestep = 0;  ///< of the whole-step kinetic plus strain energy
};

Drift energy_drift(const material::Law& law, double amplitude) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1.0, 0.5, 20, 10);
  mesh::reorder_morton(m);
  Solid s(std::move(m), law, 4200, 1.0);
  for (std::size_t n = 0; n < s.nodes(); ++n) {  // a free-free bending and shearing motion
    s.vx[n] = amplitude * std::sin(M_PI * s.y[n] / 0.5) * std::cos(M_PI * s.x[n]);
    s.vy[n] = amplitude * std::sin(2 * M_PI * s.x[n]);
  }
  s.compute_forces(0.0, true);
  const double e0 = s.diagnostics().kinetic + s.diagnostics().strain;
  const double dt = 0.9 * s.critical_time_step();
  Drift worst;
  for (int k = 1; k <= 10000; ++k) {
    const bool sample = k % 50 == 0;
    s.step(dt, k * dt, sample);
    if (sample) {
      const Diagnostics d = s.diagnostics();
      worst.wholestep = std::max(worst.wholestep, std::abs(d.kinetic + d.strain - e0) / e0);
      worst.midstep = std::max(worst.midstep, std::abs(d.kinetic_midstep + d.strain - e0) / e0);
    }
  }
  EXPECT_TRUE(s.finite());
  return worst;
}

TEST(Energy, UndampedStVenantKirchhoffConservesEnergy) {
  const Drift drift = energy_drift(
      material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)}, 5.0);
  std::printf("largest relative energy error over 1e4 steps (SVK, plane strain): %.3e "
              "(whole-step kinetic energy: %.3e)\n", drift.midstep, drift.wholestep);
  EXPECT_LT(drift.midstep, 1e-3);
}

TEST(Energy, UndampedNeoHookeanPlaneStressConservesEnergy) {
  const Drift drift =
      energy_drift(material::NeoHookean{material::lame(28e9, 0.3, material::Plane::stress)}, 20.0);
  std::printf("largest relative energy error over 1e4 steps (neo-Hookean, plane stress): %.3e "
              "(whole-step kinetic energy: %.3e)\n", drift.midstep, drift.wholestep);
  EXPECT_LT(drift.midstep, 1e-3);
}

TEST(Energy, DampingDissipatesAndTheBalanceCloses) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1.0, 0.5, 16, 8);
  Solid s(std::move(m), material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
          4200, 1.0);
  for (std::size_t n = 0; n < s.nodes(); ++n) s.vy[n] = 3.0 * std::sin(2 * M_PI * s.x[n]);
  s.damping = 2000.0;
  s.compute_forces(0.0, true);
  const double e0 = s.diagnostics().kinetic;
  const double dt = 0.9 * s.critical_time_step();
  for (int k = 1; k <= 2000; ++k) s.step(dt, k * dt, k == 2000);
  const Diagnostics d = s.diagnostics();
  EXPECT_LT(d.kinetic + d.strain, 0.5 * e0);
  // Work of the damping force: balance within 1 % of the initial energy.
  EXPECT_NEAR(d.kinetic + d.strain + d.damping_work, e0, 1e-2 * e0);
}

TEST(Energy, PressureWorkEqualsEnergyGained) {
  // A block with a pressurised edge: external work (trapezoidal) = kinetic + strain energy.
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1.0, 0.5, 20, 10);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(m, nullptr);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::left)] = true;
  Solid s(std::move(m), material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
          4200, 1.0);
  s.set_load(std::make_unique<loads::UniformPressureLoad>(loads::wetted_edges(edges, wet),
                                                          loads::PressurePulse{1e7, 2e-5, 0}));
  s.compute_forces(0.0, true);
  const double dt = 0.9 * s.critical_time_step();
  for (int k = 1; k <= 3000; ++k) s.step(dt, k * dt, k == 3000);
  const Diagnostics d = s.diagnostics();
  EXPECT_GT(d.external_work, 0);
  EXPECT_NEAR(d.kinetic + d.strain, d.external_work, 1e-3 * d.external_work);
  EXPECT_GT(d.momentum_x, 0);
}

}  // namespace
}  // namespace blast::solid::fem
