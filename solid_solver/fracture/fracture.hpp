// blast::solid::fracture — the fracture model of a run: the crack band (cracks.hpp) and
// crack insertion by node splitting (paper §4; docs/DESIGN.md §6; docs/FRACTURE.md).
//
// Splitting, once per step (split()): each triangle whose opening reached split_at w_c
// marks one of its edges as cracked, the edge best aligned with its crack in the current
// configuration, preferring among near-equally aligned edges one that continues a crack (an
// end on the free boundary or on a cracked edge), and none when the triangle lies beside an
// aligned crack that already carries its opening. A node is split when its fan of triangles
// falls into two or more groups separated by cracked edges or the free boundary; each extra
// group gets a new node (fem::Solid::split_node). Cracked edges that two triangles no longer
// share become boundary edges of Side::crack, and with wet_cracks they are wetted when their
// boundary loop (boundary edges connected through their nodes) holds a wetted edge.
#pragma once

#include "solid_solver/fem/solid.hpp"
#include "solid_solver/fracture/cracks.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

namespace blast::solid::fracture {

/// solid.fracture (model rankine).
struct Params {
  double tensile_strength = 10e6;  ///< f_t (Pa)
  double fracture_energy = 250;    ///< G_f (N/m)
  double split_at = 1.0;           ///< split when w >= split_at * 2 G_f / f_t
  bool wet_cracks = true;          ///< crack faces joined to a wetted edge carry the pressure
  double young = 0;                ///< E (Pa) for the size bound; 0: lambda + 2 mu
  /// Every crack face carries the pressure (solid.gas_load all_faces: the gas's pressure
  /// field itself says where the gas is), whatever wet_cracks says.
  bool wet_all_cracks = false;
};

/// What a split pass did.
struct SplitReport {
  std::size_t cracked_edges = 0;  ///< edges newly marked cracked
  std::size_t new_nodes = 0;      ///< nodes appended
  std::size_t new_faces = 0;      ///< new crack-face boundary edges
};

class Fracture {
 public:
  /// Attaches the crack band to `s` (which must outlive this object and stay in place).
  /// `boundary` are the mesh's boundary edges, `wet` the wetted sides (solid.wetted).
  Fracture(fem::Solid& s, const Params& p, mesh::BoundaryEdges boundary,
           const std::array<bool, mesh::kSides>& wet);
  Fracture(const Fracture&) = delete;
  Fracture& operator=(const Fracture&) = delete;
  ~Fracture();

  /// Processes the triangles queued by the crack band since the last call: marks cracked
  /// edges, splits nodes, appends crack faces, updates the wetted edges and, when anything
  /// split, refreshes the external and contact forces at time t (the internal ones move with
  /// the triangles, fem::Solid::split_node). In builds with asserts it checks the fans of
  /// the split nodes after every split (check_fan).
  SplitReport split(double t);
  /// The load whose edges follow gas_boundary() (not owned; nullptr: none).
  void set_load(loads::EdgeLoad* load) { load_ = load; }

  const Params& params() const { return params_; }
  Cracks& cracks() { return cracks_; }
  const Cracks& cracks() const { return cracks_; }
  const mesh::BoundaryEdges& boundary() const { return boundary_; }
  /// The wetted edges: the scene's wetted sides, plus the crack faces the rule wets.
  const loads::WettedEdges& wetted() const { return wetted_; }
  /// The segments that close the gas boundary across the crack mouths where a wetted chain
  /// meets a dry boundary edge (loads::gas_boundary_mouths); not mesh edges.
  const loads::WettedEdges& mouths() const { return mouths_; }
  /// What the load carries: wetted() followed by mouths(), a closed polygon, so a uniform
  /// pressure on it has no resultant (the free block's momentum is conserved).
  loads::WettedEdges gas_boundary() const;
  /// One flag per node: 1 on a crack face (the nodes where contact keeps the pairs of
  /// triangles with one common node, contact::Contact::set_vertex_pair_nodes).
  std::vector<std::uint8_t> crack_nodes() const;
  /// Bumped whenever wetted() changes (loads compare it to refresh their edges).
  std::uint64_t wetted_version() const { return wetted_version_; }
  std::size_t split_nodes() const { return split_nodes_; }
  std::size_t crack_faces() const { return crack_faces_; }
  std::size_t pending_cracked_edges() const { return pending_.size(); }
  /// The element-size bound of the crack band, 2 E G_f / f_t² (docs/PHYSICS.md §1.2), and the
  /// largest element size (longest edge) of the mesh.
  double size_limit() const { return size_limit_; }
  double largest_element() const { return largest_; }
  /// Non-empty: the once-per-run warning that elements exceed size_limit(), with the numbers.
  const std::string& size_warning() const { return warning_; }

  /// Marks the edge (a, b) as cracked, as a split pass does (tests); returns false when it
  /// is not an interior edge or is already cracked. Call split_marked() to apply.
  bool mark_edge(std::int32_t a, std::int32_t b);
  /// Splits the nodes of the edges marked since the last split (see split()).
  SplitReport split_marked(double t);

  /// The restart state (solid_solver/fracture/state.cpp): the crack band, the boundary and
  /// wetted edges with the crack faces, the mouths, the fans of the nodes, the cracked edges
  /// and the counters. load() follows fem::Solid::load (it checks the indices against the
  /// loaded mesh).
  void save(restart::Writer& w) const;
  void load(restart::Reader& r);

 private:
  fem::Solid& solid_;
  loads::EdgeLoad* load_ = nullptr;
  Params params_;
  Cracks cracks_;
  mesh::BoundaryEdges boundary_;
  std::vector<std::uint8_t> boundary_local_;  ///< local edge (0..2) of each boundary edge
  std::vector<std::uint8_t> boundary_wet_;    ///< the scene's wet flag per boundary edge
  std::array<bool, mesh::kSides> wet_sides_;
  loads::WettedEdges wetted_;
  loads::WettedEdges mouths_;
  std::uint64_t wetted_version_ = 0;
  std::vector<std::vector<std::int32_t>> node_tris_;  ///< triangles around each node
  std::vector<std::uint8_t> edge_mask_;  ///< per triangle: bit l = local edge l on the boundary
  std::vector<std::uint8_t> face_mask_;  ///< per triangle: bit l = local edge l a crack face
  std::unordered_set<std::uint64_t> pending_;  ///< cracked edges two triangles still share
  std::vector<std::int32_t> touched_;          ///< ends of edges marked since the last split
  std::size_t split_nodes_ = 0, crack_faces_ = 0;
  double size_limit_ = 0, largest_ = 0;
  std::string warning_;

  void choose_edge(std::size_t e);
  bool covered(std::size_t e, double ncx, double ncy) const;
  bool on_crack_or_boundary(std::int32_t n) const;
  bool on_crack(std::int32_t n) const;  ///< on a crack face or a cracked edge
  bool touches(std::int32_t n, const std::vector<std::uint8_t>& mask) const;
  std::size_t triangles_with_edge(std::int32_t a, std::int32_t b) const;
  std::vector<std::vector<std::int32_t>> fan_groups(std::int32_t n) const;
  SplitReport split_nodes(double t);
  void refresh_boundary(const std::vector<std::int32_t>& split, SplitReport& r);
  void refresh_wetted();
};

/// A full check of the mesh of `s` against its boundary edges `b`: every triangle
/// counter-clockwise with positive area in the current configuration, every node used by a
/// triangle, every edge shared by at most two triangles, the boundary edges exactly the
/// edges of one triangle, each oriented as in its triangle (solid on its left). Returns ""
/// when all holds, else the first problems found.
std::string check_mesh(const fem::Solid& s, const mesh::BoundaryEdges& b);

/// The local checks after a split: `tris` (the fan of `node`) is not empty and every one of
/// them uses `node`. (Not the sign of their area: an inverted triangle is a state the load can
/// produce, which erosion handles, not a bug of the split.)
std::string check_fan(const fem::Solid& s, std::int32_t node,
                      const std::vector<std::int32_t>& tris);

}  // namespace blast::solid::fracture
