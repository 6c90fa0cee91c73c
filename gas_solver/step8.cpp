#include "gas_solver/step8.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace blast::gas {
namespace {

struct Eval {
  double g, dg, Vp, phi, rho, T, U, dW, c2, P;
};

/// g(p) and g'(p) with the intermediate state (see step8.hpp for the equations).
template <class Law>
inline Eval evaluate(const Law& law, const Params& prm, const NodeInput& in, double p) {
  const double E = prm.inv_lambda > 0.0 ? std::exp(-p * prm.inv_lambda) : 1.0;
  const double Vs = in.Vs0 * E;                       // eq. 34 / step 3
  const double Vraw = in.V - Vs;                      // step 4
  const double Vmin = prm.porosity_floor * in.V;
  const bool floored = Vraw < Vmin;
  const double Vp = floored ? Vmin : Vraw;            // porosity floor (PHYSICS.md §3)
  const double dVp = floored ? 0.0 : Vs * prm.inv_lambda;
  const double rho = in.M / Vp;                       // step 5
  const double drho = -rho / Vp * dVp;
  const bool mid = prm.work == Work::MidPoint;
  const double pw = mid ? 0.5 * (in.p_old + p) : in.p_old;  // paper: p_old (first order)
  const double dW = pw * (Vp - in.Vp_old);                   // step 8, item 2
  const double ddW = (mid ? 0.5 * (Vp - in.Vp_old) : 0.0) + pw * dVp;
  const double U = in.U - dW;                                // step 8, item 2
  const double T = law.temperature(U, in.M);                 // T = U/(c_v M)
  const double dT = -ddW * law.dT_dU(in.M);
  const EosPoint e = law.evaluate(Density_kg_m3{rho}, T);    // eq. 33 (step 8, item 3)
  return {p - e.p, 1.0 - e.dp_drho * drho - e.dp_dT * dT, Vp, std::max(0.0, Vraw / in.V),
          rho, T, U, dW, e.dp_drho, e.p};
}

inline NodeResult result(const Eval& e, double p, int it, bool ok) {
  return {p, e.Vp, e.phi, e.rho, e.T, e.U, e.dW, e.c2, it, ok};
}

inline bool small(double g, double p, double tol) { return std::abs(g) <= tol * std::abs(p); }

template <class Law>
NodeResult newton(const Law& law, const Params& prm, const NodeInput& in) {
  const double tol = prm.step8.tolerance;
  double p = in.p_old;
  Eval ev = evaluate(law, prm, in, p);
  if (small(ev.g, p, tol)) return result(ev, p, 0, true);
  // g has unit slope when nothing depends on p (rigid solid, unchanged pore volume): the
  // root is P itself and the state just evaluated is already the new one
  if (ev.dg == 1.0 && (prm.inv_lambda == 0.0 || ev.Vp == prm.porosity_floor * in.V) &&
      (prm.work == Work::FirstOrder || ev.Vp == in.Vp_old))
    return result(ev, ev.P, 1, std::isfinite(ev.P));
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= prm.step8.max_iterations; ++it) {
    if (ev.g > 0.0)
      hi = std::min(hi, p);
    else
      lo = std::max(lo, p);
    double next = p - ev.g / ev.dg;  // Newton
    if (!(next > lo && next < hi))   // safeguard: stay inside the bracket
      next = std::isfinite(hi) ? 0.5 * (lo + hi) : std::max(2.0 * p, lo + std::abs(ev.g));
    p = next;
    ev = evaluate(law, prm, in, p);
    if (!std::isfinite(ev.g)) return result(ev, p, it, false);
    if (small(ev.g, p, tol) || (std::isfinite(hi) && hi - lo <= 1e-15 * hi)) return result(ev, p, it, true);
  }
  return result(ev, p, prm.step8.max_iterations, false);
}

template <class Law>
NodeResult fixed_point(const Law& law, const Params& prm, const NodeInput& in) {
  const double tol = prm.step8.tolerance;
  double p = in.p_old;  // step-8 item 1: P^{1,0} = P^0
  for (int it = 1; it <= prm.step8.max_iterations; ++it) {
    const Eval ev = evaluate(law, prm, in, p);
    const double next = ev.P;  // item 3: P^{1,i} = P(rho^{1,i}, T^{1,i})
    if (!std::isfinite(next) || next < 0.0) return result(ev, next, it, false);
    if (std::abs(next - p) <= tol * std::abs(next))  // item 4
      return result(evaluate(law, prm, in, next), next, it, true);
    p = next;
  }
  return result(evaluate(law, prm, in, p), p, prm.step8.max_iterations, false);
}

template <class Law>
NodeResult solve(const Law& law, const Params& prm, const NodeInput& in) {
  if (in.M < 0.0) {  // negative mass: the step was too large; reported, never hidden
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, in.Vp_old, 0.0, nan, nan, in.U, 0.0, 0.0, 0, false};
  }
  if (in.M == 0.0) {  // no gas: no pressure; temperature reported as ambient
    const double Vp = std::max(in.V - in.Vs0, prm.porosity_floor * in.V);  // p = 0: Vs = Vs0
    return {0.0, Vp, std::max(0.0, (in.V - in.Vs0) / in.V), 0.0, prm.ambient_temperature,
            in.U, 0.0, 0.0, 0, true};
  }
  return prm.step8.solver == Step8Solver::Newton ? newton(law, prm, in) : fixed_point(law, prm, in);
}

template <class Law>
Step8Stats solve_all(const Law& law, const Grid& g, const Params& prm, State& s) {
  Step8Stats st;
  const bool isothermal = law.cv() == 0.0;
  for (std::size_t j = 0; j <= g.ny; ++j) {
    double* pp = &s.p_pad[g.pnode(0, j)];
    for (std::size_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      const NodeInput in{s.M[n], s.U[n], s.V[n], s.Vs0[n], s.p[n], s.Vp[n]};
      const NodeResult r = solve(law, prm, in);
      st.iterations += r.iterations;
      st.max_iterations = std::max(st.max_iterations, r.iterations);
      st.work += r.dW;
      s.p[n] = r.p;
      pp[i] = r.p;
      s.Vp[n] = r.Vp;
      s.phi[n] = r.phi;
      s.rho[n] = r.rho;
      s.T[n] = r.T;
      s.U[n] = r.U;
      s.e[n] = in.M > 0.0 ? r.U / in.M : 0.0;
      s.c2[n] = r.c2;
      const bool bad = !r.converged || !std::isfinite(r.p) || r.p < 0.0 ||
                       !(r.T > 0.0 || (isothermal && in.M > 0.0)) || !std::isfinite(r.U);
      if (bad && st.ok) {
        st.ok = false;
        st.failed_node = n;
        st.failure = fmt::format(
            "step 8 ({}) failed at G-node ({}, {}) after {} iterations: p = {:.6e} Pa, "
            "T = {:.6e} K, porosity {:.4g}, M = {:.6e} kg, U = {:.6e} J{}",
            prm.step8.solver == Step8Solver::Newton ? "newton" : "fixed-point", i, j,
            r.iterations, r.p, r.T, r.phi, in.M, in.U,
            prm.step8.solver == Step8Solver::FixedPoint
                ? "; the paper's fixed-point iteration diverges at low porosity (PHYSICS.md "
                  "§1.4): set gas.step8.solver = \"newton\""
                : "");
      }
    }
  }
  return st;
}

}  // namespace

NodeResult solve_node(const Eos& eos, const Params& prm, const NodeInput& in) {
  return std::visit([&](const auto& law) { return solve(law, prm, in); }, eos);
}

Step8Stats solve_pressures(const Eos& eos, const Grid& g, const Params& prm, State& s) {
  return std::visit([&](const auto& law) { return solve_all(law, g, prm, s); }, eos);
}

}  // namespace blast::gas
