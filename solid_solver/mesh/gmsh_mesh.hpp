// blast::solid::mesh — meshes from Gmsh: generated from the scene's geometry through the
// Gmsh C++ API, or read from a user's .msh file (docs/DESIGN.md §6).
//
// Geometries (solid.geometry.type): rectangle, block_with_hole (square or circular hole),
// block_with_holes (a block minus several such holes: a bench of boreholes, docs/CHARGES.md),
// walled_chamber (a rectangular cavity inside walls, one end optionally open), quarter_ring
// (the Lamé quarter model), msh (a user's file: 3-node triangles in the plane z = 0).
#pragma once

#include "solid_solver/mesh/mesh.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace blast::solid::mesh {

/// A user's mesh is missing, unreadable or unsupported, or Gmsh failed on the geometry.
/// The message names the scene key and the file.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GeneratedMesh {
  Mesh mesh;                                  ///< counter-clockwise, Morton-ordered
  std::function<bool(double, double)> is_hole;  ///< is a boundary point on a hole wall?
};

/// Meshes `geometry` (the resolved solid.geometry object) with triangles of about
/// `element_size`; `reorder` renumbers along a Morton curve.
GeneratedMesh make_mesh(const nlohmann::json& geometry, double element_size, bool reorder);

/// Reads the 3-node triangles of a .msh file; `key` names the scene key in messages.
Mesh read_msh(const std::filesystem::path& file, const std::string& key);

}  // namespace blast::solid::mesh
