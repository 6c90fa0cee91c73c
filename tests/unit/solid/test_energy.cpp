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
#include <memory>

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

/// A 1 x 0.5 m block of rock whose left edge takes the pressure `pulse`, forces evaluated.
std::unique_ptr<Solid> pressed_block(loads::PressurePulse pulse) {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, 1.0, 0.5, 20, 10);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(m, nullptr);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::left)] = true;
  auto s = std::make_unique<Solid>(
      std::move(m), material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
      4200, 1.0);
  s->set_load(std::make_unique<loads::UniformPressureLoad>(loads::wetted_edges(edges, wet), pulse));
  s->compute_forces(0.0, true);
  return s;
}

TEST(Energy, PressureWorkEqualsEnergyGained) {
  // A block with a pressurised edge: external work (trapezoidal) = kinetic + strain energy.
  const std::unique_ptr<Solid> block = pressed_block(loads::PressurePulse{1e7, 2e-5, 0});
  Solid& s = *block;
  const double dt = 0.9 * s.critical_time_step();
  for (int k = 1; k <= 3000; ++k) s.step(dt, k * dt, k == 3000);
  const Diagnostics d = s.diagnostics();
  EXPECT_GT(d.external_work, 0);
  EXPECT_NEAR(d.kinetic + d.strain, d.external_work, 1e-3 * d.external_work);
  EXPECT_GT(d.momentum_x, 0);
}

/// The largest |residual| / external work over a run of a block whose left edge takes a
/// pressure step at t = 0 (the load a pressure front gives the hole wall), with the step
/// lengths of `lengths` (times 0.9 of the CFL bound) taken in turn, 20 steps each (a
/// window's). `without`: the same figure with the changes of length after the first step left
/// out of the residual (the first step's is the start from diagnostics() at last_dt 0);
/// `booked`: Diagnostics::step_change at the end, less the first step's.
double worst_balance(std::initializer_list<double> lengths, double& without, double& booked) {
  // 1e5 Pa: strains of 1e-6, where the law is linear to 1e-6, so the balance of each step is
  // exact to that (docs/STRESS.md, "A step of another length").
  const std::unique_ptr<Solid> block = pressed_block(loads::PressurePulse{1e5, 0, 0});
  Solid& s = *block;
  const double dt = 0.9 * s.critical_time_step();
  double t = 0, worst = 0, first = 0;
  without = 0;
  for (int k = 0; k < 600; ++k) {
    const double h = dt * std::data(lengths)[static_cast<std::size_t>(k / 20) % lengths.size()];
    t += h;
    s.step(h, t, true);
    const Diagnostics d = s.diagnostics();
    if (k == 0) first = d.step_change;
    const double r = energy_residual(d, 0);
    worst = std::max(worst, std::abs(r) / d.external_work);
    without = std::max(without, std::abs(r - (d.step_change - first)) / d.external_work);
    booked = d.step_change - first;
  }
  return worst;
}

TEST(Energy, StepsOfChangingLengthKeepTheBalanceUnderASuddenLoad) {
  // Central differences conserve (1/2) v^{n-1/2} M v^{n+1/2} + U - W exactly for a linear
  // system, but that energy is one step length's: a step of another length continues from the
  // same state with (1/8) Σ m a² (dt² - dt_old²) less of it. Under a sudden load (large a) that
  // read as a balance error of 1.4e-2 in Example 2 on the 96² G-mesh, falling as dt² with the
  // solid's step (docs/STRESS.md). With the change booked, the balance is the linear one's.
  double without = 0, booked = 0;
  const double steady = worst_balance({1.0}, without, booked);
  std::printf("one step length: largest |residual| / W %.3e (%.3e without the first step's "
              "change of length)\n", steady, without);
  EXPECT_EQ(booked, 0.0);
  EXPECT_LT(steady, 1e-6);
  const double changing = worst_balance({1.0, 0.5, 0.8, 0.25}, without, booked);
  std::printf("lengths 1, 0.5, 0.8, 0.25 in turn: largest |residual| / W %.3e with the changes "
              "booked (%.3e J after the first step), %.3e without\n",
              changing, booked, without);
  EXPECT_LT(changing, 1e-6);
  EXPECT_GT(without, 1e-3) << "the set-up must make the change of length matter";
}

}  // namespace
}  // namespace blast::solid::fem
