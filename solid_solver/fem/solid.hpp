// blast::solid::fem — the deformable rock: total-Lagrangian triangles with lumped mass,
// advanced by central differences (docs/DESIGN.md §6).
//
// State as structure of arrays, one contiguous array per component, sized from the mesh
// (node splitting will grow them). The integrator is the central-difference scheme in its
// kick–drift–kick form, which gives velocities at whole steps for the energies:
//   v^{n+1/2} = v^n + dt/2 a^n;  x^{n+1} = x^n + dt v^{n+1/2};  a^{n+1} = M⁻¹ f(x^{n+1});
//   v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}
// with the optional mass-proportional damping force -alpha M v taken at the step's end
// velocity (implicitly, so it never destabilises).
//
// Contact (docs/FDEM.md) is internal to the rock: the forces of contact::Contact go into
// (fx, fy) but not into the external work; its energy and the friction it dissipates enter
// the diagnostics. Only the triangles with a free edge take part (the mask follows the
// splits), and a single intact body never searches: add_forces is called only once the mesh
// is in pieces, has split nodes, or walls are given.
//
// Ownership: the Solid owns what is attached to it — its external load (set_load), its
// fracture model (adopt_fracture) and its contact (set_contact) — each moved in as a
// unique_ptr; ~Solid destroys the fracture model first (it refers to the Solid and to the
// load), so no lifetime depends on the order of the members.
#pragma once

#include "solid_solver/fem/triangle_kernel.hpp"
#include "solid_solver/fracture/cracks.hpp"
#include "solid_solver/material/law.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace blast::solid::contact {
class Contact;
}
namespace blast::solid::fracture {
class Fracture;
}
namespace blast::solid::restart {
class Writer;
class Reader;
}

namespace blast::solid::fem {

class Solid;

/// The fraction of its triangles' altitude a node may move in one step (Solid::motion_time_step):
/// 0.1, so that a step deforms a triangle by at most a tenth of its size, as the CFL bound
/// does for a wave; it binds only where nodes move faster than a tenth of the P-wave speed
/// times the safety (the soft rock's hole wall, the crushed zone of a dense charge).
inline constexpr double kMotionFraction = 0.1;

/// Forces applied from outside (pressure on wetted edges, ...), evaluated at time t on the
/// current configuration and added to (fx, fy).
class ExternalLoad {
 public:
  virtual ~ExternalLoad() = default;
  virtual void add(const Solid& s, double t, std::span<double> fx, std::span<double> fy) = 0;
};

/// The phases of the solid's run that PhaseTimes tells apart (docs/SOLID.md, "Threads").
enum class Phase : std::size_t {
  other,       ///< none of the below (the loop's own bookkeeping, the end of the run)
  nodal,       ///< the half kicks and the drift (Solid::step)
  forces,      ///< the internal forces and the crack band (Solid::compute_forces)
  load,        ///< the external load (ExternalLoad::add)
  contact,     ///< the contact forces (contact::Contact::add_forces)
  split,       ///< the split pass (fracture::Fracture::split), less what it re-evaluates
  bounds,      ///< the step bounds (CFL, motion, the window end's load)
  erosion,     ///< the erosion check (fem::Erosion::apply)
  window_end,  ///< diagnostics, the mapping, fragment counts, scalars at a window end
  output,      ///< solid.h5 and the fragment files
  setup,       ///< from the Solid's construction to the coupling loop (forces, cycle 0)
  coupling,    ///< Participant::advance: the hand-over to the coupler and the wait for the gas
  restart,     ///< the restart state (written to disk) and implicit coupling's checkpoints
  count
};

/// Wall seconds per Phase (omp_get_wtime), each second booked to the one phase that is
/// entered last (nested phases are not counted twice), and how often each was entered.
/// Always kept (two clock reads per phase entered); the solid prints the table at the end
/// of a run when BLAST_SOLID_PHASES is set (docs/SOLID.md, "Threads").
class PhaseTimes {
 public:
  static constexpr std::size_t kCount = static_cast<std::size_t>(Phase::count);
  PhaseTimes();
  /// Books the time since the last switch to the current phase and enters p; returns the
  /// phase left (for leave).
  Phase enter(Phase p);
  /// Books the time to the current phase and goes back to `p` (not counted as an entry).
  void leave(Phase p);
  double seconds(Phase p) const { return seconds_[static_cast<std::size_t>(p)]; }
  std::uint64_t calls(Phase p) const { return calls_[static_cast<std::size_t>(p)]; }
  static const char* name(Phase p);
  /// The OpenMP threads a parallel region would use now.
  static int threads();

 private:
  void book();
  /// True on the thread whose time the phases book (enter and leave do nothing on others).
  static bool mine();
  double seconds_[kCount] = {};
  std::uint64_t calls_[kCount] = {};
  Phase current_ = Phase::other;
  double since_ = 0;
};

/// Enters a phase for the scope's lifetime.
class PhaseScope {
 public:
  PhaseScope(PhaseTimes& t, Phase p) : t_(t), left_(t.enter(p)) {}
  ~PhaseScope() { t_.leave(left_); }
  PhaseScope(const PhaseScope&) = delete;
  PhaseScope& operator=(const PhaseScope&) = delete;

 private:
  PhaseTimes& t_;
  Phase left_;
};

/// What the solver reports per window (histories.csv).
struct Diagnostics {
  double kinetic = 0;  ///< J, (1/2) v M v at the whole step
  /// J, (1/2) v^{n-1/2} M v^{n+1/2} = (1/2) Σ m (v² - (dt/2)² a²): the kinetic part of the
  /// energy that central differences conserve exactly for a linear system (Hughes 1987,
  /// §9.1); the whole-step one fluctuates by O((w dt)²) in the highest modes.
  double kinetic_midstep = 0;
  double strain = 0;         ///< J (from the last force evaluation with energy)
  double external_work = 0;  ///< J, accumulated since the start
  double damping_work = 0;   ///< J dissipated by the damping, accumulated
  double dissipated = 0;     ///< J dissipated by fracture (crack band), accumulated
  /// J, strain energy of the eroded triangles and the contact energy of their pairs
  /// (solid_solver/fem/erosion.hpp)
  double eroded = 0;
  /// J, what the steps' changes of length moved kinetic_midstep by, accumulated: the energy
  /// central differences conserve is that of one step length, so a step of another length
  /// continues from the same state with kinetic_midstep lower by (1/8) Σ m a² (dt² - dt_old²),
  /// which no force did (docs/STRESS.md, "A step of another length").
  double step_change = 0;
  /// J, the floor of energy_balance_error's scale: the rock strained uniformly to 1e-6,
  /// (1/2) (lambda + 2 mu) 1e-12 V.
  double energy_floor = 0;
  double momentum_x = 0;     ///< kg m/s
  double momentum_y = 0;
  double mass = 0;            ///< kg, total
  double max_speed = 0;       ///< m/s, the largest nodal speed
  double contact = 0;         ///< J, contact energy (pairs + walls) at the last evaluation
  double friction_work = 0;   ///< J dissipated by contact friction, accumulated (>= 0)
  double wall_impulse_x = 0;  ///< N s, impulse of the rigid walls on the rock, accumulated
  double wall_impulse_y = 0;
  std::size_t contact_pairs = 0;   ///< triangle pairs in contact at the last evaluation
  bool contact_searching = false;  ///< contact forces are being evaluated
};

/// J, the energy budget's residual: kinetic (mid-step) + strain + dissipated + contact +
/// damping work + friction work + eroded + step change - external work - `initial` (the
/// energy at the start).
double energy_residual(const Diagnostics& d, double initial);
/// The residual relative to the energy put in so far, |external work| + |initial|, or to
/// d.energy_floor when that is larger (a microstrain of the whole rock: below it the first
/// windows' figures are round-off over round-off): what histories.csv publishes as
/// energy_balance_error.
double energy_balance_error(const Diagnostics& d, double initial);

class Solid {
 public:
  Solid(mesh::Mesh mesh, material::Law law, double density, double thickness);
  /// Destroys the fracture model first, then the contact and the load.
  ~Solid();
  Solid(const Solid&) = delete;
  Solid& operator=(const Solid&) = delete;
  /// Only before a fracture model is built on it (fracture::Fracture refers to its Solid);
  /// e.g. a Solid returned from a function that made it.
  Solid(Solid&&) noexcept;

  const mesh::Mesh& mesh() const { return mesh_; }
  const material::Lame& lame() const { return lame_; }
  const material::Law& law() const { return law_; }
  double density() const { return density_; }
  double p_wave_speed() const { return c_p_; }  ///< m/s, sqrt((lambda + 2 mu) / rho)
  double thickness() const { return thickness_; }
  std::size_t nodes() const { return x.size(); }
  std::size_t triangles() const { return mesh_.triangles(); }
  ElementData elements() const;

  // --- set-up ------------------------------------------------------------------------------
  /// Constrains the x and/or y displacement of `node` (fixed, roller); its velocity there is 0.
  void constrain(std::size_t node, bool cx, bool cy);
  /// Takes the external load (owned from now on, replacing any earlier one; nullptr: none)
  /// and returns it, so that the caller may still configure it.
  template <class Load>
  Load* set_load(std::unique_ptr<Load> load) {
    Load* kept = load.get();
    load_ = std::move(load);
    return kept;
  }
  ExternalLoad* load() { return load_.get(); }
  /// Takes the fracture model built on this Solid (fracture::Fracture(*this, ...), which
  /// attaches its crack band through set_fracture) and owns it from now on.
  fracture::Fracture& adopt_fracture(std::unique_ptr<fracture::Fracture> f);
  /// The adopted fracture model; nullptr: none (or one owned elsewhere, as in unit tests).
  fracture::Fracture* fracture() { return fracture_.get(); }
  const fracture::Fracture* fracture() const { return fracture_.get(); }
  /// Turns the Rankine crack band on (`c` sized to triangles(); nullptr: off). `c` belongs to
  /// the fracture::Fracture that calls this from its constructor and with nullptr from its
  /// destructor, so it never outlives it. Without it the forces are the elastic kernel's
  /// and no crack is ever checked.
  void set_fracture(fracture::Cracks* c);
  fracture::Cracks* cracks() { return cracks_; }
  const fracture::Cracks* cracks() const { return cracks_; }
  /// Reference volume A₀ t of triangle e (m³).
  double volume(std::size_t e) const { return vol_[e]; }
  /// Node splitting: appends a copy of `node` (same reference and current position,
  /// velocity and constraints), re-points the listed triangles (which use `node`) to it and
  /// moves their lumped share rho V₀ / 3 of the mass and their internal forces (elements do
  /// not change when a node splits); mass and momentum are conserved. The external and
  /// contact forces are stale until refresh_boundary_forces. Returns the new index.
  std::int32_t split_node(std::int32_t node, std::span<const std::int32_t> triangles);
  /// After a split pass: the external load (new wetted edges) and contact (new mask) taken
  /// again at time t, in place of their old part of (fx, fy); the internal part is kept.
  /// `before_load` (if any) runs first on the thread that evaluates the load, beside the
  /// contact's update on a threaded mesh (the split pass's refresh of the load's edges,
  /// fracture::Fracture::split); it may change the load, not what the contact reads.
  void refresh_boundary_forces(double t, const std::function<void()>& before_load = {});
  /// Internal nodal forces of triangle e at the current positions (with the crack strain of
  /// the last force evaluation), {fx_i, fy_i, fx_j, fy_j, fx_k, fy_k}; no state changes.
  void element_forces(std::size_t e, double f[6]) const;
  /// Erosion (solid_solver/fem/erosion.hpp): triangle e stops carrying force (its part of
  /// (fx, fy) is taken out), bounding the step and taking part in contact; its nodes keep
  /// their mass and momentum. The strain energy it held and the contact energy of its pairs
  /// at the last evaluation (contact::Contact::take_pair_energy) go to diagnostics().eroded.
  /// Returns them (J).
  double erode(std::size_t e);
  /// One flag per triangle: 1 once eroded.
  std::span<const std::uint8_t> eroded() const { return eroded_; }
  double damping = 0.0;  ///< mass-proportional damping alpha (1/s)

  // --- contact (docs/FDEM.md) ---------------------------------------------------------------
  /// Attaches contact (owned from now on; nullptr: none). `young` (Pa) and the contact's
  /// penalty give the time-step bound. The participating triangles are those with a free edge now.
  /// With `search_now` (the mesh is in several pieces, or walls are given) the forces are
  /// evaluated from the next compute_forces on; else from the first mesh_changed().
  void set_contact(std::unique_ptr<contact::Contact> c, double young, bool search_now);
  contact::Contact* contact() { return contact_.get(); }
  const contact::Contact* contact() const { return contact_.get(); }
  /// Contact forces are being evaluated (attached and switched on).
  bool contact_searching() const { return contact_ != nullptr && searching_; }
  /// One flag per triangle: 1 when it has a free edge (takes part in contact).
  std::span<const std::uint8_t> contact_mask() const { return active_; }
  /// Triangle e got a free edge (a crack face): it takes part in contact from now on, unless
  /// it is eroded (a split at a node of an eroded triangle's fan gives it a face too; eroded
  /// triangles, often inverted, stay out of contact; why:
  /// docs/STRESS.md, "Eroded triangles back in contact").
  void mark_free_edge(std::size_t e) {
    if (!active_.empty() && !eroded_[e]) active_[e] = 1;
  }
  /// After a split pass that changed the mesh (call after mark_free_edge): switches the
  /// contact search on and makes it rebuild its candidates; bumps mesh_version().
  void mesh_changed();
  /// Bumped by every mesh_changed() (fragment counts compare it).
  std::uint64_t mesh_version() const { return mesh_version_; }

  // --- stepping ----------------------------------------------------------------------------
  /// Smallest altitude of the live (not eroded) triangles over the P-wave speed, in the
  /// current configuration (docs/PHYSICS.md §3: dt <= h_min / c_p); multiply by a safety
  /// factor < 1.
  double cfl_time_step() const;
  /// The step in which no node of a live triangle moves more than kMotionFraction of that
  /// triangle's altitude, from the current velocities and accelerations (M⁻¹ f):
  /// |v| dt + |a| dt² / 2 <= kMotionFraction h, i.e. dt = 2 b h / (|v| + sqrt(v² + 2 |a| b h))
  /// with b = kMotionFraction; infinite when nothing moves. A wave-speed bound alone lets a
  /// soft rock take a whole window in one step while its hole wall moves 1.6 times its
  /// triangles (docs/STRESS.md, "The motion bound"). With `dfx`, `dfy` (one per node) the
  /// accelerations are those of (fx + dfx, fy + dfy): the forces under another load, such as
  /// the window end's, which the load ramps to (empty: the current forces).
  double motion_time_step(std::span<const double> dfx = {},
                          std::span<const double> dfy = {}) const;
  /// The stable step of the current state: cfl_time_step(), reduced by the contact
  /// stiffness (contact::stable_time_step) while contact_searching(), and no longer than
  /// motion_time_step(). Recompute it when the search switches on (a split pass): it drops by
  /// sqrt(E / (E + 6 p)) then.
  double critical_time_step() const;
  /// {critical_time_step(), motion_time_step(dfx, dfy)} from one pass over the triangles
  /// (one parallel region in place of three; the same bits); dfx, dfy one per node.
  std::array<double, 2> step_bounds(std::span<const double> dfx, std::span<const double> dfy) const;

 private:
  /// One pass over the live triangles, shared by the bounds above: the CFL step, the motion
  /// bound under the current forces and under f + df (df empty: zero).
  struct BoundScan {
    double cfl, motion_now, motion_end;
  };
  BoundScan scan_bounds(std::span<const double> dfx, std::span<const double> dfy) const;
  /// scan_bounds' first loop, on the calling team: each node's speed², speed and the size of
  /// its acceleration under the current forces and under f + df, into bound_work_.
  void scan_nodes(std::span<const double> dfx, std::span<const double> dfy) const;
  /// scan_bounds' per-node workspace (kept between calls; not state).
  struct BoundWork {
    std::vector<double> speed2, speed, accel, accel_end;
  };
  mutable BoundWork bound_work_;
  /// The CFL step reduced by the contact penalty while the search is on.
  double wave_time_step(double cfl) const;

 public:
  /// Evaluates internal and external forces at the current positions and time t (call once
  /// before the first step). With `energy` it also updates diagnostics().strain.
  void compute_forces(double t, bool energy);
  /// One central-difference step of size dt, the external load taken at t_new = t + dt.
  void step(double dt, double t_new, bool energy);
  /// J, (1/8) Σ m a² (dt² - dt_old²) at the current forces: what a step of length dt after
  /// one of dt_old takes from kinetic_midstep at the same state (Diagnostics::step_change).
  double step_change_energy(double dt_old, double dt) const;

  // --- results -----------------------------------------------------------------------------
  /// Kinetic energy and momentum at the current velocities; strain and works as accumulated.
  Diagnostics diagnostics() const;
  /// Cauchy stress sigma = P Fᵀ / J per triangle (xx, yy, xy), 3 per triangle into `out`.
  void cauchy_stress(std::span<double> out) const;
  /// Largest |value| of positions and velocities is finite (no NaN or inf anywhere).
  bool finite() const;
  /// The run's time per phase (the solid's own and those its caller enters).
  PhaseTimes& phases() const { return phases_; }
  /// Steps whose contact ran beside the internal forces (forces_beside_contact; 0 at one
  /// thread): a measurement, not state.
  std::uint64_t steps_beside_contact() const { return steps_beside_; }

  // --- restart (solid_solver/fem/state.cpp) ------------------------------------------------
  /// Writes the whole state to `w`: the mesh after the splits, positions, velocities,
  /// forces, masses, the erosion flags, the accumulated works, the contact's switch and
  /// history (and the Contact's own, contact::Contact::save). Not the fracture model nor the
  /// load, which save themselves.
  void save(restart::Writer& w) const;
  /// Reads what save() wrote into a Solid built from the same scene; restart::Error names
  /// the record that does not fit it.
  void load(restart::Reader& r);

  // --- state (structure of arrays) ---------------------------------------------------------
  std::vector<double> x, y;      ///< current positions (m)
  std::vector<double> vx, vy;    ///< velocities (m/s)
  std::vector<double> fx, fy;    ///< total nodal force at the current state (N)
  std::vector<double> fex, fey;  ///< its external part (N)
  std::vector<double> mass;      ///< lumped mass (kg): rho V₀ / 3 from each triangle
  std::vector<double> imx, imy;  ///< inverse mass, 0 on a constrained component

 private:
  mesh::Mesh mesh_;
  material::Law law_;
  double density_;
  double thickness_;
  material::Lame lame_;
  double c_p_;
  std::vector<double> b0_, b1_, b2_, c0_, c1_, c2_, vol_;
  std::vector<double> live_vol_;      ///< vol_, 0 for an eroded triangle: what kernels see
  std::vector<std::uint8_t> eroded_;  ///< per triangle: eroded (erosion.hpp)
  double eroded_energy_ = 0;          ///< J, booked by erode()
  std::unique_ptr<ExternalLoad> load_;
  std::unique_ptr<fracture::Fracture> fracture_;
  fracture::Cracks* cracks_ = nullptr;  ///< the crack band of a fracture model (set_fracture)
  double strain_ = 0, external_work_ = 0, damping_work_ = 0;
  double last_dt_ = 0;
  double step_change_ = 0;  ///< J, Diagnostics::step_change
  // contact
  std::unique_ptr<contact::Contact> contact_;
  bool searching_ = false;
  double young_ = 0;
  std::vector<std::uint8_t> active_;  ///< per triangle: has a free edge
  std::uint64_t mesh_version_ = 0;
  std::size_t scene_nodes_ = 0;  ///< nodes of the mesh as built, before any split (load() checks)
  double contact_energy_ = 0, friction_power_ = 0, friction_work_ = 0;
  double wall_fx_ = 0, wall_fy_ = 0;  ///< N, total wall force at the last evaluation
  double wall_ix_ = 0, wall_iy_ = 0;  ///< N s, accumulated
  std::size_t contact_pairs_ = 0;
  std::vector<double> fcx_, fcy_;  ///< contact part of (fx, fy) while searching
  bool fc_in_f_ = false;           ///< (fcx_, fcy_) are in (fx, fy)
  ForceWorkspace work_;            ///< of compute_forces and step (docs/SOLID.md, "Threads")
  mutable PhaseTimes phases_;      ///< time per phase (a measurement, not state)
  std::uint64_t steps_beside_ = 0;  ///< steps_beside_contact()
  std::vector<fracture::PathEffect> path_;  ///< per triangle: its crack path's effect (threads)

  /// The named arrays and scalars of save() and load() (solid_solver/fem/state.cpp);
  /// S: Solid or const Solid.
  template <class S>
  static auto restart_arrays(S& s);
  /// The contact forces into (fcx_, fcy_), zeroed first unless `zeroed` says they are.
  void add_contact_forces(bool zeroed);
  /// After a split pass: (fcx_, fcy_) moved with the re-pointed corners
  /// (contact::Contact::repoint_after_split); false, changing nothing, where that does not
  /// apply (the caller evaluates them again).
  bool repoint_contact_forces();
  /// refresh_boundary_forces' evaluation on a threaded mesh with contact: the contact part on
  /// the first thread beside the load on a second, then (fx, fy) += both.
  void refresh_beside_contact(double t, const std::function<void()>& before_load);
  /// The external load and contact at time t, added into (fx, fy).
  void add_boundary_forces(double t);
  /// Their evaluation into (fex, fey) and (fcx_, fcy_) (zeroed first unless `zeroed`),
  /// not yet added into (fx, fy).
  void evaluate_boundary_forces(double t, bool zeroed);
  /// (fx, fy) += the external and contact parts on the nodes [n0, n1).
  void add_boundary_part(std::size_t n0, std::size_t n1);
  /// The external and contact parts zeroed on the nodes [n0, n1).
  void clear_boundary_part(std::size_t n0, std::size_t n1);
  /// The internal part of compute_forces (fx, fy overwritten).
  void internal_forces(bool energy);
  /// The internal forces on the threads (compute_forces on a large mesh; docs/SOLID.md,
  /// "Threads"), in one parallel region whose threads first run before() (a loop over the
  /// team: Solid::step's half kick); energy: strain_ too.
  template <class Before>
  void threaded_forces(const ElementData& el, bool energy, Before&& before);
  /// The workspace of threaded_forces sized (and the node -> corner lists rebuilt after a
  /// split), before its parallel region.
  void prepare_threaded_forces(const ElementData& el);
  /// The triangles' corner forces and their gather onto (fx, fy), on the calling team.
  template <class Law>
  void forces_on_team(const Law& law, const ElementData& el, bool energy);
  /// Solid::step's half kick and drift on the team (kick(n0, n1, s) over node blocks, as
  /// node_blocks_on_team), then the contact forces on the first thread while a second one
  /// computes the internal forces and the external load at t_new, each on one thread
  /// (docs/SOLID.md, "Contact beside the forces"). An exception of either is thrown after
  /// the region.
  template <class Kick>
  void forces_beside_contact(double t_new, bool energy, Kick&& kick);
};

}  // namespace blast::solid::fem
