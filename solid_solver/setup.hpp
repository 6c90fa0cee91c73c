// blast::solid — builds the solid model of a scene's `solid` section: mesh, material,
// boundary conditions, wetted edges, initial velocity.
#pragma once

#include "common/grid/grid.hpp"
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <nlohmann/json.hpp>

#include <memory>

namespace blast::solid {

/// The solid of a scene and what main needs beside it. The Solid owns its load, fracture
/// model and contact (fem/solid.hpp); fracture() and contact() are views of them.
struct Model {
  /// On the heap: its fracture model refers to it, so it never moves with the Model.
  std::unique_ptr<fem::Solid> solid;
  mesh::BoundaryEdges boundary;
  loads::WettedEdges wetted;
  loads::PressurePulse prescribed;       ///< solid-only pressure history
  double safety{};  ///< times the CFL bound: solid.time_step_safety (default in schema.cpp)
  std::array<bool, mesh::kSides> wet{};  ///< the wetted sides (solid.wetted)
  double ambient{};  ///< Pa, solid.ambient_pressure (subtracted from the gas's; default in schema.cpp)
  double young = 0;         ///< Pa
  fem::ErosionParams erosion;  ///< solid.erosion, solid.max_substeps (defaults: fem/erosion.hpp)

  /// The fracture model (solid.fracture.model rankine); nullptr: none.
  fracture::Fracture* fracture() const { return solid->fracture(); }
  /// Contact (solid.contact.model on, or auto with fracture or walls); nullptr: none.
  contact::Contact* contact() const { return solid->contact(); }
};

/// `cfg` is the resolved scene["solid"]; `thickness` the grid's. With
/// solid.fracture.model = rankine the fracture model is built and attached last (after the
/// boundary conditions, so split nodes copy the constraints). Contact (solid.contact) is
/// attached after it: it searches from the start when the mesh is in several pieces
/// (fragments::label) or walls are given, else from the first split.
/// `gas`: a gas takes part (coupled run); then solid.gas_load all_faces wets every boundary
/// edge and every crack face.
Model build_model(const nlohmann::json& cfg, double thickness, bool gas = false);

/// Builds solid.contact (`cfg`) for m and gives it to m.solid (model on, or auto with
/// fracture or walls); searching from the start when the mesh is in pieces or walls exist.
void attach_contact(Model& m, const nlohmann::json& cfg);

/// Gives `load` (nullptr: none) to m.solid, which owns it from now on; with fracture its
/// edges follow the crack faces the rule wets (fracture::Fracture::set_load).
void attach_load(Model& m, std::unique_ptr<loads::EdgeLoad> load);

/// The area (m²) of a generated solid.geometry (0 for type msh, a user's mesh).
double geometry_area(const nlohmann::json& geometry);
/// Triangles Gmsh will make of `geometry` at `element_size`: area over sqrt(3)/4 h².
double estimate_triangles(const nlohmann::json& geometry, double element_size);
/// Memory per triangle assumed for the estimate (bytes): Gmsh's mesh data while meshing and
/// the solid's per-element arrays and fracture state afterwards, with room to spare.
inline constexpr double kBytesPerTriangle = 2048.0;
/// Refuses (std::invalid_argument naming solid.mesh.element_size, the estimate and the
/// memory) a generated mesh of fewer than one triangle or of more than `available` bytes.
/// Called before Gmsh runs.
void check_mesh_estimate(const nlohmann::json& geometry, double element_size, double available);
/// Refuses a model whose derived quantities are not finite and positive: the triangle
/// count, the CFL step (from young, poisson, density, element size) and the contact
/// stiffness (penalty_factor × young), naming the keys.
void check_derived(const Model& m, const nlohmann::json& cfg);
/// Coupled runs: refuses a solid mesh whose bounding box overlaps no G-cell of `g`.
void check_overlaps_grid(const fem::Solid& s, const grid::Grid& g);

/// Applies solid.boundary (per side: free | fixed | roller) to `s`; returns the number of
/// constrained nodes.
std::size_t apply_boundary(fem::Solid& s, const nlohmann::json& boundary);

}  // namespace blast::solid
