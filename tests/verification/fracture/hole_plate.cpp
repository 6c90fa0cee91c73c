// A plate with a circular hole under a prescribed rising pressure on the hole wall (solid only,
// solid.prescribed_pressure, the model built by solid_solver/setup.cpp from the scene): it cracks
// radially from the hole. The crack faces start at the hole, run radially, and the wetted edges
// grow with exactly the crack faces connected to the hole.
#include "scene_model.hpp"
#include "solid_solver/fracture/fracture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

namespace blast::solid::fracture {
namespace {

struct Stats {
  std::vector<std::uint8_t> hole;                        ///< per component root: holds a hole edge
  std::size_t faces = 0, faces_at_hole = 0, radial = 0;  ///< radial: of those at the hole
  double worst = 0;                                      ///< degrees off radial, at the hole
};

struct Components {  // boundary edges joined at their nodes
  std::vector<std::int32_t> p;
  explicit Components(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::int32_t find(std::int32_t a) {
    while (p[static_cast<std::size_t>(a)] != a)
      a = p[static_cast<std::size_t>(a)] =
          p[static_cast<std::size_t>(p[static_cast<std::size_t>(a)])];
    return a;
  }
};

/// The crack faces of the boundary now: how many, how many connected to the hole, how
/// radial those are; and the boundary's components (through its nodes), returned.
Components crack_stats(const fem::Solid& s, const Fracture& f, Stats& st) {
  const auto& b = f.boundary();
  // Components of the boundary through its nodes; which of them hold the hole wall.
  Components c(s.nodes());
  for (std::size_t k = 0; k < b.size(); ++k)
    c.p[static_cast<std::size_t>(c.find(b.a[k]))] = c.find(b.b[k]);
  st.hole.assign(s.nodes(), 0);
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.side[k] == mesh::Side::hole) st.hole[static_cast<std::size_t>(c.find(b.a[k]))] = 1;
  st.faces = st.faces_at_hole = st.radial = 0;
  st.worst = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.side[k] != mesh::Side::crack) continue;
    ++st.faces;
    if (!st.hole[static_cast<std::size_t>(c.find(b.a[k]))]) continue;
    ++st.faces_at_hole;
    const auto a = static_cast<std::size_t>(b.a[k]), e = static_cast<std::size_t>(b.b[k]);
    const double mx = 0.5 * (s.mesh().x[a] + s.mesh().x[e]),
                 my = 0.5 * (s.mesh().y[a] + s.mesh().y[e]);
    const double dx = s.mesh().x[e] - s.mesh().x[a], dy = s.mesh().y[e] - s.mesh().y[a];
    const double cosine = std::abs(dx * mx + dy * my) / (std::hypot(dx, dy) * std::hypot(mx, my));
    st.worst = std::max(st.worst, std::acos(std::min(1.0, cosine)) * 180 / M_PI);
    if (cosine > std::cos(35 * M_PI / 180)) ++st.radial;
  }
  return c;
}

/// The explicit run to `end`, splitting after every step; the crack statistics of the first
/// split pass that made faces.
struct PlateRun {
  Stats first;
  bool have_first = false;
  int steps = 0;
  bool contact_on = false;
};

PlateRun run_to(Model& m, double end) {
  fem::Solid& s = *m.solid;
  Fracture& f = *m.fracture();
  s.compute_forces(0, true);
  double dt = m.safety * s.critical_time_step();
  PlateRun r;
  r.contact_on = s.contact_searching();
  for (double t = 0; t < end; t += dt, ++r.steps) {
    s.step(dt, t + dt, false);
    if (f.split(t + dt).new_faces > 0 && !r.have_first) {
      crack_stats(s, f, r.first);
      r.have_first = true;
    }
    if (s.contact_searching() != r.contact_on)  // the first split: the step honours contact
      r.contact_on = true, dt = m.safety * s.critical_time_step();
  }
  return r;
}

/// The wetted boundary edges that are crack faces, and those that are neither crack faces
/// connected to the hole nor the hole wall.
struct Wetted {
  std::size_t cracks = 0, off_crack = 0;
};

Wetted wetted_edges(const Fracture& f, const Stats& last, Components& c) {
  const auto& b = f.boundary();
  const auto& w = f.wetted();
  Wetted out;
  for (std::size_t k = 0; k < b.size(); ++k) {
    bool wet = false;
    for (std::size_t j = 0; j < w.size() && !wet; ++j) wet = w.a[j] == b.a[k] && w.b[j] == b.b[k];
    if (!wet) continue;
    if (b.side[k] == mesh::Side::crack) {
      ++out.cracks;
      if (!last.hole[static_cast<std::size_t>(c.find(b.a[k]))]) ++out.off_crack;
    } else if (b.side[k] != mesh::Side::hole) {
      ++out.off_crack;
    }
  }
  return out;
}

TEST(HolePlate, CracksRadiallyFromThePressurisedHole) {
  const nlohmann::json solid = testing::hole_plate_solid();
  Model m = testing::model_from_scene(solid);
  ASSERT_TRUE(m.fracture() != nullptr);
  fem::Solid& s = *m.solid;
  Fracture& f = *m.fracture();
  attach_load(m, std::make_unique<loads::UniformPressureLoad>(f.wetted(), m.prescribed));
  const std::size_t wet0 = f.wetted().size();
  const double end = 6e-5;
  const PlateRun r = run_to(m, end);
  const Stats& first = r.first;
  EXPECT_TRUE(r.contact_on) << "contact switched on by the splits";
  ASSERT_TRUE(s.finite());
  EXPECT_EQ(check_mesh(s, f.boundary()), "");
  Stats last;
  Components c = crack_stats(s, f, last);
  const Wetted wet = wetted_edges(f, last, c);
  const auto& w = f.wetted();
  std::printf(
      "hole plate: first split pass: %zu crack faces, %zu connected to the hole, %zu of "
      "them within 35 deg of radial (worst %.1f deg)\n",
      first.faces, first.faces_at_hole, first.radial, first.worst);
  std::printf(
      "hole plate: %d steps to %.1e s, %zu cracked triangles, %zu split nodes, %zu crack "
      "faces (%zu connected to the hole, %zu of them within 35 deg of radial, worst %.1f "
      "deg); wetted %zu -> %zu (%zu crack faces); dissipated %.3f J\n",
      r.steps, end, f.cracks().cracked_count, f.split_nodes(), last.faces, last.faces_at_hole,
      last.radial, last.worst, wet0, w.size(), wet.cracks, s.diagnostics().dissipated);
  ASSERT_TRUE(r.have_first);
  EXPECT_GT(first.faces, 0u);
  EXPECT_EQ(first.faces_at_hole, first.faces) << "the first cracks start at the hole";
  EXPECT_GT(last.faces_at_hole, 100u);
  EXPECT_GT(static_cast<double>(last.radial), 0.6 * static_cast<double>(last.faces_at_hole));
  EXPECT_GT(w.size(), wet0);
  EXPECT_EQ(w.size(), wet0 + wet.cracks) << "only crack faces join the wetted edges";
  EXPECT_EQ(wet.cracks, last.faces_at_hole) << "the crack faces joined to the hole are wetted";
  EXPECT_EQ(wet.off_crack, 0u);
}

}  // namespace
}  // namespace blast::solid::fracture
