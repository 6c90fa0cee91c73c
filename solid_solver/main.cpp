// solid_solver — the deformable rock of blastsim: explicit large-deformation triangles (total
// Lagrangian, lumped mass, central differences), a participant of the coupled run
// (docs/DESIGN.md §6). It reads the gas pressure per G-node and writes the solid volume per
// G-node (eq. 28, exact clipping, common/grid).
//
// Sample runs (the coupler starts this program; it is not run by hand):
//   build/dev/bin/coupler configs/examples/solid-only-pressurised-hole.json
//   build/dev/bin/coupler configs/verification/solid-lame-dynamic.json
//
// Description: each coupling window is cut into equal sub-steps no longer than the CFL
// bound times solid.time_step_safety, so the last one lands on the window end. The wetted
// edges carry the gas pressure, linear in time inside the window (serial-explicit gives the
// solid the gas's window-end values), or the prescribed pressure of a solid-only scene.
// With solid.fracture.model = rankine the force loop carries the crack band and every step
// ends with one split pass (docs/FRACTURE.md); the wetted edges grow with the crack faces.
// Contact (solid.contact, docs/FDEM.md) is inside fem::Solid: it switches on at the first
// split (or at once for a mesh in pieces or with walls), and the step is recomputed then.
// Fragment outputs (fragments.csv, passing.csv, fragments.json) go beside solid.h5.
#include "common/coupling/participant.hpp"
#include "common/grid/solid_volume.hpp"
#include "solid_solver/output.hpp"
#include "solid_solver/setup.hpp"
#include "solid_solver/schema.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

namespace {

using blast::coupling::Participant;
using json = nlohmann::json;

json read_scene(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the resolved scene " + file);
  return json::parse(in);
}

const std::vector<std::string> kScalars = {
    "kinetic_energy",  "strain_energy",     "external_work",        "damping_work",
    "energy_residual", "momentum_x",        "momentum_y",           "time_step",
    "total_steps",     "dissipated_energy", "cracked_elements",     "split_nodes",
    "crack_edges",     "wetted_edges",      "energy_balance_error", "mean_velocity_x",
    "mean_velocity_y", "max_speed",         "contact_energy",       "friction_work",
    "contact_pairs",   "fragments"};

/// Steps between checks of the stable step inside a window (elements deform).
constexpr std::uint64_t kCheckEvery = 8;

/// Equal sub-steps no longer than `bound` that land on the end of what is left (`left`).
double sub_step(double left, double bound) {
  return left / std::ceil(left / bound * (1 - 1e-12));
}

}  // namespace

int main(int argc, char** argv) {
  if (blast::solid::describe_if_asked(argc, argv)) return 0;  // --describe: the model's keys
  std::optional<Participant> p;
  try {
    // 1. Attach to the run; learn the grid and whether a gas takes part.
    p.emplace(argc, argv);
    const json scene = read_scene(p->sceneFile());
    const json& cfg = scene.at("solid");
    const blast::grid::Grid g = p->grid();
    const bool coupled = p->hasData("pressure");

    // 2. The model: mesh (Gmsh), material, boundary conditions, initial velocity.
    blast::solid::Model model = blast::solid::build_model(cfg, g.thickness, coupled);
    blast::solid::fem::Solid& s = *model.solid;

    // 3. Loads on the wetted edges: the gas pressure, or the prescribed one.
    std::unique_ptr<blast::solid::loads::EdgeLoad> load;
    if (coupled) {
      load = std::make_unique<blast::solid::loads::GridPressureLoad>(
          model.wetted, g,
          [&p](double t, std::span<double> out) {
            const double len = p->windowEnd() - p->windowStart();
            p->readDataAt("pressure", std::clamp(t - p->windowStart(), 0.0, len), out);
          },
          model.ambient);  // gauge pressure: the ambient is in equilibrium on the boundary
      if (model.prescribed.peak > 0)
        fmt::print("solid: solid.prescribed_pressure is ignored: the gas gives the pressure\n");
    } else if (model.prescribed.peak > 0) {
      load = std::make_unique<blast::solid::loads::UniformPressureLoad>(model.wetted,
                                                                        model.prescribed);
    }
    s.set_load(load.get());
    blast::solid::fracture::Fracture* fracture = model.fracture.get();
    if (fracture != nullptr) {  // crack faces joined to a wetted edge join the load's edges
      fracture->set_load(load.get());
      if (!fracture->size_warning().empty())
        fmt::print("solid: warning: {}\n", fracture->size_warning());
      fmt::print("solid: Rankine crack band, f_t = {:.4g} Pa, G_f = {:.4g} N/m, w_c = {:.4g} m\n",
                 fracture->params().tensile_strength, fracture->params().fracture_energy,
                 2 * fracture->params().fracture_energy / fracture->params().tensile_strength);
    }
    if (s.contact() != nullptr)
      fmt::print(
          "solid: contact, penalty {:.4g} Pa, friction {:.3g}, {}; dt with contact = {:.3e} s\n",
          s.contact()->parameters().penalty, s.contact()->parameters().friction,
          s.contact_searching() ? "searching from the start (pieces or walls)"
                                : "switched on at the first split",
          blast::solid::contact::stable_time_step(s.cfl_time_step(), model.young,
                                                  s.contact()->parameters().penalty));
    fmt::print("solid: {} nodes, {} triangles, {} wetted edges, dt_cfl = {:.3e} s, {}\n", s.nodes(),
               s.triangles(), model.wetted.size(), s.cfl_time_step(),
               !coupled ? "solid-only"
               : cfg.at("gas_load").get<std::string>() == "all_faces"
                   ? "gas pressure (minus the ambient) on every boundary edge and crack face"
                   : "gas pressure (minus the ambient) on the wetted edges");

    // 4. Initial data: the solid volume per G-node at the start.
    blast::grid::SolidVolumeMap mapping(g);
    mapping.compute(s.x, s.y, s.mesh().tri, p->writeData("solid_volume"));

    // 5. Declare fields and scalars; wait for the first window.
    using blast::coupling::ScalarRole;
    blast::coupling::Interface iface{{"solid_volume"}, {}, {}, {"solid.h5"}};
    for (const std::string& name : kScalars) {
      ScalarRole role = ScalarRole::Diagnostic;
      if (name == "external_work") role = ScalarRole::InterfaceWorkReceived;
      if (name == "energy_balance_error") role = ScalarRole::BalanceError;
      for (const char* term : {"kinetic_energy", "strain_energy", "contact_energy",
                               "dissipated_energy", "damping_work", "friction_work"})
        if (name == term) role = ScalarRole::EnergyOut;
      iface.scalars.emplace_back(name, role);
    }
    if (coupled) iface.reads.push_back("pressure");
    p->initialize(iface);

    // 6. Forces and output at the start (cycle 0).
    const std::filesystem::path folder = std::filesystem::path(p->sceneFile()).parent_path();
    blast::solid::Output output(folder / "solid.h5");
    blast::solid::FragmentOutput pieces(folder);
    s.compute_forces(p->time(), true);
    const double e0 = s.diagnostics().kinetic + s.diagnostics().strain + s.diagnostics().contact;
    output.write(s, p->time());
    pieces.write(s, p->time());

    // 7. The coupling loop: dt = min(own, what is left of the window); read; step; write;
    //    advance; output when the window just completed ends at an output time.
    std::uint64_t steps = 0, window = ~std::uint64_t{0};
    double dt_own = 0;
    bool searching = s.contact_searching();
    while (p->isCouplingOngoing()) {
      if (p->windowIndex() != window) {  // equal sub-steps that land on the window end
        window = p->windowIndex();
        dt_own = sub_step(p->windowEnd() - p->windowStart(), model.safety * s.critical_time_step());
      }
      const double left = p->maxTimeStepSize();
      const bool last = left <= dt_own * (1 + 1e-9);
      const double dt = last ? left : dt_own;
      s.step(dt, p->time() + dt, last);  // reads the pressure at time + dt through the load
      // Crack insertion once per step, after the step whose force loop queued the triangles
      // (forces re-evaluated at time + dt when nodes split).
      if (fracture != nullptr) fracture->split(p->time() + dt);
      ++steps;
      if (!last && (s.contact_searching() != searching || steps % kCheckEvery == 0)) {
        // Contact switched on, or elements deformed: the rest of the window in steps that
        // honour the bound of the current state (never longer than it).
        searching = s.contact_searching();
        const double bound = model.safety * s.critical_time_step();
        if (dt_own > bound) dt_own = sub_step(p->maxTimeStepSize() - dt, bound);
      }
      if (last) {
        const blast::solid::fem::Diagnostics d = s.diagnostics();
        const double residual = blast::solid::fem::energy_residual(d, e0);
        if (!s.finite() || !std::isfinite(d.kinetic) || !std::isfinite(d.strain)) {
          const std::string msg = fmt::format(
              "solid: the state is not finite at t = {:.6e} s (dt = {:.3e} s): an element "
              "inverted or the step is unstable; try a smaller solid.time_step_safety",
              p->time() + dt, dt);
          p->abort(msg);
          fmt::print(stderr, "{}\n", msg);
          return 1;
        }
        mapping.compute(s.x, s.y, s.mesh().tri, p->writeData("solid_volume"));
        const auto count = [&](auto f) {
          return fracture != nullptr ? static_cast<double>(f()) : 0.0;
        };
        const double values[] = {d.kinetic,
                                 d.strain,
                                 d.external_work,
                                 d.damping_work,
                                 residual,
                                 d.momentum_x,
                                 d.momentum_y,
                                 dt,
                                 static_cast<double>(steps),
                                 d.dissipated,
                                 count([&] { return fracture->cracks().cracked_count; }),
                                 count([&] { return fracture->split_nodes(); }),
                                 count([&] { return fracture->crack_faces(); }),
                                 static_cast<double>(fracture != nullptr ? fracture->wetted().size()
                                                                         : model.wetted.size()),
                                 blast::solid::fem::energy_balance_error(d, e0),
                                 d.momentum_x / d.mass,
                                 d.momentum_y / d.mass,
                                 d.max_speed,
                                 d.contact,
                                 d.friction_work,
                                 static_cast<double>(d.contact_pairs),
                                 static_cast<double>(pieces.count(s))};
        for (std::size_t k = 0; k < kScalars.size(); ++k) p->writeScalar(kScalars[k], values[k]);
      }
      p->advance(dt);
      if (p->requiresOutput()) {
        output.write(s, p->time());
        pieces.write(s, p->time());
      }
    }

    // 8. Done: the fragments at the end (fragments.json) and their summary.
    const std::string summary = pieces.finish(s, p->time());
    p->finalize();
    fmt::print("solid: finished after {} steps, {} outputs\n", steps, output.cycles());
    fmt::print("solid: fragments: {}\n", summary);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "solid: {}\n", e.what());
    if (p) p->abort(e.what());
    return 1;
  }
}
