// blast::solid — builds the solid model of a scene's `solid` section: mesh, material,
// boundary conditions, wetted edges, initial velocity.
#pragma once

#include "solid_solver/contact/contact.hpp"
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

/// Applies solid.boundary (per side: free | fixed | roller) to `s`; returns the number of
/// constrained nodes.
std::size_t apply_boundary(fem::Solid& s, const nlohmann::json& boundary);

}  // namespace blast::solid
