// blast::solid::contact — contact between fragments and with rigid walls (docs/DESIGN.md §6,
// docs/CONTACT.md): binned O(N) search with a Verlet skin, Munjiza's potential contact
// forces between triangles (exact gradient of a contact energy), optional regularised
// Coulomb friction, penalty walls.
//
// Conventions. The solid is plane strain with thickness th (m). The penalty p is in Pa: the
// contact energy of an overlapping pair is p th ∫ (phi_c + phi_t) dA (J) and the forces are in
// N (per unit thickness they are p ∫ grad phi dA, N/m). A wall pushes a node that is a depth
// d behind it with p th d (N): a spring of stiffness p th.
//
// Usage (once per force evaluation, on the current configuration):
//   contact::Contact c({.penalty = 10 * E, .friction = 0.3}, walls);
//   c.add_forces(mesh.tri, active, x, y, vx, vy, th, fx, fy);  // adds into fx, fy
//   c.energy();        // J, for the energy budget (pairs + walls)
//   c.statistics();    // pairs tested, in contact, rebuilds, ...
//   dt = contact::stable_time_step(dt_cfl, E, p);
#pragma once

#include "solid_solver/contact/broad_phase.hpp"
#include "solid_solver/contact/pair_kernel.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::restart {
class Writer;
class Reader;
}

namespace blast::solid::contact {

struct Parameters {
  double penalty = 0;           ///< p (Pa), > 0; the scene gives solid.contact.penalty_factor × E
  double friction = 0;          ///< Coulomb coefficient mu >= 0 (0: frictionless)
  double slip_velocity = 1e-3;  ///< m/s, > 0: regularisation of the friction near zero slip
  /// m; the Verlet skin. Pairs are rebuilt when a node has moved more than skin/2 since the
  /// last build. <= 0: a fraction of the largest triangle side (box) at the first build
  /// (kSkinFraction, solid_solver/contact/contact.cpp).
  double skin = 0;
  double bin_factor = 1.0;  ///< >= 1: bin side = bin_factor × (largest triangle box + skin)
  /// false (the solver's): the overlap a pair already has when it is first seen (it enters
  /// the candidate list overlapping: a crushed or inverted triangle that erosion or a split
  /// exposes) is not turned into energy; the penalty acts on the penetration beyond it
  /// (docs/CONTACT.md §11). true: every overlap is penalised from the first evaluation (the
  /// kernel's tests, which set pairs up overlapping).
  bool count_first_overlap = false;
};

/// A rigid wall: the half-plane behind the line through (px, py) with normal (nx, ny); the
/// normal points into the free space where the rock may be (need not be unit).
struct Wall {
  double px, py, nx, ny;
};

/// What the last add_forces did; `rebuilds` counts since construction.
struct Statistics {
  std::size_t triangles = 0;   ///< taking part (active)
  std::size_t candidates = 0;  ///< candidate pairs in the Verlet list
  /// pairs whose current boxes overlap and whose witness does not prove them apart (narrow
  /// phase run; docs/CONTACT.md §3)
  std::size_t tested = 0;
  std::size_t in_contact = 0;  ///< pairs with a positive overlap area
  /// rejected pairs that looked for a witness (the others were waiting: Contact::witness)
  std::size_t witness_searches = 0;
  std::size_t wall_nodes = 0;  ///< nodes behind a wall
  std::size_t rebuilds = 0;    ///< candidate-list builds since construction
  std::size_t updates = 0;     ///< in-place updates after split passes since construction
  double energy = 0;           ///< J, contact energy of the pairs (C1)
  double wall_energy = 0;      ///< J, ½ p th d² summed over the nodes behind walls
  /// W, power of the friction forces of this call at the given velocities (<= 0).
  double friction_power_now = 0;
  /// W, the power over the step that ends with this call, for the energy budget's
  /// dissipated -∫ power dt: the central-difference scheme applies a force in the two half
  /// kicks around its evaluation, so over a step from v^{n+1/2} the friction forces do
  /// dt/2 (power of the last call's forces + power of this call's, both at the given
  /// velocities v^{n+1/2}), as the external load's trapezoidal work in fem::Solid::step. The
  /// power at the evaluation alone (friction_power_now) misses dt/2 f·(v^{n+3/2} - v^{n+1/2}),
  /// which sliding at low speed makes large: the borehole block's balance error was 10 %.
  double friction_power = 0;
};

/// kappa of stable_time_step: a pair overlapping by d across an edge of length l pushes
/// with p th l d (3/h_c + 3/h_t) (two potentials, each of gradient 3/h): a spring of
/// 6 p th l / h, against the solid's 4 E' / (rho h²) per node (docs/CONTACT.md §5).
inline constexpr double kContactStiffness = 6.0;

/// The stable time step with penalty contact: the solid's CFL step (h_min / c_p) times
/// sqrt(E / (E + kappa p)), kappa = kContactStiffness. docs/PHYSICS.md §3 gives sqrt(E / (E + p))
/// (kappa = 1); S5 shows it unstable at a safety of 0.9 (tests/verification/contact,
/// docs/CONTACT.md §5-6). Multiply by the usual safety factor.
double stable_time_step(double cfl_step, double young, double penalty,
                        double kappa = kContactStiffness);

/// A candidate pair's forces, as Contact's narrow phase leaves them for its gather.
struct HitResult {
  PairForces p;        ///< with the friction forces added
  bool friction;       ///< friction acts (lc, lt, ffx, ffy, power are set)
  double lc[3], lt[3];  ///< barycentrics of the overlap's centroid in contactor and target
  double ffx, ffy;     ///< N, friction force on the contactor
  double power;        ///< W, its power at the relative velocity
  bool searched;       ///< rejected, and looked for a witness
};

class Contact {
 public:
  /// Throws std::invalid_argument on a bad parameter or a wall with a zero normal (naming
  /// the scene key solid.contact.*).
  explicit Contact(Parameters params, std::vector<Wall> walls = {});

  /// Adds the contact forces (pairs, friction, walls) into (fx, fy) and updates energy()
  /// and statistics().
  ///  tri       3 node indices per triangle, counter-clockwise (mesh::Mesh::tri)
  ///  active    one flag per triangle (tri.size() / 3): 1 takes part (e.g. triangles with a
  ///            free edge; their nodes are the ones the walls act on)
  ///  x, y      current node positions (m); vx, vy velocities (m/s, used by friction only)
  ///  thickness the solid's thickness (m);  fx, fy nodal forces (N), added to
  /// The candidate pairs are rebuilt on the first call, after invalidate(), when the number
  /// of triangles or nodes differs from the last build, or when a node of an active triangle
  /// has moved more than skin/2 since the last build. When nodes were appended (a split
  /// pass: fracture re-pointed triangles to new nodes, more triangles active, more vertex-pair
  /// nodes) the list is updated in place instead, if that is all that changed (docs/CONTACT.md
  /// §3).
  void add_forces(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                  std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                  std::span<const double> vy, double thickness, std::span<double> fx,
                  std::span<double> fy);

  /// After a split pass at the positions and velocities of the last add_forces (fracture
  /// re-pointed triangles to new nodes at their origin's place, copying its velocity, and
  /// exposed new faces; nodes appended): the list updated in place as add_forces would, the
  /// forces of each re-pointed corner moved in (fx, fy) from its old node to its new one, and
  /// the first-seen energy of each pair new to the list taken, with no force (its overlap is
  /// not energy, docs/CONTACT.md §11). The pairs' geometry, velocities and first-seen
  /// energies are those of the last call, so a whole evaluation would give every pair the
  /// forces it has (docs/CONTACT.md §13): O(slots) in place of one. (fx, fy) hold the last
  /// call's forces, by node, sized to the nodes now. False, changing nothing: the shortcut
  /// does not apply (walls, count_first_overlap, no forces of a last call kept, no nodes
  /// appended, a list that cannot be updated); the caller then evaluates with add_forces.
  bool repoint_after_split(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                           std::span<const double> x, std::span<const double> y,
                           std::span<const double> vx, std::span<const double> vy,
                           double thickness, std::span<double> fx, std::span<double> fy);

  /// Forces a rebuild at the next add_forces (an update in place when nodes were appended
  /// since the last build, see add_forces): call after changing `active` or re-pointing
  /// triangles.
  void invalidate() { valid_ = false; }
  /// Pairs of triangles with one common node are candidates only when that node is flagged
  /// (one flag per node, e.g. the nodes on crack faces: fracture::Fracture sets them after a
  /// split pass); empty (the default): at every node. Takes effect at the next rebuild.
  void set_vertex_pair_nodes(std::vector<std::uint8_t> flags) { vertex_nodes_ = std::move(flags); }

  double energy() const { return stats_.energy + stats_.wall_energy; }  ///< J, pairs + walls
  const Statistics& statistics() const { return stats_; }
  /// Force of each wall on the rock (N), from the last add_forces (the rock pushes the wall
  /// with the opposite).
  std::span<const std::array<double, 2>> wall_forces() const { return wall_force_; }
  const Parameters& parameters() const { return params_; }
  /// The skin in use (m); resolved at the first build when Parameters::skin <= 0.
  double skin() const { return skin_; }
  const BroadPhase& broad_phase() const { return broad_; }  ///< the last build (tests)
  /// Candidate pairs of the current list, as triangle indices (a < b): for tests.
  std::vector<std::array<std::int32_t, 2>> candidate_pairs() const;
  /// J, the contact energy of the last evaluation's pairs that involve triangle `e`, taken out
  /// of energy() (and out of those pairs, so a pair of two eroded triangles is taken once):
  /// what leaves with an eroded triangle (fem::Solid::erode books it as eroded energy).
  double take_pair_energy(std::int32_t e);
  /// J, the first-seen energy of each candidate pair (the list's order; -1: not evaluated
  /// since it entered the list): for tests.
  std::span<const double> first_seen_energy() const { return pair_e0_; }
  /// The restart state (solid_solver/contact/state.cpp): the Verlet list and what it was
  /// built from, the skin, the last forces' friction and walls, the statistics. load()
  /// checks the indices against a mesh of `triangles` triangles and `nodes` nodes.
  void save(restart::Writer& w) const;
  void load(restart::Reader& r, std::size_t triangles, std::size_t nodes);

 private:
  void rebuild(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
               std::span<const double> x, std::span<const double> y);
  /// The list updated in place after a split pass (no rebuild); false, changing nothing,
  /// when the change is not one (docs/CONTACT.md §3).
  bool update_list(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                   std::span<const double> x, std::span<const double> y);
  /// What a split pass changed in the old slots: their nodes now (`slot_nodes`), the old
  /// node each new node was copied from (`origin`, -1: none seen), the slots whose pairs may
  /// have changed (`touched`). False: not a split pass's change.
  bool split_changes(std::span<const std::int32_t> tri, std::size_t nodes,
                     std::vector<std::int32_t>& slot_nodes, std::vector<std::int32_t>& origin,
                     std::vector<std::uint8_t>& touched);
  /// After broad_.update: the first-seen and last energies, the witnesses of the old pairs
  /// moved up past the new ones (at `added`, unseen), the witnesses of pairs of `touched`
  /// slots dropped.
  void carry_pairs(std::span<const std::int32_t> added, const std::vector<std::uint8_t>& touched);
  bool moved_beyond_skin(std::span<const double> x, std::span<const double> y) const;
  /// What rebuild carries from the last list, by triangle (its slots and pairs).
  struct LastList {
    std::vector<std::int32_t> slot_triangle, slot_nodes, offsets, second;
    std::vector<double> xy, travel, e0, wake, wake_dx, wake_dy;
    std::vector<std::uint8_t> retry;
  };
  /// Moves the slots' and pairs' records into `last` (before a build).
  void take_last_list(LastList& last);
  /// After a build: the first-seen energies of the pairs of the last list that are in the new
  /// one (by their triangles; -1 for the pairs new to the list), the travels and coordinates
  /// of the slots whose nodes are the same, and the witnesses of the pairs of two such slots
  /// (none reset by a skin rebuild); the slots' boxes and anchors of this call.
  void carry_last_list(const LastList& last, std::size_t triangles, std::span<const double> x,
                       std::span<const double> y);
  /// Scales the pair's forces and energy to the penetration beyond its first-seen overlap;
  /// false when nothing is left of it.
  bool beyond_first_overlap(std::size_t k, PairForces& p);
  /// The slots' current boxes and coordinates; `moved`: the slots are those of the last call
  /// (the first ones, at least), so each one's largest vertex displacement since it is added
  /// to its slot_travel_. From slot `from` on (the ones before it are left as they are).
  void update_boxes(std::span<const double> x, std::span<const double> y, bool moved,
                    std::size_t from = 0);
  /// The candidates whose current boxes overlap into hit_p_, hit_q_, hit_k_ (returns their
  /// number); the first-seen energy of the others is 0 (apart).
  std::size_t overlapping_boxes();
  /// The hits of row range r of `ranges` (overlapping_boxes), compacted in place from the
  /// range's first candidate index; returns their number.
  std::size_t filter_range(std::size_t r, std::size_t ranges);
  /// The pairs' forces at the positions of the last update_boxes.
  void pair_forces(std::span<const double> vx, std::span<const double> vy, double thickness,
                   std::span<double> fx, std::span<double> fy);
  /// One overlapping candidate's forces (with friction) into its slot; writes only the
  /// pair's own first-seen and last energy (so threads may run it side by side). False: no
  /// force.
  bool evaluate_hit(std::size_t h, std::span<const double> vx, std::span<const double> vy,
                    double pt, HitResult& out);
  /// A rejected pair's witness (docs/CONTACT.md §3) from its coordinates relative to the
  /// target's first node (evaluate_hit's): the pair sleeps until its slots may have moved far
  /// enough to touch. False when the pair was waiting and did not look (retry_).
  bool witness(std::size_t k, std::size_t sa, std::size_t sb, const double px[6],
               const double py[6]);
  /// The friction forces of a pair in contact (slots sa, sb) added to its hit slot.
  void add_friction(std::size_t sa, std::size_t sb, const TriangleGeometry& gc,
                    const TriangleGeometry& gt, std::span<const double> vx,
                    std::span<const double> vy, HitResult& out) const;
  /// Moves the hits of the box filter's row ranges together, in order; returns their number.
  std::size_t join_ranges(std::size_t ranges);
  /// Adds a hit's slot to (fx, fy), the friction forces and the statistics (serial, in hit
  /// order), and its forces to its slots' corners (repoint_after_split).
  void gather_hit(std::size_t h, const HitResult& r, std::span<double> fx, std::span<double> fy);
  /// Zeroes the corners' forces: at the slots of the last evaluation's pairs with a force
  /// while the list is the one they were numbered in, else all (sized to the slots).
  void clear_corner_forces();
  /// The first-seen energy of each pair new to the list (at `added`: -1), at the slots'
  /// current coordinates, as the narrow phase would take it: 0 apart, else its energy (C1).
  void first_seen_of_new_pairs(std::span<const std::int32_t> added, double pt);
  /// W, the friction forces of the last call at (vx, vy) (0 before any).
  double previous_friction_power(std::span<const double> vx, std::span<const double> vy) const;
  void wall_forces(std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                   std::span<const double> vy, double thickness, std::span<double> fx,
                   std::span<double> fy);

  Parameters params_;
  std::vector<Wall> walls_;  ///< unit normals
  std::vector<std::array<double, 2>> wall_force_;
  Statistics stats_;
  double skin_ = 0;
  bool valid_ = false;
  std::size_t built_triangles_ = 0, built_nodes_ = 0;
  // Slots: the active triangles of the last build.
  std::vector<std::int32_t> slot_triangle_;  ///< triangle index of each slot
  std::vector<std::int32_t> slot_nodes_;     ///< 3 node indices per slot
  std::vector<Box> boxes_;                   ///< current boxes of the slots
  std::vector<double> slot_xy_;  ///< current x of the 3 nodes, then their y, per slot (m)
  std::vector<Box> grown_;                   ///< boxes grown by skin/2, at the last build
  // Nodes of the active triangles; every node's reference position (m): where it was when
  // the boxes of the list were grown about it (the skin rule measures from there).
  std::vector<std::int32_t> nodes_;
  std::vector<double> x_ref_, y_ref_;
  std::vector<std::uint8_t> node_mark_;     ///< 1: a node of an active triangle (of nodes_)
  std::vector<std::uint8_t> vertex_nodes_;  ///< set_vertex_pair_nodes (empty: all)
  std::vector<std::uint8_t> vertex_built_;  ///< the flags the list was built or updated with
  BroadPhase broad_;
  std::vector<std::int32_t> permuted_;       ///< scratch of the renumbering
  std::vector<std::int32_t> hit_p_, hit_q_;  ///< candidates whose boxes overlap, this step
  std::vector<double> friction_fx_, friction_fy_;  ///< N, friction part of the last forces
  // Per candidate pair (the list's order): the energy (C1) it had when first seen, ratcheted
  // down to the least since (-1: not evaluated since it entered the list), and the energy it
  // was given at the last evaluation (J).
  std::vector<double> pair_e0_, pair_energy_;
  std::vector<std::int32_t> hit_k_;  ///< candidate index of each hit, this step
  /// The hits of the last evaluation (the first ones of hit_k_, whose pair_energy_ entries are
  /// the only ones not 0), kNoHits after the list changed (not state: a restart zeroes all).
  static constexpr std::size_t kNoHits = static_cast<std::size_t>(-1);
  std::size_t last_hits_ = kNoHits;
  // Witnesses (docs/CONTACT.md §3): slot_travel_ (m, per slot) bounds from above the sum over
  // the calls of the largest displacement of the slot's vertices relative to its vertex 0's
  // (its anchor). A pair proven apart with a margin d (its boxes' gap, the triangles'
  // distance, or apart_travel) when its two slots' travels summed to T and their anchors'
  // offset was (wake_dx_, wake_dy_) cannot touch while |offset now - that| (L1) plus the
  // travels stays below T + d, its wake_: in the frame that follows the second anchor, every
  // vertex has moved by at most that.
  std::vector<double> slot_travel_;
  std::vector<double> wake_;  ///< per candidate pair (the list's order), m
  std::vector<double> wake_dx_, wake_dy_;  ///< m, per pair: anchor offset at its witness
  struct Anchor {
    double x, y, travel;  ///< m: the slot's vertex 0 now, and slot_travel_
  };
  std::vector<Anchor> anchor_;  ///< per slot, set by update_boxes (not state)
  /// Per pair: rejections to wait before a new witness, or the evaluation of its witness
  /// (kWitnessStamp, contact.cpp).
  std::vector<std::uint8_t> retry_;
  std::uint64_t evaluations_ = 0;  ///< narrow-phase evaluations (pair_forces) so far
  LastList last_;                       ///< scratch of rebuild
  std::vector<std::int32_t> old_slot_;  ///< scratch of rebuild: each triangle's last slot (-1)
  std::vector<std::int32_t> same_slot_;  ///< scratch of rebuild: the slot's last one, nodes alike (-1)
  std::vector<std::size_t> range_hits_;  ///< hits of each row range (threaded box filter)
  std::vector<HitResult> results_;       ///< slots of the hits of one block
  std::vector<std::uint8_t> touching_;   ///< 1: the block's hit has a force
  // N, per slot corner (3 per slot): the force of the last evaluation's pairs on it, and the
  // friction part of it (repoint_after_split moves them with a re-pointed corner; not state).
  std::vector<double> corner_fx_, corner_fy_, corner_ffx_, corner_ffy_;
  /// Scratch of update_list and split_changes, kept so a split pass allocates nothing; after
  /// update_list, slot_nodes holds the old slots' nodes and `added` the new pairs' indices,
  /// which repoint_after_split reads.
  struct UpdateScratch {
    std::vector<std::int32_t> slot_of, slot_nodes, origin, slots, list, added;
    std::vector<std::uint8_t> touched, newly;
    std::vector<Box> boxes;  ///< the new slots' boxes
  };
  UpdateScratch scratch_;
  std::vector<std::int32_t> corner_slots_;  ///< the slots gather_hit added to (twice: a pair)
  bool corners_kept_ = false;  ///< the corners hold the forces of the last add_forces
};

}  // namespace blast::solid::contact
