// blast::solid — builds the solid model of a scene's `solid` section: mesh, material,
// boundary conditions, wetted edges, initial velocity.
#pragma once

#include "solid_solver/fem/solid.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <nlohmann/json.hpp>

#include <memory>

namespace blast::solid {

struct Model {
  std::unique_ptr<fem::Solid> solid;
  mesh::BoundaryEdges boundary;
  loads::WettedEdges wetted;
  loads::PressurePulse prescribed;       ///< solid-only pressure history
  double safety = 0.9;                   ///< times the CFL bound
  std::array<bool, mesh::kSides> wet{};  ///< the wetted sides (solid.wetted)
  /// The fracture model (solid.fracture.model rankine), attached to *solid; null: none.
  /// Declared after `solid` so that it is destroyed first.
  std::unique_ptr<fracture::Fracture> fracture;
};

/// `cfg` is the resolved scene["solid"]; `thickness` the grid's. With
/// solid.fracture.model = rankine the fracture model is built and attached last (after the
/// boundary conditions, so split nodes copy the constraints).
Model build_model(const nlohmann::json& cfg, double thickness);

/// Applies solid.boundary (per side: free | fixed | roller) to `s`; returns the number of
/// constrained nodes.
std::size_t apply_boundary(fem::Solid& s, const nlohmann::json& boundary);

}  // namespace blast::solid
