#include "solid_solver/contact/contact_load.hpp"

namespace blast::solid::contact {

void ContactLoad::add(const fem::Solid& s, double /*t*/, std::span<double> fx,
                      std::span<double> fy) {
  contact_.add_forces(s.mesh().tri, active_, s.x, s.y, s.vx, s.vy, s.thickness(), fx, fy);
}

std::vector<std::uint8_t> triangles_with_free_edge(const mesh::Mesh& m) {
  const mesh::BoundaryEdges edges = mesh::boundary_edges(m, {});
  std::vector<std::uint8_t> active(m.triangles(), 0);
  for (const std::int32_t e : edges.triangle) active[static_cast<std::size_t>(e)] = 1;
  return active;
}

}  // namespace blast::solid::contact
