// A block sliding on a rigid wall with Coulomb friction (docs/CONTACT.md §4, §6): pressed
// onto the wall y = 0 by a constant load F on its top nodes and launched along it at v0, it
// decelerates at exactly mu N / m while every node in contact slides (|v_t| >> v_s, so the
// regularised law is mu N to (v_s / v)² / 2). Exact answer: the tangential momentum changes
// by -mu times the wall's normal impulse, step by step, and the normal impulse is F t plus the
// block's vertical momentum (bounded: it rocks on the penalty springs), so the mean
// deceleration tends to mu F / m. The first is a round-off match, not an order in dt: the
// central-difference kicks change the momentum by h times the nodal forces, the friction of
// each node is -mu times its own normal force, and the wall impulse is accumulated with the
// same kicks (fem::Solid::step), so no time-discretisation error enters that balance.
// The energy balance (kinetic + strain + contact + friction work = external work + initial)
// is asserted with the friction work of the half kicks (contact::Statistics::friction_power)
// and converges as dt².
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/material/elasticity.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace blast::solid::contact {
namespace {

constexpr double kE = 28e9, kNu = 0.1, kRho = 4200;
constexpr double kW = 0.1, kH = 0.05;  // the block (m)
constexpr double kMu = 0.5, kV0 = 2.0, kSlip = 1e-6;
constexpr double kLoad = 5e3;  // N, total, on the top nodes

/// The constant load -F on the top nodes (equal shares).
class TopLoad : public fem::ExternalLoad {
 public:
  explicit TopLoad(std::vector<std::size_t> top) : top_(std::move(top)) {}
  void add(const fem::Solid&, double, std::span<double>, std::span<double> fy) override {
    for (const std::size_t n : top_) fy[n] -= kLoad / static_cast<double>(top_.size());
  }

 private:
  std::vector<std::size_t> top_;
};

struct Outcome {
  double dt, mass, t;
  double impulse_y;     ///< N s, the wall's normal impulse
  double dpx, py;       ///< kg m/s, tangential momentum change, vertical momentum at the end
  double deceleration;  ///< m/s², (v0 - mean v_x(t)) / t
  double energy_error;  ///< largest |residual| / external work + initial
  double min_slip;      ///< m/s, slowest node behind the wall
};

Outcome slide(double safety, double end_time) {
  fem::Solid s(mesh::structured_rectangle(0, 0, kW, kH, 8, 4),
               material::StVenantKirchhoff{material::lame(kE, kNu, material::Plane::strain)}, kRho,
               1.0);
  std::vector<std::size_t> top;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.vx[n] = kV0;
    if (s.y[n] > kH - 1e-12) top.push_back(n);
  }
  s.set_load(std::make_unique<TopLoad>(top));
  const double p = 10 * kE;
  s.set_contact(std::make_unique<Contact>(Parameters{.penalty = p, .friction = kMu,
                                                     .slip_velocity = kSlip},
                                          std::vector<Wall>{{0, 0, 0, 1}}),
                kE, true);
  s.compute_forces(0, true);
  const fem::Diagnostics d0 = s.diagnostics();
  const double e0 = d0.kinetic + d0.strain + d0.contact;
  Outcome o{};
  o.dt = safety * s.critical_time_step();
  o.min_slip = kV0;
  const int steps = static_cast<int>(std::ceil(end_time / o.dt));
  for (int k = 1; k <= steps; ++k) {
    s.step(o.dt, k * o.dt, true);
    const fem::Diagnostics d = s.diagnostics();
    o.energy_error = std::max(o.energy_error, std::abs(fem::energy_residual(d, e0)) /
                                                  (std::abs(d.external_work) + e0));
    for (std::size_t n = 0; n < s.nodes(); ++n)
      if (s.y[n] < 0) o.min_slip = std::min(o.min_slip, std::abs(s.vx[n]));
  }
  const fem::Diagnostics d = s.diagnostics();
  o.t = steps * o.dt;
  o.mass = d.mass;
  o.impulse_y = d.wall_impulse_y;
  o.dpx = d.momentum_x - d0.momentum_x;
  o.py = d.momentum_y;
  o.deceleration = (kV0 - d.momentum_x / d.mass) / o.t;
  std::printf(
      "sliding block safety %.2f: dt %.3e s, %d steps to %.3e s; dpx %.9g, -mu impulse_y %.9g "
      "kg m/s (rel. diff %.2e); deceleration %.6g m/s^2, mu F / m %.6g (rel. diff %.2e); "
      "slowest sliding node %.3f m/s; energy balance error %.3e\n",
      safety, o.dt, steps, o.t, o.dpx, -kMu * o.impulse_y,
      std::abs(o.dpx + kMu * o.impulse_y) / (kMu * o.impulse_y), o.deceleration,
      kMu * kLoad / o.mass, std::abs(o.deceleration / (kMu * kLoad / o.mass) - 1), o.min_slip,
      o.energy_error);
  return o;
}

TEST(SlidingBlock, DeceleratesAtMuNOverM) {
  const Outcome o = slide(0.9, 5e-3);
  const double exact = kMu * kLoad / o.mass;
  ASSERT_GT(o.min_slip, 1e3 * kSlip) << "every node in contact slides";
  // Friction impulse = -mu normal impulse to round-off and the regularisation (v_s/v)^2/2.
  EXPECT_NEAR(o.dpx, -kMu * o.impulse_y, 1e-10 * kMu * o.impulse_y);
  // Normal impulse = F t + the vertical momentum (the wall and the load are the only forces).
  EXPECT_NEAR(o.impulse_y, kLoad * o.t + o.py, 1e-10 * kLoad * o.t);
  // Hence the deceleration: mu (F t + p_y) / (m t); p_y is the rocking, asserted small.
  EXPECT_NEAR(o.deceleration, exact * (1 + o.py / (kLoad * o.t)), 1e-9 * exact);
  EXPECT_NEAR(o.deceleration, exact, 0.02 * exact);
}

TEST(SlidingBlock, EnergyBalanceWithFrictionConvergesAsDtSquared) {
  const Outcome a = slide(0.8, 1e-3), b = slide(0.4, 1e-3);
  const double order = std::log2(a.energy_error / b.energy_error);
  std::printf("sliding block energy error %.3e -> %.3e, observed order %.2f\n", a.energy_error,
              b.energy_error, order);
  EXPECT_LT(a.energy_error, 1e-3);
  EXPECT_GT(order, 1.7);
}

}  // namespace
}  // namespace blast::solid::contact
