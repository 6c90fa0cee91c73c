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
// The loop is the participant loop of common/coupling/participant.hpp, step by step.
#include "common/config/schema.hpp"
#include "common/coupling/participant.hpp"
#include "gas_solver/integrators/integrator.hpp"
#include "gas_solver/output.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"
#include "gas_solver/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

using blast::coupling::Participant;
namespace gas = blast::gas;

gas::Grid grid_of(const blast::grid::Grid& gi) {
  gas::Grid g;
  g.nx = static_cast<std::size_t>(gi.nx);
  g.ny = static_cast<std::size_t>(gi.ny);
  g.x0 = gi.x0;
  g.y0 = gi.y0;
  g.a = gi.a;
  g.thickness = gi.thickness;
  return g;
}

/// The per-window scalars (histories.csv columns gas.<name>).
std::vector<std::string> scalar_names(const gas::GasScene& sc) {
  std::vector<std::string> names{"mass", "internal_energy", "work", "escaped_mass",
                                 "released_mass", "peak_pressure", "mass_balance_error",
                                 "energy_balance_error", "substeps", "step8_iterations",
                                 "step8_max_iterations", "explicit_bound", "newton_iterations",
                                 "linear_iterations", "burnt_nodes", "released_energy",
                                 "escaped_energy", "energy_in", "step8_backward_work"};
  for (const gas::Probe& pr : sc.probes) names.push_back("probe_" + pr.name);
  return names;
}

void publish(Participant& p, const gas::GasSolver& g, const gas::GasScene& sc) {
  const gas::Diagnostics d = g.diagnostics();
  p.writeScalar("mass", d.mass);
  p.writeScalar("internal_energy", d.energy);
  p.writeScalar("work", d.work);
  p.writeScalar("escaped_mass", d.escaped_mass);
  p.writeScalar("released_mass", d.released_mass);
  p.writeScalar("peak_pressure", d.peak_pressure);
  p.writeScalar("mass_balance_error", d.mass_error);
  p.writeScalar("energy_balance_error", d.energy_error);
  p.writeScalar("substeps", static_cast<double>(g.counters.substeps));
  p.writeScalar("step8_iterations", static_cast<double>(g.counters.step8_iterations));
  p.writeScalar("step8_max_iterations", static_cast<double>(g.counters.step8_max_iterations));
  p.writeScalar("explicit_bound", std::min(g.counters.last_bound, 1e300));
  p.writeScalar("newton_iterations", static_cast<double>(g.counters.newton_iterations));
  p.writeScalar("linear_iterations", static_cast<double>(g.counters.linear_iterations));
  p.writeScalar("step8_backward_work", static_cast<double>(g.counters.step8_backward_work));
  p.writeScalar("burnt_nodes", static_cast<double>(g.detonation.burnt()));
  // The scene's energy budget (coupler summary): what entered the gas, what left the G-mesh.
  p.writeScalar("released_energy", g.balance.released_energy);
  p.writeScalar("escaped_energy", g.balance.escaped_energy);
  p.writeScalar("energy_in", g.balance.initial_energy + g.balance.released_energy);
  for (const gas::Probe& pr : sc.probes)
    p.writeScalar("probe_" + pr.name,
                  gas::interpolate(g.grid, g.s.p, pr.position[0], pr.position[1]));
}

/// No NaN leaves this process unreported.
void check_finite(const gas::GasSolver& g) {
  for (std::size_t n = 0; n < g.s.p.size(); ++n)
    if (!std::isfinite(g.s.p[n]) || !std::isfinite(g.s.M[n]) || !std::isfinite(g.s.U[n]))
      throw gas::GasError(fmt::format(
          "non-finite gas state at G-node ({}, {}) at t = {:.6e} s: p = {}, M = {}, U = {}",
          n % (g.grid.nx + 1), n / (g.grid.nx + 1), g.t, g.s.p[n], g.s.M[n], g.s.U[n]));
}

}  // namespace

int main(int argc, char** argv) {
  if (blast::gas::describe_if_asked(argc, argv)) return 0;  // --describe: the model's keys
  std::optional<Participant> p;
  try {
    // 1. Attach to the run.
    p.emplace(argc, argv);

    // 2. The interface grid, the scene and this side's model (keys: scene_schema_gas_porous_flow).
    const gas::Grid grid = grid_of(p->grid());
    const std::filesystem::path scene_file = p->sceneFile();
    const nlohmann::json scene = blast::config::load_json_file(scene_file);
    const gas::GasScene sc = gas::read_gas_scene(scene.at("gas"), grid);
    const bool coupled = p->hasData("solid_volume");
    const std::size_t n = p->nodeCount();

    // 3. Initial data: the ambient pressure everywhere (no charge has burnt yet).
    std::ranges::fill(p->writeData("pressure"), sc.params.ambient_pressure);

    // 4. Declare fields and scalars.
    using blast::coupling::ScalarRole;
    blast::coupling::Interface iface{{"pressure"}, {}, {}, {"gas.h5"}};
    for (const std::string& name : scalar_names(sc)) {
      ScalarRole role = ScalarRole::Diagnostic;
      if (name == "energy_in") role = ScalarRole::EnergyIn;
      if (name == "internal_energy" || name == "escaped_energy") role = ScalarRole::EnergyOut;
      if (name == "work") role = ScalarRole::InterfaceWorkDone;
      if (name.ends_with("_balance_error")) role = ScalarRole::BalanceError;
      iface.scalars.emplace_back(name, role);
    }
    if (coupled) iface.reads.push_back("solid_volume");
    p->initialize(iface);

    // 5. The gas at the start (step 1) with the solid volume of the window start (step 2).
    std::vector<double> vs = coupled ? std::vector<double>(p->readData("solid_volume").begin(),
                                                           p->readData("solid_volume").end())
                                     : gas::prescribed_solid_volume(sc.prescribed_solid, grid);
    gas::GasSolver g(grid, sc.params, sc.eos, sc.charge);
    g.initialise(vs, p->time());
    const auto integrator = gas::make_integrator(sc.time_integration);
    gas::GasOutput output(scene_file.parent_path() / "gas.h5", grid);
    std::uint64_t cycle = 0;
    output.write(g, cycle, p->time());
    fmt::print("gas: porous-flow on {}x{} cells (a = {:.6g} m), eos {}, {} integration, {} "
               "solid, charge {:.6g} kg on {} nodes\n",
               grid.nx, grid.ny, grid.a, sc.eos.index() == 0 ? "cook" : sc.eos.index() == 1 ? "ideal" : "isothermal",
               integrator->name(), coupled ? "coupled" : "prescribed",
               g.detonation.total_mass(), g.detonation.charge_nodes());
    std::optional<gas::GasSolver> checkpoint;

    // 6. The coupling loop.
    while (p->isCouplingOngoing()) {
      if (p->requiresWritingCheckpoint()) checkpoint = g;
      if (p->time() == p->windowStart()) g.counters = {};
      const double window = p->windowEnd() - p->windowStart();
      // 6a. dt = min(own stable step, what is left of the window)
      const double dt = std::min(integrator->max_step(g), p->maxTimeStepSize());
      const bool window_end = p->maxTimeStepSize() - dt <= 1e-9 * window;
      // 6b. read: the solid volume at the sub-step's end (step 12)
      if (coupled) {
        p->readDataAt("solid_volume", p->time() - p->windowStart() + dt, vs);
        g.set_solid_volume(vs);
      }
      // 6c. step (paper steps 5-8 and 13-14)
      integrator->advance(g, dt);
      check_finite(g);
      // 6d. write: pressure and diagnostics on the window's last sub-step
      if (window_end) {
        std::ranges::copy(g.s.p, p->writeData("pressure").begin());
        publish(*p, g, sc);
      }
      // 6e. the largest window the gas could take next without sub-cycling
      p->setMaxNextWindow(integrator->max_step(g));
      p->advance(dt);
      g.t = p->time();  // the coupler's clock is the reference (no drift)
      if (p->requiresReadingCheckpoint() && checkpoint) g = *checkpoint;
      // 6f. output when the window just completed ends at an output time
      if (p->requiresOutput()) output.write(g, ++cycle, p->time());
    }

    // 7. Done.
    p->finalize();
    const gas::Diagnostics d = g.diagnostics();
    fmt::print("gas: finished at t = {:.6e} s; mass {:.6e} kg, peak pressure {:.6e} Pa, mass "
               "balance {:.2e}, energy balance {:.2e}\n",
               p->time(), d.mass, d.peak_pressure, d.mass_error, d.energy_error);
    if (g.max_overlap() > 0)
      fmt::print("gas: the solid volume exceeded a node's volume by up to {:.3e} of it (fragments "
                 "overlapping in penalty contact); it was clamped to the node volume\n",
                 g.max_overlap());
    (void)n;
    return 0;
  } catch (const blast::coupling::Aborted& e) {
    fmt::print(stderr, "gas: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gas: {}\n", e.what());
    if (p) p->abort(fmt::format("gas_solver: {}", e.what()));
    return 1;
  }
}
