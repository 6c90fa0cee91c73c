// blast::solid::fem — the total-Lagrangian 3-node triangle: one short function per element,
// called from one loop over structure-of-arrays data (docs/CONTRIBUTING.md rule 6). No allocation.
//
//   F = Σ_a x_a ⊗ ∇₀N_a                      deformation gradient (constant per triangle)
//   f_a = -V₀ P(F) ∇₀N_a                     internal nodal force, V₀ = A₀ t
//   U = V₀ W(F)                              strain energy
//
// Threads (docs/SOLID.md, "Threads"): the loop over the triangles writes each triangle's
// three corner forces to its own slots (no two threads write one place), and a loop over the
// nodes gathers them through NodeCorners, in element order. That is the order the serial
// scatter added them in, so the forces are the same bit for bit at every thread count.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace blast::solid::fem {

/// Below this size a step of Solid stays on one thread: waking the others costs more than
/// the work (measured with tests/bench/bench_threads.cpp, docs/SOLID.md "Threads"). The rule
/// is the step's, not a loop's: the kick, the forces, the gather and the second kick all run
/// on the team or all on one thread, for the nodes a thread writes in one of them are those
/// it reads in the next (a loop on one thread between two on the team moves every node's
/// cache lines from one core to the other and back). With that rule the elastic step at 2
/// threads ran 0.72-0.80 times as fast as at one on 4128 triangles and 1.00-1.03 times on
/// 10084 (bench_threads --quick, two runs, 12:55-12:59 UTC): the team starts between the two.
inline constexpr std::int64_t kThreadTriangles = 8192;
/// Nodes a thread takes at a time, and a sum's block.
inline constexpr std::size_t kNodeBlock = 2048;
// Each loop of a step deals its range to the threads as contiguous parts (schedule(static)
// without a chunk): the triangles and the nodes are both in Morton order, so thread t's
// triangles read and its gather writes mostly the nodes of its own part of the node blocks,
// which its kick wrote. Chunks dealt round-robin (512 triangles before) gave every thread
// triangles all over the mesh: the elastic step of 1e5 triangles then ran at 2 threads only
// 1.08-1.11 times as fast as at one, against 1.82-1.86 times with contiguous parts
// (bench_threads, docs/SOLID.md "Threads"). Any partition gives the same bits.

/// Reference data of the triangles, precomputed once: ∇₀N_a = (b_a, c_a) and V₀.
struct ElementData {
  const std::int32_t* conn;    ///< 3 per triangle
  const double *b0, *b1, *b2;  ///< dN_a/dX
  const double *c0, *c1, *c2;  ///< dN_a/dY
  const double* vol;           ///< A₀ t (m³)
  std::size_t count;
};

/// Deformation gradient of triangle e, row-major {F11, F12, F21, F22}. Always inlined: a
/// call per triangle in the force loops costs them about a sixth (measured: GCC 12 stopped
/// inlining it into Solid::internal_forces when solid.cpp grew).
[[gnu::always_inline]] inline void deformation_gradient(const ElementData& el, std::size_t e, const double* x,
                                 const double* y, double F[4]) {
  const std::size_t i = static_cast<std::size_t>(el.conn[3 * e]);
  const std::size_t j = static_cast<std::size_t>(el.conn[3 * e + 1]);
  const std::size_t k = static_cast<std::size_t>(el.conn[3 * e + 2]);
  F[0] = x[i] * el.b0[e] + x[j] * el.b1[e] + x[k] * el.b2[e];
  F[1] = x[i] * el.c0[e] + x[j] * el.c1[e] + x[k] * el.c2[e];
  F[2] = y[i] * el.b0[e] + y[j] * el.b1[e] + y[k] * el.b2[e];
  F[3] = y[i] * el.c0[e] + y[j] * el.c1[e] + y[k] * el.c2[e];
}

/// V₀ P ∇₀N_a of triangle e's three corners a, given V₀ P row-major (p0..p3), into
/// g[0..6) = {x, y of corner 0, corner 1, corner 2}: the force on node a is -g.
inline void corner_forces(const ElementData& el, std::size_t e, double p0, double p1, double p2,
                          double p3, double g[6]) {
  g[0] = p0 * el.b0[e] + p1 * el.c0[e];
  g[1] = p2 * el.b0[e] + p3 * el.c0[e];
  g[2] = p0 * el.b1[e] + p1 * el.c1[e];
  g[3] = p2 * el.b1[e] + p3 * el.c1[e];
  g[4] = p0 * el.b2[e] + p1 * el.c2[e];
  g[5] = p2 * el.b2[e] + p3 * el.c2[e];
}

/// The elastic triangle e: its corner forces into g[0..6) (corner_forces) and, when
/// kEnergy, its strain energy V₀ W(F) (else 0).
template <class Law, bool kEnergy>
double elastic_triangle(const Law& law, const ElementData& el, std::size_t e, const double* x,
                        const double* y, double g[6]) {
  double F[4], P[4];
  deformation_gradient(el, e, x, y, F);
  law.pk1(F, P);
  const double v = el.vol[e];
  corner_forces(el, e, v * P[0], v * P[1], v * P[2], v * P[3], g);
  if constexpr (kEnergy) return v * law.energy(F);
  return 0.0;
}

/// Corner forces (corner_forces) of triangle e from its second Piola–Kirchhoff stress
/// S = {S11, S22, S12}: V₀ P = V₀ F S.
inline void pk2_corner_forces(const ElementData& el, std::size_t e, const double F[4],
                              const double S[3], double g[6]) {
  const double v = el.vol[e];
  const double p0 = v * (F[0] * S[0] + F[1] * S[2]), p1 = v * (F[0] * S[2] + F[1] * S[1]);
  const double p2 = v * (F[2] * S[0] + F[3] * S[2]), p3 = v * (F[2] * S[2] + F[3] * S[1]);
  corner_forces(el, e, p0, p1, p2, p3, g);
}

/// f_a -= g_a for the three nodes of triangle e (g from corner_forces): the scatter of the
/// loop on one thread.
inline void scatter_corner_forces(const ElementData& el, std::size_t e, const double g[6],
                                  double* fx, double* fy) {
  for (std::size_t a = 0; a < 3; ++a) {
    const auto n = static_cast<std::size_t>(el.conn[3 * e + a]);
    fx[n] -= g[2 * a];
    fy[n] -= g[2 * a + 1];
  }
}

/// Which triangle corners (3 e + a) each node has, in increasing order: node n's are
/// corner[start[n] .. end[n]). Built from the connectivity in two passes. A node split
/// (Solid::split_node) moves the listed triangles' corners to the new node: split() takes
/// them out of the old node's list (compacted in place, order kept) and appends the new
/// node's list at the back, O(fan) in place of a rebuild over every triangle; build() again
/// once the appended lists have doubled the array (Solid::prepare_threaded_forces).
struct NodeCorners {
  std::vector<std::int32_t> start;   ///< one per node
  std::vector<std::int32_t> end;     ///< one per node
  std::vector<std::int32_t> corner;  ///< 3 per triangle, and the lists appended by split()
  std::vector<std::int32_t> fill;    ///< workspace of build, nodes

  void build(const std::int32_t* conn, std::size_t triangles, std::size_t nodes) {
    start.assign(nodes + 1, 0);
    for (std::size_t k = 0; k < 3 * triangles; ++k) ++start[static_cast<std::size_t>(conn[k]) + 1];
    for (std::size_t n = 0; n < nodes; ++n) start[n + 1] += start[n];
    fill.assign(start.begin(), start.end() - 1);
    end.assign(start.begin() + 1, start.end());
    start.pop_back();
    corner.resize(3 * triangles);
    for (std::size_t k = 0; k < 3 * triangles; ++k)  // in increasing k: sorted per node
      corner[static_cast<std::size_t>(fill[static_cast<std::size_t>(conn[k])]++)] =
          static_cast<std::int32_t>(k);
  }
  /// Node `added` (the next node, nodes()) split from `from`: the corners `moved` (in
  /// increasing order, all of them `from`'s) are now its own.
  void split(std::int32_t from, std::int32_t added, const std::vector<std::int32_t>& moved) {
    assert(static_cast<std::size_t>(added) == nodes() && std::is_sorted(moved.begin(), moved.end()));
    (void)added;
    const auto f = static_cast<std::size_t>(from);
    auto kept = static_cast<std::size_t>(start[f]);
    for (auto k = static_cast<std::size_t>(start[f]); k < static_cast<std::size_t>(end[f]); ++k)
      if (!std::binary_search(moved.begin(), moved.end(), corner[k])) corner[kept++] = corner[k];
    assert(kept + moved.size() == static_cast<std::size_t>(end[f]));
    end[f] = static_cast<std::int32_t>(kept);
    start.push_back(static_cast<std::int32_t>(corner.size()));
    corner.insert(corner.end(), moved.begin(), moved.end());
    end.push_back(static_cast<std::int32_t>(corner.size()));
  }
  std::size_t nodes() const { return start.size(); }
};

/// The force loop's workspace (Solid::compute_forces), sized with the mesh and reused.
struct ForceWorkspace {
  NodeCorners corners;
  bool corners_stale = true;        ///< the connectivity changed (a load): rebuild first
  std::vector<std::int32_t> moved;  ///< workspace of Solid::split_node: the corners it moves
  std::vector<double> g;            ///< corner forces, 6 per triangle
  std::vector<double> u;            ///< strain energy per triangle (evaluations with energy)
  std::vector<std::uint8_t> crack;  ///< per triangle: takes the crack path this evaluation
  std::vector<double> partial;      ///< block sums of the nodal loops (Solid::step)
};

/// f_n = -Σ g of node n's corners, in element order, for the nodes [n0, n1): the same
/// subtractions from 0 in the same order as a scatter over the triangles in order makes.
inline void gather_corner_forces(const NodeCorners& nc, const double* g, std::size_t n0,
                                 std::size_t n1, double* fx, double* fy) {
  assert(n1 <= nc.nodes());
  for (std::size_t n = n0; n < n1; ++n) {
    double sx = 0.0, sy = 0.0;
    for (auto k = static_cast<std::size_t>(nc.start[n]); k < static_cast<std::size_t>(nc.end[n]);
         ++k) {
      const auto c = static_cast<std::size_t>(nc.corner[k]);
      sx -= g[2 * c];
      sy -= g[2 * c + 1];
    }
    fx[n] = sx;
    fy[n] = sy;
  }
}

}  // namespace blast::solid::fem
