// The restart state of contact::Contact and contact::BroadPhase (records of
// solid_solver/restart/stream.hpp): the Verlet list and the positions it was built from, the
// skin, the friction forces of the last evaluation (their power opens the next step's), the
// walls' forces, the statistics and each pair's first-seen and last energy, so that the next
// evaluations find the same pairs in the same order and penalise the same penetrations; the
// pairs' witnesses and the slots' travels and coordinates they are measured from. The current
// boxes and the build's scratch are not state: add_forces rebuilds or updates them first.
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/restart/stream.hpp"

#include <fmt/format.h>

namespace blast::solid::contact {

void BroadPhase::save(restart::Writer& w) const {
  w.array("contact.broad.first", first_);
  w.array("contact.broad.second", second_);
  w.array("contact.broad.offsets", offsets_);
  w.array("contact.broad.order", order_);
  w.scalar("contact.broad.bin_size", bin_size_);
  w.flag("contact.broad.dense", dense_);
  w.scalar<std::int64_t>("contact.broad.bins_x", nx_);
  // What update() needs: the boxes by position, the grid, how many positions were binned.
  std::vector<double> b;
  b.reserve(4 * boxes_.size());
  for (const Box& q : boxes_) b.insert(b.end(), {q.xmin, q.ymin, q.xmax, q.ymax});
  w.array("contact.broad.boxes", b);
  w.scalar("contact.broad.origin_x", x0_);
  w.scalar("contact.broad.origin_y", y0_);
  w.size("contact.broad.buckets", buckets_);
  w.size("contact.broad.binned", binned_);
}

void BroadPhase::load(restart::Reader& r, std::size_t slots) {
  first_ = r.indices("contact.broad.first", slots);
  second_ = r.indices("contact.broad.second", slots, first_.size());
  offsets_ = r.array_any<std::int32_t>("contact.broad.offsets");
  // Empty before the first build (no pairs); else one row start per slot and the end.
  r.check(offsets_.size() == slots + 1 || (offsets_.empty() && second_.empty()),
          "contact.broad.offsets",
          fmt::format("holds {} values for {} slots and {} pairs", offsets_.size(), slots,
                      second_.size()));
  for (std::size_t p = 0; p + 1 < offsets_.size(); ++p)
    if (offsets_[p] > offsets_[p + 1])
      r.fail("contact.broad.offsets", fmt::format("decreases at {}", p));
  r.check(offsets_.empty() ||
              (offsets_.front() == 0 &&
               static_cast<std::size_t>(offsets_.back()) == second_.size()),
          "contact.broad.offsets",
          fmt::format("does not run from 0 to the {} pairs", second_.size()));
  order_ = r.indices("contact.broad.order", slots, slots);
  bin_size_ = r.finite("contact.broad.bin_size");
  dense_ = r.flag("contact.broad.dense");
  nx_ = r.scalar<std::int64_t>("contact.broad.bins_x");
  r.check(nx_ >= 1, "contact.broad.bins_x", fmt::format("is {}, not >= 1", nx_));
  const std::vector<double> b = r.array<double>("contact.broad.boxes", 4 * slots);
  boxes_.resize(slots);
  for (std::size_t q = 0; q < slots; ++q) boxes_[q] = {b[4 * q], b[4 * q + 1], b[4 * q + 2], b[4 * q + 3]};
  x0_ = r.finite("contact.broad.origin_x");
  y0_ = r.finite("contact.broad.origin_y");
  buckets_ = r.size("contact.broad.buckets");
  binned_ = r.size("contact.broad.binned");
  r.check(binned_ <= slots, "contact.broad.binned",
          fmt::format("is {}, more than the {} slots", binned_, slots));
  r.check(!dense_ || buckets_ == 0 || static_cast<std::int64_t>(buckets_) % nx_ == 0,
          "contact.broad.buckets", fmt::format("{} is not a multiple of {} bins along x", buckets_, nx_));
  r.check(dense_ || buckets_ == 0 || (buckets_ & (buckets_ - 1)) == 0, "contact.broad.buckets",
          fmt::format("{} hash buckets is not a power of two", buckets_));
  r.check(bin_size_ > 0 || binned_ == 0, "contact.broad.bin_size",
          fmt::format("is {}, not > 0 with {} binned slots", bin_size_, binned_));
  r.check(rebin(), "contact.broad.boxes",
          fmt::format("the {} binned boxes do not fit the {} bins of side {} in order",
                      binned_, buckets_, bin_size_));
}

void Contact::save(restart::Writer& w) const {
  w.scalar("contact.skin", skin_);
  w.flag("contact.valid", valid_);
  w.size("contact.built_triangles", built_triangles_);
  w.size("contact.built_nodes", built_nodes_);
  w.array("contact.slot_triangle", slot_triangle_);
  w.array("contact.slot_nodes", slot_nodes_);
  w.array("contact.nodes", nodes_);
  w.array("contact.x_ref", x_ref_);
  w.array("contact.y_ref", y_ref_);
  w.array("contact.vertex_pair_nodes", vertex_nodes_);
  w.array("contact.vertex_pair_nodes_built", vertex_built_);
  w.array("contact.friction_fx", friction_fx_);
  w.array("contact.friction_fy", friction_fy_);
  std::vector<double> walls;
  for (const auto& f : wall_force_) walls.insert(walls.end(), {f[0], f[1]});
  w.array("contact.wall_forces", walls);
  for (const std::size_t v : {stats_.triangles, stats_.candidates, stats_.tested, stats_.in_contact,
                              stats_.wall_nodes, stats_.rebuilds, stats_.updates,
                              stats_.witness_searches})
    w.size("contact.statistics.count", v);
  for (const double v :
       {stats_.energy, stats_.wall_energy, stats_.friction_power_now, stats_.friction_power})
    w.scalar("contact.statistics.value", v);
  broad_.save(w);
  w.array("contact.pair_first_seen_energy", pair_e0_);
  w.array("contact.pair_energy", pair_energy_);
  // The witnesses (docs/CONTACT.md §3) and the coordinates the next call measures the travel
  // from: not needed for the same forces (a pair asleep is one the narrow phase rejects), but
  // for the same statistics.
  w.array("contact.slot_travel", slot_travel_);
  w.array("contact.pair_wake", wake_);
  w.array("contact.pair_wake_dx", wake_dx_);
  w.array("contact.pair_wake_dy", wake_dy_);
  w.array("contact.pair_retry", retry_);
  w.size("contact.evaluations", evaluations_);
  w.array("contact.slot_xy", slot_xy_);
}

void Contact::load(restart::Reader& r, std::size_t triangles, std::size_t nodes) {
  skin_ = r.finite("contact.skin");
  valid_ = r.flag("contact.valid");
  built_triangles_ = r.size("contact.built_triangles");
  built_nodes_ = r.size("contact.built_nodes");
  slot_triangle_ = r.indices("contact.slot_triangle", triangles);
  const std::size_t slots = slot_triangle_.size();
  slot_nodes_ = r.indices("contact.slot_nodes", nodes, 3 * slots);
  nodes_ = r.indices("contact.nodes", nodes);
  // Every node's reference (none before the first build).
  x_ref_ = r.array_any<double>("contact.x_ref");
  r.check(x_ref_.empty() || x_ref_.size() == built_nodes_, "contact.x_ref",
          fmt::format("holds {} values for the {} nodes of the last build", x_ref_.size(),
                      built_nodes_));
  y_ref_ = r.array<double>("contact.y_ref", x_ref_.size());
  r.check(built_nodes_ <= nodes, "contact.built_nodes",
          fmt::format("is {}, more than the mesh's {} nodes", built_nodes_, nodes));
  // The nodes of the slots (not state: they follow from them), as the last build left them.
  node_mark_.assign(built_nodes_, 0);
  for (const std::int32_t n : slot_nodes_) {
    if (static_cast<std::size_t>(n) >= built_nodes_)
      r.fail("contact.slot_nodes",
             fmt::format("holds node {}, not one of the {} of the last build", n, built_nodes_));
    node_mark_[static_cast<std::size_t>(n)] = 1;
  }
  vertex_nodes_ = r.array_any<std::uint8_t>("contact.vertex_pair_nodes");
  vertex_built_ = r.array_any<std::uint8_t>("contact.vertex_pair_nodes_built");
  friction_fx_ = r.array_any<double>("contact.friction_fx");
  r.check(friction_fx_.size() <= nodes, "contact.friction_fx",
          fmt::format("holds {} values for {} nodes", friction_fx_.size(), nodes));
  friction_fy_ = r.array<double>("contact.friction_fy", friction_fx_.size());
  const std::vector<double> walls = r.array<double>("contact.wall_forces", 2 * walls_.size());
  for (std::size_t k = 0; k < wall_force_.size(); ++k)
    wall_force_[k] = {walls[2 * k], walls[2 * k + 1]};
  for (std::size_t* v : {&stats_.triangles, &stats_.candidates, &stats_.tested, &stats_.in_contact,
                         &stats_.wall_nodes, &stats_.rebuilds, &stats_.updates,
                         &stats_.witness_searches})
    *v = r.size("contact.statistics.count");
  for (double* v :
       {&stats_.energy, &stats_.wall_energy, &stats_.friction_power_now, &stats_.friction_power})
    *v = r.finite("contact.statistics.value");
  broad_.load(r, slots);
  // One per candidate pair (none before the first build).
  pair_e0_ = r.array<double>("contact.pair_first_seen_energy", broad_.size());
  pair_energy_ = r.array_any<double>("contact.pair_energy");
  last_hits_ = kNoHits;
  corners_kept_ = false;  // the corners' forces are not state: the next call evaluates
  r.check(pair_energy_.empty() || pair_energy_.size() == broad_.size(), "contact.pair_energy",
          fmt::format("holds {} values for {} pairs", pair_energy_.size(), broad_.size()));
  slot_travel_ = r.array_any<double>("contact.slot_travel");
  r.check(slot_travel_.size() <= slots, "contact.slot_travel",
          fmt::format("holds {} values for {} slots", slot_travel_.size(), slots));
  wake_ = r.array<double>("contact.pair_wake", broad_.size());
  wake_dx_ = r.array<double>("contact.pair_wake_dx", broad_.size());
  wake_dy_ = r.array<double>("contact.pair_wake_dy", broad_.size());
  retry_ = r.array<std::uint8_t>("contact.pair_retry", broad_.size());
  evaluations_ = r.size("contact.evaluations");
  slot_xy_ = r.array_any<double>("contact.slot_xy");
  r.check(slot_xy_.empty() || slot_xy_.size() == 6 * slots, "contact.slot_xy",
          fmt::format("holds {} values for {} slots", slot_xy_.size(), slots));
}

}  // namespace blast::solid::contact
