// bench_gas_implicit — work against precision of the two gas integrators on the gas-only scene
// (configs/examples/gas-only-example2.json) with its G-mesh refined over the same 2 x 2 m extent
// (192 cells: the grid of configs/stress/gmesh192.json), issue 13 item 4 (docs/GAS.md,
// "Implicit against explicit"). Run from a release build:
//   cmake --preset release -B build/release && cmake --build build/release --target bench_gas_implicit
//   build/release/bin/bench_gas_implicit [cells = 192] [end time = 2e-4 s] [scene file]
//   build/release/bin/bench_gas_implicit 192 2e-4 implicit|explicit ['{"key": value}' [scene
//     file [trace]]]
//     one run without the reference (for perf), its gas.time_integration keys overridden;
//     `trace` prints every Newton iteration of the implicit one (NewtonTrace: residual, damping,
//     the worst node and the node that set the damping, with their mass and pressure);
//     `fixed=H` takes implicit steps of H s (ImplicitIntegrator::step, no error control; the
//     last of a window shorter), for the observed temporal order of the whole step (docs/GAS.md)
// Each integrator advances the gas as gas_solver/main.cpp does in a gas-only run: windows of the
// scene's coupling.window, in each window steps of min(max_step, what is left of the window).
// Printed per integrator: wall and CPU time, steps, Newton and CG iterations, the centre probe's
// pressure at the end time and its error against the reference, and the ratio of the times
// (explicit / this); a last implicit row takes one window to the end time (its steps are then
// its step control's alone).
// The reference: the explicit integrator at safety factors 0.45 and 0.225, extrapolated
// (Richardson, first order in the step); the difference between the extrapolation and the
// 0.225 run is printed as the reference's own error. Both sides are measured in one run, one
// after the other; the load is the caller's to state (`uptime`). No assertion: a benchmark.
#include "common/config/schema.hpp"
#include "gas_solver/integrators/implicit.hpp"
#include "gas_solver/integrators/integrator.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace blast;
using Clock = std::chrono::steady_clock;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// /proc/loadavg's first three figures (the machine is shared).
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// The scene's gas section resolved (every default filled in), its grid with `cells` cells
/// over the same extent, and its coupling window.
struct Scene {
  nlohmann::json gas;
  grid::Grid grid;
  double window = 0.0;
};

Scene load(const std::string& file, std::int64_t cells) {
  const nlohmann::json scene = config::load_json_file(file);
  nlohmann::json model = scene.at("gas");
  model.erase("model");  // the participant's keys, not the model's
  model.erase("executable");
  Scene out{gas::porous_flow_schema().resolve(model, "gas"), {},
            scene.at("coupling").at("window").get<double>()};
  const auto& g = scene.at("grid");
  const double extent = g.at("cell_size").get<double>() * g.at("cells")[0].get<double>();
  out.grid.nx = out.grid.ny = cells;
  out.grid.a = extent / static_cast<double>(cells);
  out.grid.x0 = g.at("origin")[0].get<double>();
  out.grid.y0 = g.at("origin")[1].get<double>();
  return out;
}

struct Run {
  std::string label;
  double wall = 0.0, cpu = 0.0, centre = 0.0, mass_error = 0.0, energy_error = 0.0;
  long steps = 0, newton = 0, linear = 0;
};

/// Prints one Newton iteration (the `trace` mode).
void print_trace(const gas::GasSolver& gas, const gas::NewtonTrace& t) {
  const std::size_t w = static_cast<std::size_t>(gas.grid.nx) + 1;
  const auto node = [&](std::size_t n) {
    return fmt::format("({},{}) M {:.3e} rho {:.3e} p {:.3e}", n % w, n / w, gas.s.M[n],
                       gas.s.rho[n], gas.s.p[n]);
  };
  fmt::print("newton t {:.6e} h {:.3e} it {:3} res {:.3e} theta {:.3e} bt {} cg {:3} worst {} "
             "limit {}\n",
             t.t, t.h, t.iteration, t.residual, t.theta, t.backtracks, t.linear_iterations,
             node(t.worst_node), node(t.limiting_node));
}

/// The gas-only run of gas_solver/main.cpp to `end`, with gas.time_integration = `ti`.
Run run(const Scene& sc, const nlohmann::json& ti, const std::string& label, double end,
        double window, bool trace = false, double fixed = 0.0) {
  nlohmann::json gas_cfg = sc.gas;
  gas_cfg["time_integration"] = ti;
  const gas::GasScene scene = gas::read_gas_scene(gas_cfg, sc.grid);
  gas::GasSolver solver(sc.grid, scene.params, scene.eos, scene.charges);
  solver.initialise(gas::prescribed_solid_volume(scene.prescribed_solid, sc.grid), 0.0);
  const auto integrator = gas::make_integrator(scene.time_integration);
  auto* im = dynamic_cast<gas::ImplicitIntegrator*>(integrator.get());
  if (im && trace) im->set_trace([&solver](const gas::NewtonTrace& t) { print_trace(solver, t); });
  Run r{label};
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  const auto windows = static_cast<long>(std::llround(end / window));
  for (long w = 0; w < windows; ++w) {
    const double w_end = static_cast<double>(w + 1) * window;
    solver.counters = {};
    while (w_end - solver.t > 1e-9 * window) {
      const double left = w_end - solver.t;
      if (im && fixed > 0.0) {  // one step of min(fixed, what is left)
        im->step(solver, left - fixed <= 1e-9 * window ? left : fixed);
        continue;
      }
      const double dt = std::min(integrator->max_step(solver), left);
      integrator->advance(solver, left - dt <= 1e-9 * window ? left : dt);
    }
    solver.t = w_end;  // the coupler's clock
    r.steps += solver.counters.substeps;
    r.newton += solver.counters.newton_iterations;
    r.linear += solver.counters.linear_iterations;
  }
  r.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu = cpu_seconds() - c0;
  const auto& probe = scene.probes.front();  // "centre"
  r.centre = sc.grid.interpolate(solver.s.p, probe.position[0], probe.position[1]);
  const gas::Diagnostics d = solver.diagnostics();
  r.mass_error = d.mass_error;
  r.energy_error = d.energy_error;
  return r;
}

void print(const Run& r, double ref, const Run& base) {
  fmt::print(
      "{:<34} {:8.3f} {:8.3f} {:7} {:7} {:8} {:.9e} {:+.3e} {:7.2f} {:7.2f} {:+.1e} {:+.1e}\n",
      r.label, r.wall, r.cpu, r.steps, r.newton, r.linear, r.centre, r.centre / ref - 1.0,
      base.wall / r.wall, base.cpu / r.cpu, r.mass_error, r.energy_error);
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t cells = argc > 1 ? std::stoll(argv[1]) : 192;
  const double end = argc > 2 ? std::stod(argv[2]) : 2e-4;
  const std::string only = argc > 3 ? argv[3] : "";
  const bool one = only == "implicit" || only == "explicit";
  const std::string file = argc > 3 && !one ? argv[3]
                           : one && argc > 5 ? argv[5]
                                             : std::string(BLAST_SOURCE_DIR) +
                                                   "/configs/examples/gas-only-example2.json";
  const Scene sc = load(file, cells);
  fmt::print("gas-only scene {} on {} x {} cells (a = {:.6g} m), windows of {:.3g} s, to {:.3g} s; "
             "load average {}\n",
             file, cells, cells, sc.grid.a, sc.window, end, load_average());
  const auto ti = [](const char* type) {
    return gas::porous_flow_schema()
        .resolve({{"time_integration", {{"type", type}}}}, "gas")
        .at("time_integration");
  };
  if (one) {  // one run without the reference, for a profiler
    nlohmann::json keys = ti(only.c_str());
    if (argc > 4) keys.update(nlohmann::json::parse(argv[4]));
    const std::string mode = argc > 6 ? argv[6] : "";
    const bool trace = mode == "trace";
    const double fixed = mode.rfind("fixed=", 0) == 0 ? std::stod(mode.substr(6)) : 0.0;
    const Run r = run(sc, keys, keys.dump() + (fixed > 0.0 ? " " + mode : ""), end, sc.window,
                      trace, fixed);
    print(r, r.centre, r);
    return 0;
  }
  nlohmann::json half = ti("explicit"), quarter = ti("explicit");
  half["safety_factor"] = 0.45;
  quarter["safety_factor"] = 0.225;
  const Run r_half = run(sc, half, "reference: explicit, safety 0.45", end, sc.window);
  const Run r_quarter = run(sc, quarter, "reference: explicit, safety 0.225", end, sc.window);
  const double ref = 2.0 * r_quarter.centre - r_half.centre;  // Richardson, first order
  fmt::print("reference centre pressure {:.9e} Pa (Richardson from 0.45 / 0.225; 0.225 differs "
             "by {:+.2e})\n",
             ref, r_quarter.centre / ref - 1.0);
  const Run ex = run(sc, ti("explicit"), "explicit (scene defaults)", end, sc.window);
  const Run im = run(sc, ti("implicit"), "implicit (scene defaults)", end, sc.window);
  // the same with one window to the end: the steps are the step control's alone
  const Run im1 = run(sc, ti("implicit"), "implicit, one window (see docs)", end, end);
  fmt::print("{:<34} {:>8} {:>8} {:>7} {:>7} {:>8} {:>15} {:>10} {:>7} {:>7} {:>8} {:>8}\n",
             "integrator", "wall s", "CPU s", "steps", "Newton", "CG", "centre p (Pa)",
             "error", "wall x", "CPU x", "mass", "energy");
  for (const Run* r : {&r_half, &r_quarter, &ex, &im, &im1}) print(*r, ref, ex);
  fmt::print("implicit / explicit: {:.2f}x faster in wall time, {:.2f}x in CPU time; centre "
             "errors {:+.2e} (explicit) and {:+.2e} (implicit)\n",
             ex.wall / im.wall, ex.cpu / im.cpu, ex.centre / ref - 1.0, im.centre / ref - 1.0);
  return 0;
}
