#include "gas_solver/update.hpp"

#include "gas_solver/element/h_matrix.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace blast::gas {

void element_coefficients(const Grid& g, const Params& prm, State& s) {
  const double tk = g.thickness * prm.permeability_max;
  const bool use_min = prm.element_porosity == ElementPorosity::Min;
  const std::size_t w = g.nx + 1;
  for (std::size_t j = 0; j < g.ny; ++j) {
    const double* rho0 = &s.rho[j * w];
    const double* rho1 = &s.rho[(j + 1) * w];
    const double* ph0 = &s.phi[j * w];
    const double* ph1 = &s.phi[(j + 1) * w];
    const double* e0 = &s.e[j * w];
    const double* e1 = &s.e[(j + 1) * w];
    double* c = &s.coef[g.pelem(0, j)];
    double* ce = &s.coef_e[g.pelem(0, j)];
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double rho_e = 0.25 * (rho0[i] + rho0[i + 1] + rho1[i] + rho1[i + 1]);  // step 5
      // eq. 16: K = K_max dv_g/dv; the element's porosity is its smallest nodal one by
      // default, so that gas cannot leak into sealed rock (PHYSICS.md §3)
      const double phi_e = use_min ? std::min(std::min(ph0[i], ph0[i + 1]), std::min(ph1[i], ph1[i + 1]))
                                   : 0.25 * (ph0[i] + ph0[i + 1] + ph1[i] + ph1[i + 1]);
      const double ubar = 0.25 * (e0[i] + e0[i + 1] + e1[i] + e1[i + 1]);  // step 7
      c[i] = tk * phi_e * rho_e;  // step 6: H_e = c_e pattern (eq. 30 without a², PHYSICS.md §1.1)
      ce[i] = c[i] * ubar;
    }
  }
}

void pad_pressure(const Grid& g, State& s) {
  for (std::size_t j = 0; j <= g.ny; ++j)
    std::copy_n(&s.p[g.node(0, j)], g.nx + 1, &s.p_pad[g.pnode(0, j)]);
}

void fluxes_closed_form(const Grid& g, State& s) {
  const std::size_t pw = g.padded_node_stride();
  const std::size_t ew = g.padded_element_stride();
  constexpr double k6 = 1.0 / 6.0;
  for (std::size_t j = 0; j <= g.ny; ++j) {
    // rows of the padded arrays around node row j
    const double* pS = &s.p_pad[g.pnode(0, j) - pw];
    const double* pC = &s.p_pad[g.pnode(0, j)];
    const double* pN = &s.p_pad[g.pnode(0, j) + pw];
    // elements (i-1, j-1), (i, j-1) below and (i-1, j), (i, j) above node (i, j)
    const double* cB = &s.coef[g.pelem(0, j) - ew];
    const double* cA = &s.coef[g.pelem(0, j)];
    const double* dB = &s.coef_e[g.pelem(0, j) - ew];
    const double* dA = &s.coef_e[g.pelem(0, j)];
    double* q = &s.q[g.node(0, j)];
    double* r = &s.r[g.node(0, j)];
    // the same rows shifted one to the west (valid memory: the padded ring)
    const double *pSw = pS - 1, *pCw = pC - 1, *pNw = pN - 1;
    const double *cBw = cB - 1, *cAw = cA - 1, *dBw = dB - 1, *dAw = dA - 1;
    for (std::size_t i = 0; i <= g.nx; ++i) {
      const double p = pC[i], pE = pC[i + 1], pW = pCw[i];
      // rows of eq. 30 (corrected) for the node as corner 0, 1, 2, 3 of its four elements
      const double tNE = 4 * p - pE - pN[i] - 2 * pN[i + 1];
      const double tNW = 4 * p - pW - pN[i] - 2 * pNw[i];
      const double tSE = 4 * p - pE - pS[i] - 2 * pS[i + 1];
      const double tSW = 4 * p - pW - pS[i] - 2 * pSw[i];
      q[i] = k6 * (cA[i] * tNE + cAw[i] * tNW + cB[i] * tSE + cBw[i] * tSW);
      r[i] = k6 * (dA[i] * tNE + dAw[i] * tNW + dB[i] * tSE + dBw[i] * tSW);
    }
  }
}

void fluxes_gauss(const Grid& g, const Params& prm, State& s) {
  std::fill(s.q.begin(), s.q.end(), 0.0);
  std::fill(s.r.begin(), s.r.end(), 0.0);
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n{g.node(i, j), g.node(i + 1, j), g.node(i, j + 1),
                                         g.node(i + 1, j + 1)};  // eq. 28 order
      std::array<double, 4> rho{}, K{};
      double ubar = 0.0;
      for (int k = 0; k < 4; ++k) {
        rho[k] = s.rho[n[k]];
        K[k] = prm.permeability_max * s.phi[n[k]];  // eq. 16 at the nodes, bilinear inside
        ubar += 0.25 * s.e[n[k]];                   // eq. 32
      }
      const ElementMatrix h = h_gauss(g.thickness, g.a, rho, K);
      for (int a = 0; a < 4; ++a) {
        double hp = 0.0;
        for (int b = 0; b < 4; ++b) hp += h[a][b] * s.p[n[b]];
        s.q[n[a]] += hp;
        s.r[n[a]] += ubar * hp;
      }
    }
}

namespace {

/// Upwind energy of one element: nodes losing mass ((H p)_k > 0) lose energy at their own
/// specific energy; nodes gaining mass gain it at the outflow's mean specific energy.
/// Conservative like eq. 32, and U_k - dt e_k (H p)_k = e_k M_k(new) >= 0.
inline void upwind_element(const std::array<std::size_t, 4>& n, const std::array<double, 4>& hp,
                           const std::vector<double>& e, std::vector<double>& r) {
  double out_m = 0.0, out_u = 0.0;
  for (int k = 0; k < 4; ++k)
    if (hp[k] > 0.0) {
      out_m += hp[k];
      out_u += hp[k] * e[n[k]];
    }
  if (out_m <= 0.0) return;
  const double e_in = out_u / out_m;
  for (int k = 0; k < 4; ++k) r[n[k]] += hp[k] * (hp[k] > 0.0 ? e[n[k]] : e_in);
}

}  // namespace

void energy_fluxes_upwind(const Grid& g, const Params& prm, State& s) {
  std::fill(s.r.begin(), s.r.end(), 0.0);
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n{g.node(i, j), g.node(i + 1, j), g.node(i, j + 1),
                                         g.node(i + 1, j + 1)};  // eq. 28 order
      std::array<double, 4> hp{};
      if (prm.h_form == HForm::ClosedForm) {
        const double c = s.coef[g.pelem(i, j)];
        if (c == 0.0) continue;
        for (int a = 0; a < 4; ++a) {
          double v = 0.0;
          for (int b = 0; b < 4; ++b) v += kClosedFormPattern[a][b] * s.p[n[b]];
          hp[a] = c * v;
        }
      } else {
        std::array<double, 4> rho{}, K{};
        for (int k = 0; k < 4; ++k) {
          rho[k] = s.rho[n[k]];
          K[k] = prm.permeability_max * s.phi[n[k]];
        }
        const ElementMatrix h = h_gauss(g.thickness, g.a, rho, K);
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) hp[a] += h[a][b] * s.p[n[b]];
      }
      upwind_element(n, hp, s.e, s.r);
    }
}

void fluxes(const Grid& g, const Params& prm, State& s) {
  if (prm.h_form == HForm::ClosedForm)
    fluxes_closed_form(g, s);
  else
    fluxes_gauss(g, prm, s);
  if (prm.energy_flux == EnergyFlux::Upwind) energy_fluxes_upwind(g, prm, s);
}

void update_mass_energy(State& s, double dt) {
  const std::size_t n = s.M.size();
  double* M = s.M.data();
  double* U = s.U.data();
  const double* q = s.q.data();
  const double* r = s.r.data();
  for (std::size_t k = 0; k < n; ++k) {
    M[k] -= dt * q[k];  // eq. 31 / step 13
    U[k] -= dt * r[k];  // eq. 32 / step 14
  }
}

double explicit_bound(const Grid& g, const Params& prm, const State& s) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t ew = g.padded_element_stride();
  if (prm.h_form == HForm::ClosedForm) {
    for (std::size_t j = 0; j <= g.ny; ++j) {
      const double* cB = &s.coef[g.pelem(0, j) - ew];
      const double* cA = &s.coef[g.pelem(0, j)];
      const std::size_t n0 = g.node(0, j);
      const double *cBw = cB - 1, *cAw = cA - 1;
      for (std::size_t i = 0; i <= g.nx; ++i) {
        const double hnn = (4.0 / 6.0) * (cA[i] + cAw[i] + cB[i] + cBw[i]);
        const double stiff = s.c2[n0 + i] * hnn;  // PHYSICS.md §3
        best = std::min(best, stiff > 0.0 ? s.Vp[n0 + i] / stiff : best);
      }
    }
    return best;
  }
  // Gauss: the diagonal of each element matrix
  std::vector<double> diag(g.nodes(), 0.0);
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n{g.node(i, j), g.node(i + 1, j), g.node(i, j + 1),
                                         g.node(i + 1, j + 1)};
      std::array<double, 4> rho{}, K{};
      for (int k = 0; k < 4; ++k) {
        rho[k] = s.rho[n[k]];
        K[k] = prm.permeability_max * s.phi[n[k]];
      }
      const ElementMatrix h = h_gauss(g.thickness, g.a, rho, K);
      for (int k = 0; k < 4; ++k) diag[n[k]] += h[k][k];
    }
  for (std::size_t k = 0; k < diag.size(); ++k) {
    const double stiff = s.c2[k] * diag[k];
    if (stiff > 0.0) best = std::min(best, s.Vp[k] / stiff);
  }
  return best;
}

}  // namespace blast::gas
