// blast::gas — the element permeability matrix H_e of eq. 27 on a square Q1 element, node
// order of eq. 28: (-1,-1), (1,-1), (-1,1), (1,1).
//
// Closed form (eq. 30 corrected, docs/PHYSICS.md §1.1: the paper's a² factor is spurious, the 2D
// Q1 Laplacian does not depend on the element size):
//     H_e = t rho_e K_e / 6 [[4,-1,-1,-2],[-1,4,-2,-1],[-1,-2,4,-1],[-2,-1,-1,4]]
// Gauss form (the "more accurate solution" after eq. 30): rho and K bilinear inside the
// element from their nodal values, H_ij = t ∫ rho K grad N_i . grad N_j dΩ by 3x3
// Gauss-Legendre, exact for that integrand (degree 2 in x times degree 4 in y, or reverse).
#pragma once

#include <array>

namespace blast::gas {

using ElementMatrix = std::array<std::array<double, 4>, 4>;

/// The pattern of the closed form, times 1/6.
inline constexpr ElementMatrix kClosedFormPattern{{{4.0 / 6, -1.0 / 6, -1.0 / 6, -2.0 / 6},
                                                   {-1.0 / 6, 4.0 / 6, -2.0 / 6, -1.0 / 6},
                                                   {-1.0 / 6, -2.0 / 6, 4.0 / 6, -1.0 / 6},
                                                   {-2.0 / 6, -1.0 / 6, -1.0 / 6, 4.0 / 6}}};

/// eq. 30 without a² (docs/PHYSICS.md §1.1): t rho_e K_e times the pattern.
ElementMatrix h_closed_form(double thickness, double rho_e, double K_e);

/// eq. 27 by 3x3 Gauss, rho and K bilinear from the 4 nodal values (order of eq. 28). `a` is
/// the element size: it cancels (kept to show it, and asserted not to matter in the tests).
ElementMatrix h_gauss(double thickness, double a, const std::array<double, 4>& rho,
                      const std::array<double, 4>& K);

}  // namespace blast::gas
