// blast::gas::State — the gas on the G-mesh as a structure of arrays (docs/CONTRIBUTING.md rule 5).
//
// Per node n (coupling layout i + (nx+1) j): mass M, internal energy U, pressure p (eq. 26,
// 32, 33), the solid volume at zero pressure Vs0 (eq. 28, from the solid or prescribed), the
// node volume V, the pore volume Vp = max(V - Vs0 exp(-p/lambda), floor V) (steps 3-4, eq.
// 34), the raw porosity phi = (V - Vs)/V clipped at 0 (for eq. 16), density rho = M/Vp,
// temperature T, specific energy e = U/M and c_e² = dP/drho (for the stability bound).
// Per element (padded layout, zero ring): the coefficient t rho_e K_e of H_e and its product
// with the element's mean specific energy (eq. 32). Everything is allocated once.
#pragma once

#include "gas_solver/padded.hpp"

#include <vector>

namespace blast::gas {

struct State {
  explicit State(const grid::Grid& g)
      : M(g.node_count()),
        U(g.node_count()),
        p(g.node_count()),
        Vs0(g.node_count()),
        V(grid::node_volumes(g)),
        Vp(g.node_count()),
        phi(g.node_count()),
        rho(g.node_count()),
        T(g.node_count()),
        e(g.node_count()),
        c2(g.node_count()),
        Vx(g.node_count(), 0.0),
        p_pad(padded_nodes(g), 0.0),
        coef(padded_elements(g), 0.0),
        coef_e(padded_elements(g), 0.0),
        q(g.node_count(), 0.0),
        r(g.node_count(), 0.0),
        Es(g.node_count(), 1.0),
        Es_p(g.node_count(), 0.0),
        row_a(g.nx + 1, 0.0),
        row_b(g.nx + 1, 0.0),
        row_c(g.nx + 1, 0.0),
        row_d(g.nx + 1, 0.0),
        row_w(8 * (g.nx + 2), 0.0) {}

  std::vector<double> M, U, p, Vs0, V, Vp, phi, rho, T, e, c2;
  /// the unburnt explosive's volume per node (m³): pore space the products cannot enter until
  /// the node burns (step 4: Vp = V - Vs - Vx; docs/GAS.md, "The peak pressure under refinement")
  std::vector<double> Vx;
  std::vector<double> p_pad;   ///< p in the padded node layout (zero ring)
  std::vector<double> coef;    ///< t rho_e K_e per element (padded, zero ring)
  std::vector<double> coef_e;  ///< t rho_e K_e Ubar_e per element (padded, zero ring)
  std::vector<double> q, r;    ///< work arrays: mass and energy fluxes (H p)_n, (Ubar H p)_n
  /// exp(-Es_p / lambda) of eq. 34, cached by step 8 with the pressure Es_p it was computed
  /// at (step 8 starts at p = Es_p and skips that exp; any other p is recomputed)
  std::vector<double> Es, Es_p;
  std::vector<double> row_a, row_b, row_c, row_d;  ///< work arrays of one node row (step 8)
  /// the upwind energy at the 4 corners of two element rows (energy_fluxes_upwind)
  std::vector<double> row_w;
  /// the largest nodal pressure step 8 has produced since the caller last set it to 0 (Pa): the
  /// peak over every sub-step, not only at window ends (gas.peak_pressure, docs/GAS.md)
  double peak_pressure = 0.0;
  /// the open cracks' mobility tensor per element, i + nx j (m²/(Pa s); docs/CRACK-FLOW.md):
  /// empty when the scene has no crack flow (then the isotropic kernels run unchanged)
  std::vector<double> kc_xx, kc_yy, kc_xy;
  /// the rest of its line moments px, py, ss (common/grid/crack_permeability.hpp), as kc_*
  std::vector<double> kc_px, kc_py, kc_ss;
  /// work array of fluxes_with_cracks: the limiter's R_n per G-node (docs/CRACK-FLOW.md §3)
  std::vector<double> kc_limit;
};

}  // namespace blast::gas
