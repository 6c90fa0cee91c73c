// Threads in the solid (docs/SOLID.md, "Threads"): a short fracturing run of the borehole
// block (1 x 1 m, 0.1 m hole, 100 MPa pulse, E 50 GPa, nu 0.25, f_t 10 MPa, G_f 50 N/m) gives
// the same bits run twice at one thread and twice at two, and the same bits at one thread as
// at two and at three (the design's promise: corner forces gathered in element order, sums in
// fixed node blocks, the crack path on one thread in element order; with contact, the contact
// on one thread beside the forces, its loops' tasks writing their own entries). The nodal forces gathered through
// the node -> corner lists equal a plain scatter of the element forces after nodes split. The
// solid-volume mapping (eq. 28) in its threaded chunks: the same bits at one and two threads,
// and the clipping reference to round-off. The G-grid gas load on many edges: the same bits
// at one, two and three threads as edge by edge (the serial loop's additions in its order); the
// CFL and motion bounds' minima the same at both, and the one-pass bounds those of the two
// calls. An elastic rock stepped with the kick in the force loop's region: the same bits.
// The erosion check's scan on the threads: the same eroded triangles and weakest one. The
// bounds' pass over the nodes gives the per-triangle bits; the node -> corner lists updated
// at each split hold a rebuild's.
#include "common/grid/solid_volume.hpp"
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/loads/grid_traction.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

namespace {

using namespace blast::solid;

constexpr double kYoung = 50e9;

/// The borehole block with fracture (and contact when asked), hole wall loaded.
struct Borehole {
  std::unique_ptr<fem::Solid> s;
  std::unique_ptr<fracture::Fracture> f;

  explicit Borehole(bool contact) {
    const nlohmann::json geo = {
        {"type", "block_with_hole"},
        {"size", {1.0, 1.0}},
        {"centre", {0.0, 0.0}},
        {"hole", {{"shape", "circle"}, {"size", 0.1}, {"offset", {0.0, 0.0}}}}};
    mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.0155, true);
    const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
    std::array<bool, mesh::kSides> wet{};
    wet[static_cast<std::size_t>(mesh::Side::hole)] = true;
    s = std::make_unique<fem::Solid>(
        std::move(gen.mesh),
        material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)}, 4200,
        1.0);
    loads::EdgeLoad* load = s->set_load(std::make_unique<loads::UniformPressureLoad>(
        loads::wetted_edges(edges, wet), loads::PressurePulse{1e8, 2e-5, 1e-4}));
    f = std::make_unique<fracture::Fracture>(
        *s, fracture::Params{.tensile_strength = 10e6, .fracture_energy = 50, .young = kYoung},
        edges, wet);
    f->set_load(load);
    if (contact)
      s->set_contact(
          std::make_unique<contact::Contact>(contact::Parameters{.penalty = 10 * kYoung}), kYoung,
          false);
  }

  /// `steps` steps of 0.9 x the contact-stable step (the same in every run), split passes
  /// after each, the energy every 10th.
  void run(int steps) {
    s->compute_forces(0, true);
    const double dt = 0.9 * contact::stable_time_step(s->cfl_time_step(), kYoung, 10 * kYoung);
    for (int k = 1; k <= steps; ++k) {
      s->step(dt, k * dt, k % 10 == 0);
      f->split(k * dt);
    }
  }
};

/// Everything a run leaves that the threads could change, as bits.
struct Outcome {
  std::vector<double> values;
  std::size_t nodes = 0, cracked = 0, split = 0;
  std::uint64_t beside = 0;  ///< steps with the contact beside the forces
};

Outcome run_with(int threads, bool contact, int steps) {
  omp_set_num_threads(threads);
  Borehole b(contact);
  b.run(steps);
  omp_set_num_threads(1);
  const fem::Solid& s = *b.s;
  Outcome o;
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy})
    o.values.insert(o.values.end(), v->begin(), v->end());
  const fem::Diagnostics d = s.diagnostics();
  o.values.insert(o.values.end(),
                  {d.kinetic, d.kinetic_midstep, d.strain, d.external_work, d.dissipated,
                   d.momentum_x, d.momentum_y, d.max_speed, d.contact});
  o.nodes = s.nodes();
  o.cracked = b.f->cracks().cracked_count;
  o.split = b.f->split_nodes();
  o.beside = s.steps_beside_contact();
  return o;
}

/// Index of the first value whose bits differ, or -1.
long first_difference(const Outcome& a, const Outcome& b) {
  if (a.values.size() != b.values.size()) return 0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (std::memcmp(&a.values[i], &b.values[i], sizeof(double)) != 0) return static_cast<long>(i);
  return -1;
}

TEST(Threads, FracturingRunIsBitwiseTheSameAtOneAndTwoThreads) {
  constexpr int kSteps = 300;  // ~7e-5 s: cracks from the hole, nodes split, contact on
  const Outcome one_a = run_with(1, true, kSteps), one_b = run_with(1, true, kSteps);
  const Outcome two_a = run_with(2, true, kSteps), two_b = run_with(2, true, kSteps);
  const Outcome three = run_with(3, true, kSteps);
  // The run must reach the crack path and the splits, else it checks little; at two threads
  // and more, the steps with contact ran it beside the forces (fem::Solid::forces_beside_contact).
  ASSERT_GT(one_a.cracked, 50u);
  ASSERT_GT(one_a.split, 0u);
  EXPECT_EQ(one_a.beside, 0u);
  EXPECT_GT(two_a.beside, 50u);
  EXPECT_EQ(three.beside, two_a.beside);
  EXPECT_EQ(first_difference(one_a, one_b), -1) << "1 thread, two runs";
  EXPECT_EQ(first_difference(two_a, two_b), -1) << "2 threads, two runs";
  EXPECT_EQ(first_difference(one_a, two_a), -1) << "1 thread against 2";
  EXPECT_EQ(first_difference(one_a, three), -1) << "1 thread against 3";
  EXPECT_EQ(one_a.nodes, two_a.nodes);
  EXPECT_EQ(one_a.cracked, two_a.cracked);
}

TEST(Threads, AGasPressureRefusedBesideTheContactIsThrownFromTheStep) {
  // The gas load runs on the second thread while the first evaluates the contact
  // (fem::Solid::forces_beside_contact): a field it refuses must leave Solid::step as the
  // serial step's exception, not end the program (an exception may not leave an OpenMP
  // region).
  omp_set_num_threads(2);
  Borehole b(false);
  const blast::grid::Grid g{.nx = 30, .ny = 30, .x0 = -0.75, .y0 = -0.75, .a = 0.05};
  bool poisoned = false;
  loads::WettedEdges edges = static_cast<loads::EdgeLoad*>(b.s->load())->edges();
  b.f->set_load(b.s->set_load(std::make_unique<loads::GridPressureLoad>(
      std::move(edges), g, [&](double, std::span<double> p) {
        std::fill(p.begin(), p.end(), poisoned ? std::nan("") : 2e5);
      })));
  b.s->set_contact(std::make_unique<contact::Contact>(contact::Parameters{.penalty = 10 * kYoung}),
                   kYoung, true);
  ASSERT_TRUE(b.s->contact_searching());
  b.s->compute_forces(0, true);
  const double dt = 0.9 * contact::stable_time_step(b.s->cfl_time_step(), kYoung, 10 * kYoung);
  b.s->step(dt, dt, false);
  ASSERT_EQ(b.s->steps_beside_contact(), 1u);
  poisoned = true;
  EXPECT_THROW(b.s->step(dt, 2 * dt, false), std::runtime_error);
  EXPECT_EQ(b.s->steps_beside_contact(), 2u);
  omp_set_num_threads(1);
}

TEST(Threads, GatheredForcesEqualAScatterAfterSplits) {
  omp_set_num_threads(2);
  Borehole b(false);
  b.run(300);
  fem::Solid& s = *b.s;
  const std::size_t nodes_before = s.mesh().nodes();
  ASSERT_GT(b.f->split_nodes(), 0u) << "no node split: the lists were never rebuilt";
  ASSERT_GE(s.triangles(), static_cast<std::size_t>(fem::kThreadTriangles));
  s.compute_forces(300.0, false);
  omp_set_num_threads(1);
  std::vector<double> rx(s.nodes(), 0.0), ry(s.nodes(), 0.0);
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    double f[6];
    s.element_forces(e, f);
    const auto [i, j, k] = s.mesh().triangle(e);
    const std::size_t n[3] = {static_cast<std::size_t>(i), static_cast<std::size_t>(j),
                              static_cast<std::size_t>(k)};
    for (std::size_t c = 0; c < 3; ++c) rx[n[c]] += f[2 * c], ry[n[c]] += f[2 * c + 1];
  }
  double scale = 0.0, err = 0.0;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    scale = std::max({scale, std::abs(rx[n]), std::abs(ry[n])});
    err =
        std::max({err, std::abs(s.fx[n] - s.fex[n] - rx[n]), std::abs(s.fy[n] - s.fey[n] - ry[n])});
  }
  EXPECT_EQ(nodes_before, s.nodes());
  EXPECT_LT(err, 1e-12 * scale) << "largest difference " << err << " N of " << scale << " N";
}

TEST(Threads, MappingIsBitwiseTheSameAtOneAndTwoThreads) {
  const nlohmann::json geo = {{"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}}};
  mesh::Mesh m = mesh::make_mesh(geo, 0.012, true).mesh;
  ASSERT_GE(m.triangles(), blast::grid::SolidVolumeMap::kThreadTriangles);
  // Moved off the mesh's lines by a smooth field, so that triangles cross the grid lines.
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    m.x[n] += 1e-3 * std::sin(7 * m.y[n]);
    m.y[n] += 1e-3 * std::cos(5 * m.x[n]);
  }
  const blast::grid::Grid grids[2] = {{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0},
                                      {48, 48, -0.51, -0.51, 1.02 / 48, 1.0}};
  for (const blast::grid::Grid& g : grids) {
    std::vector<double> one(g.node_count()), two(g.node_count()), ref(g.node_count());
    blast::grid::SolidVolumeMap map(g);
    omp_set_num_threads(1);
    map.compute(m.x, m.y, m.tri, one);
    omp_set_num_threads(2);
    map.compute(m.x, m.y, m.tri, two);
    omp_set_num_threads(1);
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0)
        << g.nx << " x " << g.ny << " cells";
    blast::grid::solid_volume_clipped(g, m.x, m.y, m.tri, ref);
    double err = 0, sum = 0;
    for (std::size_t n = 0; n < ref.size(); ++n) err = std::max(err, std::abs(two[n] - ref[n]));
    for (const double v : ref) sum += v;
    EXPECT_LT(err, 1e-13 * sum) << "largest difference " << err << " m3 of " << sum << " m3";
  }
}

/// Every edge of every triangle of a perturbed 1 x 1 m mesh (far more than kThreadEdges),
/// as wetted edges: the load's arithmetic does not care that they are interior.
struct ManyEdges {
  mesh::Mesh m;
  loads::WettedEdges w;
  ManyEdges() {
    const nlohmann::json geo = {
        {"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.02, -0.01}}};
    m = mesh::make_mesh(geo, 0.015, true).mesh;  // ~1e4 triangles: above kThreadTriangles
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      m.x[n] += 1e-3 * std::sin(7 * m.y[n]);
      m.y[n] += 1e-3 * std::cos(5 * m.x[n]);
    }
    for (std::size_t e = 0; e < m.triangles(); ++e)
      for (std::size_t c = 0; c < 3; ++c) {
        w.a.push_back(m.tri[3 * e + c]);
        w.b.push_back(m.tri[3 * e + (c + 1) % 3]);
      }
  }
};

// Solid::step runs its first half kick and drift in the force loop's parallel region (one
// region per step): an elastic rock (no crack band: the elastic kernel's pass) stepped with
// and without the energy gives the same bits twice at each thread count and at 1 as at 2.
TEST(Threads, ElasticSteppingInOneRegionIsBitwiseTheSameAtOneAndTwoThreads) {
  const auto run = [](int threads) {
    ManyEdges me;
    const mesh::Mesh ref = me.m;
    omp_set_num_threads(threads);
    fem::Solid s(std::move(me.m),
                 material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)},
                 4200, 1.0);
    s.damping = 50;  // the damping power's block sums too
    for (std::size_t n = 0; n < s.nodes(); ++n) {
      s.vx[n] = 30 * std::cos(9 * ref.y[n]);
      s.vy[n] = 20 * std::sin(13 * ref.x[n]);
    }
    s.compute_forces(0, true);
    const double dt = 0.5 * s.cfl_time_step();
    for (int k = 1; k <= 40; ++k) s.step(dt, k * dt, k % 4 == 0);
    omp_set_num_threads(1);
    std::vector<double> v;
    for (const auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy})
      v.insert(v.end(), a->begin(), a->end());
    const fem::Diagnostics d = s.diagnostics();
    v.insert(v.end(), {d.strain, d.external_work, d.damping_work, d.kinetic});
    return v;
  };
  const std::vector<double> one_a = run(1), one_b = run(1), two_a = run(2), two_b = run(2);
  ASSERT_EQ(one_a.size(), two_a.size());
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  EXPECT_TRUE(same(one_a, one_b)) << "1 thread, two runs";
  EXPECT_TRUE(same(two_a, two_b)) << "2 threads, two runs";
  EXPECT_TRUE(same(one_a, two_a)) << "1 thread against 2";
  EXPECT_GT(one_a[one_a.size() - 4], 0) << "no strain energy: the rock did not deform";
  EXPECT_GT(one_a[one_a.size() - 2], 0) << "no damping work";
}

TEST(Threads, GridPressureLoadIsBitwiseTheSameAtOneAndTwoThreadsAsEdgeByEdge) {
  const ManyEdges me;
  ASSERT_GE(me.w.size(), 2 * loads::kThreadEdges);
  // Example 2's G-grid; a gauge pressure in a disc (exactly 0 outside: the skipped cells).
  const blast::grid::Grid g{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0};
  std::vector<double> p(g.node_count(), 0.0);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const double x = g.x(i), y = g.y(j), r = std::hypot(x - 0.1, y + 0.05);
      if (r < 0.35) p[g.node(i, j)] = 1e8 * (1 + x - 2 * y * y);
    }
  const std::size_t nn = me.m.nodes();
  const auto forces = [&](int threads) {
    omp_set_num_threads(threads);
    std::vector<double> f(2 * nn, 0.0);
    loads::TractionWork work;
    for (int k = 0; k < 2; ++k)  // twice: the workspace reused
      loads::add_grid_pressure_forces(me.w, me.m.x.data(), me.m.y.data(), g, p, 1.0, f.data(),
                                      f.data() + nn, work);
    omp_set_num_threads(1);
    return f;
  };
  const std::vector<double> one = forces(1), two = forces(2), three = forces(3);
  std::vector<double> serial(2 * nn, 0.0);
  for (int k = 0; k < 2; ++k)
    for (std::size_t e = 0; e < me.w.size(); ++e) {
      loads::WettedEdges single;
      single.a = {me.w.a[e]};
      single.b = {me.w.b[e]};
      loads::add_grid_pressure_forces(single, me.m.x.data(), me.m.y.data(), g, p, 1.0,
                                      serial.data(), serial.data() + nn);
    }
  std::size_t loaded = 0;
  for (const double v : serial) loaded += v != 0;
  ASSERT_GT(loaded, nn / 4) << "the disc should load a good part of the nodes";
  ASSERT_LT(loaded, 2 * nn - nn / 4) << "and leave a good part unloaded";
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0) << "1 against 2";
  EXPECT_EQ(std::memcmp(one.data(), three.data(), one.size() * sizeof(double)), 0) << "1 against 3";
  EXPECT_EQ(std::memcmp(one.data(), serial.data(), one.size() * sizeof(double)), 0)
      << "1 thread against edge by edge";
}

// The erosion check (fem::Erosion::apply) scans the triangles on the threads and erodes
// those past the limit in element order after: a rock crushed along a band gives the same
// eroded triangles, forces and weakest triangle at 1, 2 and 3 threads as one plain loop over
// the triangles finds (the first smallest altitude ratio among those left).
TEST(Threads, ErosionCheckIsBitwiseTheSameAtOneTwoAndThreeThreads) {
  struct Result {
    std::vector<double> forces;
    std::vector<std::uint8_t> eroded;
    fem::Weakest weakest;
    std::size_t count = 0;
    fem::Weakest plain;  ///< the plain loop's weakest over the same state
  };
  const auto run = [](int threads) {
    ManyEdges me;
    const mesh::Mesh ref = me.m;
    fem::Solid s(std::move(me.m),
                 material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)},
                 4200, 1.0);
    fem::Erosion erosion(s, fem::ErosionParams{});
    // A band across the block squashed to 5 % of its height, the rest sheared a little.
    for (std::size_t n = 0; n < s.nodes(); ++n) {
      const double y = ref.y[n];
      s.y[n] = std::abs(y - 0.1) < 0.03 ? 0.1 + 0.05 * (y - 0.1) : y;
      s.x[n] += 1e-3 * std::sin(17 * y);
    }
    s.compute_forces(0, true);
    omp_set_num_threads(threads);
    Result r;
    r.count = erosion.apply(s, 1e-5, 1);
    omp_set_num_threads(1);
    r.weakest = erosion.weakest();
    r.eroded.assign(s.eroded().begin(), s.eroded().end());
    for (const auto* a : {&s.fx, &s.fy}) r.forces.insert(r.forces.end(), a->begin(), a->end());
    r.plain.ratio = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < s.triangles(); ++e) {
      if (s.eroded()[e]) continue;
      const auto [i, j, k] = s.mesh().triangle(e);
      double two_a = 0;
      const double ratio =
          std::sqrt(fem::altitude_squared(s.x.data(), s.y.data(), i, j, k, two_a)) /
          erosion.initial_altitude();
      if (ratio < r.plain.ratio) r.plain = {e, ratio, 0.0};
    }
    return r;
  };
  const Result one = run(1), two = run(2), three = run(3), again = run(2);
  ASSERT_GE(one.eroded.size(), static_cast<std::size_t>(fem::kThreadTriangles))
      << "too few triangles for the threaded scan";
  ASSERT_GT(one.count, 20u) << "the band should erode triangles";
  ASSERT_LT(one.count, one.eroded.size() / 4) << "and leave most of them";
  for (const Result* r : {&two, &three, &again}) {
    EXPECT_EQ(r->count, one.count);
    EXPECT_EQ(r->eroded, one.eroded);
    EXPECT_EQ(std::memcmp(r->forces.data(), one.forces.data(), one.forces.size() * sizeof(double)),
              0);
    EXPECT_EQ(r->weakest.triangle, one.weakest.triangle);
    EXPECT_EQ(std::memcmp(&r->weakest.ratio, &one.weakest.ratio, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&r->weakest.area_ratio, &one.weakest.area_ratio, sizeof(double)), 0);
  }
  EXPECT_EQ(one.weakest.triangle, one.plain.triangle) << "the first smallest ratio";
  EXPECT_EQ(one.weakest.ratio, one.plain.ratio);
}

/// The CFL step and the motion bound (under f + df) of the live triangles the plain way, each
/// triangle's nodes' speeds and accelerations squared and rooted per triangle, as
/// Solid::scan_bounds took them before its pass over the nodes.
std::array<double, 2> plain_bounds(const fem::Solid& s, const std::vector<double>& dfx,
                                   const std::vector<double>& dfy) {
  double h2_min = std::numeric_limits<double>::infinity();
  double motion = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    const auto [i, j, k] = s.mesh().triangle(e);
    double v2 = 0, a2 = 0;
    for (const std::int32_t node : {i, j, k}) {
      const auto n = static_cast<std::size_t>(node);
      const double bx = (s.fx[n] + dfx[n]) * s.imx[n], by = (s.fy[n] + dfy[n]) * s.imy[n];
      v2 = std::max(v2, s.vx[n] * s.vx[n] + s.vy[n] * s.vy[n]);
      a2 = std::max(a2, bx * bx + by * by);
    }
    double two_a = 0;
    const double h2 = fem::altitude_squared(s.x.data(), s.y.data(), i, j, k, two_a);
    h2_min = std::min(h2_min, h2);
    const double bh = fem::kMotionFraction * std::sqrt(h2);
    if (v2 > 0 || a2 > 0)
      motion = std::min(motion, 2 * bh / (std::sqrt(v2) + std::sqrt(v2 + 2 * std::sqrt(a2) * bh)));
  }
  return {std::sqrt(h2_min) / s.p_wave_speed(), motion};
}

TEST(Threads, StepBoundsAreTheSameAtOneAndTwoThreads) {
  ManyEdges me;
  ASSERT_GE(me.m.triangles(), static_cast<std::size_t>(fem::kThreadTriangles));
  const mesh::Mesh ref = me.m;
  fem::Solid s(std::move(me.m),
               material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)},
               4200, 1.0);
  const auto bounds = [&](int threads) {
    omp_set_num_threads(threads);
    const std::array<double, 2> b{s.cfl_time_step(), s.motion_time_step()};
    omp_set_num_threads(1);
    return b;
  };
  const std::array<double, 2> rest = bounds(2);
  EXPECT_TRUE(std::isinf(rest[1])) << "nothing moves: no motion bound at 2 threads";
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.x[n] += 2e-3 * std::sin(11 * ref.x[n] * ref.y[n]);
    s.vx[n] = 30 * std::cos(9 * ref.y[n]);
    s.vy[n] = 20 * std::sin(13 * ref.x[n]);
  }
  s.compute_forces(0, false);
  const std::array<double, 2> one = bounds(1), two = bounds(2);
  EXPECT_EQ(std::memcmp(one.data(), two.data(), sizeof one), 0)
      << "cfl " << one[0] << " / " << two[0] << " s, motion " << one[1] << " / " << two[1] << " s";
  EXPECT_GT(one[0], 0);
  EXPECT_TRUE(std::isfinite(one[1]));
  // The one-pass bounds of the window's step (solid_solver/main.cpp) are the two calls'.
  std::vector<double> dfx(s.nodes()), dfy(s.nodes());
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    dfx[n] = 1e9 * std::cos(7 * ref.x[n]);
    dfy[n] = -2e9 * std::sin(5 * ref.y[n]);
  }
  for (const int threads : {1, 2, 1, 2}) {
    omp_set_num_threads(threads);
    const std::array<double, 2> calls{s.critical_time_step(), s.motion_time_step(dfx, dfy)};
    const std::array<double, 2> pass = s.step_bounds(dfx, dfy);
    omp_set_num_threads(1);
    EXPECT_EQ(std::memcmp(calls.data(), pass.data(), sizeof calls), 0)
        << threads << " threads: critical " << calls[0] << " / " << pass[0] << " s, motion "
        << calls[1] << " / " << pass[1] << " s";
    EXPECT_LT(pass[1], one[1]) << "the extra forces must bind the motion bound";
    // The pass over the nodes first (their square roots once) gives the per-triangle bits.
    omp_set_num_threads(threads);
    const std::array<double, 2> split{s.cfl_time_step(), s.motion_time_step(dfx, dfy)};
    omp_set_num_threads(1);
    const std::array<double, 2> plain = plain_bounds(s, dfx, dfy);
    EXPECT_EQ(std::memcmp(split.data(), plain.data(), sizeof plain), 0)
        << threads << " threads: cfl " << split[0] << " / " << plain[0] << " s, motion "
        << split[1] << " / " << plain[1] << " s";
  }
}

// The node -> corner lists that Solid::split_node updates in place (fem::NodeCorners::split)
// hold what a rebuild from the connectivity holds, list by list and in the same order, after
// splits that move some of a node's triangles to a new node, again and again.
TEST(Threads, NodeCornersAfterSplitsAreARebuildsLists) {
  ManyEdges me;
  std::vector<std::int32_t> conn = me.m.tri;
  const std::size_t nt = me.m.triangles();
  std::size_t nn = me.m.nodes();
  fem::NodeCorners kept;
  kept.build(conn.data(), nt, nn);
  std::size_t splits = 0;
  for (std::size_t e = 0; e < nt; e += 37) {  // the node of corner 0 of every 37th triangle
    const std::int32_t from = conn[3 * e];
    std::vector<std::int32_t> moved;
    // its corners in the triangles of index parity e's, a subset of its fan
    for (std::size_t k = 0; k < 3 * nt; ++k)
      if (conn[k] == from && (k / 3) % 2 == e % 2) moved.push_back(static_cast<std::int32_t>(k));
    const auto fan = static_cast<std::size_t>(kept.end[static_cast<std::size_t>(from)] -
                                              kept.start[static_cast<std::size_t>(from)]);
    if (moved.empty() || moved.size() == fan) continue;  // none or all of them: no split
    const auto added = static_cast<std::int32_t>(nn++);
    for (const std::int32_t k : moved) conn[static_cast<std::size_t>(k)] = added;
    kept.split(from, added, moved);
    ++splits;
  }
  ASSERT_GT(splits, 100u);
  fem::NodeCorners rebuilt;
  rebuilt.build(conn.data(), nt, nn);
  ASSERT_EQ(kept.nodes(), nn);
  for (std::size_t n = 0; n < nn; ++n) {
    const std::vector<std::int32_t> a(kept.corner.begin() + kept.start[n],
                                      kept.corner.begin() + kept.end[n]);
    const std::vector<std::int32_t> b(rebuilt.corner.begin() + rebuilt.start[n],
                                      rebuilt.corner.begin() + rebuilt.end[n]);
    ASSERT_EQ(a, b) << "node " << n;
  }
}

}  // namespace

// gmsh::initialize() sets OpenMP's thread count to General.NumThreads (1): before the session
// put it back, every solid built from a generated mesh ran its loops on one thread whatever
// solid.threads (OMP_NUM_THREADS) said.
TEST(Threads, MeshingWithGmshKeepsTheProcessThreadCount) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  const nlohmann::json geo = {{"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}}};
  const mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.2, false);
  ASSERT_GT(gen.mesh.triangles(), 0u);
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(before);
}
