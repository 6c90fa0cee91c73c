#include "gas_solver/step8.hpp"

#include "gas_solver/eos/exp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace blast::gas {
namespace {

struct Eval {
  double g, dg, Vp, phi, rho, T, U, dW, c2, P;
};

/// exp(-p/lambda) of eq. 34 (1 for an incompressible solid, also at p = inf).
inline double compression(const Params& prm, double p) {
  return prm.inv_lambda > 0.0 ? exp_inline(-p * prm.inv_lambda) : 1.0;
}

/// g(p) and g'(p) with the intermediate state (see step8.hpp for the equations), given
/// E = compression(prm, p).
template <class Law>
inline Eval evaluate_at(const Law& law, const Params& prm, const NodeInput& in, double p,
                        double E) {
  const double Vs = in.Vs0 * E;   // eq. 34 / step 3
  const double Vraw = in.V - Vs;  // step 4
  const double Vmin = prm.porosity_floor * in.V;
  const bool floored = Vraw < Vmin;
  const double Vp = floored ? Vmin : Vraw;  // porosity floor (PHYSICS.md §3)
  const double dVp = floored ? 0.0 : Vs * prm.inv_lambda;
  const double rho = in.M / Vp;  // step 5
  const double drho = -rho / Vp * dVp;
  const bool mid = prm.work == Work::MidPoint;
  const double pw = mid ? 0.5 * (in.p_old + p) : in.p_old;  // paper: p_old (first order)
  const double dW = pw * (Vp - in.Vp_old);                  // step 8, item 2
  const double ddW = (mid ? 0.5 * (Vp - in.Vp_old) : 0.0) + pw * dVp;
  const double U = in.U - dW;                 // step 8, item 2
  const double T = law.temperature(U, in.M);  // T = U/(c_v M)
  const double dT = -ddW * law.dT_dU(in.M);
  const EosPoint e = law.evaluate(Density_kg_m3{rho}, T);  // eq. 33 (step 8, item 3)
  return {p - e.p,   1.0 - e.dp_drho * drho - e.dp_dT * dT,
          Vp,        std::max(0.0, Vraw / in.V),
          rho,       T,
          U,         dW,
          e.dp_drho, e.p};
}

template <class Law>
inline Eval evaluate(const Law& law, const Params& prm, const NodeInput& in, double p) {
  return evaluate_at(law, prm, in, p, compression(prm, p));
}

/// a ? x : y field by field (a select the vectoriser understands).
inline Eval pick(bool a, const Eval& x, const Eval& y) {
  return {a ? x.g : y.g, a ? x.dg : y.dg, a ? x.Vp : y.Vp, a ? x.phi : y.phi, a ? x.rho : y.rho,
          a ? x.T : y.T, a ? x.U : y.U,   a ? x.dW : y.dW, a ? x.c2 : y.c2,   a ? x.P : y.P};
}

inline NodeResult result(const Eval& e, double p, int it, bool ok) {
  return {p, e.Vp, e.phi, e.rho, e.T, e.U, e.dW, e.c2, it, ok};
}

inline bool small(double g, double p, double tol) {
  return std::abs(g) <= tol * std::abs(p);
}

/// The safeguarded Newton from iterate number `it0` at p (state ev there) with the bracket
/// [lo, hi] of the iterates before it.
template <class Law>
NodeResult newton_from(const Law& law, const Params& prm, const NodeInput& in, double p, Eval ev,
                       int it0, double lo, double hi) {
  const double tol = prm.step8.tolerance;
  for (int it = it0 + 1; it <= prm.step8.max_iterations; ++it) {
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
    if (small(ev.g, p, tol) || (std::isfinite(hi) && hi - lo <= 1e-15 * hi))
      return result(ev, p, it, true);
  }
  return result(ev, p, prm.step8.max_iterations, false);
}

template <class Law>
NodeResult newton(const Law& law, const Params& prm, const NodeInput& in) {
  const double tol = prm.step8.tolerance;
  double p = in.p_old;
  Eval ev = evaluate(law, prm, in, p);
  if (small(ev.g, p, tol)) return result(ev, p, 0, true);
  // g has unit slope when nothing depends on p (rigid solid, unchanged pore volume): the
  // root is P itself and the state just evaluated is already the new one. (Not for a pore
  // volume at the floor of a compressible solid: at P it may leave the floor.)
  if (ev.dg == 1.0 && prm.inv_lambda == 0.0 &&
      (prm.work == Work::FirstOrder || ev.Vp == in.Vp_old))
    return result(ev, ev.P, 1, std::isfinite(ev.P));
  return newton_from(law, prm, in, p, ev, 0, 0.0, std::numeric_limits<double>::infinity());
}

/// `newton` continued from its first iterate p1 (found by newton_row inside the bracket that
/// g(p_old)'s sign gave: g(p_old) > 0 when `above`); the same iterates as `newton`.
template <class Law>
NodeResult newton_warm(const Law& law, const Params& prm, const NodeInput& in, double p1,
                       bool above) {
  const Eval ev = evaluate(law, prm, in, p1);
  if (!std::isfinite(ev.g)) return result(ev, p1, 1, false);
  if (small(ev.g, p1, prm.step8.tolerance)) return result(ev, p1, 1, true);
  const double inf = std::numeric_limits<double>::infinity();
  return newton_from(law, prm, in, p1, ev, 1, above ? 0.0 : in.p_old, above ? in.p_old : inf);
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
    return {0.0,
            Vp,
            std::max(0.0, (in.V - in.Vs0) / in.V),
            0.0,
            prm.ambient_temperature,
            in.U,
            0.0,
            0.0,
            0,
            true};
  }
  return prm.step8.solver == Step8Solver::Newton ? newton(law, prm, in) : fixed_point(law, prm, in);
}

/// 1.0 if c else 0.0: flags as doubles, combined by multiplication, so that the row loop
/// below has no control flow and vectorises (GCC 12 keeps `bool && bool` as branches).
inline double flag(bool c) {
  return c ? 1.0 : 0.0;
}

/// The common case, branch-free over one node row so that the compiler vectorises it: the
/// safeguarded Newton above, warm-started at p_old (the previous step's pressure, with the
/// cached exp of eq. 34), taken for its first step. At every node: g at p_old, one Newton
/// step if it stays inside the bracket, g there. A node is settled when g(p_old) or g(p_1)
/// meets the tolerance (the same test and the same result as `newton`) and the new state is
/// admissible; the others keep their inputs and are marked (row_a = -1) for the scalar
/// safeguarded solve in `solve_all`, which continues from p_1 (row_b) when that iterate is
/// inside the bracket. row_a: iterations; row_b: dW (settled) or p_1 (not settled);
/// row_c: the bracket side of p_1 (settled: unused).
template <class Law, bool Compressible>
void newton_row(const Law& law_in, const Params& prm_in, State& s, std::size_t n0,
                std::size_t count, double* pp) {
  const Law law = law_in;  // local copies: the stores below cannot alias them
  const Params prm = prm_in;
  const double tol = prm.step8.tolerance;
  const double inf = std::numeric_limits<double>::infinity();
  const double il = prm.inv_lambda;
  const bool mid = prm.work == Work::MidPoint;
  const double isothermal = flag(law.cv() == 0.0);
  const double *M = &s.M[n0], *V = &s.V[n0], *Vs0 = &s.Vs0[n0];
  double *U = &s.U[n0], *p = &s.p[n0], *Vp = &s.Vp[n0], *phi = &s.phi[n0], *rho = &s.rho[n0];
  double *T = &s.T[n0], *e = &s.e[n0], *c2 = &s.c2[n0], *Es = &s.Es[n0], *Esp = &s.Es_p[n0];
  double *its = s.row_a.data(), *out = s.row_b.data(), *side = s.row_c.data();
#pragma GCC ivdep
  for (std::size_t i = 0; i < count; ++i) {
    const NodeInput in{M[i], U[i], V[i], Vs0[i], p[i], Vp[i]};
    const double p0 = in.p_old;
    const double cached = flag(Esp[i] == p0);
    const double E0 = Compressible ? Es[i] : 1.0;
    const Eval e0 = evaluate_at(law, prm, in, p0, E0);
    const double done0 = cached * flag(std::abs(e0.g) <= tol * std::abs(p0));
    // nothing depends on p (as in `newton`): the root is P itself
    const double rigid =
        Compressible ? 0.0
                     : cached * flag(e0.dg == 1.0) * std::max(flag(!mid), flag(e0.Vp == in.Vp_old));
    const double p1 = p0 - e0.g / e0.dg;                                  // Newton
    const double lo = e0.g > 0.0 ? 0.0 : p0, hi = e0.g > 0.0 ? p0 : inf;  // the bracket
    const double inside = flag(p1 > lo) * flag(p1 < hi);
    const double E1 = Compressible ? exp_inline(-p1 * il) : 1.0;  // eq. 34
    const Eval e1 = evaluate_at(law, prm, in, p1, E1);
    const double done1 = cached * inside * flag(std::abs(e1.g) <= tol * std::abs(p1));
    const double use0 = std::max(done0, rigid);
    const Eval r = pick(use0 > 0.0, e0, e1);
    const double pr = rigid > 0.0 ? e0.P : p1;
    const double pn = done0 > 0.0 ? p0 : pr;
    const double ok = std::max(use0, done1) * flag(in.M > 0.0) * flag(pn >= 0.0) * flag(pn < inf) *
                      std::max(flag(r.T > 0.0), isothermal) * flag(std::abs(r.U) < inf);
    const bool set = ok > 0.0;
    p[i] = set ? pn : p0;
    pp[i] = set ? pn : p0;
    Vp[i] = set ? r.Vp : in.Vp_old;
    U[i] = set ? r.U : in.U;
    phi[i] = r.phi;
    rho[i] = r.rho;
    T[i] = r.T;
    e[i] = r.U / in.M;
    c2[i] = r.c2;
    if constexpr (Compressible) Es[i] = done0 > 0.0 ? E0 : E1;
    Esp[i] = set ? pn : std::numeric_limits<double>::quiet_NaN();
    its[i] = set ? 1.0 - done0 : -1.0;
    // not settled: the first iterate for the fallback when it is a usable start
    const double warm = cached * inside * flag(std::abs(e1.g) < inf) * flag(in.M > 0.0);
    const double start = warm > 0.0 ? p1 : -1.0;
    out[i] = set ? r.dW : start;
    side[i] = e0.g > 0.0 ? 1.0 : 0.0;
  }
}

template <class Law>
Step8Stats solve_all(const Law& law, const Grid& g, const Params& prm, State& s) {
  Step8Stats st;
  const bool isothermal = law.cv() == 0.0;
  const bool fast = prm.step8.solver == Step8Solver::Newton;
  for (std::size_t j = 0; j <= g.ny; ++j) {
    double* pp = &s.p_pad[g.pnode(0, j)];
    const std::size_t n0 = g.node(0, j);
    if (fast && prm.inv_lambda > 0.0)
      newton_row<Law, true>(law, prm, s, n0, g.nx + 1, pp);
    else if (fast)
      newton_row<Law, false>(law, prm, s, n0, g.nx + 1, pp);
    for (std::size_t i = 0; i <= g.nx; ++i) {
      if (fast && s.row_a[i] >= 0.0) {  // settled by newton_row
        const int it = static_cast<int>(s.row_a[i]);
        st.iterations += it;
        st.max_iterations = std::max(st.max_iterations, it);
        st.work += s.row_b[i];
        continue;
      }
      const std::size_t n = n0 + i;
      const NodeInput in{s.M[n], s.U[n], s.V[n], s.Vs0[n], s.p[n], s.Vp[n]};
      // warm start from newton_row's first iterate when it left one (row_b >= 0)
      const NodeResult r = fast && s.row_b[i] >= 0.0
                               ? newton_warm(law, prm, in, s.row_b[i], s.row_c[i] > 0.0)
                               : solve(law, prm, in);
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
      s.Es[n] = compression(prm, r.p);
      s.Es_p[n] = r.p;
      const bool bad = !r.converged || !std::isfinite(r.p) || r.p < 0.0 ||
                       !(r.T > 0.0 || (isothermal && in.M > 0.0)) || !std::isfinite(r.U);
      if (bad && st.ok) {
        st.ok = false;
        st.failed_node = n;
        st.failure = fmt::format(
            "step 8 ({}) failed at G-node ({}, {}) after {} iterations: p = {:.6e} Pa, "
            "T = {:.6e} K, porosity {:.4g}, M = {:.6e} kg, U = {:.6e} J{}",
            prm.step8.solver == Step8Solver::Newton ? "newton" : "fixed-point", i, j, r.iterations,
            r.p, r.T, r.phi, in.M, in.U,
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
