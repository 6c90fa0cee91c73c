// The restart state of fem::Solid and fem::Erosion (solid_solver/restart/stream.hpp): every
// member that the next steps read, so that a Solid built from the same scene and loaded
// steps on bit for bit as the one that was saved. Scratch (the force workspace) is not
// state: the node -> corner lists are rebuilt from the loaded connectivity.
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/restart/stream.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>

namespace blast::solid::fem {

template <class S>
auto Solid::restart_arrays(S& s) {
  using V = decltype(&s.x);        // std::vector<double>*, const for a const Solid
  using D = decltype(&s.strain_);  // double*, const for a const Solid
  struct Arrays {
    std::array<std::pair<const char*, V>, 8> elements;
    std::array<std::pair<const char*, V>, 11> nodes;
    std::array<std::pair<const char*, D>, 13> scalars;
  };
  return Arrays{{{{"solid.b0", &s.b0_},
                  {"solid.b1", &s.b1_},
                  {"solid.b2", &s.b2_},
                  {"solid.c0", &s.c0_},
                  {"solid.c1", &s.c1_},
                  {"solid.c2", &s.c2_},
                  {"solid.volume", &s.vol_},
                  {"solid.live_volume", &s.live_vol_}}},
                {{{"solid.x", &s.x},
                  {"solid.y", &s.y},
                  {"solid.vx", &s.vx},
                  {"solid.vy", &s.vy},
                  {"solid.fx", &s.fx},
                  {"solid.fy", &s.fy},
                  {"solid.fex", &s.fex},
                  {"solid.fey", &s.fey},
                  {"solid.mass", &s.mass},
                  {"solid.imx", &s.imx},
                  {"solid.imy", &s.imy}}},
                {{{"solid.eroded_energy", &s.eroded_energy_},
                  {"solid.strain_energy", &s.strain_},
                  {"solid.external_work", &s.external_work_},
                  {"solid.damping_work", &s.damping_work_},
                  {"solid.last_dt", &s.last_dt_},
                  {"solid.step_change", &s.step_change_},
                  {"solid.contact_energy", &s.contact_energy_},
                  {"solid.friction_power", &s.friction_power_},
                  {"solid.friction_work", &s.friction_work_},
                  {"solid.wall_fx", &s.wall_fx_},
                  {"solid.wall_fy", &s.wall_fy_},
                  {"solid.wall_ix", &s.wall_ix_},
                  {"solid.wall_iy", &s.wall_iy_}}}};
}

void Solid::save(restart::Writer& w) const {
  w.array("solid.mesh.x", mesh_.x);
  w.array("solid.mesh.y", mesh_.y);
  w.array("solid.mesh.tri", mesh_.tri);
  const auto named = restart_arrays(*this);
  for (const auto& [name, v] : named.elements) w.array(name, *v);
  w.array("solid.eroded", eroded_);
  for (const auto& [name, v] : named.nodes) w.array(name, *v);
  for (const auto& [name, v] : named.scalars) w.scalar(name, *v);
  w.flag("solid.searching", searching_);
  w.flag("solid.contact_in_force", fc_in_f_);
  w.scalar<std::uint64_t>("solid.mesh_version", mesh_version_);
  w.size("solid.contact_pairs", contact_pairs_);
  w.array("solid.contact_mask", active_);
  w.array("solid.contact_fx", fcx_);
  w.array("solid.contact_fy", fcy_);
  w.flag("solid.has_contact", contact_ != nullptr);
  if (contact_ != nullptr) contact_->save(w);
}

void Solid::load(restart::Reader& r) {
  // Splits only add nodes: a state holds at least the mesh's nodes as built. Not the current
  // count: an implicit window's checkpoint is restored into a solid that split since.
  const std::size_t nt = triangles(), scene_nodes = scene_nodes_;
  mesh_.x = r.array_any<double>("solid.mesh.x");
  const std::size_t nn = mesh_.x.size();
  r.check(nn >= scene_nodes, "solid.mesh.x",
          fmt::format("holds {} nodes, fewer than the scene's mesh ({}): the state of another "
                      "mesh",
                      nn, scene_nodes));
  mesh_.y = r.array<double>("solid.mesh.y", nn);
  mesh_.tri = r.indices("solid.mesh.tri", nn, 3 * nt);
  const auto named = restart_arrays(*this);
  for (const auto& [name, v] : named.elements) *v = r.array<double>(name, nt);
  eroded_ = r.codes("solid.eroded", nt, 2);
  for (const auto& [name, v] : named.nodes) *v = r.array<double>(name, nn);
  for (const auto& [name, v] : named.scalars) *v = r.finite(name);
  searching_ = r.flag("solid.searching");
  fc_in_f_ = r.flag("solid.contact_in_force");
  mesh_version_ = r.scalar<std::uint64_t>("solid.mesh_version");
  contact_pairs_ = r.size("solid.contact_pairs");
  active_ = r.codes("solid.contact_mask", contact_ != nullptr ? nt : 0, 2);
  fcx_ = r.array_any<double>("solid.contact_fx");
  r.check(fcx_.empty() || fcx_.size() == nn, "solid.contact_fx",
          fmt::format("holds {} values for {} nodes", fcx_.size(), nn));
  fcy_ = r.array<double>("solid.contact_fy", fcx_.size());
  r.check(!fc_in_f_ || fcx_.size() == nn, "solid.contact_in_force",
          "is set without the contact forces it says are in the total");
  const bool has_contact = r.flag("solid.has_contact");
  r.check(has_contact == (contact_ != nullptr), "solid.has_contact",
          has_contact ? "the state has contact, the scene's solid none"
                      : "the scene's solid has contact, the state none");
  if (contact_ != nullptr) contact_->load(r, nt, nn);
  work_.corners_stale = true;  // the node -> corner lists of the loaded connectivity
}

void Erosion::save(restart::Writer& w) const {
  w.scalar("erosion.initial_altitude", h0_);
  w.size("erosion.count", count_);
  w.size("erosion.weakest.triangle", weakest_.triangle);
  w.scalar("erosion.weakest.ratio", weakest_.ratio);
  w.scalar("erosion.weakest.area_ratio", weakest_.area_ratio);
}

void Erosion::load(restart::Reader& r, const Solid& s) {
  h0_ = r.finite("erosion.initial_altitude");
  count_ = r.size("erosion.count");
  std::size_t eroded = 0;
  for (const std::uint8_t e : s.eroded()) eroded += e;
  r.check(count_ == eroded, "erosion.count",
          fmt::format("is {}, the solid's state has {} triangles eroded", count_, eroded));
  weakest_.triangle = r.size("erosion.weakest.triangle");
  r.check(weakest_.triangle < s.triangles(), "erosion.weakest.triangle",
          fmt::format("is {}, the mesh has {} triangles", weakest_.triangle, s.triangles()));
  weakest_.ratio = r.scalar<double>("erosion.weakest.ratio");  // inf before the first check
  weakest_.area_ratio = r.scalar<double>("erosion.weakest.area_ratio");
}

}  // namespace blast::solid::fem
