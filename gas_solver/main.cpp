// gas_solver — the detonation-gas participant of blastsim: the paper's §3 (porous-medium gas
// flow on the G-mesh) with the corrections of docs/PHYSICS.md §1. See docs/GAS.md.
//
// Sample runs (through the coupler, which starts this program):
//   build/dev/bin/coupler configs/examples/gas-only-example2.json
//   build/dev/bin/coupler configs/verification/gas-closed-chamber.json
//
// Description: reads the solid volume per G-node (field "solid_volume", or the scene's
// prescribed solid when no solid runs), advances mass, energy and pressure with its own
// stable sub-steps inside each coupling window, writes the pressure per G-node (field
// "pressure"), publishes its diagnostics per window and writes gas.h5 at the output times.
//
// main is the participant loop of common/coupling/participant.hpp in named phases:
//   1. attach  2. scene and model  3. initial data  4. interface  5. the gas at the start
//   6. coupling loop (dt = min(own, maxTimeStepSize); read; step; write; advance; checkpoint
//   and output)  7. finalize and report.
// A resumed run (coupler --restart, docs/COUPLING.md "Restart") takes the gas of phase 5 from
// its restart state (gas_solver/checkpoint.hpp) and gas.h5 up to that state's time.
#include "common/config/schema.hpp"
#include "common/coupling/participant.hpp"
#include "gas_solver/checkpoint.hpp"
#include "gas_solver/integrators/integrator.hpp"
#include "gas_solver/output.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"
#include "gas_solver/solver.hpp"
#include "gas_solver/update.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using blast::coupling::Participant;
using blast::coupling::ScalarRole;
namespace gas = blast::gas;

/// What the published scalars are taken from at a window end.
struct WindowEnd {
  const gas::GasSolver& solver;
  const gas::Diagnostics& d;
};

/// One per-window scalar: histories.csv column gas.<name>, its role in the coupler's
/// summary, and its value.
struct PublishedScalar {
  std::string name;
  ScalarRole role;
  std::function<double(const WindowEnd&)> value;
  double target = 0.0;  ///< BalanceError: the summary's target of its largest |.| (0: none)
};

/// The gas's scalars, in the order of the histories.csv columns; one probe_<name> per
/// gas.probes entry last.
std::vector<PublishedScalar> scalar_table(const gas::GasScene& scene) {
  using Window = const WindowEnd&;
  const auto count = [](auto n) { return static_cast<double>(n); };
  std::vector<PublishedScalar> table{
      {"mass", ScalarRole::Diagnostic, [](Window w) { return w.d.mass; }},
      {"internal_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.energy; }},
      {"work", ScalarRole::InterfaceWorkDone, [](Window w) { return w.d.work; }},
      {"escaped_mass", ScalarRole::Diagnostic, [](Window w) { return w.d.escaped_mass; }},
      {"released_mass", ScalarRole::Diagnostic, [](Window w) { return w.d.released_mass; }},
      // the largest nodal pressure over the window's sub-steps (step 8 tracks it, docs/GAS.md)
      {"peak_pressure", ScalarRole::Diagnostic, [](Window w) { return w.solver.s.peak_pressure; }},
      // Target 1e-10 for both: the gas balance target of docs/EXAMPLES.md (exact sums, at
      // round-off, 1e-12 at most in the shipped and stress scenes).
      {"mass_balance_error", ScalarRole::BalanceError, [](Window w) { return w.d.mass_error; },
       1e-10},
      {"energy_balance_error", ScalarRole::BalanceError,
       [](Window w) { return w.d.energy_error; }, 1e-10},
      {"substeps", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.substeps); }},
      {"step8_iterations", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.step8_iterations); }},
      {"step8_max_iterations", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.step8_max_iterations); }},
      {"explicit_bound", ScalarRole::Diagnostic,
       [](Window w) { return std::min(w.solver.counters.last_bound, 1e300); }},
      {"newton_iterations", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.newton_iterations); }},
      {"linear_iterations", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.linear_iterations); }},
      {"burnt_nodes", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.detonation.burnt()); }},
      // The scene's energy budget (coupler summary): what entered the gas, what left the G-mesh.
      {"released_energy", ScalarRole::Diagnostic,
       [](Window w) { return w.solver.balance.released_energy; }},
      {"escaped_energy", ScalarRole::EnergyOut,
       [](Window w) { return w.solver.balance.escaped_energy; }},
      {"energy_in", ScalarRole::EnergyIn,
       [](Window w) { return w.solver.balance.initial_energy + w.solver.balance.released_energy; }},
      {"step8_isentropic_work", ScalarRole::Diagnostic,
       [count](Window w) { return count(w.solver.counters.step8_isentropic_work); }},
  };
  for (const gas::Probe& probe : scene.probes)
    table.push_back({"probe_" + probe.name, ScalarRole::Diagnostic,
                     [x = probe.position[0], y = probe.position[1]](Window w) {
                       return w.solver.grid.interpolate(w.solver.s.p, x, y);
                     }});
  return table;
}

/// The cracks' line moments per G-cell (m², docs/CRACK-FLOW.md §2), read when written.
const std::array<std::string, 6> kCrackFields{
    "crack_permeability_xx", "crack_permeability_yy", "crack_permeability_xy",
    "crack_permeability_px", "crack_permeability_py", "crack_permeability_ss"};

/// 4. The interface: the pressure written, the solid volume (coupled) and the cracks'
/// permeability (crack flow) read, the scalars.
blast::coupling::Interface interface(const std::vector<PublishedScalar>& scalars, bool coupled,
                                     bool crack_flow) {
  blast::coupling::Interface iface{{"pressure"}, {}, {}, {"gas.h5"}};
  iface.restart = true;  // gas_solver/checkpoint.hpp
  for (const PublishedScalar& scalar : scalars)
    iface.scalars.emplace_back(scalar.name, scalar.role, scalar.target);
  if (coupled) iface.reads.emplace_back("solid_volume");
  if (crack_flow)
    for (const std::string& f : kCrackFields) iface.reads.push_back(f);
  return iface;
}

/// 2. The crack-flow keys of gas_solver/schema.cpp; crack flow needs the explicit integrator
/// (the implicit one assembles the isotropic 9-point stencil only).
void read_crack_flow(const nlohmann::json& gas_section, gas::GasScene& scene, bool crack_flow) {
  scene.params.viscosity = gas_section.at("viscosity").get<double>();
  scene.params.crack_acoustic_limit = gas_section.at("crack_acoustic_limit").get<bool>();
  if (crack_flow && scene.time_integration.at("type") != "explicit")
    throw std::invalid_argument(
        "the solid writes the cracks' permeability (solid.crack_flow = true), which only "
        "gas.time_integration.type = \"explicit\" takes: set it, or solid.crack_flow = false");
}

/// The cracks' permeability at the sub-step's end (tau into the window) into the gas.
void read_cracks(const Participant& participant, gas::GasSolver& solver, double tau,
                 std::array<std::vector<double>, 6>& k) {
  for (std::size_t c = 0; c < k.size(); ++c) participant.readDataAt(kCrackFields[c], tau, k[c]);
  gas::set_crack_moments(solver.grid, solver.prm, solver.s, {k[0], k[1], k[2], k[3], k[4], k[5]});
}

/// No NaN leaves this process unreported.
void check_finite(const gas::GasSolver& solver) {
  for (std::size_t n = 0; n < solver.s.p.size(); ++n)
    if (!std::isfinite(solver.s.p[n]) || !std::isfinite(solver.s.M[n]) ||
        !std::isfinite(solver.s.U[n]))
      throw gas::GasError(fmt::format(
          "non-finite gas state at G-node ({}, {}) at t = {:.6e} s: p = {}, M = {}, U = {}",
          n % (solver.grid.nx + 1), n / (solver.grid.nx + 1), solver.t, solver.s.p[n],
          solver.s.M[n], solver.s.U[n]));
}

/// 5. The solid volume at the start: the solid's (coupled), else the scene's prescribed one.
std::vector<double> initial_solid_volume(const Participant& participant, const gas::GasScene& scene,
                                         const blast::grid::Grid& grid, bool coupled) {
  if (!coupled) return gas::prescribed_solid_volume(scene.prescribed_solid, grid);
  const std::span<const double> read = participant.readData("solid_volume");
  return {read.begin(), read.end()};
}

/// What the coupling loop works on.
struct GasLoop {
  gas::GasSolver& solver;
  gas::Integrator& integrator;
  gas::GasOutput& output;
  const std::vector<PublishedScalar>& scalars;
  bool coupled;
  std::vector<double> solid_volume;          ///< m³ per G-node, read each sub-step (coupled)
  std::optional<gas::GasSolver> checkpoint;  ///< implicit coupling: the window start
  std::uint64_t cycle = 0;                   ///< output cycles written after the first
  bool crack_flow = false;                   ///< the solid writes the cracks' permeability
  std::array<std::vector<double>, 6> cracks;  ///< m² per G-cell, read each sub-step
};

/// The restart state the coupler asks for at the top of the loop (docs/COUPLING.md, "Restart").
void write_restart(Participant& participant, const GasLoop& loop) {
  if (!participant.requiresWritingRestart()) return;
  gas::save_state(participant.restartPath(), loop.solver, loop.integrator.name(), {loop.cycle},
                  participant.sceneHash());
  participant.restartWritten();
}

/// The pressure field the solid is loaded with. A node whose pore volume is at the floor (the
/// rock fills it, step 4) takes no work from the rock's motion (step 8: dVp = 0 there), so it
/// loads the rock with the ambient pressure (none): the load stays the work-conjugate of the
/// pore volume and the gas's work is the work the rock receives (docs/COUPLING.md §15,
/// "K_max = 1e-4": the floored nodes' pressure was 1 % of the work at porosity_floor 1e-3).
void write_pressure(const gas::GasSolver& solver, std::span<double> out) {
  const gas::State& s = solver.s;
  for (std::size_t n = 0; n < out.size(); ++n) {
    const double pores = s.V[n] - s.Vx[n] - s.Vs0[n] * s.Es[n];
    out[n] = pores < solver.prm.porosity_floor * s.V[n] ? solver.prm.ambient_pressure : s.p[n];
  }
}

/// 6. One pass of the loop: checkpoint; dt = min(own stable step, what is left of the
/// window); read; step; write; advance; restore; output.
void couple_one_step(Participant& participant, GasLoop& loop) {
  gas::GasSolver& solver = loop.solver;
  if (participant.requiresWritingCheckpoint()) loop.checkpoint = solver;
  write_restart(participant, loop);
  if (participant.time() == participant.windowStart()) {
    solver.counters = {};
    solver.s.peak_pressure = 0.0;  // gas.peak_pressure: the maximum over this window's sub-steps
  }
  const double window = participant.windowEnd() - participant.windowStart();
  const double dt = std::min(loop.integrator.max_step(solver), participant.maxTimeStepSize());
  const bool window_end = participant.maxTimeStepSize() - dt <= 1e-9 * window;
  if (loop.coupled) {  // read: the solid volume at the sub-step's end (step 12)
    participant.readDataAt("solid_volume", participant.time() - participant.windowStart() + dt,
                           loop.solid_volume);
    solver.set_solid_volume(loop.solid_volume);
  }
  if (loop.crack_flow)  // read: the cracks' permeability at the sub-step's end
    read_cracks(participant, solver, participant.time() - participant.windowStart() + dt,
                loop.cracks);
  loop.integrator.advance(solver, dt);  // step (paper steps 5-8 and 13-14)
  check_finite(solver);
  if (window_end) {  // write: pressure and scalars on the window's last sub-step
    write_pressure(solver, participant.writeData("pressure"));
    const gas::Diagnostics d = solver.diagnostics();
    for (const PublishedScalar& scalar : loop.scalars)
      participant.writeScalar(scalar.name, scalar.value({solver, d}));
  }
  // the largest window the gas could take next without sub-cycling
  participant.setMaxNextWindow(loop.integrator.max_step(solver));
  participant.advance(dt);
  solver.t = participant.time();  // the coupler's clock is the reference (no drift)
  if (participant.requiresReadingCheckpoint() && loop.checkpoint) solver = *loop.checkpoint;
  // output when the window just completed ends at an output time
  if (participant.requiresOutput()) loop.output.write(solver, ++loop.cycle, participant.time());
}

/// A resumed run: the gas of the restart state at time(), checked against the coupler's clock.
gas::LoopCounters resume(const Participant& participant, gas::GasSolver& solver,
                         const gas::Integrator& integrator) {
  const std::filesystem::path file = participant.restartPath();
  const gas::LoopCounters loop =
      gas::load_state(file, solver, integrator.name(), participant.sceneHash());
  if (solver.t != participant.time())
    throw gas::GasError(fmt::format(
        "the restart state '{}' is the gas at t = {:.17g} s, the coupler resumes at t = {:.17g} "
        "s: the restart set mixes states of different times; start the run anew",
        file.string(), solver.t, participant.time()));
  fmt::print("gas: resumed from '{}' at t = {:.6e} s\n", file.string(), solver.t);
  return loop;
}

/// gas.h5: a new file with the step of the start, or, resumed, the old one up to time().
std::unique_ptr<gas::GasOutput> open_output(const Participant& participant,
                                            const gas::GasSolver& solver, bool resumed) {
  const std::filesystem::path file =
      std::filesystem::path(participant.sceneFile()).parent_path() / "gas.h5";
  if (resumed)
    return std::make_unique<gas::GasOutput>(file, solver.grid, participant.time());
  auto output = std::make_unique<gas::GasOutput>(file, solver.grid);
  output->write(solver, 0, participant.time());
  return output;
}

void report_start(const gas::GasScene& scene, const blast::grid::Grid& grid,
                  const gas::GasSolver& solver, const gas::Integrator& integrator, bool coupled) {
  fmt::print(
      "gas: porous-flow on {}x{} cells (a = {:.6g} m), eos {}, {} integration, {} "
      "solid, charge {:.6g} kg on {} nodes\n",
      grid.nx, grid.ny, grid.a,
      scene.eos.index() == 0   ? "cook"
      : scene.eos.index() == 1 ? "ideal"
                               : "isothermal",
      integrator.name(), coupled ? "coupled" : "prescribed", solver.detonation.total_mass(),
      solver.detonation.charge_nodes());
}

void report_end(const gas::GasSolver& solver, double time) {
  const gas::Diagnostics d = solver.diagnostics();
  fmt::print(
      "gas: finished at t = {:.6e} s; mass {:.6e} kg, peak pressure {:.6e} Pa, mass "
      "balance {:.2e}, energy balance {:.2e}\n",
      time, d.mass, d.peak_pressure, d.mass_error, d.energy_error);
  if (solver.max_overlap() > 0)
    fmt::print(
        "gas: the solid volume exceeded a node's volume by up to {:.3e} of it (fragments "
        "overlapping in penalty contact); it was clamped to the node volume\n",
        solver.max_overlap());
}

}  // namespace

int main(int argc, char** argv) {
  if (blast::config::describe_if_asked(argc, argv, blast::gas::description))
    return 0;  // --describe: the model's keys
  std::optional<Participant> attached;
  try {
    // 1. Attach to the run.
    Participant& participant = attached.emplace(argc, argv);
    // 2. The interface grid, the scene and this side's model (keys: gas_solver/schema.cpp).
    const blast::grid::Grid grid = participant.grid();
    const std::filesystem::path scene_file = participant.sceneFile();
    participant.startupProgress("reading the gas scene");  // common/coupling/participant.hpp
    const nlohmann::json gas_section = blast::config::load_json_file(scene_file).at("gas");
    gas::GasScene scene = gas::read_gas_scene(gas_section, grid);
    const bool coupled = participant.hasData("solid_volume");
    const bool crack_flow = coupled && participant.hasData(kCrackFields[0]);
    read_crack_flow(gas_section, scene, crack_flow);
    const std::vector<PublishedScalar> scalars = scalar_table(scene);
    // 3. Initial data: the ambient pressure everywhere (no charge has burnt yet; a resumed run's
    // coupler puts the restart set's fields in after the handshake).
    participant.startupProgress("initial data");
    std::ranges::fill(participant.writeData("pressure"), scene.params.ambient_pressure);
    // 4. Declare fields, scalars and field files; wait for the first window.
    participant.initialize(interface(scalars, coupled, crack_flow));
    // 5. The gas at the start (step 1) with the solid volume of the window start (step 2), or
    // a resumed run's restart state.
    std::vector<double> solid_volume = initial_solid_volume(participant, scene, grid, coupled);
    gas::GasSolver solver(grid, scene.params, scene.eos, scene.charges);
    const auto integrator = gas::make_integrator(scene.time_integration);
    const bool resumed = participant.isRestart();
    const gas::LoopCounters counters =
        resumed ? resume(participant, solver, *integrator) : gas::LoopCounters{};
    if (!resumed) solver.initialise(solid_volume, participant.time());
    const std::unique_ptr<gas::GasOutput> output = open_output(participant, solver, resumed);
    report_start(scene, grid, solver, *integrator, coupled);
    // 6. The coupling loop.
    GasLoop loop{solver, *integrator, *output, scalars, coupled, std::move(solid_volume), {},
                 counters.output_cycle, crack_flow, {}};
    if (crack_flow) {  // the cracks at the start (none before the first window's splits)
      for (std::vector<double>& k : loop.cracks) k.resize(grid.node_count());
      if (!resumed) read_cracks(participant, solver, 0.0, loop.cracks);  // resumed: the state's
    }
    while (participant.isCouplingOngoing()) couple_one_step(participant, loop);
    // 7. Finalize and report.
    participant.finalize();
    report_end(solver, participant.time());
    return 0;
  } catch (const blast::coupling::Aborted& e) {
    fmt::print(stderr, "gas: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gas: {}\n", e.what());
    if (attached) attached->abort(fmt::format("gas_solver: {}", e.what()));
    return 1;
  }
}
