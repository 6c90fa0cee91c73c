// Contact in a rock that erodes (docs/CONTACT.md §11, docs/STRESS.md): a pair that is first
// seen overlapped (a crushed or inverted triangle exposed by erosion or a split) gets no energy
// from that overlap, only from the penetration beyond it, and the energy is the exact potential
// of its forces; the contact energy of an eroded triangle's pairs leaves with it into the
// eroded energy. (The step bound on motion: tests/unit/solid/test_motion_bound_load.cpp.)
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace blast::solid {
namespace {

/// Two triangles, c (nodes 0-2) fixed and t (nodes 3-5) shifted by (dx, dy) so that its
/// right-angle corner pokes into c's hypotenuse.
struct Pair {
  std::vector<double> x{0.0, 1.0, 0.0, 0.0, 1.0, 0.0}, y{0.0, 0.0, 1.0, 0.0, 0.0, 1.0};
  std::vector<double> vx = std::vector<double>(6, 0.0), vy = vx, fx = vx, fy = vx;
  std::vector<std::int32_t> tri{0, 1, 2, 3, 4, 5};
  std::vector<std::uint8_t> active{1, 1};
  Pair(double dx, double dy) {
    for (int i = 3; i < 6; ++i) x[static_cast<std::size_t>(i)] += dx, y[static_cast<std::size_t>(i)] += dy;
  }
  void move_t(double dx, double dy) {
    for (std::size_t i = 3; i < 6; ++i) x[i] += dx, y[i] += dy;
  }
  double run(contact::Contact& c) {
    fx.assign(6, 0.0);
    fy.assign(6, 0.0);
    c.add_forces(tri, active, x, y, vx, vy, 1.0, fx, fy);
    return c.energy();
  }
  double largest_force() const {
    double f = 0;
    for (std::size_t i = 0; i < 6; ++i) f = std::max(f, std::hypot(fx[i], fy[i]));
    return f;
  }
};

constexpr double kPenalty = 1e9;  // Pa

TEST(ErodingContact, APairFirstSeenOverlappedGetsNoEnergyFromTheOverlap) {
  Pair s(0.4, 0.4);  // t's corner (0.4, 0.4) lies 0.1 sqrt(2) inside c's hypotenuse
  contact::Contact counted({.penalty = kPenalty, .count_first_overlap = true});
  const double e_counted = s.run(counted);
  contact::Contact c({.penalty = kPenalty});
  const double e = s.run(c);
  std::printf("first seen overlapped: energy %.3e J (counting the overlap: %.3e J), force %.3e N\n",
              e, e_counted, s.largest_force());
  EXPECT_GT(e_counted, 1e6) << "the set-up overlaps";
  EXPECT_EQ(e, 0.0);
  EXPECT_EQ(s.largest_force(), 0.0);
  ASSERT_EQ(c.first_seen_energy().size(), 1u);
  EXPECT_EQ(c.first_seen_energy()[0], e_counted);
}

TEST(ErodingContact, TheEnergyBeyondTheFirstOverlapIsThePotentialOfItsForces) {
  // First seen at the overlap E0; pushed deeper by d the energy is (sqrt(E) - sqrt(E0))²
  // and the forces its exact gradient (central finite differences of the energy).
  Pair s(0.4, 0.4);
  contact::Contact c({.penalty = kPenalty, .skin = 1.0});
  s.run(c);
  const double e0 = c.first_seen_energy()[0];
  s.move_t(-0.02, -0.01);
  const double e = s.run(c);
  contact::Contact full({.penalty = kPenalty, .count_first_overlap = true});
  Pair ref = s;
  const double e_full = ref.run(full);
  EXPECT_NEAR(e, std::pow(std::sqrt(e_full) - std::sqrt(e0), 2), 1e-12 * e);
  const std::vector<double> gx = s.fx, gy = s.fy;
  const double h = 1e-7;
  double worst = 0, scale = 0;
  for (std::size_t n = 0; n < 6; ++n)
    for (int axis = 0; axis < 2; ++axis) {
      std::vector<double>& coord = axis == 0 ? s.x : s.y;
      contact::Contact probe = c;  // the same first-seen energy, not re-seen
      coord[n] += h;
      const double ep = s.run(probe);
      probe = c;
      coord[n] -= 2 * h;
      const double em = s.run(probe);
      coord[n] += h;
      const double f = axis == 0 ? gx[n] : gy[n];
      worst = std::max(worst, std::abs(f + (ep - em) / (2 * h)));
      scale = std::max(scale, std::abs(f));
    }
  std::printf("beyond the first overlap: E0 %.4e J, E %.4e J, |f + dE/dx| %.2e of %.3e N\n", e0,
              e, worst, scale);
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(ErodingContact, SeparatingAndComingBackIsANewContact) {
  Pair s(0.4, 0.4);
  contact::Contact c({.penalty = kPenalty, .skin = 1.0});
  s.run(c);
  s.move_t(0.05, 0.05);  // less overlap: the first-seen energy follows it down
  EXPECT_EQ(s.run(c), 0.0);
  const double less = c.first_seen_energy()[0];
  s.move_t(0.2, 0.2);  // apart (still a candidate)
  EXPECT_EQ(s.run(c), 0.0);
  EXPECT_EQ(c.first_seen_energy()[0], 0.0);
  s.move_t(-0.25, -0.25);  // back to the first-seen position: a new contact, penalised whole
  contact::Contact full({.penalty = kPenalty, .count_first_overlap = true});
  Pair ref = s;
  EXPECT_GT(less, 0.0);
  EXPECT_EQ(s.run(c), ref.run(full));
}

TEST(ErodingContact, TwoTrianglesExposedOverlappedKeepTheirEnergyToRoundOff) {
  // t takes part from the second evaluation on (as erosion exposes a crushed neighbour),
  // overlapping c and moving away from it at 3 m/s: kinetic + contact energy stay what they
  // were before it took part. Counting the first overlap the pair would gain E0 from nothing.
  for (const bool counted : {false, true}) {
    Pair s(0.4, 0.4);
    s.active = {1, 0};
    for (std::size_t i = 3; i < 6; ++i) s.vx[i] = s.vy[i] = 3.0 / std::sqrt(2.0);
    contact::Contact c({.penalty = kPenalty, .count_first_overlap = counted});
    const double mass = 1.0, dt = 1e-4;  // kg per node, s
    auto kinetic = [&] {
      double k = 0;
      for (std::size_t i = 0; i < 6; ++i) k += 0.5 * mass * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
      return k;
    };
    double energy = s.run(c);
    const double before = kinetic() + energy;
    s.active = {1, 1};
    c.invalidate();
    energy = s.run(c);
    double worst = std::abs(kinetic() + energy - before);
    for (int step = 0; step < 200; ++step) {  // kick-drift-kick with the contact forces
      for (std::size_t i = 0; i < 6; ++i) {
        s.vx[i] += 0.5 * dt * s.fx[i] / mass, s.vy[i] += 0.5 * dt * s.fy[i] / mass;
        s.x[i] += dt * s.vx[i], s.y[i] += dt * s.vy[i];
      }
      energy = s.run(c);
      for (std::size_t i = 0; i < 6; ++i)
        s.vx[i] += 0.5 * dt * s.fx[i] / mass, s.vy[i] += 0.5 * dt * s.fy[i] / mass;
      worst = std::max(worst, std::abs(kinetic() + energy - before));
    }
    std::printf("exposed overlapped (first overlap %s): energy before %.6e J, worst change %.3e J\n",
                counted ? "counted" : "not counted", before, worst);
    if (counted)
      EXPECT_GT(worst, 1e3 * before) << "the counted overlap makes energy: the test can fail";
    else
      EXPECT_LE(worst, 1e-14 * before);
  }
}

// Two loose triangles, c = (0, 1, 2) and t = (3, 4, 5), seen apart once, then t moved 0.25 m
// into c: a Solid with contact energy, as both tests below start.
std::unique_ptr<fem::Solid> two_triangles_in_contact() {
  mesh::Mesh m;
  m.x = {0.0, 1.0, 0.0, 0.6, 1.6, 0.6};
  m.y = {0.0, 0.0, 1.0, 0.6, 0.6, 1.6};
  m.tri = {0, 1, 2, 3, 4, 5};
  auto s = std::make_unique<fem::Solid>(
      std::move(m), material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
      4200, 1.0);
  s->set_contact(std::make_unique<contact::Contact>(contact::Parameters{.penalty = kPenalty, .skin = 1.0}),
                 28e9, true);
  s->compute_forces(0.0, true);  // seen apart
  EXPECT_EQ(s->diagnostics().contact, 0.0);
  for (std::size_t i = 3; i < 6; ++i) s->x[i] -= 0.25, s->y[i] -= 0.25;  // into c
  s->compute_forces(0.0, true);
  return s;
}

TEST(ErodingContact, AnErodedTrianglesPairEnergyLeavesWithIt) {
  // Two loose triangles in contact in a Solid: eroding one moves its pairs' contact energy
  // into the eroded energy, so the residual does not change.
  const std::unique_ptr<fem::Solid> solid = two_triangles_in_contact();
  fem::Solid& s = *solid;
  const fem::Diagnostics before = s.diagnostics();
  ASSERT_GT(before.contact, 0.0);
  const double booked = s.erode(1);
  const fem::Diagnostics after = s.diagnostics();
  std::printf("eroded: contact %.6e -> %.6e J, eroded %.6e J, residual %.3e -> %.3e J\n",
              before.contact, after.contact, after.eroded, fem::energy_residual(before, 0),
              fem::energy_residual(after, 0));
  EXPECT_EQ(after.contact, 0.0);
  EXPECT_EQ(booked, after.eroded);
  EXPECT_NEAR(after.eroded, before.contact + before.strain, 1e-12 * before.contact);
  EXPECT_NEAR(fem::energy_residual(after, 0), fem::energy_residual(before, 0),
              1e-12 * before.contact);
}

TEST(ErodingContact, AnErodedTriangleStaysOutOfContactWhenASplitGivesItAFace) {
  // A split pass marks every triangle of a split node's fan that gets a crack face
  // (fracture::Fracture::refresh_boundary), eroded ones included. An eroded triangle is a free
  // particle set, crushed and often inverted: back in contact, its pairs were energy from
  // nothing (E / 100 to 0.25 ms: 3.8e6 J of residual; measured in
  // docs/STRESS.md, "Eroded triangles back in contact"). Here t is eroded, marked again as a
  // split pass does, and its free nodes move on into c: no contact energy, no force, the
  // residual unchanged.
  const std::unique_ptr<fem::Solid> solid = two_triangles_in_contact();
  fem::Solid& s = *solid;
  ASSERT_GT(s.diagnostics().contact, 0.0);
  s.erode(1);
  const double residual = fem::energy_residual(s.diagnostics(), 0);
  s.mark_free_edge(1);  // what a split pass at one of its nodes does
  s.mesh_changed();
  s.compute_forces(0.0, true);
  double worst = 0;
  for (int step = 1; step <= 4; ++step) {  // its free nodes move on into c
    for (std::size_t i = 3; i < 6; ++i) s.x[i] -= 0.05, s.y[i] -= 0.05;
    s.compute_forces(0.0, true);
    worst = std::max(worst, std::abs(s.diagnostics().contact));
  }
  const double moved = fem::energy_residual(s.diagnostics(), 0);
  std::printf("eroded and marked again: contact mask %d, largest contact energy %.3e J, residual "
              "%.6e -> %.6e J\n",
              static_cast<int>(s.contact_mask()[1]), worst, residual, moved);
  EXPECT_EQ(s.contact_mask()[1], 0);
  EXPECT_EQ(worst, 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.fx[i], 0.0);
    EXPECT_EQ(s.fy[i], 0.0);
  }
  EXPECT_EQ(moved, residual);
}

}  // namespace
}  // namespace blast::solid
