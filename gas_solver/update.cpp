#include "gas_solver/update.hpp"

#include "gas_solver/element/h_matrix.hpp"
#include "gas_solver/lanes.hpp"
#include "gas_solver/padded.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace blast::gas {

namespace {

/// The nodes of element (i, j) in eq. 28's order.
std::array<std::size_t, 4> element_nodes(const grid::Grid& g, std::int64_t i, std::int64_t j) {
  return {g.node(i, j), g.node(i + 1, j), g.node(i, j + 1), g.node(i + 1, j + 1)};
}

/// H_e by 3x3 Gauss (eq. 27) with the nodal densities and eq. 16 at the nodes, K = K_max phi,
/// both bilinear inside the element.
ElementMatrix gauss_matrix(const grid::Grid& g, const Params& prm, const State& s,
                           const std::array<std::size_t, 4>& n) {
  std::array<double, 4> rho{}, K{};
  for (int k = 0; k < 4; ++k) {
    rho[k] = s.rho[n[k]];
    K[k] = prm.permeability_max * s.phi[n[k]];
  }
  return h_gauss(g.thickness, g.a, rho, K);
}

/// Steps 5-7 for elements i .. i + width(L) - 1 of one row (the scalar loop's operations).
template <class L>
[[gnu::always_inline]] inline void coefficients_at(const double* const* rows, double tk,
                                                   bool use_min, double* c, double* ce,
                                                   std::size_t i) {
  const double *rho0 = rows[0], *rho1 = rows[1], *ph0 = rows[2], *ph1 = rows[3];
  const double *e0 = rows[4], *e1 = rows[5];
  const L r00 = load<L>(rho0 + i), r01 = load<L>(rho0 + i + 1);
  const L r10 = load<L>(rho1 + i), r11 = load<L>(rho1 + i + 1);
  const L rho_e = 0.25 * (((r00 + r01) + r10) + r11);  // step 5
  const L f00 = load<L>(ph0 + i), f01 = load<L>(ph0 + i + 1);
  const L f10 = load<L>(ph1 + i), f11 = load<L>(ph1 + i + 1);
  // eq. 16: K = K_max dv_g/dv; the element's porosity is its smallest nodal one by
  // default, so that gas cannot leak into sealed rock (docs/PHYSICS.md §3)
  const L phi_e = use_min ? min_lanes(min_lanes(f00, f01), min_lanes(f10, f11))
                          : 0.25 * (((f00 + f01) + f10) + f11);
  const L ubar = 0.25 * (((load<L>(e0 + i) + load<L>(e0 + i + 1)) + load<L>(e1 + i)) +
                         load<L>(e1 + i + 1));  // step 7
  const L cc =
      tk * phi_e * rho_e;  // step 6: H_e = c_e pattern (eq. 30 without a², docs/PHYSICS.md §1.1)
  store(c + i, cc);
  store(ce + i, cc * ubar);
}

template <class L>
[[gnu::always_inline]] inline void coefficients_row(const double* const* rows, double tk,
                                                    bool use_min, double* c, double* ce,
                                                    std::size_t count) {
  std::size_t i = 0;
  for (; i + kLaneWidth<L> <= count; i += kLaneWidth<L>)
    coefficients_at<L>(rows, tk, use_min, c, ce, i);
  for (; i < count; ++i) coefficients_at<double>(rows, tk, use_min, c, ce, i);
}

__attribute__((target("avx2"))) void coefficients_row_avx2(const double* const* rows, double tk,
                                                           bool use_min, double* c, double* ce,
                                                           std::size_t count) {
  coefficients_row<v4d>(rows, tk, use_min, c, ce, count);
}

}  // namespace

void element_coefficients(const grid::Grid& g, const Params& prm, State& s) {
  const double tk = g.thickness * prm.permeability_max;
  const bool use_min = prm.element_porosity == ElementPorosity::Min;
  const std::size_t w = g.nx + 1;
  const bool avx2 = cpu_has_avx2();
  for (std::int64_t j = 0; j < g.ny; ++j) {
    const std::array<const double*, 6> rows{&s.rho[j * w], &s.rho[(j + 1) * w],
                                            &s.phi[j * w], &s.phi[(j + 1) * w],
                                            &s.e[j * w],   &s.e[(j + 1) * w]};
    double* c = &s.coef[pelem(g, 0, j)];
    double* ce = &s.coef_e[pelem(g, 0, j)];
    if (avx2)
      coefficients_row_avx2(rows.data(), tk, use_min, c, ce, g.nx);
    else
      coefficients_row<v2d>(rows.data(), tk, use_min, c, ce, g.nx);
  }
}

void pad_pressure(const grid::Grid& g, State& s) {
  for (std::int64_t j = 0; j <= g.ny; ++j)
    std::copy_n(&s.p[g.node(0, j)], g.nx + 1, &s.p_pad[pnode(g, 0, j)]);
}

namespace {

/// The rows around node row j of fluxes_closed_form (padded layouts).
struct FluxRows {
  const double *pS, *pC, *pN, *cB, *cA, *dB, *dA;
  double *q, *r;
};

/// (H p)_n and (Ubar H p)_n for nodes i .. i + width(L) - 1 of a row (the scalar operations).
template <class L>
[[gnu::always_inline]] inline void fluxes_at(const FluxRows& w, std::size_t i) {
  constexpr double k6 = 1.0 / 6.0;
  const L p = load<L>(w.pC + i), pE = load<L>(w.pC + i + 1), pW = load<L>(w.pC + i - 1);
  const L pN = load<L>(w.pN + i), pS = load<L>(w.pS + i);
  // rows of eq. 30 (corrected) for the node as corner 0, 1, 2, 3 of its four elements
  const L tNE = 4 * p - pE - pN - 2 * load<L>(w.pN + i + 1);
  const L tNW = 4 * p - pW - pN - 2 * load<L>(w.pN + i - 1);
  const L tSE = 4 * p - pE - pS - 2 * load<L>(w.pS + i + 1);
  const L tSW = 4 * p - pW - pS - 2 * load<L>(w.pS + i - 1);
  store(w.q + i, k6 * (load<L>(w.cA + i) * tNE + load<L>(w.cA + i - 1) * tNW +
                       load<L>(w.cB + i) * tSE + load<L>(w.cB + i - 1) * tSW));
  store(w.r + i, k6 * (load<L>(w.dA + i) * tNE + load<L>(w.dA + i - 1) * tNW +
                       load<L>(w.dB + i) * tSE + load<L>(w.dB + i - 1) * tSW));
}

template <class L>
[[gnu::always_inline]] inline void fluxes_row(const FluxRows& w, std::size_t count) {
  std::size_t i = 0;
  for (; i + kLaneWidth<L> <= count; i += kLaneWidth<L>) fluxes_at<L>(w, i);
  for (; i < count; ++i) fluxes_at<double>(w, i);
}

__attribute__((target("avx2"))) void fluxes_row_avx2(const FluxRows& w, std::size_t count) {
  fluxes_row<v4d>(w, count);
}

}  // namespace

void fluxes_closed_form(const grid::Grid& g, State& s) {
  const std::size_t pw = padded_node_stride(g);
  const std::size_t ew = padded_element_stride(g);
  const bool avx2 = cpu_has_avx2();
  for (std::int64_t j = 0; j <= g.ny; ++j) {
    // rows of the padded arrays around node row j; elements (i-1, j-1), (i, j-1) below and
    // (i-1, j), (i, j) above node (i, j) (the west ones: index - 1, in the padded ring)
    const FluxRows w{
        &s.p_pad[pnode(g, 0, j) - pw], &s.p_pad[pnode(g, 0, j)], &s.p_pad[pnode(g, 0, j) + pw],
        &s.coef[pelem(g, 0, j) - ew],  &s.coef[pelem(g, 0, j)],  &s.coef_e[pelem(g, 0, j) - ew],
        &s.coef_e[pelem(g, 0, j)],     &s.q[g.node(0, j)],      &s.r[g.node(0, j)]};
    if (avx2)
      fluxes_row_avx2(w, g.nx + 1);
    else
      fluxes_row<v2d>(w, g.nx + 1);
  }
}

void fluxes_gauss(const grid::Grid& g, const Params& prm, State& s) {
  std::fill(s.q.begin(), s.q.end(), 0.0);
  std::fill(s.r.begin(), s.r.end(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      double ubar = 0.0;
      for (int k = 0; k < 4; ++k) ubar += 0.25 * s.e[n[k]];  // eq. 32
      const ElementMatrix h = gauss_matrix(g, prm, s, n);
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

/// The upwind energy of elements i .. i + width(L) - 1 of row j (closed-form H) at their four
/// corners: w_k = (H_e p)_k e_k for a node losing mass, (H_e p)_k e_in for one gaining it
/// (upwind_element's values and sums, without control flow), into w[k][i + 1] for element i.
template <class L>
[[gnu::always_inline]] inline void upwind_elements(const double* pS, const double* pN,
                                                   const double* eS, const double* eN,
                                                   const double* c, double* const* w,
                                                   std::size_t i) {
  const auto& P = kClosedFormPattern;
  const L zero = splat<L>(0.0);
  const L p0 = load<L>(pS + i), p1 = load<L>(pS + i + 1);  // eq. 28 order
  const L p2 = load<L>(pN + i), p3 = load<L>(pN + i + 1);
  const L e0 = load<L>(eS + i), e1 = load<L>(eS + i + 1);
  const L e2 = load<L>(eN + i), e3 = load<L>(eN + i + 1);
  const L ce = load<L>(c + i);
  // (H_e p)_a = c (pattern p)_a, summed in upwind_element's order
  const L h0 = ce * ((((0.0 + P[0][0] * p0) + P[0][1] * p1) + P[0][2] * p2) + P[0][3] * p3);
  const L h1 = ce * ((((0.0 + P[1][0] * p0) + P[1][1] * p1) + P[1][2] * p2) + P[1][3] * p3);
  const L h2 = ce * ((((0.0 + P[2][0] * p0) + P[2][1] * p1) + P[2][2] * p2) + P[2][3] * p3);
  const L h3 = ce * ((((0.0 + P[3][0] * p0) + P[3][1] * p1) + P[3][2] * p2) + P[3][3] * p3);
  const auto x0 = h0 > zero, x1 = h1 > zero, x2 = h2 > zero, x3 = h3 > zero;  // outflow
  const L o0 = select(x0, h0, zero), o1 = select(x1, h1, zero);
  const L o2 = select(x2, h2, zero), o3 = select(x3, h3, zero);
  const L out_m = ((o0 + o1) + o2) + o3;
  const L out_u = (((0.0 + o0 * e0) + o1 * e1) + o2 * e2) + o3 * e3;
  const auto flows = (ce != zero) & (out_m > zero);
  const L e_in = out_u / select(flows, out_m, splat<L>(1.0));  // the outflow's mean energy
  store(w[0] + 1 + i, select(flows, h0 * select(x0, e0, e_in), zero));
  store(w[1] + 1 + i, select(flows, h1 * select(x1, e1, e_in), zero));
  store(w[2] + 1 + i, select(flows, h2 * select(x2, e2, e_in), zero));
  store(w[3] + 1 + i, select(flows, h3 * select(x3, e3, e_in), zero));
}

/// upwind_elements over a row of elements in lanes of L, then one by one.
template <class L>
[[gnu::always_inline]] inline void upwind_row_lanes(const double* pS, const double* pN,
                                                    const double* eS, const double* eN,
                                                    const double* c, double* const* w,
                                                    std::size_t count) {
  std::size_t i = 0;
  for (; i + kLaneWidth<L> <= count; i += kLaneWidth<L>)
    upwind_elements<L>(pS, pN, eS, eN, c, w, i);
  for (; i < count; ++i) upwind_elements<double>(pS, pN, eS, eN, c, w, i);
}

/// upwind_row_lanes in 4 lanes (AVX2, no FMA: the scalar roundings).
__attribute__((target("avx2"))) void upwind_row_avx2(const double* pS, const double* pN,
                                                     const double* eS, const double* eN,
                                                     const double* c, double* const* w,
                                                     std::size_t count) {
  upwind_row_lanes<v4d>(pS, pN, eS, eN, c, w, count);
}

/// The upwind energy of the elements of row j at their corners into w[k][1 .. nx] (w[k][0]
/// and w[k][nx + 1] stay 0), in the widest lanes this CPU runs.
void upwind_element_row(const grid::Grid& g, const State& s, std::size_t j,
                        const std::array<double*, 4>& w) {
  const std::size_t nw = g.nx + 1;
  const double *pS = &s.p[j * nw], *pN = &s.p[(j + 1) * nw];
  const double *eS = &s.e[j * nw], *eN = &s.e[(j + 1) * nw];
  const double* c = &s.coef[pelem(g, 0, j)];
  if (cpu_has_avx2())
    upwind_row_avx2(pS, pN, eS, eN, c, w.data(), g.nx);
  else
    upwind_row_lanes<v2d>(pS, pN, eS, eN, c, w.data(), g.nx);
}

/// The upwind energy flux with the closed-form H as a per-row stencil: each element row's
/// corner energies once (upwind_element_row, two rows kept), then every node gathers its four
/// elements' in the order of the element scatter (the same sums, no clearing pass).
void energy_fluxes_upwind_closed_form(const grid::Grid& g, State& s) {
  const std::size_t m = g.nx + 2;
  std::array<double*, 4> below{}, above{};
  for (std::size_t k = 0; k < 4; ++k) {
    below[k] = &s.row_w[k * m];
    above[k] = &s.row_w[(4 + k) * m];
  }
  std::fill(s.row_w.begin(), s.row_w.end(), 0.0);  // element row -1: nothing
  for (std::int64_t j = 0; j <= g.ny; ++j) {
    if (j < g.ny)
      upwind_element_row(g, s, j, above);
    else
      for (double* a : above) std::fill_n(a, m, 0.0);  // element row ny: nothing
    double* r = &s.r[g.node(0, j)];
    const double *b2 = below[2] + 1, *b3 = below[3], *a0 = above[0] + 1, *a1 = above[1];
    // node (i, j): corner 3 of element (i-1, j-1), 2 of (i, j-1), 1 of (i-1, j), 0 of (i, j)
    for (std::int64_t i = 0; i <= g.nx; ++i) r[i] = (((0.0 + b3[i]) + b2[i]) + a1[i]) + a0[i];
    std::swap(below, above);
  }
}

}  // namespace

void energy_fluxes_upwind(const grid::Grid& g, const Params& prm, State& s) {
  if (prm.h_form == HForm::ClosedForm) {
    energy_fluxes_upwind_closed_form(g, s);
    return;
  }
  std::fill(s.r.begin(), s.r.end(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      std::array<double, 4> hp{};
      const ElementMatrix h = gauss_matrix(g, prm, s, n);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) hp[a] += h[a][b] * s.p[n[b]];
      upwind_element(n, hp, s.e, s.r);
    }
}

void fluxes(const grid::Grid& g, const Params& prm, State& s) {
  if (!s.kc_xx.empty()) {  // crack flow: the anisotropic element matrices (docs/CRACK-FLOW.md)
    fluxes_with_cracks(g, prm, s);
    return;
  }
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

double bound_speed2(const State& s, std::size_t n) {
  const double positivity = s.rho[n] > 0.0 ? s.p[n] / s.rho[n] : 0.0;
  return std::max(s.c2[n], positivity);
}

double explicit_bound(const grid::Grid& g, const Params& prm, const State& s) {
  if (!s.kc_xx.empty()) return explicit_bound_with_cracks(g, prm, s);
  double best = std::numeric_limits<double>::infinity();
  const std::size_t ew = padded_element_stride(g);
  if (prm.h_form == HForm::ClosedForm) {
    for (std::int64_t j = 0; j <= g.ny; ++j) {
      const double* cB = &s.coef[pelem(g, 0, j) - ew];
      const double* cA = &s.coef[pelem(g, 0, j)];
      const std::size_t n0 = g.node(0, j);
      const double *cBw = cB - 1, *cAw = cA - 1;
      for (std::int64_t i = 0; i <= g.nx; ++i) {
        const double hnn = (4.0 / 6.0) * (cA[i] + cAw[i] + cB[i] + cBw[i]);
        const double stiff = bound_speed2(s, n0 + i) * hnn;  // docs/PHYSICS.md §3
        best = std::min(best, stiff > 0.0 ? s.Vp[n0 + i] / stiff : best);
      }
    }
    return best;
  }
  // Gauss: the diagonal of each element matrix
  std::vector<double> diag(g.node_count(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      const ElementMatrix h = gauss_matrix(g, prm, s, n);
      // the gas entering a node carries its neighbours' energy, and with it their c_e²: with
      // nodal K (eq. 16 bilinear) a sealed node's elements still flow (docs/GAS.md)
      double c2_max = 0.0;
      for (int k = 0; k < 4; ++k) c2_max = std::max(c2_max, s.c2[n[k]]);
      for (int k = 0; k < 4; ++k)
        diag[n[k]] += h[k][k] * std::max(c2_max, bound_speed2(s, n[k]));  // and the own p/rho
    }
  for (std::size_t k = 0; k < diag.size(); ++k) {
    const double stiff = diag[k];
    if (stiff > 0.0) best = std::min(best, s.Vp[k] / stiff);
  }
  return best;
}

void set_crack_permeability(const grid::Grid& g, const Params& prm, State& s,
                            std::span<const double> kxx, std::span<const double> kyy,
                            std::span<const double> kxy) {
  assert(kxx.size() == g.node_count() && kyy.size() == g.node_count() &&
         kxy.size() == g.node_count());
  std::vector<double> zero(g.node_count(), 0.0), ss(g.node_count());
  for (std::size_t n = 0; n < ss.size(); ++n) ss[n] = (kxx[n] + kyy[n]) / 3;  // spread evenly
  set_crack_moments(g, prm, s, {kxx, kyy, kxy, zero, zero, ss});
}

namespace {

/// True when the six moments of one cell are those of a line density (Cauchy-Schwarz on
/// ∫ k t_i t_j ds, ∫ k t_i v ds, ∫ k v² ds), to round-off.
bool line_density(const LineMoments& m) {
  for (const double v : {m.xx, m.yy, m.xy, m.px, m.py, m.ss})
    if (!std::isfinite(v)) return false;
  const double scale = std::max(m.xx + m.yy + m.ss, 0.0), tol = 1e-12 * scale * scale;
  return m.xx >= 0.0 && m.yy >= 0.0 && m.ss >= 0.0 && m.xy * m.xy <= m.xx * m.yy + tol &&
         m.px * m.px <= m.xx * m.ss + tol && m.py * m.py <= m.yy * m.ss + tol;
}

}  // namespace

void set_crack_moments(const grid::Grid& g, const Params& prm, State& s,
                       const std::array<std::span<const double>, 6>& k) {
  const std::array<std::vector<double>*, 6> to{&s.kc_xx, &s.kc_yy, &s.kc_xy,
                                               &s.kc_px, &s.kc_py, &s.kc_ss};
  for (std::size_t f = 0; f < 6; ++f) {
    assert(k[f].size() == g.node_count());
    to[f]->resize(g.cell_count());
  }
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::size_t n = g.node(i, j), c = static_cast<std::size_t>(i + g.nx * j);
      const LineMoments m{k[0][n], k[1][n], k[2][n], k[3][n], k[4][n], k[5][n]};
      if (!line_density(m))
        throw std::runtime_error(fmt::format(
            "the fields \"crack_permeability_xx/_yy/_xy/_px/_py/_ss\" of G-cell ({}, {}) are "
            "({:.6e}, {:.6e}, {:.6e}, {:.6e}, {:.6e}, {:.6e}) m²: not the moments of a crack's "
            "line density (not a positive semi-definite tensor); the other participant (the "
            "solid, solid.crack_flow) wrote them, the gas did not compute them",
            i, j, m.xx, m.yy, m.xy, m.px, m.py, m.ss));
      for (std::size_t f = 0; f < 6; ++f)  // mobility: mu_g folded into K, as eq. 16's K
        (*to[f])[c] = k[f][n] / prm.viscosity;
    }
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

LineMoments scaled(const LineMoments& m, double f) {
  return {m.xx * f, m.yy * f, m.xy * f, m.px * f, m.py * f, m.ss * f};
}

/// The element's crack moments, scaled down where the largest eigenvalue of their tensor
/// exceeds the acoustic cap (Vp/V)_e a / (rho_e c_e) (docs/CRACK-FLOW.md §3).
LineMoments capped_crack_moments(const grid::Grid& g, const Params& prm, const State& s,
                                 std::size_t c, const std::array<std::size_t, 4>& n,
                                 double rho_e) {
  const LineMoments k{s.kc_xx[c], s.kc_yy[c], s.kc_xy[c], s.kc_px[c], s.kc_py[c], s.kc_ss[c]};
  if (!prm.crack_acoustic_limit) return k;
  const double m = 0.5 * (k.xx + k.yy), d = 0.5 * (k.xx - k.yy);
  const double lmax = m + std::sqrt(d * d + k.xy * k.xy);
  double fill = 0.0, c2 = 0.0;
  for (std::size_t node : n) {
    fill += 0.25 * s.Vp[node] / s.V[node];
    c2 += 0.25 * s.c2[node];
  }
  const double cap = fill * g.a / (rho_e * std::sqrt(c2));
  if (!(lmax > cap)) return k;  // also when rho_e c_e = 0 (cap = inf or NaN): nothing flows
  return scaled(k, cap / lmax);
}

}  // namespace

ElementMatrix element_matrix_with_cracks(const grid::Grid& g, const Params& prm, const State& s,
                                         std::int64_t i, std::int64_t j, double& ubar) {
  const std::array<std::size_t, 4> n = element_nodes(g, i, j);
  double rho_e = 0.0, phi_min = s.phi[n[0]], phi_mean = 0.0;
  ubar = 0.0;
  for (int k = 0; k < 4; ++k) {
    rho_e += 0.25 * s.rho[n[k]];  // step 5
    phi_min = std::min(phi_min, s.phi[n[k]]);
    phi_mean += 0.25 * s.phi[n[k]];
    ubar += 0.25 * s.e[n[k]];  // step 7, eq. 32
  }
  // eq. 16 with the element's porosity (docs/PHYSICS.md §3), plus the cracks' line element
  const double k_iso = prm.permeability_max *
                       (prm.element_porosity == ElementPorosity::Min ? phi_min : phi_mean);
  assert(s.kc_px.size() == s.kc_xx.size());  // set_crack_moments sets all six
  const LineMoments kc =
      capped_crack_moments(g, prm, s, static_cast<std::size_t>(i + g.nx * j), n, rho_e);
  ElementMatrix h = prm.h_form == HForm::Gauss ? gauss_matrix(g, prm, s, n)
                                               : h_closed_form(g.thickness, rho_e, k_iso);
  const ElementMatrix hc = h_line(g.thickness, rho_e, kc);  // rho_e on the crack, as step 5
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) h[a][b] += hc[a][b];
  return h;
}

SplitMatrix split_positive_links(const ElementMatrix& h) {
  SplitMatrix out{h, {}, false};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (i != j && h[i][j] > 0.0) {  // a link of negative conductance: into the low order
        out.d[i][j] = h[i][j];
        out.low[i][j] = 0.0;
        out.low[i][i] += h[i][j];
        out.anti = true;
      }
  return out;
}

namespace {

/// Pass 1 of the limiter (docs/CRACK-FLOW.md §3): per node, the low-order outflow capacity
/// L_nn p_n into cap and the antidiffusive outflow sum_m d_nm max(0, p_m - p_n) into out.
void limiter_sums(const grid::Grid& g, const Params& prm, const State& s, std::vector<double>& cap,
                  std::vector<double>& out) {
  std::fill(cap.begin(), cap.end(), 0.0);
  std::fill(out.begin(), out.end(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      double ubar = 0.0;
      const SplitMatrix h = split_positive_links(element_matrix_with_cracks(g, prm, s, i, j, ubar));
      if (!h.anti) continue;
      for (int a = 0; a < 4; ++a) {
        cap[n[a]] += h.low[a][a] * s.p[n[a]];
        for (int b = 0; b < 4; ++b) out[n[a]] += h.d[a][b] * std::max(0.0, s.p[n[b]] - s.p[n[a]]);
      }
    }
}

}  // namespace

void fluxes_with_cracks(const grid::Grid& g, const Params& prm, State& s) {
  // the limiter's R_n = min(1, cap_n / out_n): pass 1 in s.q and s.r, then into s.kc_limit
  if (s.kc_limit.size() != g.node_count()) s.kc_limit.assign(g.node_count(), 1.0);  // once
  if (prm.crack_m_matrix) {
    limiter_sums(g, prm, s, s.q, s.r);
    for (std::size_t k = 0; k < s.q.size(); ++k)
      s.kc_limit[k] = s.r[k] > s.q[k] ? s.q[k] / s.r[k] : 1.0;
  }
  std::fill(s.q.begin(), s.q.end(), 0.0);
  std::fill(s.r.begin(), s.r.end(), 0.0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      double ubar = 0.0;
      const ElementMatrix raw = element_matrix_with_cracks(g, prm, s, i, j, ubar);
      const SplitMatrix h =
          prm.crack_m_matrix ? split_positive_links(raw) : SplitMatrix{raw, {}, false};
      std::array<double, 4> hp{};
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          hp[a] += h.low[a][b] * s.p[n[b]];
          if (h.anti)  // the limited antidiffusive link, conservative: alpha_ab = alpha_ba
            hp[a] += std::min(s.kc_limit[n[a]], s.kc_limit[n[b]]) * h.d[a][b] *
                     (s.p[n[b]] - s.p[n[a]]);
        }
        s.q[n[a]] += hp[a];  // step 6 / eq. 31
      }
      if (prm.energy_flux == EnergyFlux::Upwind)
        upwind_element(n, hp, s.e, s.r);
      else
        for (int a = 0; a < 4; ++a) s.r[n[a]] += ubar * hp[a];  // eq. 32
    }
}

double explicit_bound_with_cracks(const grid::Grid& g, const Params& prm, const State& s) {
  std::vector<double> row(g.node_count(), 0.0);  // the stiffness of each node
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const std::array<std::size_t, 4> n = element_nodes(g, i, j);
      double ubar = 0.0;
      const ElementMatrix h = element_matrix_with_cracks(g, prm, s, i, j, ubar);
      // As the Gauss bound: the gas a crack carries into a node brings its neighbours' energy,
      // and with it their c_e², so each element counts with its largest (a sealed node holding
      // unburnt explosive went to a negative mass with its own c_e², docs/GAS.md)
      double c2_max = 0.0;
      for (int a = 0; a < 4; ++a) c2_max = std::max(c2_max, s.c2[n[a]]);
      std::array<double, 4> w{};  // and no less than the node's own p/rho (bound_speed2)
      for (int a = 0; a < 4; ++a) w[a] = std::max(c2_max, bound_speed2(s, n[a]));
      if (prm.crack_m_matrix) {
        // positivity with the limiter: L_nn p_n for the low order, as much again for the
        // limited antidiffusion where the element has some (docs/CRACK-FLOW.md §3)
        const SplitMatrix sp = split_positive_links(h);
        for (int a = 0; a < 4; ++a) row[n[a]] += (sp.anti ? 2.0 : 1.0) * sp.low[a][a] * w[a];
      } else {  // Gershgorin on the raw matrix: half of sum_m |H_nm|
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) row[n[a]] += 0.5 * std::abs(h[a][b]) * w[a];
      }
    }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < row.size(); ++k)
    if (row[k] > 0.0) best = std::min(best, s.Vp[k] / row[k]);  // docs/CRACK-FLOW.md §3
  return best;
}

}  // namespace blast::gas
