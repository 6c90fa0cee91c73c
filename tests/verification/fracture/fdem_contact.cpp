// Fracture and contact together in fem::Solid (docs/FDEM.md): a single intact body never
// searches for contact until its first split; a mesh in pieces searches from the start; a
// block broken by its radial velocity and thrown against a rigid wall stays in front of it,
// its momentum changes by the wall's impulse, and its energy balances.
#include "scene_model.hpp"
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/fragments/label.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace blast::solid::fracture {
namespace {

nlohmann::json breaking_block(double vx) {
  return {{"model", "fdem"},
          {"geometry", {{"type", "rectangle"}, {"size", {0.2, 0.2}}}},
          {"mesh", {{"element_size", 0.008}}},
          {"material", {{"young", 28e9}, {"poisson", 0.1}, {"density", 4200}}},
          {"initial_velocity", {{"radial", 20.0}, {"uniform", {vx, 0.0}}}},
          {"fracture", {{"model", "rankine"}, {"tensile_strength", 1e6}, {"fracture_energy", 5}}}};
}

TEST(FdemContact, AnIntactBodySearchesNothingUntilItsFirstSplit) {
  // The plate of hole_plate.cpp: the pressure on its hole rises over 50 us.
  const nlohmann::json solid = testing::hole_plate_solid();
  Model m = testing::model_from_scene(solid);
  fem::Solid& s = *m.solid;
  attach_load(m,
              std::make_unique<loads::UniformPressureLoad>(m.fracture()->wetted(), m.prescribed));
  ASSERT_TRUE(m.contact() != nullptr) << "solid.contact.model auto: on with fracture";
  s.compute_forces(0, true);
  const double dt_intact = s.critical_time_step();
  EXPECT_EQ(dt_intact, s.cfl_time_step());
  double t = 0;
  int steps = 0, before = 0;
  std::size_t rebuilds_before = 0;
  while (t < 3e-4 && !s.contact_searching()) {
    const double dt = m.safety * s.critical_time_step();
    s.step(dt, t + dt, false);
    t += dt;
    ++steps;
    rebuilds_before = std::max(rebuilds_before, m.contact()->statistics().rebuilds);
    if (!s.contact_searching()) ++before;
    m.fracture()->split(t);
  }
  ASSERT_TRUE(s.contact_searching()) << "the first split switches contact on";
  const double dt_contact = s.critical_time_step();
  const double expected = contact::stable_time_step(s.cfl_time_step(), 28e9, 10 * 28e9);
  for (int k = 0; k < 5; ++k) {
    const double dt = m.safety * s.critical_time_step();
    s.step(dt, t + dt, false);
    t += dt;
    m.fracture()->split(t);
  }
  const contact::Statistics& st = m.contact()->statistics();
  std::printf(
      "fdem: %d steps without a contact search (%zu candidate builds), first split at %.3e s "
      "(%zu split nodes); 5 steps later %zu builds, %zu triangles with a free edge, %zu "
      "candidates; step %.3e -> %.3e s (ratio %.4f, sqrt(E/(E+6p)) = %.4f)\n",
      before, rebuilds_before, t, m.fracture()->split_nodes(), st.rebuilds, st.triangles,
      st.candidates, dt_intact, dt_contact, dt_contact / s.cfl_time_step(), std::sqrt(1.0 / 61.0));
  EXPECT_GT(before, 10);
  EXPECT_EQ(rebuilds_before, 0u) << "no contact search before the first split";
  EXPECT_GE(st.rebuilds, 1u);
  EXPECT_GT(st.triangles, 0u);
  EXPECT_DOUBLE_EQ(dt_contact, expected);
}

TEST(FdemContact, AMeshInPiecesSearchesFromTheStart) {
  mesh::Mesh a = mesh::structured_rectangle(0, 0, 0.1, 0.1, 4, 4);
  const mesh::Mesh b = mesh::structured_rectangle(0.2, 0, 0.1, 0.1, 4, 4);
  const auto offset = static_cast<std::int32_t>(a.nodes());
  a.x.insert(a.x.end(), b.x.begin(), b.x.end());
  a.y.insert(a.y.end(), b.y.begin(), b.y.end());
  for (const std::int32_t n : b.tri) a.tri.push_back(n + offset);
  Model m;
  m.young = 1e9;
  m.solid = std::make_unique<fem::Solid>(
      std::move(a), material::StVenantKirchhoff{material::lame(1e9, 0.25, material::Plane::strain)},
      2000, 1.0);
  attach_contact(m, {{"model", "auto"},
                     {"penalty_factor", 10.0},
                     {"friction", 0.0},
                     {"walls", nlohmann::json::array()}});
  EXPECT_TRUE(m.contact() == nullptr) << "auto without fracture or walls: no contact";
  attach_contact(m, {{"model", "on"},
                     {"penalty_factor", 10.0},
                     {"friction", 0.0},
                     {"walls", nlohmann::json::array()}});
  ASSERT_TRUE(m.contact() != nullptr);
  EXPECT_TRUE(m.solid->contact_searching()) << "two bars: contact from the start";
  m.solid->compute_forces(0, true);
  EXPECT_EQ(m.contact()->statistics().rebuilds, 1u);
}

TEST(FdemContact, FragmentsThrownAgainstAWallStayInFrontOfIt) {
  nlohmann::json scene = breaking_block(-30.0);  // 30 m/s towards the wall, 20 m/s radial
  const double wall_x = -0.102;                  // the block spans [-0.1, 0.1]
  scene["contact"] = {{"walls", {{{"point", {wall_x, 0.0}}, {"normal", {1.0, 0.0}}}}}};
  Model m = testing::model_from_scene(scene);
  fem::Solid& s = *m.solid;
  ASSERT_TRUE(s.contact_searching()) << "walls: contact from the start";
  s.compute_forces(0, true);
  const fem::Diagnostics d0 = s.diagnostics();
  const double e0 = d0.kinetic + d0.strain + d0.contact;
  double t = 0, deepest = 0, worst_balance = 0, hit = 0;
  int steps = 0;
  while (t < 4e-4) {
    const double dt = m.safety * s.critical_time_step();
    s.step(dt, t + dt, true);
    t += dt;
    ++steps;
    m.fracture()->split(t);
    for (std::size_t n = 0; n < s.nodes(); ++n) deepest = std::max(deepest, wall_x - s.x[n]);
    const fem::Diagnostics d = s.diagnostics();
    worst_balance = std::max(worst_balance, std::abs(fem::energy_balance_error(d, e0)));
    if (hit == 0 && d.wall_impulse_x > 0) hit = t;
  }
  s.compute_forces(t, true);
  const fem::Diagnostics d = s.diagnostics();
  const double dpx = d.momentum_x - d0.momentum_x, dpy = d.momentum_y - d0.momentum_y;
  const int pieces = fragments::label(s.mesh().tri, s.nodes()).count;
  std::printf(
      "wall: %d steps to %.1e s, first wall force at %.2e s, %d fragments, %zu split nodes; "
      "deepest node behind the wall %.3e m (element 0.008 m); momentum change (%.6g, %.6g) "
      "kg m/s, wall impulse (%.6g, %.6g) N s (of |p0| = %.6g); mean velocity x %.3f -> %.3f "
      "m/s; contact energy %.4g J, %zu pairs; relative energy balance error: worst %.3e, "
      "end %.3e\n",
      steps, t, hit, pieces, m.fracture()->split_nodes(), deepest, dpx, dpy, d.wall_impulse_x,
      d.wall_impulse_y, std::abs(d0.momentum_x), d0.momentum_x / d0.mass, d.momentum_x / d.mass,
      d.contact, d.contact_pairs, worst_balance, fem::energy_balance_error(d, e0));
  EXPECT_GT(hit, 0.0) << "the block reaches the wall";
  EXPECT_GE(pieces, 20);
  EXPECT_GT(d.momentum_x / d.mass, d0.momentum_x / d0.mass + 10) << "the wall slows it down";
  EXPECT_LT(deepest, 0.01 * 0.008) << "no node deeper than 1 % of an element behind the wall";
  EXPECT_NEAR(dpx, d.wall_impulse_x, 1e-9 * std::abs(d0.momentum_x));
  EXPECT_NEAR(dpy, d.wall_impulse_y, 1e-9 * std::abs(d0.momentum_x));
  EXPECT_LT(worst_balance, 5e-3);
  EXPECT_EQ(check_mesh(s, m.fracture()->boundary()), "");
}

}  // namespace
}  // namespace blast::solid::fracture
