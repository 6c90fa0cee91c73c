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

/// The explicit bound of docs/PHYSICS.md §3, per node: dt <= Vp_n / (c_e,n² H_nn) with H_nn the
/// assembled diagonal of H. On a uniform grid this is 3 phi a²/(8 rho K c_e²) (positivity:
/// the update is an M-matrix) and it is a Gershgorin bound on the stability limit anywhere.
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
/// H_e of element (i, j) with the isotropic eq. 16 and the crack tensor (closed form or Gauss
/// by prm.h_form, the crack tensor capped by prm.crack_acoustic_limit); ubar its eq. 32 mean.
ElementMatrix element_matrix_with_cracks(const grid::Grid& g, const Params& prm, const State& s,
                                         std::int64_t i, std::int64_t j, double& ubar);
/// (H p)_n into s.q and the energy flux (prm.energy_flux) into s.r, element by element.
void fluxes_with_cracks(const grid::Grid& g, const Params& prm, State& s);
/// Gershgorin on C⁻¹H (C = Vp / c_e²): dt <= min_n 2 Vp_n / (c_n² sum_e sum_m |H^e_nm|),
/// which is Vp_n / (c_n² H_nn) where every element row has the M-matrix sign pattern (docs/CRACK-FLOW.md §3).
double explicit_bound_with_cracks(const grid::Grid& g, const Params& prm, const State& s);

}  // namespace blast::gas
