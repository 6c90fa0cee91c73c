// blast::solid::fem — the total-Lagrangian 3-node triangle: one short function per element,
// called from one loop over structure-of-arrays data (docs/CONTRIBUTING.md rule 6). No allocation.
//
//   F = Σ_a x_a ⊗ ∇₀N_a                      deformation gradient (constant per triangle)
//   f_a = -V₀ P(F) ∇₀N_a                     internal nodal force, V₀ = A₀ t
//   U = V₀ W(F)                              strain energy
#pragma once

#include <cstddef>
#include <cstdint>

namespace blast::solid::fem {

/// Reference data of the triangles, precomputed once: ∇₀N_a = (b_a, c_a) and V₀.
struct ElementData {
  const std::int32_t* conn;    ///< 3 per triangle
  const double *b0, *b1, *b2;  ///< dN_a/dX
  const double *c0, *c1, *c2;  ///< dN_a/dY
  const double* vol;           ///< A₀ t (m³)
  std::size_t count;
};

/// Deformation gradient of triangle e, row-major {F11, F12, F21, F22}.
inline void deformation_gradient(const ElementData& el, std::size_t e, const double* x,
                                 const double* y, double F[4]) {
  const std::size_t i = static_cast<std::size_t>(el.conn[3 * e]);
  const std::size_t j = static_cast<std::size_t>(el.conn[3 * e + 1]);
  const std::size_t k = static_cast<std::size_t>(el.conn[3 * e + 2]);
  F[0] = x[i] * el.b0[e] + x[j] * el.b1[e] + x[k] * el.b2[e];
  F[1] = x[i] * el.c0[e] + x[j] * el.c1[e] + x[k] * el.c2[e];
  F[2] = y[i] * el.b0[e] + y[j] * el.b1[e] + y[k] * el.b2[e];
  F[3] = y[i] * el.c0[e] + y[j] * el.c1[e] + y[k] * el.c2[e];
}

/// f_a -= V₀ P ∇₀N_a for the three nodes of triangle e, given V₀ P row-major (p0..p3).
inline void scatter_internal_forces(const ElementData& el, std::size_t e, double p0, double p1,
                                    double p2, double p3, double* fx, double* fy) {
  const std::size_t i = static_cast<std::size_t>(el.conn[3 * e]);
  const std::size_t j = static_cast<std::size_t>(el.conn[3 * e + 1]);
  const std::size_t k = static_cast<std::size_t>(el.conn[3 * e + 2]);
  fx[i] -= p0 * el.b0[e] + p1 * el.c0[e];
  fy[i] -= p2 * el.b0[e] + p3 * el.c0[e];
  fx[j] -= p0 * el.b1[e] + p1 * el.c1[e];
  fy[j] -= p2 * el.b1[e] + p3 * el.c1[e];
  fx[k] -= p0 * el.b2[e] + p1 * el.c2[e];
  fy[k] -= p2 * el.b2[e] + p3 * el.c2[e];
}

/// Adds the internal forces of every triangle to (fx, fy); returns the strain energy when
/// kEnergy (else 0).
template <class Law, bool kEnergy>
double internal_forces(const Law& law, const ElementData& el, const double* x, const double* y,
                       double* fx, double* fy) {
  double energy = 0.0;
  for (std::size_t e = 0; e < el.count; ++e) {
    double F[4], P[4];
    deformation_gradient(el, e, x, y, F);
    law.pk1(F, P);
    const double v = el.vol[e];
    scatter_internal_forces(el, e, v * P[0], v * P[1], v * P[2], v * P[3], fx, fy);
    if constexpr (kEnergy) energy += v * law.energy(F);
  }
  return energy;
}

}  // namespace blast::solid::fem
