// bench_gas — gas cell-updates per second on 24x24, 200x200 and 1000x1000 grids (docs/GAS.md).
// Run from a release build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_gas
//   build/release/bin/bench_gas
// Explicit: sub-steps at 0.9x the bound, each a full step (coefficients, bound, fluxes,
// updates, step 8). Implicit: backward-Euler steps of 100x the explicit bound; the cost is
// reported per cell and Newton iteration. The state: Cook gas, Table 1 lambda, a Gaussian
// pressure bump over a porous medium; "rigid" repeats the explicit case with lambda off.
// Each explicit line also gives the thread's CPU time and the rate per CPU second: on a shared,
// loaded machine the wall-clock rate falls with the load, the CPU-time rate much less.
// `bench_gas eq34|rigid|implicit <n> [steps]` runs one case (for perf or valgrind: the
// difference of two step counts gives the cost of a step without the set-up).
#include "gas_solver/integrators/explicit.hpp"
#include "gas_solver/integrators/implicit.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

namespace {

using namespace blast::gas;
using Clock = std::chrono::steady_clock;

/// CPU time of this thread, s.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

GasSolver make(std::size_t n, bool rigid) {
  blast::grid::Grid g;
  g.nx = g.ny = n;
  g.a = 1.0 / static_cast<double>(n);
  Params prm;
  if (rigid) prm.inv_lambda = 0.0;
  GasSolver gas(g, prm, Eos{CookEos(360.0, 1440.0)}, std::nullopt);
  std::vector<double> vs = blast::grid::node_volumes(g);
  for (double& v : vs) v *= 0.5;
  gas.initialise(vs, 0.0);
  for (std::size_t j = 0; j <= n; ++j)
    for (std::size_t i = 0; i <= n; ++i) {
      const std::size_t k = g.node(i, j);
      const double r2 = std::pow(g.x(i) - 0.5, 2) + std::pow(g.y(j) - 0.5, 2);
      gas.s.M[k] = (100.0 + 700.0 * std::exp(-r2 / 0.05)) * gas.s.Vp[k];
      gas.s.U[k] = 3.0e6 * gas.s.M[k];
    }
  gas.finish_step(0.0);
  return gas;
}

double explicit_case(std::size_t n, bool rigid, long steps_asked = 0) {
  GasSolver gas = make(n, rigid);
  const ExplicitIntegrator ex(0.9, 1000000000);
  const long steps =
      steps_asked > 0
          ? steps_asked
          : std::max(5L, static_cast<long>(4e7 / static_cast<double>(gas.grid.node_count())));
  ex.step(gas, 0.9 * ExplicitIntegrator::bound(gas));  // warm-up
  gas.counters = {};
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  for (long s = 0; s < steps; ++s) ex.step(gas, 0.9 * ExplicitIntegrator::bound(gas));
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpu_seconds() - c0;
  const double updates = static_cast<double>(gas.grid.node_count()) * static_cast<double>(steps);
  fmt::print(
      "explicit {:>5} {:>4}x{:<4} {:>8} steps {:8.3f} s  {:8.2f} M cell-updates/s  (CPU {:.3f} s: "
      "{:.2f} M/s, {:.1f} ns per cell-update)  step 8: {:.3f} it/node, worst {}\n",
      rigid ? "rigid" : "eq.34", n, n, steps, sec, updates / sec * 1e-6, cpu, updates / cpu * 1e-6,
      cpu / updates * 1e9, static_cast<double>(gas.counters.step8_iterations) / updates,
      gas.counters.step8_max_iterations);
  return updates / sec * 1e-6;
}

struct ImplicitFigures {
  double ns_per_cell_newton, cg_per_newton;
};

ImplicitFigures implicit_case(std::size_t n) {
  GasSolver gas = make(n, false);
  ImplicitIntegrator im(ImplicitOptions{});
  const long steps = n >= 1000 ? 2 : n >= 200 ? 5 : 50;
  gas.counters = {};
  double sec = 0.0;
  for (long s = 0; s < steps; ++s) {
    const double h = 100.0 * ExplicitIntegrator::bound(gas);
    const auto t0 = Clock::now();
    im.step(gas, h);
    sec += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const double cells = static_cast<double>(gas.grid.node_count());
  const double newton = static_cast<double>(gas.counters.newton_iterations);
  fmt::print(
      "implicit       {:>4}x{:<4} {:>8} steps {:8.3f} s  {:8.2f} M cell-updates/s  {:.1f} "
      "Newton/step, {:.1f} CG/Newton, {:.1f} ns per cell and Newton iteration\n",
      n, n, steps, sec, cells * static_cast<double>(steps) / sec * 1e-6,
      newton / static_cast<double>(steps),
      static_cast<double>(gas.counters.linear_iterations) / newton, sec / (cells * newton) * 1e9);
  return {sec / (cells * newton) * 1e9,
          static_cast<double>(gas.counters.linear_iterations) / newton};
}

}  // namespace

int main(int argc, char** argv) {
  // optional: one case for profiling, `bench_gas eq34|rigid|implicit <n> [steps]`
  if (argc == 3 || argc == 4) {
    const std::string which = argv[1];
    const auto n = static_cast<std::size_t>(std::stoul(argv[2]));
    const long steps = argc == 4 ? std::stol(argv[3]) : 0;
    if (which == "implicit")
      implicit_case(n);
    else
      explicit_case(n, which == "rigid", steps);
    return 0;
  }
  std::vector<double> eq34, rigid;
  std::vector<ImplicitFigures> imp;
  for (std::size_t n : {24u, 200u, 1000u}) eq34.push_back(explicit_case(n, false));
  for (std::size_t n : {24u, 200u, 1000u}) rigid.push_back(explicit_case(n, true));
  for (std::size_t n : {24u, 200u, 1000u}) imp.push_back(implicit_case(n));
  // the targets of issue 3, item 6 (docs/GAS.md)
  fmt::print(
      "target explicit >= 20 M cell-updates/s at 1000x1000: eq. 34 on {:.2f} ({}), rigid "
      "{:.2f} ({})\n",
      eq34[2], eq34[2] >= 20.0 ? "met" : "missed", rigid[2], rigid[2] >= 20.0 ? "met" : "missed");
  const double ratio = imp[2].ns_per_cell_newton / imp[1].ns_per_cell_newton;
  fmt::print(
      "target implicit ns per cell and Newton iteration 1000^2 / 200^2 <= 1.5: {:.1f} / "
      "{:.1f} = {:.2f} ({}); CG per Newton {:.1f} -> {:.1f}\n",
      imp[2].ns_per_cell_newton, imp[1].ns_per_cell_newton, ratio, ratio <= 1.5 ? "met" : "missed",
      imp[1].cg_per_newton, imp[2].cg_per_newton);
  return 0;
}
