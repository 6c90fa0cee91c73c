#include "gas_solver/step8.hpp"

#include "gas_solver/eos/exp.hpp"
#include "gas_solver/eos/isentrope.hpp"
#include "gas_solver/lanes.hpp"
#include "gas_solver/padded.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace blast::gas {

RowKernel resolve(RowKernel k) {
  if (k == RowKernel::Auto) return cpu_has_avx2() ? RowKernel::Avx2 : RowKernel::Sse2;
  assert(k != RowKernel::Avx2 || cpu_has_avx2());  // the caller asked for what the CPU lacks
  return k;
}

namespace {

/// The state at one iterate (L: a double or lanes, gas_solver/lanes.hpp).
template <class L>
struct EvalOf {
  L g, dg, Vp, phi, rho, T, U, dW, c2, P;
};
using Eval = EvalOf<double>;

/// A node's data (NodeInput) in lanes.
template <class L>
struct InputOf {
  L M, U, V, Vs0, p_old, Vp_old, Vx;
};

/// exp(-p/lambda) of eq. 34 (1 for an incompressible solid, also at p = inf).
inline double compression(const Params& prm, double p) {
  return prm.inv_lambda > 0.0 ? exp_inline(-p * prm.inv_lambda) : 1.0;
}

/// g(p) and g'(p) with the intermediate state (see step8.hpp for the equations), given
/// E = compression(prm, p), in lanes: the scalar solve and the SIMD rows run these same
/// operations, so their results agree bit for bit.
template <class Law, class L>
[[gnu::always_inline]] inline EvalOf<L> evaluate_lanes(const Law& law, const Params& prm,
                                                       const InputOf<L>& in, L p, L E) {
  const L zero = splat<L>(0.0);
  const L Vs = in.Vs0 * E;            // eq. 34 / step 3
  const L Vraw = (in.V - in.Vx) - Vs;  // step 4, without the unburnt explosive (state.hpp)
  const L Vmin = prm.porosity_floor * in.V;
  const auto floored = Vraw < Vmin;
  const L Vp = select(floored, Vmin, Vraw);  // porosity floor (docs/PHYSICS.md §3)
  const L dVp = select(floored, zero, Vs * prm.inv_lambda);
  const L rho = in.M / Vp;  // step 5
  const L drho = -rho / Vp * dVp;
  const bool mid = prm.work == Work::MidPoint;
  const L pw = mid ? 0.5 * (in.p_old + p) : in.p_old;  // paper: p_old (first order)
  const L dW = pw * (Vp - in.Vp_old);                  // step 8, item 2
  const L ddW = (mid ? 0.5 * (Vp - in.Vp_old) : zero) + pw * dVp;
  const L U = in.U - dW;                 // step 8, item 2
  const L T = law.temperature(U, in.M);  // T = U/(c_v M)
  const L dT = -ddW * law.dT_dU(in.M);
  const EosPointOf<L> e = law.evaluate_lanes(rho, T);  // eq. 33 (step 8, item 3)
  return {p - e.p,   1.0 - e.dp_drho * drho - e.dp_dT * dT,
          Vp,        max_lanes(zero, Vraw / in.V),
          rho,       T,
          U,         dW,
          e.dp_drho, e.p};
}

/// The panels of isentropic_work for a node (docs/GAS.md, "Step 8 for any change of pore
/// volume"): at most 0.05 in ln Vp each over the widest change of pore volume any p allows
/// (Vp(0) in compression, the node's whole volume with eq. 34 in expansion), so that g stays one
/// continuous function of p during the solve.
inline int isentrope_panels(const Params& prm, const NodeInput& in) {
  const double Vmin = prm.porosity_floor * in.V;
  const double Vp0 = std::max((in.V - in.Vx) - in.Vs0, Vmin);  // p = 0: Vs = Vs0 (eq. 34)
  const double Vp_inf = prm.inv_lambda > 0.0 ? std::max(in.V - in.Vx, Vmin) : Vp0;  // Vs = 0
  const double span = std::max(std::abs(std::log(Vp0 / in.Vp_old)),
                               std::abs(std::log(Vp_inf / in.Vp_old)));
  return 1 + static_cast<int>(std::min(span / 0.05, 1e6));
}

/// g(p) and g'(p) with the work along the isentrope (Work::Isentropic): the same equations as
/// evaluate_lanes but dW = isentropic_work(M, U, Vp_old -> Vp(p)), whose derivative in Vp is the
/// pressure there (dU = -P dV), so g' has evaluate_lanes's form with ddW = P dVp/dp.
template <class Law>
inline Eval evaluate_isentropic(const Law& law, const Params& prm, const NodeInput& in, double p,
                                double E) {
  const double Vs = in.Vs0 * E;            // eq. 34 / step 3
  const double Vraw = (in.V - in.Vx) - Vs;  // step 4, without the unburnt explosive
  const double Vmin = prm.porosity_floor * in.V;
  const bool floored = Vraw < Vmin;
  const double Vp = floored ? Vmin : Vraw;  // porosity floor (docs/PHYSICS.md §3)
  const double dVp = floored ? 0.0 : Vs * prm.inv_lambda;
  const double rho = in.M / Vp;  // step 5
  const double drho = -rho / Vp * dVp;
  const double dW = isentropic_work(law, in.M, in.U, in.Vp_old, Vp, isentrope_panels(prm, in));
  const double U = in.U - dW;  // step 8, item 2
  const double T = law.temperature(U, in.M);
  const EosPoint e = law.evaluate_lanes(rho, T);  // eq. 33 (step 8, item 3)
  const double dT = -e.p * dVp * law.dT_dU(in.M);
  return {p - e.p, 1.0 - e.dp_drho * drho - e.dp_dT * dT, Vp, std::max(0.0, Vraw / in.V),
          rho,     T,   U, dW, e.dp_drho, e.p};
}

/// evaluate_lanes for one node.
template <class Law>
inline Eval evaluate_at(const Law& law, const Params& prm, const NodeInput& in, double p,
                        double E) {
  if (prm.work == Work::Isentropic) return evaluate_isentropic(law, prm, in, p, E);
  return evaluate_lanes(
      law, prm, InputOf<double>{in.M, in.U, in.V, in.Vs0, in.p_old, in.Vp_old, in.Vx}, p, E);
}

template <class Law>
inline Eval evaluate(const Law& law, const Params& prm, const NodeInput& in, double p) {
  return evaluate_at(law, prm, in, p, compression(prm, p));
}

/// a ? x : y field by field, lane by lane.
template <class M, class L>
[[gnu::always_inline]] inline EvalOf<L> pick(M a, const EvalOf<L>& x, const EvalOf<L>& y) {
  return {select(a, x.g, y.g),     select(a, x.dg, y.dg),   select(a, x.Vp, y.Vp),
          select(a, x.phi, y.phi), select(a, x.rho, y.rho), select(a, x.T, y.T),
          select(a, x.U, y.U),     select(a, x.dW, y.dW),   select(a, x.c2, y.c2),
          select(a, x.P, y.P)};
}

inline NodeResult result(const Eval& e, double p, int it, bool ok) {
  return {p, e.Vp, e.phi, e.rho, e.T, e.U, e.dW, e.c2, it, ok, false};
}

/// The slope of g below which p dVp is not used (docs/GAS.md, "Step 8 for any change of pore
/// volume"): with a rigid solid g' = 1 - Gamma dVp_mid/Vp, so g' < 1/2 means that the work term
/// changes the pressure more than the pressure itself does (a compression of about 1 + 1/Gamma
/// and more); at g' <= 0 p dVp has no root at all.
inline constexpr double kMinWorkSlope = 0.5;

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
NodeResult newton(const Law& law, const Params& prm, const NodeInput& in);

/// `newton` with the work along the isentrope, flagged (Step8Stats counts these nodes).
template <class Law>
NodeResult newton_isentropic(const Law& law, const Params& prm, const NodeInput& in) {
  Params iso = prm;
  iso.work = Work::Isentropic;
  NodeResult r = newton(law, iso, in);
  r.isentropic = true;
  return r;
}

/// The safeguarded Newton from p_old. g(0) <= 0 and, for the isentropic work, g(p) > 0 above the
/// bound of docs/GAS.md ("Step 8 for any change of pore volume"), so that the doubling ends and
/// the bracket holds a root.
template <class Law>
NodeResult newton(const Law& law, const Params& prm, const NodeInput& in) {
  const double tol = prm.step8.tolerance;
  double p = in.p_old;
  Eval ev = evaluate(law, prm, in, p);
  // p dVp compressed so far that its slope falls below 1/2: the isentrope (checked first, as the
  // row kernel does)
  if (prm.work != Work::Isentropic && !(ev.dg >= kMinWorkSlope))
    return newton_isentropic(law, prm, in);
  if (small(ev.g, p, tol)) return result(ev, p, 0, true);
  // g has unit slope when nothing depends on p (rigid solid, unchanged pore volume or work that
  // does not depend on p): the root is P itself and the state just evaluated is already the new
  // one. (Not for a pore volume at the floor of a compressible solid: at P it may leave the floor.)
  if (ev.dg == 1.0 && prm.inv_lambda == 0.0 &&
      (prm.work != Work::MidPoint || ev.Vp == in.Vp_old))
    return result(ev, ev.P, 1, std::isfinite(ev.P));
  return newton_from(law, prm, in, p, ev, 0, 0.0, std::numeric_limits<double>::infinity());
}

/// `newton` continued from its iterate number k >= 1, p_k (found by newton_row inside the
/// bracket [lo, hi] of the iterates before it); the same iterates as `newton`.
template <class Law>
NodeResult newton_warm(const Law& law, const Params& prm, const NodeInput& in, double pk, int k,
                       double lo, double hi) {
  const Eval ev = evaluate(law, prm, in, pk);
  if (!std::isfinite(ev.g)) return result(ev, pk, k, false);
  if (small(ev.g, pk, prm.step8.tolerance) || (std::isfinite(hi) && hi - lo <= 1e-15 * hi))
    return result(ev, pk, k, true);
  return newton_from(law, prm, in, pk, ev, k, lo, hi);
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

/// A converged, finite, non-negative pressure with a positive temperature (or an isothermal
/// gas with mass).
inline bool usable(const NodeResult& r, const NodeInput& in, bool isothermal) {
  return r.converged && std::isfinite(r.p) && r.p >= 0.0 &&
         (r.T > 0.0 || (isothermal && in.M > 0.0)) && std::isfinite(r.U);
}

/// r if usable, else (Newton with p dVp) the solve with the work along the isentrope, which always
/// has a root (docs/GAS.md, "Step 8 for any change of pore volume"): e.g. the pore volume grew so
/// much in one step that p_old dVp / 2 exceeds U, and p dVp has no root with T > 0.
template <class Law>
NodeResult with_isentrope(const Law& law, const Params& prm, const NodeInput& in, NodeResult r) {
  if (usable(r, in, law.cv() == 0.0) || prm.step8.solver != Step8Solver::Newton ||
      prm.work == Work::Isentropic || !(in.M > 0.0))
    return r;
  const NodeResult b = newton_isentropic(law, prm, in);
  return usable(b, in, law.cv() == 0.0) ? b : r;
}

template <class Law>
NodeResult solve(const Law& law, const Params& prm, const NodeInput& in) {
  if (in.M < 0.0) {  // negative mass: the step was too large; reported, never hidden
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, in.Vp_old, 0.0, nan, nan, in.U, 0.0, 0.0, 0, false};
  }
  if (in.M == 0.0) {  // no gas: no pressure; temperature reported as ambient
    const double Vraw = (in.V - in.Vx) - in.Vs0;  // p = 0: Vs = Vs0
    const double Vp = std::max(Vraw, prm.porosity_floor * in.V);
    return {0.0,
            Vp,
            std::max(0.0, Vraw / in.V),
            0.0,
            prm.ambient_temperature,
            in.U,
            0.0,
            0.0,
            0,
            true};
  }
  if (prm.step8.solver == Step8Solver::FixedPoint) return fixed_point(law, prm, in);
  return with_isentrope(law, prm, in, newton(law, prm, in));
}

/// Sums over a row's nodes settled by the row kernel, in lanes.
template <class L>
struct RowSumsOf {
  L iterations;      ///< summed Newton iterations
  L max_iterations;  ///< the worst node's
  L work;            ///< summed dW (J)
};
using RowSums = RowSumsOf<double>;

/// A mask with every lane b.
template <class L>
[[gnu::always_inline]] inline auto mask_all(bool b) {
  return splat<L>(0.0) == splat<L>(b ? 0.0 : 1.0);
}

/// The new state is admissible (as solve_all's checks): gas, p in [0, inf), T > 0 (unless
/// isothermal), U finite. (A function, not a lambda: always inlined, also at -O0, so that no
/// vector crosses a call between the AVX2 kernel and default-ISA code.)
template <class L, class Law>
[[gnu::always_inline]] inline auto admissible(const Law& law, const InputOf<L>& in,
                                              const EvalOf<L>& x, L px) {
  const L zero = splat<L>(0.0), inf = splat<L>(std::numeric_limits<double>::infinity());
  return (in.M > zero) & (px >= zero) & (px < inf) &
         (law.cv() == 0.0 ? mask_all<L>(true) : x.T > zero) & (abs_lanes(x.U) < inf);
}

/// True if any lane of the mask is set.
template <class M>
[[gnu::always_inline]] inline bool any_lane(M m) {
  if constexpr (std::is_integral_v<M>) {
    return m != 0;
  } else {
    bool any = false;
    for (std::size_t k = 0; k < sizeof(M) / sizeof(m[0]); ++k) any = any || m[k] != 0;
    return any;
  }
}

/// The common case of `newton` for the nodes i .. i + width(L) - 1 of a row, without control
/// flow (masks and selects) but for one test: warm-started at p_old (the previous step's
/// pressure, with the cached exp of eq. 34). At every node: g at p_old, one Newton step if it
/// stays inside the bracket, g there; when a lane needs it, the second iterate of
/// `newton_from` (bracket update, Newton or bisection/doubling, g there) for all lanes. A node
/// is settled when an iterate meets `newton`'s convergence test (the same test and the same
/// result) and the new state is admissible; the others keep their inputs and are left to the
/// scalar safeguarded solve in `solve_all`, which continues from the last iterate.
/// A lane is only settled where the exp of eq. 34 was cached at p_old and g'(p_old) >= 1/2
/// ("gentle"; else the scalar solve takes the work along the isentrope, as `newton` does).
/// row_a: Newton iterations of a settled node, as `newton` counts them (0: g(p_old) met the
/// tolerance, 1 or 2: that iterate did; the rigid shortcut counts 1), or -1 - k for a node not
/// settled, k the iterate the fallback continues from (0: none, solve from p_old);
/// row_b: dW (settled) or p_k; row_c, row_d: the bracket [lo, hi] of p_k.
template <class L, class Law, bool Compressible>
[[gnu::always_inline]] inline void row_nodes(const Law& law, const Params& prm, State& s,
                                             std::size_t n0, std::size_t i, double* pp,
                                             RowSumsOf<L>& sum) {
  const std::size_t n = n0 + i;
  const double tol = prm.step8.tolerance;
  const L inf = splat<L>(std::numeric_limits<double>::infinity());
  const L zero = splat<L>(0.0), one = splat<L>(1.0), two = splat<L>(2.0);
  const bool mid = prm.work == Work::MidPoint;
  const InputOf<L> in{load<L>(&s.M[n]),  load<L>(&s.U[n]), load<L>(&s.V[n]), load<L>(&s.Vs0[n]),
                      load<L>(&s.p[n]),  load<L>(&s.Vp[n]), load<L>(&s.Vx[n])};
  const L p0 = in.p_old;
  const L E0 = Compressible ? load<L>(&s.Es[n]) : one;
  const EvalOf<L> e0 = evaluate_lanes(law, prm, in, p0, E0);
  const auto gentle = (load<L>(&s.Es_p[n]) == p0) & (e0.dg >= splat<L>(kMinWorkSlope));
  const auto done0 = gentle & (abs_lanes(e0.g) <= tol * abs_lanes(p0));
  // nothing depends on p (as in `newton`): the root is P itself
  const auto rigid = Compressible
                         ? mask_all<L>(false)
                         : gentle & (e0.dg == one) & (mid ? e0.Vp == in.Vp_old : mask_all<L>(true));
  const L p1 = p0 - e0.g / e0.dg;  // Newton
  const auto above = e0.g > zero;
  const L lo1 = select(above, zero, p0), hi1 = select(above, p0, inf);  // the bracket
  const auto inside = (p1 > lo1) & (p1 < hi1);
  const L E1 = Compressible ? exp_lanes(-p1 * prm.inv_lambda) : one;  // eq. 34
  const EvalOf<L> e1 = evaluate_lanes(law, prm, in, p1, E1);
  const auto done1 = gentle & inside & (abs_lanes(e1.g) <= tol * abs_lanes(p1));
  const auto use0 = done0 | rigid;
  EvalOf<L> r = pick(use0, e0, e1);
  L pn = select(done0, p0, select(rigid, e0.P, p1));
  L En = select(done0, E0, E1);
  auto set = (use0 | done1) & admissible(law, in, r, pn);
  L its = select(done0, zero, one);
  // not settled: p_1 is the fallback's start when it is usable (inside, g finite)
  const auto warm = gentle & inside & (abs_lanes(e1.g) < inf) & (in.M > zero);
  L pk = p1, lo = lo1, hi = hi1;
  L level = select(warm, one, zero);
  const auto need2 = warm & ((use0 | done1) == 0);
  if (any_lane(need2)) {  // newton_from's iteration 2, in every lane
    const auto g1pos = e1.g > zero;
    const L lo2 = select(g1pos, lo1, select(lo1 < p1, p1, lo1));  // std::max(lo, p1)
    const L hi2 = select(g1pos, select(p1 < hi1, p1, hi1), hi1);  // std::min(hi, p1)
    const L step = p1 - e1.g / e1.dg;                             // Newton
    const auto hi_finite = abs_lanes(hi2) < inf;
    const L bisect =
        select(hi_finite, 0.5 * (lo2 + hi2), max_lanes(2.0 * p1, lo2 + abs_lanes(e1.g)));
    const L p2 = select((step > lo2) & (step < hi2), step, bisect);
    const L E2 = Compressible ? exp_lanes(-p2 * prm.inv_lambda) : one;  // eq. 34
    const EvalOf<L> e2 = evaluate_lanes(law, prm, in, p2, E2);
    const auto done2 =
        need2 & (abs_lanes(e2.g) < inf) &
        ((abs_lanes(e2.g) <= tol * abs_lanes(p2)) | (hi_finite & (hi2 - lo2 <= 1e-15 * hi2)));
    const auto set2 = done2 & admissible(law, in, e2, p2);
    r = pick(done2, e2, r);
    pn = select(done2, p2, pn);
    En = select(done2, E2, En);
    its = select(done2, two, its);
    set = set | set2;
    pk = select(need2, p2, pk);
    lo = select(need2, lo2, lo);
    hi = select(need2, hi2, hi);
    level = select(need2, two, level);
  }
  store(&s.p[n], select(set, pn, p0));
  store(&pp[i], select(set, pn, p0));
  store(&s.Vp[n], select(set, r.Vp, in.Vp_old));
  store(&s.U[n], select(set, r.U, in.U));
  store(&s.phi[n], r.phi);
  store(&s.rho[n], r.rho);
  store(&s.T[n], r.T);
  store(&s.e[n], r.U / in.M);
  store(&s.c2[n], r.c2);
  if constexpr (Compressible) store(&s.Es[n], En);
  store(&s.Es_p[n], select(set, pn, splat<L>(std::numeric_limits<double>::quiet_NaN())));
  its = select(set, its, -one - level);
  store(&s.row_a[i], its);
  sum.iterations += max_lanes(its, zero);  // settled nodes only
  sum.max_iterations = max_lanes(sum.max_iterations, its);
  sum.work += select(set, r.dW, zero);
  store(&s.row_b[i], select(set, r.dW, pk));
  store(&s.row_c[i], lo);
  store(&s.row_d[i], hi);
}

/// row_nodes over the nodes n0 .. n0 + count - 1 of a row, in lanes of L (then one by one);
/// returns the sums over the settled nodes.
template <class L, class Law, bool Compressible>
[[gnu::always_inline]] inline RowSums newton_row_lanes(const Law& law_in, const Params& prm_in,
                                                       State& s, std::size_t n0, std::size_t count,
                                                       double* pp) {
  const Law law = law_in;  // local copies: the stores cannot alias them
  const Params prm = prm_in;
  constexpr std::size_t w = kLaneWidth<L>;
  RowSumsOf<L> lanes{splat<L>(0.0), splat<L>(0.0), splat<L>(0.0)};
  std::size_t i = 0;
  for (; i + w <= count; i += w) row_nodes<L, Law, Compressible>(law, prm, s, n0, i, pp, lanes);
  RowSums sum{0.0, 0.0, 0.0};
  for (; i < count; ++i) row_nodes<double, Law, Compressible>(law, prm, s, n0, i, pp, sum);
  for (std::size_t k = 0; k < w; ++k) {
    const auto lane = [&](const L& v) {
      if constexpr (w > 1)
        return v[k];
      else
        return v;
    };
    sum.iterations += lane(lanes.iterations);
    sum.max_iterations = std::max(sum.max_iterations, lane(lanes.max_iterations));
    sum.work += lane(lanes.work);
  }
  return sum;
}

/// newton_row_lanes in 4 lanes (AVX2, chosen at run time when the CPU has it). No FMA:
/// the same roundings as the scalar solve (bit-for-bit, Gas.Step8Row.*).
template <class Law, bool Compressible>
__attribute__((target("avx2"))) RowSums newton_row_avx2(const Law& law, const Params& prm, State& s,
                                                        std::size_t n0, std::size_t count,
                                                        double* pp) {
  return newton_row_lanes<v4d, Law, Compressible>(law, prm, s, n0, count, pp);
}

/// newton_row_lanes in 2 lanes (SSE2: every x86-64).
template <class Law, bool Compressible>
RowSums newton_row_sse2(const Law& law, const Params& prm, State& s, std::size_t n0,
                        std::size_t count, double* pp) {
  return newton_row_lanes<v2d, Law, Compressible>(law, prm, s, n0, count, pp);
}

/// The row kernel of step 8 chosen by prm.step8.row_kernel (Auto: AVX2 if the CPU has it).
template <class Law, bool Compressible>
RowSums newton_row(const Law& law, const Params& prm, State& s, std::size_t n0, std::size_t count,
                   double* pp) {
  switch (resolve(prm.step8.row_kernel)) {
    case RowKernel::Avx2:
      return newton_row_avx2<Law, Compressible>(law, prm, s, n0, count, pp);
    case RowKernel::Sse2:
      return newton_row_sse2<Law, Compressible>(law, prm, s, n0, count, pp);
    case RowKernel::Scalar:
    case RowKernel::Auto:  // not returned by resolve
      break;
  }
  return newton_row_lanes<double, Law, Compressible>(law, prm, s, n0, count, pp);
}

/// What went wrong at node (i, j), for the user.
inline std::string failure_message(const Params& prm, const NodeInput& in, const NodeResult& r,
                                   std::int64_t i, std::int64_t j) {
  return fmt::format(
      "step 8 ({}) failed at G-node ({}, {}) after {} iterations: p = {:.6e} Pa, "
      "T = {:.6e} K, porosity {:.4g}, M = {:.6e} kg, U = {:.6e} J{}",
      prm.step8.solver == Step8Solver::Newton ? "newton" : "fixed-point", i, j, r.iterations, r.p,
      r.T, r.phi, in.M, in.U,
      prm.step8.solver == Step8Solver::FixedPoint
          ? "; the paper's fixed-point iteration diverges at low porosity (docs/PHYSICS.md "
            "§1.4): set gas.step8.solver = \"newton\""
          : "");
}

/// The scalar solve of node n (column i of its row), warm-started from the row kernel's last
/// iterate when it left one (row_a = -1 - k, k >= 1, when `rows`).
template <class Law>
NodeResult solve_scalar(const Law& law, const Params& prm, const State& s, std::size_t n,
                        std::int64_t i, bool rows) {
  const NodeInput in{s.M[n], s.U[n], s.V[n], s.Vs0[n], s.p[n], s.Vp[n], s.Vx[n]};
  const int k = rows ? -1 - static_cast<int>(s.row_a[i]) : 0;
  if (k < 1) return solve(law, prm, in);
  return with_isentrope(law, prm, in,
                        newton_warm(law, prm, in, s.row_b[i], k, s.row_c[i], s.row_d[i]));
}

template <class Law>
Step8Stats solve_all(const Law& law, const grid::Grid& g, const Params& prm, State& s) {
  Step8Stats st;
  const bool isothermal = law.cv() == 0.0;
  // the row kernel: Newton with p dVp (Work::Isentropic is scalar only)
  const bool rows = prm.step8.solver == Step8Solver::Newton && prm.work != Work::Isentropic;
  for (std::int64_t j = 0; j <= g.ny; ++j) {
    double* pp = &s.p_pad[pnode(g, 0, j)];
    const std::size_t n0 = g.node(0, j);
    if (rows) {
      const RowSums rs = prm.inv_lambda > 0.0
                             ? newton_row<Law, true>(law, prm, s, n0, g.nx + 1, pp)
                             : newton_row<Law, false>(law, prm, s, n0, g.nx + 1, pp);
      st.iterations += static_cast<long long>(rs.iterations);
      st.max_iterations = std::max(st.max_iterations, static_cast<int>(rs.max_iterations));
      st.work += rs.work;
    }
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      if (rows && s.row_a[i] >= 0.0) continue;  // settled by newton_row (counted above)
      const std::size_t n = n0 + i;
      const NodeInput in{s.M[n], s.U[n], s.V[n], s.Vs0[n], s.p[n], s.Vp[n], s.Vx[n]};
      const NodeResult r = solve_scalar(law, prm, s, n, i, rows);
      if (r.isentropic) {
        ++st.isentropic_work_nodes;
        if (st.first_isentropic_node == ~std::size_t{0}) st.first_isentropic_node = n;
      }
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
      if (!usable(r, in, isothermal) && st.ok) {
        st.ok = false;
        st.failed_node = n;
        st.failure = failure_message(prm, in, r, i, j);
      }
    }
    for (std::int64_t i = 0; i <= g.nx; ++i) st.peak_pressure = std::max(st.peak_pressure, pp[i]);
  }
  return st;
}

/// A relative change of pore volume below which the rock has not moved: the mapping of a rock
/// at rest jitters by about 1e-16 of a node's volume (common/grid/solid_volume.hpp), and such a
/// jitter displaces nothing.
inline constexpr double kRoundOff = 1e-12;

/// The pore volume step 8 starts from at p_old (eq. 34 at p_old, step 4 with the floor).
inline double pores_at_old_pressure(const Params& prm, const State& s, std::size_t n) {
  const double Vraw = (s.V[n] - s.Vx[n]) - s.Vs0[n] * compression(prm, s.p[n]);
  return std::max(Vraw, prm.porosity_floor * s.V[n]);
}

/// What the rock's sweep over one node moves out of it (docs/GAS.md, "A node the rock sweeps
/// over"): the node keeps the gas of the pore volume V1 at its density, the rest leaves.
struct Sweep {
  std::size_t n;
  double V1, dM, dU, dW;  ///< pore volume kept, mass and energy out, work of the gas (J, < 0)
};

/// The sweep at node n (i, j), or none (docs/GAS.md, "A node the rock sweeps over"). The rock
/// compresses a node's gas no denser than the gas around it: where the pore volume at p_old,
/// Vp*, is below Vp_old and M / Vp* would exceed rho_t = max(rho, the densest neighbour's), rho =
/// M / Vp_old, the gas of the volume Vp_old - V1 is displaced at the density rho instead of
/// compressed, V1 = rho_t Vp* / rho in [Vp*, Vp_old] so that what is kept reaches rho_t in Vp*;
/// the displaced gas takes its internal energy and the flow work p (Vp_old - V1) the rock does
/// on it, p = P(rho, U / (c_v M)): the work of the gas is p (V1 - Vp_old).
template <class Law>
bool sweep_at(const Law& law, const grid::Grid& g, const Params& prm, const State& s,
              std::int64_t i, std::int64_t j, Sweep& out) {
  const std::size_t n = g.node(i, j);
  const double M = s.M[n], U = s.U[n], Vp_old = s.Vp[n];
  const double Vp = pores_at_old_pressure(prm, s, n);
  if (!(Vp < Vp_old * (1.0 - kRoundOff))) return false;  // not compressed beyond round-off
  const double rho = M / Vp_old;
  double rho_t = rho;  // no denser than the gas around it
  for (std::int64_t dj = -1; dj <= 1; ++dj)
    for (std::int64_t di = -1; di <= 1; ++di) {
      const std::int64_t a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a > g.nx || b > g.ny) continue;
      const std::size_t m = g.node(a, b);
      if (s.Vp[m] > 0.0) rho_t = std::max(rho_t, s.M[m] / s.Vp[m]);
    }
  if (!(M > rho_t * Vp)) return false;  // compressed at most to rho_t: step 8 as before
  const double V1 = std::clamp(rho_t * Vp / rho, Vp, Vp_old);
  const double p = law.evaluate_lanes(rho, law.temperature(U, M)).p;
  const double dM = rho * (Vp_old - V1);
  out = {n, V1, dM, U / M * dM + p * (Vp_old - V1), p * (V1 - Vp_old)};
  return dM > 0.0 && p >= 0.0 && std::isfinite(out.dU);
}

/// A node that can take displaced gas: burnt (no unburnt explosive), not swept itself, with pore
/// space above the floor at p_old; its weight is that pore volume.
inline double recipient_weight(const Params& prm, const State& s, std::size_t m,
                               const std::vector<Sweep>& sweeps) {
  if (s.Vx[m] > 0.0) return 0.0;
  for (const Sweep& w : sweeps)
    if (w.n == m) return 0.0;
  const double Vp = pores_at_old_pressure(prm, s, m);
  return Vp > prm.porosity_floor * s.V[m] ? Vp : 0.0;
}

/// Moves the gas a sweep displaces to the node's eight neighbours, in proportion to their pore
/// volume; false (nothing moved) when none can take it.
inline bool displace(const grid::Grid& g, const Params& prm, State& s, const Sweep& w,
                     const std::vector<Sweep>& sweeps) {
  const auto i = static_cast<std::int64_t>(w.n % static_cast<std::size_t>(g.nx + 1));
  const auto j = static_cast<std::int64_t>(w.n / static_cast<std::size_t>(g.nx + 1));
  std::array<std::size_t, 8> to{};
  std::array<double, 8> weight{};
  std::size_t k = 0;
  double total = 0.0;
  for (std::int64_t dj = -1; dj <= 1; ++dj)
    for (std::int64_t di = -1; di <= 1; ++di) {
      const std::int64_t a = i + di, b = j + dj;
      if ((di == 0 && dj == 0) || a < 0 || b < 0 || a > g.nx || b > g.ny) continue;
      to[k] = g.node(a, b);
      weight[k] = recipient_weight(prm, s, to[k], sweeps);
      total += weight[k++];
    }
  if (!(total > 0.0)) return false;
  for (std::size_t r = 0; r < k; ++r) {
    s.M[to[r]] += w.dM * (weight[r] / total);
    s.U[to[r]] += w.dU * (weight[r] / total);
  }
  s.M[w.n] -= w.dM;
  s.U[w.n] -= w.dU + w.dW;  // its own energy out: e dM (the flow work -dW came from the rock)
  s.Vp[w.n] = w.V1;
  return true;
}

/// The rock's sweep before step 8 (docs/GAS.md, "A node the rock sweeps over"): finds the swept
/// nodes from the state before any is moved, then moves their displaced gas. Adds the work of
/// the gas (the flow work, < 0) to st.work and counts the nodes.
template <class Law>
void displace_swept(const Law& law, const grid::Grid& g, const Params& prm, State& s,
                    Step8Stats& st) {
  // the paper's fixed point is kept as the paper has it; the isothermal gas has no energy to move
  if (prm.step8.solver != Step8Solver::Newton || prm.work == Work::Isentropic || law.cv() == 0.0)
    return;
  std::vector<Sweep> sweeps;  // allocates only where a node is swept
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      Sweep w{};
      if (s.M[n] > 0.0 && s.Vx[n] == 0.0 && sweep_at(law, g, prm, s, i, j, w)) sweeps.push_back(w);
    }
  for (const Sweep& w : sweeps)
    if (displace(g, prm, s, w, sweeps)) {
      st.work += w.dW;
      st.displaced_mass += w.dM;
      ++st.displaced_nodes;
    }
}

}  // namespace

NodeResult solve_node(const Eos& eos, const Params& prm, const NodeInput& in) {
  return std::visit([&](const auto& law) { return solve(law, prm, in); }, eos);
}

Step8Stats solve_pressures(const Eos& eos, const grid::Grid& g, const Params& prm, State& s) {
  const Step8Stats st = std::visit(
      [&](const auto& law) {
        Step8Stats moved;
        displace_swept(law, g, prm, s, moved);  // the rock's sweep first (docs/GAS.md)
        Step8Stats all = solve_all(law, g, prm, s);
        all.work += moved.work;
        all.displaced_nodes = moved.displaced_nodes;
        all.displaced_mass = moved.displaced_mass;
        return all;
      },
      eos);
  s.peak_pressure = std::max(s.peak_pressure, st.peak_pressure);
  return st;
}

}  // namespace blast::gas
