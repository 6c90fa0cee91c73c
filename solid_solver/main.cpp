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
//
// main is the participant loop of common/coupling/participant.hpp in named phases:
//   1. attach  2. scene and model  3. initial data  4. interface  5. coupling loop
//   (dt = min(own, maxTimeStepSize); read through the load; step; write; advance; output)
//   6. finalize and report.
// Restart (docs/COUPLING.md, "Restart"): the whole state (model, erosion, sub-stepping,
// output counters; solid_solver/restart/) goes to a state file whenever the coupler asks; a
// resumed run (coupler --restart) loads it in place of the start and drops the later outputs.
// Implicit coupling keeps the same records in memory as the window's checkpoint.
#include "common/coupling/participant.hpp"
#include "common/grid/solid_volume.hpp"
#include "solid_solver/crack_flow.hpp"
#include "solid_solver/output.hpp"
#include "solid_solver/restart/file.hpp"
#include "solid_solver/restart/model.hpp"
#include "solid_solver/schema.hpp"
#include "solid_solver/setup.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using blast::coupling::Participant;
using blast::coupling::ScalarRole;
using json = nlohmann::json;
namespace solid = blast::solid;

json read_scene(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the resolved scene " + file);
  return json::parse(in);
}

using solid::fem::kCheckEvery;

/// Equal sub-steps no longer than `bound` that land on the end of what is left (`left`).
double sub_step(double left, double bound) {
  return left / std::ceil(left / bound * (1 - 1e-12));
}

/// The solid's own sub-stepping across the windows.
struct Stepping {
  std::uint64_t steps = 0;                   ///< sub-steps taken since the start
  std::uint64_t window = ~std::uint64_t{0};  ///< the window dt_own was cut for
  double dt_own = 0;                         ///< s, the equal sub-step of that window
  bool searching = false;                    ///< contact searched at the last bound check
  std::int64_t in_window = 0;                ///< sub-steps taken in this window
  double dt0 = 0;                            ///< s, the first window's step (drop messages)
  int drop_reported = 0;                     ///< the step fell below dt0 / 10^this (logged)
  /// The all-faces gas load, which follows the live boundary once triangles erode; nullptr:
  /// another load, which keeps its edges.
  solid::loads::EdgeLoad* all_faces = nullptr;
  std::uint64_t wetted_for = 0;  ///< mesh_version + eroded count the load's edges were made for
  /// The load on the rock (nullptr: none), read at the window end by the step bound.
  solid::loads::EdgeLoad* load = nullptr;
  /// window_bound's workspace, kept between its calls (not state): the window end's load.
  std::vector<double> dfx = {}, dfy = {};
};

/// The field outputs: solid.h5 and the fragment files beside it.
struct Outputs {
  solid::Output fields;
  solid::FragmentOutput pieces;
  void write(const solid::fem::Solid& rock, double time) {
    fields.write(rock, time);
    pieces.write(rock, time);
  }
};

/// The restart records of the sub-stepping (all_faces and load are the load's, not state).
void save(solid::restart::Writer& w, const Stepping& s) {
  w.scalar<std::uint64_t>("main.steps", s.steps);
  w.scalar<std::uint64_t>("main.window", s.window);
  w.scalar("main.dt_own", s.dt_own);
  w.flag("main.searching", s.searching);
  w.scalar<std::int64_t>("main.in_window", s.in_window);
  w.scalar("main.dt0", s.dt0);
  w.scalar<std::int32_t>("main.drop_reported", s.drop_reported);
  w.scalar<std::uint64_t>("main.wetted_for", s.wetted_for);
}

void load(solid::restart::Reader& r, Stepping& s) {
  s.steps = r.scalar<std::uint64_t>("main.steps");
  s.window = r.scalar<std::uint64_t>("main.window");
  s.dt_own = r.finite("main.dt_own");
  s.searching = r.flag("main.searching");
  s.in_window = r.scalar<std::int64_t>("main.in_window");
  s.dt0 = r.finite("main.dt0");
  s.drop_reported = r.scalar<std::int32_t>("main.drop_reported");
  s.wetted_for = r.scalar<std::uint64_t>("main.wetted_for");
}

/// What the loop carries beside the model.
struct Loop {
  Outputs out;
  Stepping stepping;
  solid::fem::Erosion erosion;
  double e0;  ///< J, kinetic + strain + contact energy at the start
  /// The last restart state's bytes, whose memory the next one reuses (not state).
  std::string restart_bytes;
};

/// The records of the state that a window changes: the model, the erosion, the sub-stepping
/// (the in-memory checkpoint of implicit coupling; the restart state adds e0 and the outputs).
void save_window_state(solid::restart::Writer& w, const solid::Model& model, const Loop& loop) {
  solid::restart::save(w, model);
  loop.erosion.save(w);
  save(w, loop.stepping);
}

void load_window_state(solid::restart::Reader& r, solid::Model& model, solid::fem::Erosion& erosion,
                       Stepping& stepping) {
  solid::restart::load(r, model);
  erosion.load(r, *model.solid);
  load(r, stepping);
}

/// What the published scalars are taken from at a window end.
struct WindowEnd {
  const solid::Model& model;
  const solid::fem::Diagnostics& d;
  double e0;  ///< J, kinetic + strain + contact energy at the start
  double dt;  ///< s, the window's last sub-step
  std::uint64_t steps;
  std::size_t eroded;  ///< triangles eroded so far (solid_solver/fem/erosion.hpp)
  solid::FragmentOutput& pieces;
  /// A count of the fracture model; 0 without one.
  template <class Get>
  double fracture_count(Get get) const {
    const solid::fracture::Fracture* f = model.fracture();
    return f != nullptr ? static_cast<double>(get(*f)) : 0.0;
  }
};

/// One per-window scalar: histories.csv column solid.<name>, its role in the coupler's
/// summary, and its value.
struct PublishedScalar {
  const char* name;
  ScalarRole role;
  double (*value)(const WindowEnd&);
  double target = 0.0;  ///< BalanceError: the summary's target of its largest |.| (0: none)
};

using Fracture = solid::fracture::Fracture;
using Window = const WindowEnd&;
/// The solid's scalars, in the order of the histories.csv columns.
constexpr PublishedScalar kScalars[] = {
    // The whole-step (1/2) v M v leads the works booked so far by the half kick of the last
    // step's end forces, (1/2) sum m (dt/2)^2 a^2: 10x the external work in the window a
    // pressure front reaches a soft rock (issue 14). The budget takes the mid-step one, which
    // those works have paid for (docs/STRESS.md).
    {"kinetic_energy", ScalarRole::Diagnostic, [](Window w) { return w.d.kinetic; }},
    {"strain_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.strain; }},
    {"external_work", ScalarRole::InterfaceWorkReceived,
     [](Window w) { return w.d.external_work; }},
    {"damping_work", ScalarRole::EnergyOut, [](Window w) { return w.d.damping_work; }},
    {"energy_residual", ScalarRole::Diagnostic,
     [](Window w) { return solid::fem::energy_residual(w.d, w.e0); }},
    {"momentum_x", ScalarRole::Diagnostic, [](Window w) { return w.d.momentum_x; }},
    {"momentum_y", ScalarRole::Diagnostic, [](Window w) { return w.d.momentum_y; }},
    {"time_step", ScalarRole::Diagnostic, [](Window w) { return w.dt; }},
    {"total_steps", ScalarRole::Diagnostic, [](Window w) { return static_cast<double>(w.steps); }},
    {"dissipated_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.dissipated; }},
    {"cracked_elements", ScalarRole::Diagnostic,
     [](Window w) {
       return w.fracture_count([](const Fracture& f) { return f.cracks().cracked_count; });
     }},
    {"split_nodes", ScalarRole::Diagnostic,
     [](Window w) { return w.fracture_count([](const Fracture& f) { return f.split_nodes(); }); }},
    {"crack_edges", ScalarRole::Diagnostic,
     [](Window w) { return w.fracture_count([](const Fracture& f) { return f.crack_faces(); }); }},
    {"wetted_edges", ScalarRole::Diagnostic,
     [](Window w) {
       const Fracture* f = w.model.fracture();
       return static_cast<double>(f != nullptr ? f->wetted().size() : w.model.wetted.size());
     }},
    // Target 1e-2: the solid's own balance bound of docs/STRESS.md.
    {"energy_balance_error", ScalarRole::BalanceError,
     [](Window w) { return solid::fem::energy_balance_error(w.d, w.e0); }, 1e-2},
    {"mean_velocity_x", ScalarRole::Diagnostic, [](Window w) { return w.d.momentum_x / w.d.mass; }},
    {"mean_velocity_y", ScalarRole::Diagnostic, [](Window w) { return w.d.momentum_y / w.d.mass; }},
    {"max_speed", ScalarRole::Diagnostic, [](Window w) { return w.d.max_speed; }},
    {"contact_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.contact; }},
    {"friction_work", ScalarRole::EnergyOut, [](Window w) { return w.d.friction_work; }},
    {"contact_pairs", ScalarRole::Diagnostic,
     [](Window w) { return static_cast<double>(w.d.contact_pairs); }},
    {"fragments", ScalarRole::Diagnostic,
     [](Window w) { return static_cast<double>(w.pieces.count(*w.model.solid)); }},
    {"eroded_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.eroded; }},
    {"kinetic_energy_midstep", ScalarRole::EnergyOut,
     [](Window w) { return w.d.kinetic_midstep; }},
    {"eroded_elements", ScalarRole::Diagnostic,
     [](Window w) { return static_cast<double>(w.eroded); }},
    // What the changes of step length took from kinetic_energy_midstep (docs/STRESS.md, "A step
    // of another length"): the budget holds it beside the mid-step kinetic energy.
    {"step_change_energy", ScalarRole::EnergyOut, [](Window w) { return w.d.step_change; }},
};

// --- 2. the scene and the model ------------------------------------------------------------

/// The load on the wetted edges, given to the Solid: the gas pressure (gauge: the ambient is
/// in equilibrium on the boundary), or the prescribed one of a solid-only scene. The gas
/// load reads through `participant`, which main keeps until after the model is gone.
/// Returns it (nullptr: none).
solid::loads::EdgeLoad* attach_load(solid::Model& model, Participant& participant, bool coupled) {
  std::unique_ptr<solid::loads::EdgeLoad> load;
  if (coupled) {
    load = std::make_unique<solid::loads::GridPressureLoad>(
        model.wetted, participant.grid(),
        [&participant](double t, std::span<double> out) {
          const double len = participant.windowEnd() - participant.windowStart();
          participant.readDataAt("pressure", std::clamp(t - participant.windowStart(), 0.0, len),
                                 out);
        },
        model.ambient);
    if (model.prescribed.peak > 0)
      fmt::print("solid: solid.prescribed_pressure is ignored: the gas gives the pressure\n");
  } else if (model.prescribed.peak > 0) {
    load = std::make_unique<solid::loads::UniformPressureLoad>(model.wetted, model.prescribed);
  }
  solid::loads::EdgeLoad* kept = load.get();
  solid::attach_load(model, std::move(load));
  return kept;
}

/// The model's lines of the log: fracture, contact, then mesh and load.
void report_model(const solid::Model& model, const json& cfg, bool coupled) {
  const solid::fem::Solid& rock = *model.solid;
  if (const Fracture* fracture = model.fracture()) {
    const solid::fracture::Params& fp = fracture->params();
    if (!fracture->size_warning().empty())
      fmt::print("solid: warning: {}\n", fracture->size_warning());
    fmt::print("solid: Rankine crack band, f_t = {:.4g} Pa, G_f = {:.4g} N/m, w_c = {:.4g} m\n",
               fp.tensile_strength, fp.fracture_energy,
               2 * fp.fracture_energy / fp.tensile_strength);
  }
  if (const solid::contact::Contact* contact = model.contact())
    fmt::print(
        "solid: contact, penalty {:.4g} Pa, friction {:.3g}, {}; dt with contact = {:.3e} s\n",
        contact->parameters().penalty, contact->parameters().friction,
        rock.contact_searching() ? "searching from the start (pieces or walls)"
                                 : "switched on at the first split",
        solid::contact::stable_time_step(rock.cfl_time_step(), model.young,
                                         contact->parameters().penalty));
  fmt::print("solid: {} nodes, {} triangles, {} wetted edges, dt_cfl = {:.3e} s, {}\n",
             rock.nodes(), rock.triangles(), model.wetted.size(), rock.cfl_time_step(),
             !coupled ? "solid-only"
             : cfg.at("gas_load").get<std::string>() == "all_faces"
                 ? "gas pressure (minus the ambient) on every boundary edge and crack face"
                 : "gas pressure (minus the ambient) on the wetted edges");
}

// --- 4. the interface ----------------------------------------------------------------------

blast::coupling::Interface interface(bool coupled) {
  blast::coupling::Interface iface{{"solid_volume"}, {}, {}, {"solid.h5"}};
  iface.restart = true;  // writes restart states and resumes from them (solid_solver/restart/)
  for (const PublishedScalar& scalar : kScalars)
    iface.scalars.emplace_back(scalar.name, scalar.role, scalar.target);
  if (coupled) iface.reads.emplace_back("pressure");
  return iface;
}

// --- 5. the coupling loop ------------------------------------------------------------------

/// The bound of the rest of the window: the solid's critical step, and the motion bound under
/// the load of the window end `t_end` as well as the current one. The gas load ramps linearly
/// to the window end's, so a window that starts at rest with a pressure front arriving in it
/// was one long step (the current accelerations are zero) that ended with the wall's
/// acceleration at the end pressure, and the next window's short steps broke the
/// central-difference kinetic energy of the balance (E / 100: docs/STRESS.md, "The motion
/// bound").
double window_bound(const solid::Model& model, Stepping& stepping, double t_end) {
  const solid::fem::Solid& rock = *model.solid;
  const solid::fem::PhaseScope scope(rock.phases(), solid::fem::Phase::bounds);
  if (stepping.load == nullptr) return model.safety * rock.critical_time_step();
  std::vector<double>& dfx = stepping.dfx;
  std::vector<double>& dfy = stepping.dfy;
  dfx.assign(rock.nodes(), 0.0);
  dfy.assign(rock.nodes(), 0.0);
  stepping.load->add(rock, t_end, dfx, dfy);
  for (std::size_t n = 0; n < dfx.size(); ++n) {
    dfx[n] -= rock.fex[n];  // the end load in place of the current one
    dfy[n] -= rock.fey[n];
  }
  // critical_time_step() and motion_time_step(dfx, dfy) in one pass
  const auto [now, end] = rock.step_bounds(dfx, dfy);
  return model.safety * std::min(now, end);
}

/// dt = min(own, what is left of the window): equal sub-steps that land on the window end.
/// `last`: this sub-step ends the window.
double next_step(const Participant& participant, const solid::Model& model, Stepping& stepping,
                 bool& last) {
  if (participant.windowIndex() != stepping.window) {
    stepping.window = participant.windowIndex();
    stepping.in_window = 0;
    stepping.dt_own = sub_step(participant.windowEnd() - participant.windowStart(),
                               window_bound(model, stepping, participant.windowEnd()));
    if (stepping.dt0 == 0) stepping.dt0 = stepping.dt_own;
  }
  const double left = participant.maxTimeStepSize();
  last = left <= stepping.dt_own * (1 + 1e-9);
  return last ? left : stepping.dt_own;
}

/// Stops the run (solid.max_substeps) when the window has taken its sub-steps, and logs
/// each tenfold drop of the step below the first window's.
void check_collapse(const solid::Model& model, Stepping& stepping,
                    const solid::fem::Erosion& erosion, double t) {
  if (++stepping.in_window > model.erosion.max_substeps)
    throw std::runtime_error(fmt::format(
        "solid.max_substeps = {}: the solid has taken that many sub-steps in the window ending "
        "at t = {:.6e} s with dt = {:.3e} s (the first window's was {:.3e} s; triangle {} is "
        "the smallest, at {:.3g} of the initial altitude); raise solid.max_substeps, or let "
        "collapsing triangles erode (solid.erosion.model = \"time_step\", a larger "
        "solid.erosion.time_step_ratio)",
        model.erosion.max_substeps, t, stepping.dt_own, stepping.dt0, erosion.weakest().triangle,
        erosion.weakest().ratio));
  if (stepping.dt_own * std::pow(10.0, stepping.drop_reported + 1) > stepping.dt0) return;
  ++stepping.drop_reported;
  fmt::print("solid: the step fell to {:.3e} s, below 1/{:g} of the first window's {:.3e} s, "
             "at t = {:.6e} s (triangle {} at {:.3g} of the initial altitude; "
             "solid.erosion.time_step_ratio = {})\n",
             stepping.dt_own, std::pow(10.0, stepping.drop_reported), stepping.dt0, t,
             erosion.weakest().triangle, erosion.weakest().ratio,
             model.erosion.time_step_ratio);
  std::fflush(stdout);
}

/// With triangles eroded, the all-faces gas load acts on the boundary of those left (the
/// conjugate of the mapping, which leaves the eroded out), again after each split pass.
void rewet(solid::fem::Solid& rock, Stepping& stepping, const solid::fem::Erosion& erosion,
           double t) {
  const std::uint64_t version = rock.mesh_version() + erosion.count();
  if (stepping.all_faces == nullptr || erosion.count() == 0 || version == stepping.wetted_for)
    return;
  stepping.wetted_for = version;
  solid::loads::WettedEdges edges;
  solid::fem::live_boundary(rock, edges.a, edges.b);
  stepping.all_faces->set_edges(std::move(edges));
  rock.refresh_boundary_forces(t);
}

/// One sub-step to t_new (the load reads the pressure at t_new), then the split pass, then
/// the erosion and bound check for the rest of the window (`left` after this sub-step).
void step(solid::Model& model, Stepping& stepping, solid::fem::Erosion& erosion, double dt,
          double t_new, bool last, double left, double t_end) {
  solid::fem::Solid& rock = *model.solid;
  rock.step(dt, t_new, last);
  ++stepping.steps;
  const bool check = stepping.steps % kCheckEvery == 0;
  // Collapsed triangles erode (or stop the run) before they bound the step or split.
  if (check || last) {
    const solid::fem::PhaseScope scope(rock.phases(), solid::fem::Phase::erosion);
    erosion.apply(rock, t_new, stepping.steps);
  }
  // Crack insertion once per step, after the step whose force loop queued the triangles
  // (forces re-evaluated at t_new when nodes split).
  if (Fracture* fracture = model.fracture()) {
    const solid::fem::PhaseScope scope(rock.phases(), solid::fem::Phase::split);
    fracture->split(t_new);
  }
  rewet(rock, stepping, erosion, t_new);
  if (!last && (rock.contact_searching() != stepping.searching || check)) {
    // Contact switched on, or elements deformed: the rest of the window in steps that
    // honour the bound of the current state (never longer than it).
    stepping.searching = rock.contact_searching();
    const double bound = window_bound(model, stepping, t_end);
    if (stepping.dt_own > bound) stepping.dt_own = sub_step(left, bound);
  }
  check_collapse(model, stepping, erosion, t_new);
}

/// At the window end: the solid volume and the scalars. False (after abort) when the state
/// is not finite.
bool write_window_end(Participant& participant, const solid::Model& model,
                      blast::grid::SolidVolumeMap& mapping, Outputs& out, double e0, double dt,
                      std::uint64_t steps, solid::fem::Erosion& erosion) {
  const solid::fem::Solid& rock = *model.solid;
  const solid::fem::PhaseScope scope(rock.phases(), solid::fem::Phase::window_end);
  const solid::fem::Diagnostics d = rock.diagnostics();
  if (!rock.finite() || !std::isfinite(d.kinetic) || !std::isfinite(d.strain)) {
    const std::string msg = fmt::format(
        "solid: the state is not finite at t = {:.6e} s (dt = {:.3e} s): an element "
        "inverted or the step is unstable; try a smaller solid.time_step_safety",
        participant.time() + dt, dt);
    participant.abort(msg);
    fmt::print(stderr, "{}\n", msg);
    return false;
  }
  // The eroded triangles hold no rock: the gas sees the space they leave.
  mapping.compute(rock.x, rock.y, erosion.remaining(rock), participant.writeData("solid_volume"));
  solid::write_crack_flow(rock, participant);  // solid.crack_flow: docs/CRACK-FLOW.md §1
  const WindowEnd window{model, d, e0, dt, steps, erosion.count(), out.pieces};
  for (const PublishedScalar& scalar : kScalars)
    participant.writeScalar(scalar.name, scalar.value(window));
  return true;
}

/// One pass of the loop: dt; read (through the load) and step; write; advance; output.
bool couple_one_step(Participant& participant, solid::Model& model,
                     blast::grid::SolidVolumeMap& mapping, Outputs& out, Stepping& stepping,
                     solid::fem::Erosion& erosion, double e0) {
  bool last = false;
  const double dt = next_step(participant, model, stepping, last);
  step(model, stepping, erosion, dt, participant.time() + dt, last,
       participant.maxTimeStepSize() - dt, participant.windowEnd());
  if (last &&
      !write_window_end(participant, model, mapping, out, e0, dt, stepping.steps, erosion))
    return false;
  {
    const solid::fem::PhaseScope scope(model.solid->phases(), solid::fem::Phase::coupling);
    participant.advance(dt);
  }
  if (participant.requiresOutput()) {
    const solid::fem::PhaseScope scope(model.solid->phases(), solid::fem::Phase::output);
    out.write(*model.solid, participant.time());
  }
  return true;
}

/// With BLAST_SOLID_PHASES set: the run's wall seconds per phase (fem::PhaseTimes) and per
/// step, at the thread count it ran with (docs/SOLID.md, "Threads"; scripts/bench_default.py
/// reads these lines).
void print_phases(const solid::fem::Solid& rock, std::uint64_t steps) {
  if (std::getenv("BLAST_SOLID_PHASES") == nullptr) return;
  solid::fem::PhaseTimes& t = rock.phases();
  t.leave(solid::fem::Phase::other);  // books the time up to now
  fmt::print("solid: phases at {} threads, {} steps, {} triangles (s, ms per step, entries):\n",
             solid::fem::PhaseTimes::threads(), steps, rock.triangles());
  fmt::print("solid: steps with the contact beside the forces: {}\n", rock.steps_beside_contact());
  if (const solid::contact::Contact* c = rock.contact(); c != nullptr)
    fmt::print("solid: contact list builds {}, updates after split passes {}\n",
               c->statistics().rebuilds, c->statistics().updates);
  for (std::size_t k = 0; k < solid::fem::PhaseTimes::kCount; ++k) {
    const auto p = static_cast<solid::fem::Phase>(k);
    const double per_step = t.seconds(p) / static_cast<double>(std::max<std::uint64_t>(steps, 1));
    fmt::print("solid: phase {:<10} {:9.3f} s {:8.4f} ms {:9d}\n", solid::fem::PhaseTimes::name(p),
               t.seconds(p), 1e3 * per_step, t.calls(p));
  }
}

// --- the start: fresh or resumed, and the restart states ---------------------------------

/// A fresh run: forces and output at the start (cycle 0).
std::unique_ptr<Loop> start_fresh(const Participant& participant, solid::Model& model,
                                  const std::filesystem::path& folder, Stepping stepping) {
  solid::fem::Solid& rock = *model.solid;
  rock.compute_forces(participant.time(), true);
  const solid::fem::Diagnostics at_start = rock.diagnostics();
  stepping.searching = rock.contact_searching();
  auto loop = std::unique_ptr<Loop>(
      new Loop{Outputs{solid::Output(folder / "solid.h5"), solid::FragmentOutput(folder)},
               stepping, solid::fem::Erosion(rock, model.erosion),
               at_start.kinetic + at_start.strain + at_start.contact, std::string{}});
  loop->out.write(rock, participant.time());
  return loop;
}

/// A resumed run (coupler --restart): the whole state from participant.restartPath(); the
/// outputs of later times dropped from solid.h5 and the fragment files.
std::unique_ptr<Loop> resume(const Participant& participant, solid::Model& model,
                             const std::filesystem::path& folder, Stepping stepping) {
  solid::restart::Header h;
  const std::filesystem::path file = participant.restartPath();
  solid::restart::Reader r = solid::restart::read_file(file, participant.sceneHash(), h);
  if (h.time != participant.time())
    throw solid::restart::Error(fmt::format(
        "{}: header: the state is at t = {:.17g} s, the resumed run at t = {:.17g} s: not the "
        "state of this restart set",
        file.string(), h.time, participant.time()));
  solid::fem::Erosion erosion(*model.solid, model.erosion);
  load_window_state(r, model, erosion, stepping);
  const double e0 = r.finite("main.e0");
  auto loop = std::unique_ptr<Loop>(new Loop{
      Outputs{solid::Output(folder / "solid.h5", r), solid::FragmentOutput(folder, r)},
      stepping, std::move(erosion), e0, std::string{}});
  r.finish();
  fmt::print("solid: resumed from {} at t = {:.6e} s ({} nodes, {} steps taken)\n",
             file.string(), h.time, model.solid->nodes(), loop->stepping.steps);
  return loop;
}

/// The restart state at participant.time(), whole, to participant.restartPath().
void write_restart(Participant& participant, const solid::Model& model, Loop& loop) {
  solid::restart::Writer w(std::move(loop.restart_bytes));
  save_window_state(w, model, loop);
  w.scalar("main.e0", loop.e0);
  loop.out.fields.save(w);
  loop.out.pieces.save(w);
  solid::restart::write_file(
      participant.restartPath(),
      {participant.sceneHash(), participant.time(), model.solid->nodes(),
       model.solid->triangles()},
      w);
  loop.restart_bytes = std::move(w).release();
  participant.restartWritten();
}

/// Implicit coupling (common/coupling/participant.hpp, "Checkpoints"): the state at the
/// window start, in memory, in the records of the restart state, written over the last
/// checkpoint (its memory reused: no 10 MB allocation, zero fill and copy per window).
void save_checkpoint(const solid::Model& model, const Loop& loop, std::string& checkpoint) {
  solid::restart::Writer w(std::move(checkpoint));
  save_window_state(w, model, loop);
  checkpoint = std::move(w).release();
}

void restore_checkpoint(const std::string& bytes, solid::Model& model, Loop& loop) {
  solid::restart::Reader r("the window's checkpoint", bytes, 0, bytes.size());
  load_window_state(r, model, loop.erosion, loop.stepping);
  r.finish();
}

/// At the top of a window: the restart state when the coupler asks for one, the window's
/// checkpoint in implicit coupling (phase restart).
void keep_state(Participant& participant, const solid::Model& model, Loop& loop,
                std::string& checkpoint) {
  const bool restart = participant.requiresWritingRestart();
  const bool window = participant.requiresWritingCheckpoint();
  if (!restart && !window) return;
  const solid::fem::PhaseScope scope(model.solid->phases(), solid::fem::Phase::restart);
  if (restart) write_restart(participant, model, loop);
  if (window) save_checkpoint(model, loop, checkpoint);
}

}  // namespace

int main(int argc, char** argv) {
  if (blast::config::describe_if_asked(argc, argv, blast::solid::description))
    return 0;  // --describe: the model's keys
  std::optional<Participant> attached;
  try {
    // 1. Attach to the run; learn whether a gas takes part.
    Participant& participant = attached.emplace(argc, argv);
    const bool coupled = participant.hasData("pressure");
    // 2. The scene and the model: mesh, material, boundary conditions, initial velocity,
    //    fracture and contact (setup.hpp), and the load on the wetted edges.
    const json scene = read_scene(participant.sceneFile());
    const json& cfg = scene.at("solid");
    // Start-up progress (common/coupling/participant.hpp, "Liveness"): each report restarts the coupler's
    // coupling.startup_timeout; meshing a large geometry needs a larger one.
    participant.startupProgress("meshing and reordering");
    solid::Model model = solid::build_model(cfg, participant.grid().thickness, coupled);
    participant.startupProgress("checking the mesh against the grid");
    if (coupled) solid::check_overlaps_grid(*model.solid, participant.grid());
    participant.startupProgress("load set-up");
    solid::loads::EdgeLoad* load = attach_load(model, participant, coupled);
    report_model(model, cfg, coupled);
    solid::fem::Solid& rock = *model.solid;
    // 3. Initial data: the solid volume per G-node at the start.
    participant.startupProgress("mapping set-up");
    blast::grid::SolidVolumeMap mapping(participant.grid());
    mapping.compute(rock.x, rock.y, rock.mesh().tri, participant.writeData("solid_volume"));
    participant.startupProgress("initial data done");
    // 4. Declare fields, scalars and field files; wait for the first window.
    participant.initialize(solid::with_crack_flow(interface(coupled), cfg));
    // 5. Forces and output at the start (cycle 0), or the state of a resumed run; then the
    //    coupling loop, which writes a restart state whenever the coupler asks.
    const std::filesystem::path folder =
        std::filesystem::path(participant.sceneFile()).parent_path();
    const bool all_faces = coupled && cfg.at("gas_load").get<std::string>() == "all_faces";
    const Stepping stepping{.all_faces = all_faces ? load : nullptr, .load = load};
    const std::unique_ptr<Loop> loop =
        participant.isRestart() ? resume(participant, model, folder, stepping)
                                : start_fresh(participant, model, folder, stepping);
    std::string checkpoint;  // implicit coupling: the state at the window start
    rock.phases().leave(solid::fem::Phase::other);  // the set-up ends here
    while (participant.isCouplingOngoing()) {
      keep_state(participant, model, *loop, checkpoint);
      if (!couple_one_step(participant, model, mapping, loop->out, loop->stepping,
                           loop->erosion, loop->e0))
        return 1;
      if (participant.requiresReadingCheckpoint()) {
        const solid::fem::PhaseScope scope(rock.phases(), solid::fem::Phase::restart);
        restore_checkpoint(checkpoint, model, *loop);
      }
    }
    // 6. Done: the fragments at the end (fragments.json) and their summary.
    const std::string summary = loop->out.pieces.finish(rock, participant.time());
    participant.finalize();
    fmt::print("solid: finished after {} steps, {} outputs, {} triangles eroded\n",
               loop->stepping.steps, loop->out.fields.cycles(), loop->erosion.count());
    fmt::print("solid: fragments: {}\n", summary);
    print_phases(rock, loop->stepping.steps);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "solid: {}\n", e.what());
    if (attached) attached->abort(e.what());
    return 1;
  }
}
