// blast::gas — the element permeability matrix H_e of eq. 27 on a square Q1 element, node
// order of eq. 28: (-1,-1), (1,-1), (-1,1), (1,1).
//
// Closed form (eq. 30 corrected, docs/PHYSICS.md §1.1: the paper's a² factor is spurious, the 2D
// Q1 Laplacian does not depend on the element size):
//     H_e = t rho_e K_e / 6 [[4,-1,-1,-2],[-1,4,-2,-1],[-1,-2,4,-1],[-2,-1,-1,4]]
// Gauss form (the "more accurate solution" after eq. 30): rho and K bilinear inside the
// element from their nodal values, H_ij = t ∫ rho K grad N_i . grad N_j dΩ by 3x3
// Gauss-Legendre, exact for that integrand (degree 2 in x times degree 4 in y, or reverse).
//
// Anisotropic K (a constant tensor in the element: the cracks' mobility, docs/CRACK-FLOW.md):
//     H_ij = t rho_e ∫ grad N_i . K grad N_j dΩ = t rho_e (Kxx Axx + Kyy Ayy + Kxy B)_ij
// with Axx_ij = ∫ dN_i/dx dN_j/dx, Ayy likewise and B_ij = ∫ (dN_i/dx dN_j/dy + dN_i/dy
// dN_j/dx) = (xi_i eta_j + xi_j eta_i) / 4, all independent of a (docs/CRACK-FLOW.md §2);
// Axx + Ayy is the isotropic pattern above.
//
// A crack on its own line (docs/CRACK-FLOW.md §2): H_ij = t rho_e ∫ k (t . grad N_i)(t . grad N_j)
// ds along the crack's segments in the element, from six moments of its line density:
//     H_ij = t rho_e / 4 [xx xi_i xi_j + yy eta_i eta_j + xy (xi_i eta_j + eta_i xi_j)
//            + s_j (xi_i px + eta_i py) + s_i (xi_j px + eta_j py) + s_i s_j ss],  s_i = xi_i eta_i
// A tensor K spread evenly over the element (px = py = 0, ss = (Kxx + Kyy) / 3) gives the
// closed form of K above.
#pragma once

#include <array>

namespace blast::gas {

using ElementMatrix = std::array<std::array<double, 4>, 4>;

/// The pattern of the closed form, times 1/6.
inline constexpr ElementMatrix kClosedFormPattern{{{4.0 / 6, -1.0 / 6, -1.0 / 6, -2.0 / 6},
                                                   {-1.0 / 6, 4.0 / 6, -2.0 / 6, -1.0 / 6},
                                                   {-1.0 / 6, -2.0 / 6, 4.0 / 6, -1.0 / 6},
                                                   {-2.0 / 6, -1.0 / 6, -1.0 / 6, 4.0 / 6}}};

/// ∫ dN_i/dx dN_j/dx over the element (eq. 28 order), the Kxx pattern.
inline constexpr ElementMatrix kPatternXX{{{2.0 / 6, -2.0 / 6, 1.0 / 6, -1.0 / 6},
                                           {-2.0 / 6, 2.0 / 6, -1.0 / 6, 1.0 / 6},
                                           {1.0 / 6, -1.0 / 6, 2.0 / 6, -2.0 / 6},
                                           {-1.0 / 6, 1.0 / 6, -2.0 / 6, 2.0 / 6}}};
/// ∫ dN_i/dy dN_j/dy, the Kyy pattern.
inline constexpr ElementMatrix kPatternYY{{{2.0 / 6, 1.0 / 6, -2.0 / 6, -1.0 / 6},
                                           {1.0 / 6, 2.0 / 6, -1.0 / 6, -2.0 / 6},
                                           {-2.0 / 6, -1.0 / 6, 2.0 / 6, 1.0 / 6},
                                           {-1.0 / 6, -2.0 / 6, 1.0 / 6, 2.0 / 6}}};
/// ∫ (dN_i/dx dN_j/dy + dN_i/dy dN_j/dx), the Kxy pattern: it couples the diagonal corners.
inline constexpr ElementMatrix kPatternXY{{{0.5, 0.0, 0.0, -0.5},
                                           {0.0, -0.5, 0.5, 0.0},
                                           {0.0, 0.5, -0.5, 0.0},
                                           {-0.5, 0.0, 0.0, 0.5}}};

/// A constant symmetric permeability (mobility) tensor, m²/(Pa s).
struct Tensor2 {
  double xx = 0.0, yy = 0.0, xy = 0.0;
};

/// The six moments of an element's crack line density (common/grid/crack_permeability.hpp)
/// divided by mu: mobilities, m²/(Pa s).
struct LineMoments {
  double xx = 0.0, yy = 0.0, xy = 0.0, px = 0.0, py = 0.0, ss = 0.0;
};

/// The moments of a tensor K spread evenly over the element.
inline LineMoments spread(const Tensor2& K) {
  return {K.xx, K.yy, K.xy, 0.0, 0.0, (K.xx + K.yy) / 3};
}

/// The crack line element t rho_e ∫ k (B t)(B t)ᵀ ds from its moments (docs/CRACK-FLOW.md §2).
ElementMatrix h_line(double thickness, double rho_e, const LineMoments& m);

/// eq. 30 without a² (docs/PHYSICS.md §1.1): t rho_e K_e times the pattern.
ElementMatrix h_closed_form(double thickness, double rho_e, double K_e);

/// eq. 27 by 3x3 Gauss, rho and K bilinear from the 4 nodal values (order of eq. 28). `a` is
/// the element size: it cancels (kept to show it, and asserted not to matter in the tests).
ElementMatrix h_gauss(double thickness, double a, const std::array<double, 4>& rho,
                      const std::array<double, 4>& K);

/// The closed form for a constant tensor K: t rho_e (Kxx kPatternXX + Kyy kPatternYY + Kxy
/// kPatternXY) (docs/CRACK-FLOW.md §2).
ElementMatrix h_closed_form_tensor(double thickness, double rho_e, const Tensor2& K);

/// eq. 27 by 3x3 Gauss with rho and the isotropic K bilinear from their nodal values plus the
/// constant tensor Kc: t ∫ rho grad N_i . (K I + Kc) grad N_j dΩ (exact for this integrand).
ElementMatrix h_gauss_tensor(double thickness, double a, const std::array<double, 4>& rho,
                             const std::array<double, 4>& K, const Tensor2& Kc);

}  // namespace blast::gas
