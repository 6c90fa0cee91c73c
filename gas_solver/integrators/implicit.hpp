// blast::gas::ImplicitIntegrator — an implicit integrator of the mass equation (eq. 26 with the
// fluxes at the new time), for stiff gas (docs/PHYSICS.md §3, "Remedies"): backward Euler
// (scheme "backward-euler", first order) or TR-BDF2 (scheme "tr-bdf2", second order, below).
//
// One implicit stage solves, for the masses M at the stage's end,
//     F(M) = M - R + h_s q(M) = 0,   q(M) = H(rho(M)) p(M)   (the mass flux)
// with R the stage's explicit part and h_s its coefficient: backward Euler R = M^n, h_s = h.
// rho = M/Vp and p = P(rho, T) at the pore volume of the step start and the stage's
// temperature (T of the step start for backward Euler; predicted for TR-BDF2, below): the
// full step 8 follows the step. Newton with the full Jacobian, in the variables z = C dM:
//     J z = -F,   J = C^-1 + h_s H + h_s (dH/dM p) C^-1,   dM = C^-1 z,   C = diag(w / Vp),
//     w = max(c_e², p/rho)
// where dH/dM p is the derivative of the element coefficients t K phi_e rho_e (rho_e the mean of
// the element's M/Vp) with respect to the masses: a 9-point stencil, not symmetric. Without it
// (a Picard H) Newton converged linearly, 0.25-0.3 per iteration where gas floods empty pores
// (docs/GAS.md, "Implicit against explicit (issue 13, item 4)"). J z = -F is solved by BiCGSTAB
// preconditioned by a multigrid V-cycle of the symmetric positive-definite part C^-1 + h_s H,
// inexactly (relative residual max(linear_tolerance, min(0.1, max |F| / max M)), which keeps
// the convergence quadratic). The correction is cut per node so that each node keeps a tenth of
// its mass (positivity without one global damping factor set by the worst node), and halved
// until |F|_2 decreases by the Armijo factor (a descent direction of |F|_2 wherever w = c_e²).
// A Newton whose max |F| does not halve in 3 iterations in a row gives the step up: it is taken
// again with h / 2. The storage coefficient w is bound_speed2 (gas_solver/update.hpp),
// the explicit bound's speed²: c_e² itself (exact Newton) where c_e² >= p/rho, p/rho where the
// Cook law's c_e² falls below it (above 2.5 g/cm³; negative at 2.73-8.28 g/cm³, where c_e²
// made C^-1 + h H indefinite and Newton diverge). The residual F is unchanged, so a converged
// step is the same solution (docs/GAS.md, "The implicit storage coefficient of dense gas").
// Once converged, the masses and energies are updated conservatively with the stages' fluxes,
// M = M^n - h sum_i b_i q_i, U = U^n - h sum_i b_i r_i (r the energy flux), so mass and energy
// are conserved to round-off whatever the tolerance. Then the charge, the boundary and step 8
// as in every step.
//
// TR-BDF2 (Bank et al.'s trapezoid + BDF2 step, written as the ESDIRK of Hosea and Shampine,
// "Analysis and implementation of TR-BDF2", 1996), gamma = 2 - sqrt 2, d = gamma / 2,
// w = sqrt 2 / 4 (so 2 w + d = 1):
//     stage 1 (the trapezoid to t + gamma h):  M_g = M^n - h d (q_0 + q_g)
//     stage 2 (BDF2 to t + h):                 M_1 = M^n - h w (q_0 + q_g) - h d q_1
// q_0 = q(M^n), q_g = q(M_g), q_1 = q(M_1); both stages have the matrix coefficient h_s = h d
// (one Newton matrix form), the scheme is L-stable and second order, and stiffly accurate (the
// step's result is stage 2, b = (w, w, d)). Its embedded third-order solution
// b^ = ((1 - w)/3, (3 w + 1)/3, d/3) (Hosea and Shampine) gives the local-error estimate
//     err = h ((4 w - 1)/3 q_0 - 1/3 q_g + 2 d / 3 q_1)      (coefficients summing to 0),
// filtered, as those authors do, by (I + h d dq/dM)^-1 so that the stiff modes, which the
// scheme damps, do not set the step: one V-cycle of C^-1 + h d H applied to err, times C^-1.
// The stage temperature and specific energy (the pressure's T, the energy flux's e = U / M)
// are the step start's advanced to the stage time by their rate at the step start,
//     e(t_n + c h) = e^n + c h (e q_0 - r_0) / M,   T = T(e)   (clamped to the range of e^n),
// so they err by O(h²) and the step stays second order; frozen at the step start (as backward
// Euler keeps them) they would cost the order: p errs by O(h) within a step.
//
// Step size (advance): set by accuracy, not by the explicit bound. Backward Euler: the local
// error is (h²/2) M'' ~ (h/2) |H p(new) - H p(old)|, so each step's estimate is
//     est = (h/2) max_n |q_n(M^{n+1}) - q_n(M^n)| / max M      (q = H p, the mass flux)
// from the flux of the first and of the converged Newton iterate (no extra evaluation); TR-BDF2:
// est = max_n |filtered err_n| / max M. A step with est > step_tolerance is taken again from the
// same state with h * max(0.2, 0.9 (tol/est)^(1/k)) (h / 2 if its Newton gave up); an accepted
// one sets the next h to h * min(5, 0.9 (tol/est)^(1/k)), k = 2 (backward Euler) or 3 (TR-BDF2,
// est = O(h³)). Each advance() call starts from its whole interval (a
// checkpoint restores the solver, not the integrator: the steps depend on the solver alone).
// The burn is a source between steps that est cannot see: max_step ends a step at most one
// cell's front transit (a / VOD) after the next burn, so the front is resolved to a cell.
// Released at the end of the step it falls in (backward Euler), each node's burn is late by up
// to h: an error of first order in the step, which dominated TR-BDF2's where the burn goes on
// (docs/GAS.md, "Implicit against explicit"). TR-BDF2 releases at a step's end every burn up to
// half a step after it (h of that step), so each burn is released at the step end nearest to
// its time (the next step taken of a similar length): the timing errors of -h/2 .. +h/2 of a
// front's many node burns cancel to O(h²) in their sum.
#pragma once

#include "gas_solver/integrators/integrator.hpp"

#include "gas_solver/integrators/multigrid.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace blast::gas {

/// The implicit scheme (gas.time_integration.scheme).
enum class ImplicitScheme { BackwardEuler, TrBdf2 };

struct ImplicitOptions {
  ImplicitScheme scheme = ImplicitScheme::BackwardEuler;
  double max_step_factor = 0.0;     ///< step <= factor * explicit bound; 0: no such bound
  double step_tolerance = 1e-4;     ///< the local error estimate est of a step (above)
  double newton_tolerance = 1e-10;  ///< max |F_n| / max M
  int max_newton_iterations = 50;
  double linear_tolerance = 1e-8;  ///< CG relative residual
};

/// One Newton iteration of an implicit step, for a caller's trace (set_trace).
struct NewtonTrace {
  double t = 0.0, h = 0.0;      ///< the step's start and length (s)
  int iteration = 0;            ///< 0: the first iterate's residual
  double residual = 0.0;        ///< max |F| / max M after this iteration's update
  double theta = 1.0;           ///< the line search's lambda of this iteration's correction
  int backtracks = 0;           ///< its halvings of lambda
  int cut_nodes = 0;            ///< nodes whose correction was cut to keep kKeep of their mass
  int linear_iterations = 0;    ///< of this iteration's solve
  std::size_t worst_node = 0;   ///< argmax |F| after the update
  std::size_t limiting_node = 0;  ///< the last node cut (0 if none)
};

class ImplicitIntegrator final : public Integrator {
 public:
  explicit ImplicitIntegrator(const ImplicitOptions& opt) : opt_(opt) {}
  std::string_view name() const override { return "implicit"; }
  void advance(GasSolver& gas, double dt) override;
  double max_step(GasSolver& gas) const override;
  /// One step of exactly h (no error control).
  void step(GasSolver& gas, double h);
  /// Steps taken again with a smaller h since construction (a diagnostic, not saved).
  long rejected_steps() const { return rejected_; }
  /// Called after every Newton iteration (a diagnostic; empty: none).
  void set_trace(std::function<void(const NewtonTrace&)> f) { trace_ = std::move(f); }

 private:
  /// One step of h from the current state to t_new if its estimate passes (or `force`): true;
  /// false: rejected, the solver unchanged. `est` is the step's estimate (+inf: no Newton
  /// convergence, `res` its last residual).
  bool try_step(GasSolver& gas, double h, double t_new, bool force, double& est, double& res);
  // the phases of try_step
  /// Keeps the step-start state (M, U, p); the mass scale.
  double start_step(GasSolver& gas);
  /// Newton's first iterate, M of the step start (open-boundary nodes at ambient).
  void first_iterate(GasSolver& gas);
  /// Newton on the backward-Euler residual: true if converged; `res` the last max |F| / m_scale.
  /// Unless `force`, false also after kSlowIterations in a row that did not halve max |F| (the
  /// step is then taken again shorter).
  bool newton(GasSolver& gas, double h, double m_scale, bool force, double& res);
  /// The step's stages (header): true if every Newton converged.
  bool backward_euler(GasSolver& gas, double h, double m_scale, bool force, double& res);
  bool tr_bdf2(GasSolver& gas, double h, double m_scale, bool force, double& res);
  /// s.r: the energy flux of the last residual (the upwind one computed; eq. 32's came with it).
  void energy_flux(GasSolver& gas);
  /// de_ = e' at the step start from q0_, r0_; the range [e_lo_, e_hi_] of e^n.
  void energy_rates();
  /// s.e and s.T at t + dt predicted from de_ (TR-BDF2's stages).
  void stage_state(GasSolver& gas, double dt);
  /// TR-BDF2's filtered embedded estimate (header).
  double tr_bdf2_estimate(GasSolver& gas, double h, double m_scale);
  /// TR-BDF2: the burns up to t released now, at the step's end (header).
  static void release_to_nearest_step_end(GasSolver& gas, double t);
  /// p, T and e of the step start back in the state.
  void restore_start(GasSolver& gas) const;
  /// Cinv_ = Vp / w per node at the current pressures.
  void storage(const State& s);
  /// The Newton correction dM_ at the iterate Mk_: J z = -F (J = A_ + the density derivative)
  /// by BiCGSTAB preconditioned by the V-cycle of A_, to a relative residual
  /// max(linear_tolerance, min(kMaxForcing, res)), res = max |F| / m_scale; dM = C^-1 z.
  void newton_direction(GasSolver& gas, double h, double res);
  /// Mk_ = Mk_ + lambda dM_ (cut per node at kKeep of its mass), lambda halved from 1 until
  /// |F|_2 decreases by the Armijo factor (else, after kMaxHalvings, lambda = 1); returns
  /// max |F| at the new iterate.
  double line_search(GasSolver& gas, double h);
  /// Mk_ = before_ + lambda dM_, cut per node at kKeep of before_; max |F| there.
  double try_correction(GasSolver& gas, double h, double lambda);
  /// The trace of iteration `it` (when set_trace gave one).
  void report(const GasSolver& gas, double h, int it, double res);
  /// est of the converged step (header).
  double error_estimate(double h, const State& s, double m_scale) const;
  /// F(M_k) of backward Euler at the iterate M_k (pressures, coefficients, fluxes); max |F|.
  double residual(GasSolver& gas, double h);
  /// M and U of the new time from the converged fluxes; p back to the step start for step 8.
  void conservative_update(GasSolver& gas, double h, double m_scale);
  void prepare(const grid::Grid& g);
  void assemble(const grid::Grid& g, const State& s, double h);
  /// J_ = A_ plus the derivative of the element densities (the full Newton matrix).
  void assemble_density_derivative(const grid::Grid& g, const Params& prm, const State& s,
                                   double h);

  static constexpr int kSlowIterations = 3;  ///< Newton gives up the step after these
  static constexpr double kKeep = 0.1;       ///< a correction keeps this share of a node's mass
  static constexpr int kMaxHalvings = 10;    ///< of the line search's lambda
  static constexpr double kMaxForcing = 0.1;  ///< the loosest linear tolerance of inexact Newton

  ImplicitOptions opt_;
  std::size_t nodes_ = 0;
  Stencil9 A_;    ///< C^-1 + h H, padded 9-point stencil
  Multigrid mg_;  ///< its preconditioner, set up at the first Newton iteration of a step
  bool mg_current_ = false;  ///< mg_ was set up in this step
  Stencil9 J_;    ///< the full Newton matrix (not symmetric)
  std::vector<double> inv_w_;  ///< 1 / w per node
  std::array<std::vector<double>, 6> krylov_;  ///< BiCGSTAB's work vectors
  std::vector<double> b_pad_, z_pad_;
  std::vector<unsigned char> dirichlet_;  ///< open-boundary nodes (held at ambient)
  std::vector<unsigned char> dirichlet_pad_;  ///< the same in A_'s padded layout (ring 0)
  Eigen::VectorXd F_, z_, Mn_, Un_, Mk_, Cinv_, Pn_, dM_, before_;
  Eigen::VectorXd R_;  ///< the stage's explicit part (M^n for backward Euler)
  std::vector<double> q0_;  ///< the mass flux of the step start (backward Euler: first iterate's)
  std::vector<double> qg_, r0_, rg_;  ///< TR-BDF2: q_g and the energy fluxes r_0, r_g
  std::vector<double> Tn_, en_, de_;  ///< T, e of the step start; e' there (TR-BDF2)
  double e_lo_ = 0.0, e_hi_ = 0.0;   ///< the range of e^n
  long rejected_ = 0;
  std::function<void(const NewtonTrace&)> trace_;
  NewtonTrace last_;  ///< the iteration being traced
};

}  // namespace blast::gas
