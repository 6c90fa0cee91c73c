// The borehole block of configs/verification/borehole-block.json (docs/FDEM.md): a free
// 1 x 1 m block with a 0.1 m borehole under a prescribed 100 MPa pulse breaks into fragments
// with contact and friction. Nothing acts on it from outside but the gas in the hole, whose
// pressure on a closed gas boundary has no resultant, so its net momentum stays at round-off
// of the nodes' momenta, and the energy balance (kinetic + strain + dissipated + contact +
// friction work = external work) holds through full fragmentation.
#include "scene_model.hpp"
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/fragments/label.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace blast::solid::fracture {
namespace {

nlohmann::json borehole_block() {
  std::ifstream in(BLAST_SOURCE_DIR "/configs/verification/borehole-block.json");
  EXPECT_TRUE(in.good()) << "configs/verification/borehole-block.json";
  return nlohmann::json::parse(in).at("solid");
}

struct Outcome {
  double balance_error = 0;  ///< relative, at the end
  double worst_balance = 0;  ///< relative, worst over the run
  double momentum = 0;       ///< |Σ m v| (kg m/s), worst relative to Σ |m v| over the run
  double momentum_ratio = 0;
  double friction_work = 0, external_work = 0;
  double friction_work_at_evaluation = 0;  ///< J, -∫ power at the evaluation dt
  int fragments = 0;
  std::size_t split_nodes = 0, wetted = 0;
};

Outcome run_block(double friction, bool wet, double end_time) {
  nlohmann::json solid = borehole_block();
  solid["contact"]["friction"] = friction;
  solid["fracture"]["wet_cracks"] = wet;
  Model m = testing::model_from_scene(solid);
  fem::Solid& s = *m.solid;
  attach_load(m,
              std::make_unique<loads::UniformPressureLoad>(m.fracture()->wetted(), m.prescribed));
  s.compute_forces(0, true);
  Outcome o;
  double t = 0, next = 0;
  while (t < end_time * (1 - 1e-12)) {
    const double dt = std::min(m.safety * s.critical_time_step(), end_time - t);
    s.step(dt, t + dt, true);
    t += dt;
    // The friction work as counted before (the power at the evaluation only), for the report.
    if (s.contact_searching()) o.friction_work_at_evaluation -= dt * m.contact()->statistics().friction_power_now;
    m.fracture()->split(t);
    const fem::Diagnostics d = s.diagnostics();
    double sum = 0;
    for (std::size_t n = 0; n < s.nodes(); ++n) sum += s.mass[n] * std::hypot(s.vx[n], s.vy[n]);
    const double p = std::hypot(d.momentum_x, d.momentum_y);
    if (sum > 0 && p / sum > o.momentum_ratio) o.momentum_ratio = p / sum, o.momentum = p;
    o.worst_balance = std::max(o.worst_balance, std::abs(fem::energy_balance_error(d, 0)));
    if (t >= next) {
      std::printf(
          "borehole mu %.1f wet %d: t %.3e s momentum (%.4g, %.4g) sum|mv| %.4g balance %.3e "
          "external %.4g friction %.4g contact %.4g dissipated %.4g split nodes %zu\n",
          friction, wet, t, d.momentum_x, d.momentum_y, sum, fem::energy_balance_error(d, 0),
          d.external_work, d.friction_work, d.contact, d.dissipated, m.fracture()->split_nodes());
      next += 5e-5;
    }
  }
  const fem::Diagnostics d = s.diagnostics();
  o.balance_error = fem::energy_balance_error(d, 0);
  o.friction_work = d.friction_work;
  o.external_work = d.external_work;
  o.fragments = fragments::label(s.mesh().tri, s.nodes()).count;
  o.split_nodes = m.fracture()->split_nodes();
  o.wetted = m.fracture()->wetted().size();
  std::printf(
      "borehole mu %.1f wet %d to %.2e s: %d fragments, %zu split nodes, %zu wetted edges; "
      "energy balance error end %.3e worst %.3e (friction work %.4g J of external %.4g J); "
      "worst |momentum| / sum |m v| %.3e (|momentum| %.3e kg m/s); friction work counted at "
      "the evaluation only %.4g J (balance error %.3e)\n",
      friction, wet, t, o.fragments, o.split_nodes, o.wetted, o.balance_error, o.worst_balance,
      o.friction_work, o.external_work, o.momentum_ratio, o.momentum,
      o.friction_work_at_evaluation,
      o.balance_error + (o.friction_work_at_evaluation - o.friction_work) / o.external_work);
  return o;
}

TEST(BoreholeBlock, WetFacesWithFriction) {
  const Outcome o = run_block(0.6, true, 5e-4);
  EXPECT_LT(std::abs(o.balance_error), 1e-2);
  EXPECT_LT(o.momentum_ratio, 1e-6);
}

TEST(BoreholeBlock, WetFacesWithoutFriction) {
  const Outcome o = run_block(0.0, true, 5e-4);
  EXPECT_LT(std::abs(o.balance_error), 1e-2);
  EXPECT_LT(o.momentum_ratio, 1e-6);
}

TEST(BoreholeBlock, DryFacesWithoutFriction) {
  const Outcome o = run_block(0.0, false, 5e-4);
  EXPECT_LT(std::abs(o.balance_error), 1e-2);
  EXPECT_LT(o.momentum_ratio, 1e-6);
}

}  // namespace
}  // namespace blast::solid::fracture
