// The G-grid gas load's workspace (solid_solver/loads/grid_traction.hpp, docs/SOLID.md
// "Threads"): an edge's integrals kept from the last call while the field, the edge and its
// nodes' places are that call's, the forces added per node range on the threads. On edges in a
// scattered order, as the crack faces of a broken rock come (their nodes numbered as the
// splits made them), with one workspace through calls that repeat, move some nodes, split
// the list, change the field and the thickness, and return to the start, the forces are at
// 1, 2 and 3 threads the same bits as the edge-by-edge loop (the serial scatter's additions
// in its order, nothing kept), added to forces already there.
#include "solid_solver/loads/grid_traction.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace {

using namespace blast::solid;

/// Every edge of every triangle of a perturbed 1 x 1 m mesh, in a shuffled order; then
/// `copies` nodes appended as copies of random nodes (the new nodes of a split, same place).
struct ScatteredEdges {
  std::vector<double> x, y;
  loads::WettedEdges w;
  std::vector<std::int32_t> copy_of;  ///< the node each appended copy copies
  explicit ScatteredEdges(std::size_t copies) {
    const nlohmann::json geo = {
        {"type", "rectangle"}, {"size", {1.0, 1.0}}, {"centre", {0.03, -0.02}}};
    const mesh::Mesh m = mesh::make_mesh(geo, 0.025, true).mesh;
    x = m.x;
    y = m.y;
    for (std::size_t n = 0; n < x.size(); ++n) {
      x[n] += 2e-3 * std::sin(11 * m.y[n]);
      y[n] += 2e-3 * std::cos(7 * m.x[n]);
    }
    for (std::size_t e = 0; e < m.triangles(); ++e)
      for (std::size_t c = 0; c < 3; ++c) {
        w.a.push_back(m.tri[3 * e + c]);
        w.b.push_back(m.tri[3 * e + (c + 1) % 3]);
      }
    std::mt19937 rng(17);
    std::vector<std::size_t> order(w.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), rng);
    loads::WettedEdges shuffled;
    for (const std::size_t k : order) {
      shuffled.a.push_back(w.a[k]);
      shuffled.b.push_back(w.b[k]);
    }
    w = shuffled;
    std::uniform_int_distribution<std::size_t> pick(0, m.nodes() - 1);
    for (std::size_t k = 0; k < copies; ++k) {
      const std::size_t n = pick(rng);
      copy_of.push_back(static_cast<std::int32_t>(n));
      x.push_back(x[n]);
      y.push_back(y[n]);
    }
  }
  std::size_t nodes() const { return x.size(); }
};

/// The list after a split pass: the ends on the copied nodes moved to their copies in every
/// third edge where they occur, every 11th edge gone, the first fifth moved to the end.
loads::WettedEdges after_splits(const ScatteredEdges& se) {
  const std::size_t first_copy = se.nodes() - se.copy_of.size();
  loads::WettedEdges moved;
  for (std::size_t k = 0; k < se.w.size(); ++k) {
    if (k % 11 == 5) continue;
    std::int32_t a = se.w.a[k], b = se.w.b[k];
    for (std::size_t c = 0; c < se.copy_of.size() && k % 3 == 0; ++c) {
      const auto copy = static_cast<std::int32_t>(first_copy + c);
      if (a == se.copy_of[c]) a = copy;
      if (b == se.copy_of[c]) b = copy;
    }
    moved.a.push_back(a);
    moved.b.push_back(b);
  }
  const auto fifth = static_cast<std::ptrdiff_t>(moved.size() / 5);
  std::rotate(moved.a.begin(), moved.a.begin() + fifth, moved.a.end());
  std::rotate(moved.b.begin(), moved.b.begin() + fifth, moved.b.end());
  return moved;
}

/// Example 2's G-grid; a gauge pressure in a disc, exactly 0 outside (the skipped cells).
std::vector<double> disc_pressure(const blast::grid::Grid& g) {
  std::vector<double> p(g.node_count(), 0.0);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const double x = g.x(i), y = g.y(j), r = std::hypot(x + 0.08, y - 0.04);
      if (r < 0.4) p[g.node(i, j)] = 3e7 * (2 - x + y * y);
    }
  return p;
}

/// Forces that are already there (the caller's other loads): the load adds to them.
std::vector<double> start_forces(std::size_t nodes) {
  std::vector<double> f(2 * nodes);
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = 1e3 * std::sin(0.37 * static_cast<double>(k));
  return f;
}

/// One call's inputs: the list, the node places, the field and the thickness.
struct Inputs {
  const loads::WettedEdges* w;
  const std::vector<double>* x;
  const std::vector<double>* y;
  const std::vector<double>* p;
  double thickness;
};

/// The load edge by edge (one-edge lists, each with a workspace of its own): the serial
/// scatter's additions in edge order, nothing kept between calls.
std::vector<double> edge_by_edge(const Inputs& in, const blast::grid::Grid& g) {
  const std::size_t nn = in.x->size();
  std::vector<double> f = start_forces(nn);
  loads::WettedEdges single;
  for (std::size_t e = 0; e < in.w->size(); ++e) {
    single.a = {in.w->a[e]};
    single.b = {in.w->b[e]};
    loads::add_grid_pressure_forces(single, in.x->data(), in.y->data(), g, *in.p, in.thickness,
                                    f.data(), f.data() + nn);
  }
  return f;
}

bool same_bits(const std::vector<double>& u, const std::vector<double>& v) {
  return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(double)) == 0;
}

TEST(GridTractionThreads, KeptIntegralsAcrossStepsAndSplitsGiveTheSerialBitsAtOneTwoThree) {
  const ScatteredEdges se(400);
  ASSERT_GE(se.w.size(), 4 * loads::kThreadEdges);
  const loads::WettedEdges split = after_splits(se);
  ASSERT_NE(split.a, se.w.a) << "the split list should differ";
  const blast::grid::Grid g{24, 24, -1.0, -1.0, 1.0 / 12.0, 1.0};
  const std::vector<double> p = disc_pressure(g);
  std::vector<double> p2 = p;  // the next window's field
  for (double& v : p2) v *= 0.93;
  std::vector<double> x2 = se.x, y2 = se.y;  // a step: every fifth node moved
  for (std::size_t n = 0; n < x2.size(); n += 5) {
    x2[n] += 3e-4 * std::cos(static_cast<double>(n));
    y2[n] -= 2e-4 * std::sin(static_cast<double>(n));
  }
  // The calls in turn on one workspace: the same inputs twice (all kept), some nodes moved,
  // the list split (same places: most kept), the next field, another thickness, the start.
  const std::vector<Inputs> calls = {{&se.w, &se.x, &se.y, &p, 0.8}, {&se.w, &se.x, &se.y, &p, 0.8},
                                     {&se.w, &x2, &y2, &p, 0.8},     {&split, &x2, &y2, &p, 0.8},
                                     {&split, &x2, &y2, &p2, 0.8},   {&split, &x2, &y2, &p2, 0.5},
                                     {&se.w, &se.x, &se.y, &p, 0.8}};
  std::vector<std::vector<double>> ref;
  for (const Inputs& in : calls) ref.push_back(edge_by_edge(in, g));
  const std::size_t nn = se.nodes();
  const std::vector<double> before = start_forces(nn);
  std::size_t loaded = 0;
  for (std::size_t k = 0; k < ref[0].size(); ++k) loaded += ref[0][k] != before[k];
  ASSERT_GT(loaded, nn / 4) << "the disc should load a good part of the nodes";
  ASSERT_LT(loaded, 2 * nn - nn / 4) << "and leave a good part unloaded";
  EXPECT_TRUE(same_bits(ref[1], ref[0]) && same_bits(ref[6], ref[0])) << "the same inputs";
  for (std::size_t k = 2; k < 6; ++k)
    EXPECT_FALSE(same_bits(ref[k], ref[k - 1])) << "call " << k << " should change the forces";
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    loads::TractionWork work;  // one workspace through the calls
    std::vector<std::vector<double>> got;
    for (const Inputs& in : calls) {
      std::vector<double> f = start_forces(nn);
      loads::add_grid_pressure_forces(*in.w, in.x->data(), in.y->data(), g, *in.p, in.thickness,
                                      f.data(), f.data() + nn, work);
      got.push_back(f);
    }
    omp_set_num_threads(1);
    for (std::size_t k = 0; k < calls.size(); ++k)
      EXPECT_TRUE(same_bits(got[k], ref[k])) << threads << " threads, call " << k;
  }
}

}  // namespace
