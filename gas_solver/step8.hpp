// blast::gas — step 8 of the paper: the new nodal pressures.
//
// At each node, with the new mass M and energy U (steps 13-14) and the new zero-pressure
// solid volume Vs0 (step 12), the pressure p must satisfy
//     g(p) = p - P(rho(p), T(p)) = 0,
//     Vs(p) = Vs0 exp(-p/lambda)                  (eq. 34, step 3)
//     Vp(p) = max(V - Vs(p) - Vx, floor V)        (step 4, with the porosity floor; Vx the
//                                                  unburnt explosive, state.hpp)
//     rho(p) = M / Vp(p)                          (step 5)
//     dW(p) = p_w (Vp(p) - Vp_old)                (step 8, item 2: work done by the gas)
//     T(p) = (U - dW(p)) / (c_v M)                (step 8, item 2)
// with p_w = p_old (the paper, first order in dt) or (p_old + p)/2 (mid-point, second
// order; docs/PHYSICS.md §4 C2; the default). Where p dVp has no root or g' < 1/2 at p_old (a
// compression by more than about 1 + 1/Gamma in one step, or an expansion whose work exceeds U),
// dW is the work along the gas's isentrope, U(Vp) = U exp(-int Gamma d ln Vp)
// (gas_solver/eos/isentrope.hpp), whose g has a root for every pore volume: g(0) <= 0 and g > 0
// above a bound (docs/GAS.md, "Step 8 for any change of pore volume").
// Before any node is solved, the rock's sweep (docs/GAS.md, "A node the rock sweeps over"): the
// rock compresses a node's gas no denser than the densest gas of its 3 x 3 neighbourhood; the gas
// it would squeeze beyond is displaced to the eight neighbours with its internal energy and the
// flow work p dVp the rock does on it (booked as the gas's work), so that a node swept to the
// porosity floor neither holds hundreds of times the explosion pressure nor loads the rock with it.
//
// Solvers (gas.step8.solver):
//  * "newton" (default): Newton on g with g' = 1 + (positive terms) >= 1 (docs/PHYSICS.md §1.4),
//    safeguarded by a bracket [lo, hi] that every iterate tightens (g(0) <= 0 < g(hi));
//    a step that leaves the bracket is replaced by bisection (or doubling while hi = inf).
//  * "fixed-point": the paper's iteration p <- P(rho(p), T(p)). Its contraction factor is
//    about (1-phi)/phi rho c_e²/lambda, so it diverges below phi ~ 0.25 with Table 1
//    values (docs/PHYSICS.md §1.4); kept selectable to show it.
// The Newton solve runs its first step for whole node rows without control flow, in SIMD
// lanes (AVX2 x4 chosen at run time, SSE2 x2 otherwise; prm.step8.row_kernel), with the same
// operations as the scalar solve (bit-for-bit); nodes not settled by that step continue in the
// scalar safeguarded Newton from the first iterate.
// Both count their iterations (Newton: the iterates after p_old, as the scalar solve counts them);
// a failure (no convergence, non-finite, T <= 0) is reported with the node, never returned as a
// silent NaN.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/eos/eos.hpp"
#include "gas_solver/lanes.hpp"
#include "gas_solver/params.hpp"
#include "gas_solver/state.hpp"

#include <cstddef>
#include <string>

namespace blast::gas {

/// One node's data for step 8 (Vx: the unburnt explosive's volume, State::Vx).
struct NodeInput {
  double M, U, V, Vs0, p_old, Vp_old;
  double Vx = 0.0;
};

/// One node's result.
struct NodeResult {
  double p, Vp, phi, rho, T, U, dW, c2;
  int iterations = 0;
  bool converged = false;
  bool isentropic = false;  ///< dW along the isentrope (p dVp had no usable root)
};

/// Solves one node (the kernel of solve_pressures; public for the unit tests).
NodeResult solve_node(const Eos& eos, const Params& prm, const NodeInput& in);

struct Step8Stats {
  long long iterations = 0;  ///< summed over nodes
  int max_iterations = 0;    ///< worst node
  double work = 0.0;         ///< sum of dW: work done by the gas in this step (J)
  /// Nodes where p dVp had no usable root and the work along the isentrope was taken (Work).
  long isentropic_work_nodes = 0;
  std::size_t first_isentropic_node = ~std::size_t{0};  ///< the first of them
  double peak_pressure = 0.0;  ///< the largest new nodal pressure (Pa)
  /// Nodes the rock swept over in this step, whose gas was displaced to their neighbours
  /// (docs/GAS.md, "A node the rock sweeps over"), and the mass moved (kg).
  long displaced_nodes = 0;
  double displaced_mass = 0.0;
  bool ok = true;
  std::size_t failed_node = 0;
  std::string failure;  ///< what went wrong, for the user
};

/// The row kernel that `k` means on this CPU (Auto: Avx2 or Sse2). Precondition: Avx2 only
/// on a CPU that has it.
RowKernel resolve(RowKernel k);

/// Step 8 at every node, after the rock's sweep (which moves s.M and s.U between neighbours):
/// reads s.M, s.U, s.V, s.Vs0 and the old s.p, s.Vp; writes s.p, s.Vp, s.phi, s.rho, s.T, s.e,
/// s.c2, s.M and s.U (after the sweep and the work), s.p_pad, and raises s.peak_pressure.
Step8Stats solve_pressures(const Eos& eos, const grid::Grid& g, const Params& prm, State& s);

}  // namespace blast::gas
