// S5 (docs/PHYSICS.md §4): two equal bars colliding at ±v0. Each bar is a structured_rectangle
// (length L, height H), merged into one Mesh with separate nodes, a small gap between them;
// rollers on every node (u_y = 0): uniaxial strain, so the bar wave speed is the plane-strain
// P-wave speed c = c_p = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)). Stepped by fem::Solid
// with the contact forces as its ExternalLoad (contact::ContactLoad), dt = safety ×
// stable_time_step(h_min / c_p, E, p). Exact answer for elastic bars: contact lasts 2L/c,
// the velocities are swapped, momentum stays zero. The energy error is printed against the
// penalty and the time step (docs/CONTACT.md §6).
#include "solid_solver/contact/contact_load.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/material/elasticity.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::solid::contact {
namespace {

constexpr double kE = 28e9, kNu = 0.1, kRho = 4200;  // rock (docs/PHYSICS.md §2)
constexpr double kL = 1.0, kH = 0.04, kGap = 1e-4, kV0 = 1.0;
constexpr int kNx = 50, kNy = 2;

struct Outcome {
  double penalty_factor, safety, dt;
  int steps;
  double first, last;      ///< s, first and last time with a pair in contact
  double v_left, v_right;  ///< m/s, mean velocities of the bars at the end
  double momentum;         ///< kg m/s, largest |total momentum| over the run
  double energy_error;     ///< largest |E(t) - E(0)| / E(0), E = K (mid-step) + U + E_contact
  double final_energy_error;
  double c;             ///< m/s, bar wave speed
  double bar_momentum;  ///< kg m/s, m v0 of one bar
};

mesh::Mesh two_bars() {
  mesh::Mesh m = mesh::structured_rectangle(0, 0, kL, kH, kNx, kNy);
  const mesh::Mesh r = mesh::structured_rectangle(kL + kGap, 0, kL, kH, kNx, kNy);
  const auto offset = static_cast<std::int32_t>(m.nodes());
  for (std::size_t n = 0; n < r.nodes(); ++n) m.add_node(r.x[n], r.y[n]);
  for (const std::int32_t i : r.tri) m.tri.push_back(i + offset);
  return m;
}

Outcome collide(double penalty_factor, double safety, double kappa) {
  fem::Solid s(two_bars(),
               material::StVenantKirchhoff{material::lame(kE, kNu, material::Plane::strain)}, kRho,
               1.0);
  const std::size_t half = s.nodes() / 2;  // nodes [0, half) are the left bar's
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.vx[n] = n < half ? kV0 : -kV0;
    s.constrain(n, false, true);  // rollers: uniaxial strain
  }
  const double p = penalty_factor * kE;
  Contact contact({.penalty = p});
  s.set_load(std::make_unique<ContactLoad>(contact, triangles_with_free_edge(s.mesh())));
  const double c = material::p_wave_speed(material::lame(kE, kNu, material::Plane::strain), kRho);
  const double dt = safety * stable_time_step(s.critical_time_step(), kE, p, kappa);
  const double t_end = kGap / (2 * kV0) + 2.6 * kL / c;
  Outcome o{penalty_factor, safety, dt, 0, -1, -1, 0, 0, 0, 0, 0, c, 0};
  s.compute_forces(0.0, true);
  auto total = [&] {
    const fem::Diagnostics d = s.diagnostics();
    return d.kinetic_midstep + d.strain + contact.energy();
  };
  const double e0 = total();
  double m_bar = 0;
  for (std::size_t n = 0; n < half; ++n) m_bar += s.mass[n];
  o.bar_momentum = m_bar * kV0;
  double t = 0;
  while (t < t_end) {
    t += dt;
    s.step(dt, t, true);
    ++o.steps;
    if (contact.statistics().in_contact > 0) {
      if (o.first < 0) o.first = t;
      o.last = t;
    }
    const fem::Diagnostics d = s.diagnostics();
    o.momentum = std::max(o.momentum, std::abs(d.momentum_x));
    o.energy_error = std::max(o.energy_error, std::abs(total() - e0) / e0);
  }
  o.final_energy_error = std::abs(total() - e0) / e0;
  double pl = 0, pr = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) (n < half ? pl : pr) += s.mass[n] * s.vx[n];
  o.v_left = pl / m_bar;
  o.v_right = pr / m_bar;
  return o;
}

void print_header() {
  std::printf(
      "| p / E | kappa | dt / dt_contact | dt (s) | steps | contact / (2L/c) | v_left / v0 | "
      "v_right / v0 | max abs(P) / (m v0) | max energy error | final energy error |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

void print(const Outcome& o, double kappa) {
  std::printf("| %g | %g | %g | %.3e | %d | %.4f | %.4f | %.4f | %.1e | %.2e | %.2e |\n",
              o.penalty_factor, kappa, o.safety, o.dt, o.steps, (o.last - o.first) * o.c / (2 * kL),
              o.v_left / kV0, o.v_right / kV0, o.momentum / o.bar_momentum, o.energy_error,
              o.final_energy_error);
}

TEST(S5CollidingBars, MomentumZeroContactLasts2LOverCVelocitiesSwapped) {
  std::printf(
      "S5: L = %g m, %d x %d cells a bar, rollers (c = c_p), v0 = %g m/s, gap %g m; "
      "dt_contact = stable_time_step(h_min / c_p, E, p, kappa)\n",
      kL, kNx, kNy, kV0, kGap);
  print_header();
  double err[3][2];
  const double factors[3] = {1.0, 10.0, 100.0}, safeties[2] = {0.9, 0.45};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      const Outcome o = collide(factors[i], safeties[j], kContactStiffness);
      print(o, kContactStiffness);
      err[i][j] = o.energy_error;
      ASSERT_GT(o.first, 0.0) << "the bars never touched";
      EXPECT_NEAR((o.last - o.first) * o.c / (2 * kL), 1.0, 0.05);
      EXPECT_NEAR(o.v_left / kV0, -1.0, 0.05);
      EXPECT_NEAR(o.v_right / kV0, 1.0, 0.05);
      EXPECT_LT(o.momentum / o.bar_momentum, 1e-12);
      EXPECT_LT(o.energy_error, 0.05);
    }
  for (int i = 0; i < 3; ++i)
    std::printf("p = %gE: halving dt divides the largest energy error by %.2f\n", factors[i],
                err[i][0] / err[i][1]);
  // For the record (docs/CONTACT.md §5): docs/PHYSICS.md §3's factor sqrt(E / (E + p)), kappa = 1.
  std::printf("docs/PHYSICS.md §3's factor (kappa = 1), not asserted:\n");
  print_header();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) print(collide(factors[i], safeties[j], 1.0), 1.0);
}

// The same bar against a rigid wall (a nodal penalty, docs/CONTACT.md §5): it bounces back
// at -v0 after 2L/c, and the bar's momentum change equals the impulse of the reported wall
// force (trapezoidal, as the kick-drift-kick scheme applies it) to round-off.
TEST(S5CollidingBars, BarBouncesOffAWallWithTheReportedImpulse) {
  fem::Solid s(mesh::structured_rectangle(0, 0, kL, kH, kNx, kNy),
               material::StVenantKirchhoff{material::lame(kE, kNu, material::Plane::strain)}, kRho,
               1.0);
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.vx[n] = -kV0;
    s.constrain(n, false, true);
  }
  const double p = 10 * kE;
  Contact contact({.penalty = p}, {Wall{-kGap, 0.0, 1.0, 0.0}});
  s.set_load(std::make_unique<ContactLoad>(contact, triangles_with_free_edge(s.mesh())));
  const double c = material::p_wave_speed(material::lame(kE, kNu, material::Plane::strain), kRho);
  const double dt = 0.9 * stable_time_step(s.critical_time_step(), kE, p);
  s.compute_forces(0.0, true);
  double m = 0, p0 = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) m += s.mass[n], p0 += s.mass[n] * s.vx[n];
  const double e0 = s.diagnostics().kinetic_midstep;
  double t = 0, first = -1, last = -1, impulse = 0, worst = 0;
  double f_old = contact.wall_forces()[0][0];
  while (t < kGap / kV0 + 2.6 * kL / c) {
    t += dt;
    s.step(dt, t, true);
    const double f_new = contact.wall_forces()[0][0];
    impulse += 0.5 * dt * (f_old + f_new);
    f_old = f_new;
    if (contact.statistics().wall_nodes > 0) {
      if (first < 0) first = t;
      last = t;
    }
    const fem::Diagnostics d = s.diagnostics();
    worst = std::max(worst, std::abs(d.kinetic_midstep + d.strain + contact.energy() - e0) / e0);
  }
  const double p1 = s.diagnostics().momentum_x;
  std::printf(
      "wall, p = 10E, safety 0.9: contact / (2L/c) = %.4f, v / v0 = %.4f, "
      "|dP - impulse| / (m v0) = %.1e, max energy error %.2e\n",
      (last - first) * c / (2 * kL), p1 / m / kV0, std::abs(p1 - p0 - impulse) / (m * kV0), worst);
  ASSERT_GT(first, 0.0);
  EXPECT_NEAR((last - first) * c / (2 * kL), 1.0, 0.05);
  EXPECT_NEAR(p1 / m / kV0, 1.0, 0.05);
  EXPECT_LT(std::abs(p1 - p0 - impulse) / (m * kV0), 1e-12);
  EXPECT_LT(worst, 0.05);
}

}  // namespace
}  // namespace blast::solid::contact
