#include "solid_solver/loads/pressure.hpp"

#include "solid_solver/loads/grid_traction.hpp"

namespace blast::solid::loads {

WettedEdges wetted_edges(const mesh::BoundaryEdges& edges,
                         const std::array<bool, mesh::kSides>& wet) {
  WettedEdges w;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (wet[static_cast<std::size_t>(edges.side[k])]) {
      w.a.push_back(edges.a[k]);
      w.b.push_back(edges.b[k]);
    }
  return w;
}

void GridPressureLoad::add(const fem::Solid& s, double t, std::span<double> fx,
                           std::span<double> fy) {
  nodal_(t, p_);
  for (double& v : p_) v -= ambient_;  // gauge: the ambient is in equilibrium on the boundary
  // Exactly integrated along each edge: the work-conjugate of the mapping (grid_traction.hpp).
  add_grid_pressure_forces(edges_, s.x.data(), s.y.data(), grid_, p_, s.thickness(), fx.data(),
                           fy.data());
}

void UniformPressureLoad::add(const fem::Solid& s, double t, std::span<double> fx,
                              std::span<double> fy) {
  const double p = p_(t);
  add_pressure_forces(
      edges_, s.x.data(), s.y.data(), [p](double, double) { return p; }, s.thickness(), fx.data(),
      fy.data());
}

}  // namespace blast::solid::loads
