#include "gas_solver/integrators/implicit.hpp"

#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/padded.hpp"
#include "gas_solver/update.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace blast::gas {
namespace {

// TR-BDF2 as an ESDIRK (header): gamma, the diagonal d = gamma / 2, the weight w of q_0 and q_g
constexpr double kGamma = 2.0 - std::numbers::sqrt2;
constexpr double kD = 0.5 * kGamma;
constexpr double kW = 0.25 * std::numbers::sqrt2;
// b - b^ of the embedded third-order solution (Hosea and Shampine), for q_0, q_g, q_1
constexpr double kE0 = (4.0 * kW - 1.0) / 3.0, kEg = -1.0 / 3.0, kE1 = 2.0 * kD / 3.0;
static_assert(2.0 * kW + kD > 1.0 - 1e-15 && 2.0 * kW + kD < 1.0 + 1e-15);

/// p and c_e² = dP/drho at every node for rho = M/Vp at the frozen temperature.
void pressures_at_frozen_T(const Eos& eos, State& s, const Eigen::VectorXd& M) {
  std::visit(
      [&](const auto& law) {
        for (std::size_t n = 0; n < s.M.size(); ++n) {
          const auto k = static_cast<Eigen::Index>(n);
          s.rho[n] = std::max(M[k], 0.0) / s.Vp[n];
          const EosPoint e = law.evaluate(Density_kg_m3{s.rho[n]}, s.T[n]);  // eq. 33
          s.p[n] = e.p;
          s.c2[n] = e.dp_drho;
        }
      },
      eos);
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += a[k] * b[k];
  return sum;
}

/// BiCGSTAB on J x = b (J not symmetric), right-preconditioned by one V-cycle of `mg` (set up
/// for the symmetric part C^-1 + h H), from x = 0, until |r| <= tol |b| or max_iterations; padded
/// vectors whose zero ring J.apply and the V-cycle keep. `w` holds the six work vectors.
PcgResult bicgstab(const Stencil9& J, Multigrid& mg, const std::vector<double>& b,
                   std::vector<double>& x, double tol, int max_iterations,
                   std::array<std::vector<double>, 6>& w) {
  const std::size_t n = J.size();
  x.assign(n, 0.0);
  auto &r = w[0], &r0 = w[1], &p = w[2], &v = w[3], &y = w[4], &t = w[5];
  r = b;
  r0 = b;
  p.assign(n, 0.0);
  v.assign(n, 0.0);
  y.assign(n, 0.0);
  t.assign(n, 0.0);
  const double bnorm = std::sqrt(dot(b, b));
  PcgResult res;
  if (bnorm == 0.0) return res;
  double rho = 1.0, alpha = 1.0, omega = 1.0, rnorm = bnorm;
  while (res.iterations < max_iterations && rnorm > tol * bnorm) {
    const double rho_new = dot(r0, r);
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t k = 0; k < n; ++k) p[k] = r[k] + beta * (p[k] - omega * v[k]);
    mg.vcycle(p.data(), y.data());  // y = B p
    J.apply(y.data(), v.data());
    alpha = rho / dot(r0, v);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] += alpha * y[k];
      r[k] -= alpha * v[k];  // s = r - alpha v
    }
    ++res.iterations;
    rnorm = std::sqrt(dot(r, r));
    if (rnorm <= tol * bnorm) break;
    mg.vcycle(r.data(), y.data());  // y = B s
    J.apply(y.data(), t.data());
    omega = dot(t, r) / dot(t, t);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] += omega * y[k];
      r[k] -= omega * t[k];
    }
    rnorm = std::sqrt(dot(r, r));
  }
  res.relative_residual = rnorm / bnorm;
  return res;
}

}  // namespace

void ImplicitIntegrator::prepare(const grid::Grid& g) {
  if (nodes_ == g.node_count()) return;
  nodes_ = g.node_count();
  const auto N = static_cast<Eigen::Index>(nodes_);
  A_.resize(g.nx, g.ny);
  J_.resize(g.nx, g.ny);
  F_.resize(N);
  z_.resize(N);
  Mn_.resize(N);
  Un_.resize(N);
  Mk_.resize(N);
  R_.resize(N);
  dM_.resize(N);
  Cinv_.resize(N);
  Pn_.resize(N);
  dirichlet_.assign(nodes_, 0);
  inv_w_.assign(nodes_, 0.0);
  dirichlet_pad_.assign(A_.size(), 0);
}

void ImplicitIntegrator::assemble(const grid::Grid& g, const State& s, double h) {
  // A = C^-1 + h H: H from the closed-form element coefficients (eq. 30 corrected),
  // gathered per node from its four elements (the padded ring of coefficients is zero, so
  // entries to nodes outside vanish); Dirichlet nodes eliminated symmetrically
  const std::size_t ew = padded_element_stride(g);
  const std::size_t pw = A_.stride();
  constexpr double k6 = 1.0 / 6.0;
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j), pn = A_.at(i, j);
      const std::size_t e = pelem(g, i, j);
      const double cNE = s.coef[e], cNW = s.coef[e - 1], cSE = s.coef[e - ew],
                   cSW = s.coef[e - ew - 1];
      // stencil (di, dj) -> H entry; index (dj+1)*3 + (di+1)
      const std::array<double, 9> H{-2 * k6 * cSW,
                                    -k6 * (cSE + cSW),
                                    -2 * k6 * cSE,
                                    -k6 * (cNW + cSW),
                                    4 * k6 * (cNE + cNW + cSE + cSW),
                                    -k6 * (cNE + cSE),
                                    -2 * k6 * cNW,
                                    -k6 * (cNE + cNW),
                                    -2 * k6 * cNE};
      for (std::size_t k = 0; k < 9; ++k) {
        // a Dirichlet node's row is the identity, its column zero elsewhere
        const std::size_t m = pn + k % 3 + pw * (k / 3) - 1 - pw;  // the neighbour, padded
        const bool zero = k != 4 && (dirichlet_pad_[pn] != 0 || dirichlet_pad_[m] != 0);
        A_.a[k][pn] = zero ? 0.0 : h * H[k];
      }
      A_.a[4][pn] = dirichlet_pad_[pn] != 0 ? 1.0 : Cinv_[static_cast<Eigen::Index>(n)] + h * H[4];
    }
}

void ImplicitIntegrator::assemble_density_derivative(const grid::Grid& g, const Params& prm,
                                                     const State& s, double h) {
  // J = A + h (dH/dM) p C^-1 in the variables z = C dM: the element coefficient
  // c_e = t K_max phi_e rho_e with rho_e the mean of its nodes' M/Vp, so
  // dq_n/dM_m = sum over the elements e of n and m of t_{e,n} t K_max phi_e / (4 Vp_m), with
  // t_{e,n} = (H_e p)_n / c_e; times C^-1_m = Vp_m / w_m (header)
  for (std::size_t k = 0; k < 9; ++k) J_.a[k] = A_.a[k];
  for (std::size_t n = 0; n < nodes_; ++n)
    inv_w_[n] = Cinv_[static_cast<Eigen::Index>(n)] / s.Vp[n];  // 1 / w = C^-1 / Vp
  const double tk = g.thickness * prm.permeability_max;
  const bool use_min = prm.element_porosity == ElementPorosity::Min;
  constexpr double k6 = 1.0 / 6.0;
  for (std::int64_t ej = 0; ej < g.ny; ++ej)
    for (std::int64_t ei = 0; ei < g.nx; ++ei) {
      const std::array<std::size_t, 4> c{g.node(ei, ej), g.node(ei + 1, ej), g.node(ei, ej + 1),
                                         g.node(ei + 1, ej + 1)};
      const double phi_e = use_min ? std::min({s.phi[c[0]], s.phi[c[1]], s.phi[c[2]], s.phi[c[3]]})
                                   : 0.25 * (s.phi[c[0]] + s.phi[c[1]] + s.phi[c[2]] + s.phi[c[3]]);
      const double dc = 0.25 * h * tk * phi_e;  // d c_e / d rho_m, times h
      for (std::size_t a = 0; a < 4; ++a) {  // the row: corner a; its horizontal, vertical and
        // diagonal partners in the element are a ^ 1, a ^ 2, a ^ 3
        if (dirichlet_[c[a]]) continue;
        const double t = k6 * (4.0 * s.p[c[a]] - s.p[c[a ^ 1]] - s.p[c[a ^ 2]] - 2.0 * s.p[c[a ^ 3]]);
        const std::size_t pa = J_.at(static_cast<std::size_t>(ei) + (a & 1),
                                     static_cast<std::size_t>(ej) + (a >> 1));
        for (std::size_t b = 0; b < 4; ++b) {
          if (dirichlet_[c[b]]) continue;
          const std::size_t k = 3 * (1 + (b >> 1) - (a >> 1)) + 1 + (b & 1) - (a & 1);
          J_.a[k][pa] += dc * t * inv_w_[c[b]];
        }
      }
    }
}

void ImplicitIntegrator::step(GasSolver& gas, double h) {
  double est = 0.0, res = 0.0;
  try_step(gas, h, gas.t + h, true, est, res);
}

bool ImplicitIntegrator::try_step(GasSolver& gas, double h, double t_new, bool force,
                                  double& est, double& res) {
  if (gas.prm.h_form != HForm::ClosedForm)
    throw GasError("gas.time_integration.type = \"implicit\" needs gas.h_matrix = \"closed-form\"");
  prepare(gas.grid);
  const double m_scale = start_step(gas);
  const bool trb = opt_.scheme == ImplicitScheme::TrBdf2;
  const bool converged =
      trb ? tr_bdf2(gas, h, m_scale, force, res) : backward_euler(gas, h, m_scale, force, res);
  est = !converged ? std::numeric_limits<double>::infinity()
        : trb      ? tr_bdf2_estimate(gas, h, m_scale)
                   : error_estimate(h, gas.s, m_scale);
  if (!converged && force)
    throw GasError(fmt::format(
        "implicit gas step {:.6e} s at t = {:.6e} s: Newton did not converge in {} iterations "
        "(residual {:.3e} > gas.time_integration.newton_tolerance = {:.3e}); reduce "
        "gas.time_integration.step_tolerance",
        h, gas.t, opt_.max_newton_iterations, res, opt_.newton_tolerance));
  if (!force && !(est <= opt_.step_tolerance)) {  // the step-start state is untouched but p, T, e
    restore_start(gas);
    ++rejected_;
    return false;
  }
  conservative_update(gas, h, m_scale);
  if (trb) release_to_nearest_step_end(gas, t_new + 0.5 * h);
  gas.finish_step(t_new);
  ++gas.counters.substeps;
  gas.counters.min_step = gas.counters.min_step > 0.0 ? std::min(gas.counters.min_step, h) : h;
  return true;
}

bool ImplicitIntegrator::backward_euler(GasSolver& gas, double h, double m_scale, bool force,
                                        double& res) {
  R_ = Mn_;
  first_iterate(gas);
  return newton(gas, h, m_scale, force, res);
}

bool ImplicitIntegrator::tr_bdf2(GasSolver& gas, double h, double m_scale, bool force,
                                 double& res) {
  // header: the two stages, each F = M - R + h d q(M), at the stage's predicted T and e
  State& s = gas.s;
  first_iterate(gas);
  residual(gas, 0.0);  // q_0 at M^n, T^n, e^n
  q0_ = s.q;
  energy_flux(gas);
  r0_ = s.r;
  energy_rates();
  stage_state(gas, kGamma * h);  // stage 1: the trapezoid to t + gamma h
  for (Eigen::Index k = 0; k < R_.size(); ++k)
    R_[k] = Mn_[k] - kD * h * q0_[static_cast<std::size_t>(k)];
  if (!newton(gas, kD * h, m_scale, force, res)) return false;
  qg_ = s.q;
  energy_flux(gas);
  rg_ = s.r;
  stage_state(gas, h);  // stage 2: BDF2 to t + h, from stage 1 extrapolated to t + h
  for (Eigen::Index k = 0; k < R_.size(); ++k) {
    const auto n = static_cast<std::size_t>(k);
    R_[k] = Mn_[k] - kW * h * (q0_[n] + qg_[n]);
    if (!dirichlet_[n])
      Mk_[k] = std::max(Mk_[k] + (1.0 / kGamma - 1.0) * (Mk_[k] - Mn_[k]), kKeep * Mk_[k]);
  }
  mg_current_ = false;
  return newton(gas, kD * h, m_scale, force, res);
}

void ImplicitIntegrator::release_to_nearest_step_end(GasSolver& gas, double t) {
  // header: a burn up to half the step after the step's end is released at that end (the rest
  // by finish_step, which releases to the step's end)
  const Detonation::Released r = gas.detonation.release_until(t, gas.s);
  gas.balance.released_mass += r.mass;
  gas.balance.released_energy += r.energy;
}

void ImplicitIntegrator::energy_flux(GasSolver& gas) {
  // the element-mean flux (eq. 32) came with the mass flux; the upwind one is its own pass
  if (gas.prm.energy_flux == EnergyFlux::Upwind) energy_fluxes_upwind(gas.grid, gas.prm, gas.s);
}

void ImplicitIntegrator::energy_rates() {
  // e' = (U' M - U M') / M² = (e q - r) / M at the step start (U' = -r, M' = -q); none where the
  // node is empty or held at ambient
  de_.assign(nodes_, 0.0);
  e_lo_ = *std::min_element(en_.begin(), en_.end());
  e_hi_ = *std::max_element(en_.begin(), en_.end());
  for (std::size_t n = 0; n < nodes_; ++n) {
    const double M = Mn_[static_cast<Eigen::Index>(n)];
    if (!dirichlet_[n] && M > 0.0) de_[n] = (en_[n] * q0_[n] - r0_[n]) / M;
  }
}

void ImplicitIntegrator::stage_state(GasSolver& gas, double dt) {
  // e and T of the stage end t + dt advanced from the step start's at its rate (header), within
  // the step start's range of e (the flux mixes specific energies: none leaves that range)
  State& s = gas.s;
  std::visit(
      [&](const auto& law) {
        for (std::size_t n = 0; n < nodes_; ++n) {
          if (de_[n] == 0.0) continue;
          s.e[n] = std::clamp(en_[n] + dt * de_[n], e_lo_, e_hi_);
          s.T[n] = law.temperature(s.e[n], 1.0);  // T(e) of the law (T = e / c_v, or T0)
        }
      },
      gas.eos);
  mg_current_ = false;
}

double ImplicitIntegrator::tr_bdf2_estimate(GasSolver& gas, double h, double m_scale) {
  // err = h (kE0 q_0 + kEg q_g + kE1 q_1), filtered by (I + h d dq/dM)^-1 ~ C^-1 (C^-1 + h d H)^-1
  // applied as one V-cycle (header)
  const grid::Grid& g = gas.grid;
  const State& s = gas.s;
  if (!mg_current_) {  // stage 2 converged at its first iterate: no V-cycle of its matrix yet
    storage(s);
    assemble(g, s, kD * h);
    mg_.setup(A_);
    mg_current_ = true;
  }
  b_pad_.assign(A_.size(), 0.0);
  z_pad_.assign(A_.size(), 0.0);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      if (!dirichlet_[n])
        b_pad_[A_.at(i, j)] = h * (kE0 * q0_[n] + kEg * qg_[n] + kE1 * s.q[n]);
    }
  mg_.vcycle(b_pad_.data(), z_pad_.data());
  double worst = 0.0;
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const auto k = static_cast<Eigen::Index>(g.node(i, j));
      worst = std::max(worst, std::abs(Cinv_[k] * z_pad_[A_.at(i, j)]));
    }
  return worst / m_scale;
}

void ImplicitIntegrator::restore_start(GasSolver& gas) const {
  State& s = gas.s;
  for (std::size_t n = 0; n < s.p.size(); ++n) s.p[n] = Pn_[static_cast<Eigen::Index>(n)];
  s.T = Tn_;
  s.e = en_;
}

bool ImplicitIntegrator::newton(GasSolver& gas, double h, double m_scale, bool force,
                                double& res) {
  res = residual(gas, h) / m_scale;
  if (opt_.scheme == ImplicitScheme::BackwardEuler)
    q0_ = gas.s.q;  // the flux of the step start, for the estimate
  last_ = NewtonTrace{};
  report(gas, h, 0, res);
  int slow = 0;  // iterations in a row that did not halve max |F|
  for (int it = 1; it <= opt_.max_newton_iterations; ++it) {
    if (res <= opt_.newton_tolerance) return true;
    newton_direction(gas, h, res);
    const double next = line_search(gas, h) / m_scale;
    // header: a Newton that does not converge quadratically is a step too long for it
    slow = next > 0.5 * res ? slow + 1 : 0;
    res = next;
    report(gas, h, it, res);
    if (slow == kSlowIterations && !force) return false;
  }
  return res <= opt_.newton_tolerance;
}

void ImplicitIntegrator::report(const GasSolver& gas, double h, int it, double res) {
  if (!trace_) return;
  last_.t = gas.t;
  last_.h = h;
  last_.iteration = it;
  last_.residual = res;
  Eigen::Index worst = 0;
  F_.cwiseAbs().maxCoeff(&worst);
  last_.worst_node = static_cast<std::size_t>(worst);
  trace_(last_);
}

double ImplicitIntegrator::line_search(GasSolver& gas, double h) {
  // merit phi = |F|_2: along the Newton direction of the full Jacobian its derivative is
  // -(1 - eta) |F|_2 < 0 (eta the linear solve's relative residual), so halving lambda finds
  // phi(lambda) <= (1 - 1e-4 lambda) phi(0) (Armijo). Where w = p/rho > c_e² (dense Cook gas)
  // the matrix is not the Jacobian and phi may have a minimum off the root: when no lambda down
  // to 2^-kMaxHalvings passes, the full correction is taken (docs/GAS.md, "Implicit against
  // explicit")
  const double phi0 = F_.norm();
  before_ = Mk_;
  for (int b = 0; b <= kMaxHalvings; ++b) {
    const double lambda = std::ldexp(1.0, -b);
    const double worst = try_correction(gas, h, lambda);
    last_.theta = lambda;
    last_.backtracks = b;
    if (F_.norm() <= (1.0 - 1e-4 * lambda) * phi0) return worst;
  }
  last_.theta = 1.0;
  return try_correction(gas, h, 1.0);
}

double ImplicitIntegrator::try_correction(GasSolver& gas, double h, double lambda) {
  // per node, a correction that would leave less than kKeep of the node's mass is cut there:
  // the mass stays positive without one global factor set by the worst node (for lambda small
  // enough no node is cut)
  int cut = 0;
  for (Eigen::Index k = 0; k < Mk_.size(); ++k) {
    const double floor = kKeep * before_[k];
    Mk_[k] = before_[k] + lambda * dM_[k];
    if (Mk_[k] < floor) {
      Mk_[k] = floor;
      ++cut;
      last_.limiting_node = static_cast<std::size_t>(k);
    }
  }
  last_.cut_nodes = cut;
  return residual(gas, h);
}

double ImplicitIntegrator::error_estimate(double h, const State& s, double m_scale) const {
  double worst = 0.0;
  for (std::size_t n = 0; n < q0_.size(); ++n)
    if (!dirichlet_[n]) worst = std::max(worst, std::abs(s.q[n] - q0_[n]));
  return 0.5 * h * worst / m_scale;
}

double ImplicitIntegrator::start_step(GasSolver& gas) {
  const State& s = gas.s;
  const auto N = static_cast<Eigen::Index>(nodes_);
  for (Eigen::Index k = 0; k < N; ++k) {
    Mn_[k] = s.M[static_cast<std::size_t>(k)];
    Un_[k] = s.U[static_cast<std::size_t>(k)];
    Pn_[k] = s.p[static_cast<std::size_t>(k)];
  }
  Tn_ = s.T;
  en_ = s.e;
  return std::max(Mn_.cwiseAbs().maxCoeff(), 1e-300);
}

void ImplicitIntegrator::first_iterate(GasSolver& gas) {
  Mk_ = Mn_;
  mg_current_ = false;
  if (gas.prm.open_boundary)  // held at the ambient state during the solve
    for (const std::size_t n : gas.open.nodes()) {
      dirichlet_[n] = 1;
      const std::size_t w = gas.grid.nx + 1;
      dirichlet_pad_[A_.at(n % w, n / w)] = 1;
      Mk_[static_cast<Eigen::Index>(n)] = gas.open.ambient_mass(gas.prm, gas.s, n);
    }
}

double ImplicitIntegrator::residual(GasSolver& gas, double h) {
  const grid::Grid& g = gas.grid;
  State& s = gas.s;
  pressures_at_frozen_T(gas.eos, s, Mk_);
  pad_pressure(g, s);
  element_coefficients(g, gas.prm, s);  // rho_e of the iterate, Ubar_e of the step start
  fluxes_closed_form(g, s);
  const auto N = static_cast<Eigen::Index>(nodes_);
  for (Eigen::Index k = 0; k < N; ++k) {
    const auto n = static_cast<std::size_t>(k);
    F_[k] = dirichlet_[n] ? 0.0 : Mk_[k] - R_[k] + h * s.q[n];  // the stage's eq. 26
  }
  return F_.cwiseAbs().maxCoeff();
}

void ImplicitIntegrator::newton_direction(GasSolver& gas, double h, double res) {
  const grid::Grid& g = gas.grid;
  const State& s = gas.s;
  const auto N = static_cast<Eigen::Index>(nodes_);
  storage(s);
  assemble(g, s, h);
  // the V-cycle of the step's first symmetric part C^-1 + h H preconditions the later Newton
  // matrices too (any preconditioner of the same grid keeps BiCGSTAB exact, only its count
  // changes); its set-up costs a dozen V-cycles
  if (!mg_current_) mg_.setup(A_);
  mg_current_ = true;
  b_pad_.assign(A_.size(), 0.0);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      b_pad_[A_.at(i, j)] = -F_[static_cast<Eigen::Index>(g.node(i, j))];
  assemble_density_derivative(g, gas.prm, s, h);
  // inexact Newton: a relative linear residual eta = O(|F|) keeps the convergence quadratic
  const double eta = std::max(opt_.linear_tolerance, std::min(kMaxForcing, res));
  const PcgResult lin = bicgstab(J_, mg_, b_pad_, z_pad_, eta, 1000, krylov_);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      z_[static_cast<Eigen::Index>(g.node(i, j))] = z_pad_[A_.at(i, j)];
  gas.counters.linear_iterations += lin.iterations;
  ++gas.counters.newton_iterations;
  last_.linear_iterations = lin.iterations;
  for (Eigen::Index k = 0; k < N; ++k) dM_[k] = Cinv_[k] * z_[k];  // dM = C^-1 z
}

void ImplicitIntegrator::storage(const State& s) {
  for (std::size_t n = 0; n < nodes_; ++n)  // header: the storage coefficient
    Cinv_[static_cast<Eigen::Index>(n)] = s.Vp[n] / bound_speed2(s, n);
}

void ImplicitIntegrator::conservative_update(GasSolver& gas, double h, double m_scale) {
  // conservative update with the converged stages' fluxes (mass and energy to round-off); the
  // energy flux with the stage's specific energies (the step start's for backward Euler)
  State& s = gas.s;
  energy_flux(gas);
  const bool trb = opt_.scheme == ImplicitScheme::TrBdf2;
  for (std::size_t n = 0; n < s.M.size(); ++n) {
    const auto k = static_cast<Eigen::Index>(n);
    const double q = trb ? kW * (q0_[n] + qg_[n]) + kD * s.q[n] : s.q[n];  // sum_i b_i q_i
    const double r = trb ? kW * (r0_[n] + rg_[n]) + kD * s.r[n] : s.r[n];
    s.M[n] = Mn_[k] - h * q;  // eq. 31 at the new time
    s.U[n] = Un_[k] - h * r;  // eq. 32
    if (s.M[n] < 0.0 && -s.M[n] <= 10.0 * opt_.newton_tolerance * m_scale) {
      gas.balance.clipped_mass += -s.M[n];  // round-off below zero, counted
      s.M[n] = 0.0;
    }
  }
  restore_start(gas);  // step 8 starts from the step-start pressure and pore volume
}

void ImplicitIntegrator::advance(GasSolver& gas, double dt) {
  const double t_end = gas.t + dt;
  double h = dt;  // each call starts from its whole interval (header: checkpoints)
  int rejected = 0;
  while (gas.t < t_end) {
    const double left = t_end - gas.t;
    h = std::min({h, left, max_step(gas)});
    const bool last = left - h <= 1e-9 * dt;
    if (last) h = left;
    double est = 0.0, res = 0.0;
    // at 30 rejections in a row the step is ~1e-21 of the last accepted one: give up
    const bool give_up = rejected == 30;
    const bool accepted = try_step(gas, h, last ? t_end : gas.t + h, give_up, est, res);
    // est = O(h²) (backward Euler) or O(h³) (TR-BDF2): header
    const double ratio = opt_.step_tolerance / est;
    const double f = !(est > 0.0)                                  ? 5.0
                     : opt_.scheme == ImplicitScheme::BackwardEuler ? 0.9 * std::sqrt(ratio)
                                                                    : 0.9 * std::cbrt(ratio);
    if (accepted) {
      rejected = 0;
      h *= std::min(5.0, f);
    } else {
      ++rejected;
      // a Newton that did not converge (est = inf): the step halved (header)
      h *= std::isinf(est) ? 0.5 : std::clamp(f, 0.2, 0.9);
    }
  }
}

double ImplicitIntegrator::max_step(GasSolver& gas) const {
  // the burn is a source between steps, which the estimate does not see: a step ends at most one
  // cell's front transit after the next burn, so the front is resolved to a cell
  double h = std::numeric_limits<double>::infinity();
  const Detonation& d = gas.detonation;
  if (d.burnt() < d.burns().size()) {
    const Detonation::Burn& next = d.burns()[d.burnt()];
    h = std::max(next.time - gas.t, 0.0) + gas.grid.a / d.vod(next.charge);
  }
  if (opt_.max_step_factor <= 0.0) return h;
  const double b = ExplicitIntegrator::bound(gas);
  gas.counters.last_bound = b;
  return std::min(h, opt_.max_step_factor * b);
}

}  // namespace blast::gas
