// blast::solid::loads — the gas pressure of the G-grid on the rock's boundary edges, integrated
// exactly: the work-conjugate of the solid-volume mapping (common/grid, eq. 28).
//
// The gas does the work dW = Σ_n p_n dVp,n = -Σ_n p_n dVs,n at its nodes (eq. 30, docs/PHYSICS.md
// §1.1), with Vs,n = t ∫_{Ω ∩ G} N_n dΩ. Moving the rock's nodes by δx changes Vs,n by
// t ∮_{∂Ω ∩ G} N_n (δx · n) ds (Reynolds' transport theorem on the boundary of the rock; the
// interior edges of the mesh cancel), so the nodal forces that do exactly the gas's work are
//     f_a = -t ∮_{∂Ω ∩ G} φ_a p_h n ds,   p_h = Σ_n p_n N_n  (the bilinear interpolant),
// summed over every boundary edge of the rock: outer faces, hole walls and crack faces. The
// edge is cut where it crosses the grid lines; on each piece p_h is quadratic in the edge's
// parameter, p_h φ_a cubic, and the 2-point Gauss rule is exact. Pieces outside the grid carry
// nothing (there the gas is at ambient: zero gauge pressure). So, for any pressures and any
// virtual motion, Σ_a f_a · δx_a = -Σ_n p_n δVs,n to round-off (test GridTraction.*).
#pragma once

#include "common/grid/grid.hpp"
#include "solid_solver/loads/pressure.hpp"

#include <cstddef>
#include <span>

namespace blast::solid::loads {

/// From this many edges the integrals run on the threads (docs/SOLID.md, "Threads"): each
/// edge into its own slots, then each thread adds the slots of the edge ends whose node lies
/// in its range of nodes, in edge order, so the forces are the serial loop's bit for bit at
/// every thread count.
inline constexpr std::size_t kThreadEdges = 2048;

/// Adds f_a = -t ∫_e φ_a p_h n ds for every edge e = (a, b) of `w` (solid on the left of
/// a -> b), p_h the bilinear interpolant of the nodal field `p` of `g` (eq. 28), exactly.
/// An edge whose cells all have p = 0 at their four nodes (a gas at ambient) adds nothing
/// and is skipped (the same bits: its terms are zeros). `work` keeps the last call's inputs
/// and each edge's integrals: an edge at the same place k of the list, whose nodes are where
/// they were (bit for bit), under the same field, grid and thickness keeps them (the same
/// bits: they are a function of those alone). So a call that repeats the last one's inputs
/// (the window's bound under a field that changes at window ends only, the refresh after a
/// split pass, whose list keeps its old edges in place) integrates only what changed.
void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy, TractionWork& work);
/// The same with a workspace of its own (tests). TractionWork: pressure.hpp.
void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy);

}  // namespace blast::solid::loads
