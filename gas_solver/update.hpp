// blast::gas — the flux kernels of one step: element coefficients (steps 5-7), the mass and
// energy fluxes (H p)_n and (Ubar_e H p)_n assembled per node (eqs. 26, 31, 32), the mass and
// energy updates (steps 13-14) and the explicit stability bound (docs/PHYSICS.md §3).
//
// The closed-form H (eq. 30 corrected) is applied as a 9-point stencil gathered per node
// from the four surrounding elements' coefficients: one branch-free loop over the padded
// arrays that the compiler vectorises, no allocation. The Gauss form (h_gauss) is applied
// element by element (scatter), for verification and for strongly varying fields.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/element/h_matrix.hpp"
#include "gas_solver/params.hpp"
#include "gas_solver/state.hpp"

#include <array>
#include <span>

namespace blast::gas {

/// Steps 5-7: per element rho_e (mean of the nodal densities), K_e = K_max phi_e (eq. 16,
/// phi_e the min or mean nodal porosity, docs/PHYSICS.md §3), Ubar_e (mean nodal specific
/// energy, eq. 32); writes s.coef = t rho_e K_e and s.coef_e = coef Ubar_e.
void element_coefficients(const grid::Grid& g, const Params& prm, State& s);

/// (H p)_n into s.q and (Ubar H p)_n into s.r, closed form, from s.coef, s.coef_e, s.p_pad.
void fluxes_closed_form(const grid::Grid& g, State& s);
/// The same with the Gauss-integrated H_e (rho and K bilinear in the element), from the
/// nodal s.rho, s.phi, s.e and s.p.
void fluxes_gauss(const grid::Grid& g, const Params& prm, State& s);
/// (H p)_n split per element into outflow at the node's own specific energy and inflow at
/// the outflow's mean (upwind; replaces eq. 32's element mean, docs/GAS.md), into s.r.
void energy_fluxes_upwind(const grid::Grid& g, const Params& prm, State& s);
/// Dispatches on prm.h_form, then prm.energy_flux.
void fluxes(const grid::Grid& g, const Params& prm, State& s);

/// Steps 13-14 / eqs. 31-32: M -= dt (H p), U -= dt (Ubar H p), from s.q and s.r.
void update_mass_energy(State& s, double dt);

/// The speed² the explicit bound uses at node n: max(c_e², p/rho). c_e² is the stability limit
/// (docs/PHYSICS.md §3); p/rho makes dt <= Vp_n / (w H_nn) also the positivity limit, since the
/// outflow (H p)_n <= H_nn p_n when H has the M-matrix signs, so dt (H p)_n <= rho Vp = M_n: no
/// step takes more mass out of a node than it holds. The Cook law's c_e² falls below p/rho
/// above 2.5 g/cm³ and is negative between 2.73 and 8.28 g/cm³ (derived and measured in
/// docs/STRESS.md, "The explicit bound and a node's mass"). Where rho = 0: c_e² alone.
double bound_speed2(const State& s, std::size_t n);

/// The explicit bound of docs/PHYSICS.md §3, per node: dt <= Vp_n / (w_n H_nn) with H_nn the
/// assembled diagonal of H and w_n = bound_speed2. On a uniform grid this is
/// 3 phi a²/(8 rho K w) (positivity: the update is an M-matrix) and it is a Gershgorin bound on
/// the stability limit anywhere.
/// Needs s.coef (closed form) or the nodal fields (Gauss). +inf when nothing flows.
double explicit_bound(const grid::Grid& g, const Params& prm, const State& s);

/// Copies s.p into the padded layout s.p_pad (the ring stays zero).
void pad_pressure(const grid::Grid& g, State& s);

// --- crack flow (docs/CRACK-FLOW.md): used instead of the isotropic kernels above when
// s.kc_xx is not empty; fluxes() and explicit_bound() dispatch on it.

/// The cracks' permeability per G-cell (m², cell (i, j) at node(i, j), the layout of
/// common/grid/crack_permeability.hpp) into the mobility s.kc_* = k / prm.viscosity per
/// element. Throws std::runtime_error naming the field and the cell when a value is not
/// finite or the tensor is not positive semi-definite (the other participant wrote it).
void set_crack_permeability(const grid::Grid& g, const Params& prm, State& s,
                            std::span<const double> kxx, std::span<const double> kyy,
                            std::span<const double> kxy);
/// The six line moments of the cracks per G-cell (m², the fields xx, yy, xy, px, py, ss of
/// common/grid/crack_permeability.hpp) into s.kc_* / prm.viscosity: the crack line element of
/// docs/CRACK-FLOW.md §2. set_crack_permeability above is a tensor spread evenly over each cell
/// (px = py = 0, ss = (xx + yy) / 3). Throws as above when a cell's moments are not finite or
/// not those of a line density (xx, yy, ss >= 0, xy² <= xx yy, px² <= xx ss, py² <= yy ss).
void set_crack_moments(const grid::Grid& g, const Params& prm, State& s,
                       const std::array<std::span<const double>, 6>& k);
/// H_e of element (i, j): the isotropic eq. 16 (closed form or Gauss by prm.h_form) plus the
/// crack line element (h_line at rho_e, capped by prm.crack_acoustic_limit); ubar its eq. 32
/// mean. The Galerkin matrix as such: fluxes_with_cracks limits its positive links.
ElementMatrix element_matrix_with_cracks(const grid::Grid& g, const Params& prm, const State& s,
                                         std::int64_t i, std::int64_t j, double& ubar);

/// H_e = low - D (docs/CRACK-FLOW.md §3): low has the M-matrix signs (each positive off-diagonal
/// H_ij moved onto the diagonal, row sums kept), d_ij = max(H_ij, 0) the links of negative
/// conductance that D = sum d_ij (e_i - e_j)(e_i - e_j)ᵀ takes out; anti: some d_ij > 0.
struct SplitMatrix {
  ElementMatrix low, d;
  bool anti = false;
};
SplitMatrix split_positive_links(const ElementMatrix& h);

/// (H p)_n into s.q and the energy flux (prm.energy_flux) into s.r, element by element. With
/// prm.crack_m_matrix: the low-order part plus the antidiffusive links d_nm (p_m - p_n) scaled
/// by alpha_nm = min(R_n, R_m), R_n = min(1, L_nn p_n / sum_m d_nm max(0, p_m - p_n)), so that a
/// node's antidiffusive outflow never exceeds its low-order capacity L_nn p_n (docs/CRACK-FLOW.md
/// §3); exact H p wherever |p_m - p_n| <= p_n.
void fluxes_with_cracks(const grid::Grid& g, const Params& prm, State& s);
/// The explicit bound dt <= min_n Vp_n / stiff_n. With prm.crack_m_matrix, stiff_n = sum_e
/// c_e,max² L^e_nn (twice that in an element with positive links): the positivity bound of the
/// limited update (docs/CRACK-FLOW.md §3). Without, Gershgorin on the raw C⁻¹H: stiff_n = sum_e
/// c_e,max² sum_m |H^e_nm| / 2. Both are Vp_n / (c² H_nn) where H_e has the M-matrix signs.
double explicit_bound_with_cracks(const grid::Grid& g, const Params& prm, const State& s);

}  // namespace blast::gas
