// blast::solid::contact — contact as an fem::ExternalLoad: an adapter so that a Solid can
// be stepped with contact before the lead wires it into the solver (docs/CONTACT.md §8).
// The load is evaluated after the drift, so friction sees the mid-step velocities
// v^{n+1/2} of the kick–drift–kick scheme.
#pragma once

#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/solid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::contact {

/// Adds the contact forces of `contact` on the Solid's current state; `active` has one flag
/// per triangle (resize it and call contact().invalidate() when the mesh changes).
class ContactLoad : public fem::ExternalLoad {
 public:
  ContactLoad(Contact& contact, std::vector<std::uint8_t> active)
      : contact_(contact), active_(std::move(active)) {}
  void add(const fem::Solid& s, double t, std::span<double> fx, std::span<double> fy) override;
  Contact& contact() { return contact_; }
  std::vector<std::uint8_t>& active() { return active_; }

 private:
  Contact& contact_;
  std::vector<std::uint8_t> active_;
};

/// One flag per triangle: 1 for the triangles with a free (boundary) edge.
std::vector<std::uint8_t> triangles_with_free_edge(const mesh::Mesh& m);

}  // namespace blast::solid::contact
