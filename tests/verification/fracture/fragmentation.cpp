// A block with a strong radial initial velocity and a low tensile strength breaks into at
// least 50 fragments; the mesh check runs after every split (asserts, dev build) and at the
// end: no inverted or dangling element. Fragments counted by fragments::label.
#include "scene_model.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/fragments/label.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::solid::fracture {
namespace {

TEST(Fragmentation, ABlockBreaksIntoAtLeastFiftyFragments) {
  const nlohmann::json solid = {
      {"model", "fdem"},
      {"geometry", {{"type", "rectangle"}, {"size", {0.2, 0.2}}}},
      {"mesh", {{"element_size", 0.008}}},
      {"material", {{"young", 28e9}, {"poisson", 0.1}, {"density", 4200}}},
      {"initial_velocity", {{"radial", 20.0}}},
      {"fracture", {{"model", "rankine"}, {"tensile_strength", 1e6}, {"fracture_energy", 5}}}};
  Model m = testing::model_from_scene(solid);
  fem::Solid& s = *m.solid;
  Fracture& f = *m.fracture();
  s.compute_forces(0, true);
  ASSERT_TRUE(s.contact() != nullptr) << "contact auto: on with fracture";
  EXPECT_FALSE(s.contact_searching()) << "one intact body: no search before the first split";
  const double e0 = s.diagnostics().kinetic + s.diagnostics().strain;
  double t = 0;
  int steps = 0, passes = 0;
  std::string check;
  while (t < 3e-4) {
    const double dt = m.safety * s.critical_time_step();
    s.step(dt, t + dt, false);
    t += dt;
    ++steps;
    if (f.split(t).new_nodes > 0) {
      ++passes;
      if (check.empty()) check = check_mesh(s, f.boundary());
    }
  }
  s.compute_forces(t, true);
  const fragments::Labels pieces = fragments::label(s.mesh().tri, s.nodes());
  const fem::Diagnostics d = s.diagnostics();
  const double balance = fem::energy_balance_error(d, e0);
  std::printf(
      "fragmentation: contact %s, %zu pairs in contact at the end, contact energy %.4g J; "
      "relative energy balance error %.3e\n",
      s.contact_searching() ? "on" : "off", d.contact_pairs, d.contact, balance);
  std::printf(
      "fragmentation: %d steps to %.1e s, %d split passes, %zu cracked triangles of %zu, "
      "%zu split nodes, %zu crack faces, %d fragments; energy: kinetic %.4g + strain %.4g + "
      "dissipated %.4g = %.4g J of %.4g J\n",
      steps, t, passes, f.cracks().cracked_count, s.triangles(), f.split_nodes(), f.crack_faces(),
      pieces.count, d.kinetic, d.strain, d.dissipated, d.kinetic + d.strain + d.dissipated, e0);
  EXPECT_EQ(check, "") << "after a split";
  EXPECT_EQ(check_mesh(s, f.boundary()), "") << "at the end";
  EXPECT_GE(pieces.count, 50);
  EXPECT_TRUE(s.finite());
  EXPECT_LT(d.kinetic + d.strain + d.dissipated, 1.01 * e0);
  EXPECT_TRUE(s.contact_searching());
  EXPECT_LT(std::abs(balance), 2e-3) << "kinetic + strain + dissipated + contact = initial";
}

}  // namespace
}  // namespace blast::solid::fracture
