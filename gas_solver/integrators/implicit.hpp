// blast::gas::ImplicitIntegrator — backward Euler on the mass equation (eq. 26 with the
// fluxes at the new time), for stiff gas (docs/PHYSICS.md §3, "Remedies").
//
// Unknowns: the nodal masses M. Residual F(M) = M - M^n + h H(rho(M)) p(M), with
// rho = M/Vp and p = P(rho, T) at the pore volume and temperature of the step start
// (linearly implicit in T and Vp: the full step 8 follows the solve). Newton with the full
// Jacobian, in the variables z = C dM:
//     J z = -F,   J = C^-1 + h H + h (dH/dM p) C^-1,   dM = C^-1 z,   C = diag(w / Vp),
//     w = max(c_e², p/rho)
// where dH/dM p is the derivative of the element coefficients t K phi_e rho_e (rho_e the mean of
// the element's M/Vp) with respect to the masses: a 9-point stencil, not symmetric. Without it
// (a Picard H) Newton converged linearly, 0.25-0.3 per iteration where gas floods empty pores
// (docs/GAS.md, "Implicit against explicit (issue 13, item 4)"). J z = -F is solved by BiCGSTAB
// preconditioned by a multigrid V-cycle of the symmetric positive-definite part C^-1 + h H,
// inexactly (relative residual max(linear_tolerance, min(0.1, max |F| / max M)), which keeps
// the convergence quadratic). The correction is cut per node so that each node keeps a tenth of
// its mass (positivity without one global damping factor set by the worst node), and halved
// until |F|_2 decreases by the Armijo factor (a descent direction of |F|_2 wherever w = c_e²).
// A Newton whose max |F| does not halve in 3 iterations in a row gives the step up: it is taken
// again with h / 2. The storage coefficient w is bound_speed2 (gas_solver/update.hpp),
// the explicit bound's speed²: c_e² itself (exact Newton) where c_e² >= p/rho, p/rho where the
// Cook law's c_e² falls below it (above 2.5 g/cm³; negative at 2.73-8.28 g/cm³, where c_e²
// made C^-1 + h H indefinite and Newton diverge). The residual F is unchanged, so a converged
// step is the same backward-Euler solution (docs/GAS.md, "The implicit storage coefficient of
// dense gas"). Once converged, the masses and energies are updated
// conservatively with the converged p, M = M^n - h H p, U = U^n - h Ubar H p (Ubar of the step
// start), so mass and energy are conserved to round-off whatever the tolerance. Then the
// charge, the boundary and step 8 as in every step.
//
// Step size (advance): set by accuracy, not by the explicit bound. The local error of backward
// Euler is (h²/2) M'' ~ (h/2) |H p(new) - H p(old)|, so each step's estimate is
//     est = (h/2) max_n |q_n(M^{n+1}) - q_n(M^n)| / max M      (q = H p, the mass flux)
// from the flux of the first and of the converged Newton iterate (no extra evaluation). A step
// with est > step_tolerance is taken again from the same state with h * max(0.2,
// 0.9 sqrt(tol/est)) (h / 2 if its Newton gave up); an accepted one sets the next h to
// h * min(5, 0.9 sqrt(tol/est)). Each advance() call starts from its whole interval (a
// checkpoint restores the solver, not the integrator: the steps depend on the solver alone).
// The burn is a source between steps that est cannot see: max_step ends a step at most one
// cell's front transit (a / VOD) after the next burn, so the front is resolved to a cell.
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

struct ImplicitOptions {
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
  /// One backward-Euler step of exactly h (no error control).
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
  std::vector<double> q0_;  ///< the mass flux of the first iterate (for est)
  long rejected_ = 0;
  std::function<void(const NewtonTrace&)> trace_;
  NewtonTrace last_;  ///< the iteration being traced
};

}  // namespace blast::gas
