// The restart state of fracture::Cracks and fracture::Fracture (records of
// solid_solver/restart/stream.hpp): what the crack band and the split passes read, so that a
// model built from the same scene and loaded cracks and splits on bit for bit as the saved
// one. The parameters, the scene's wetted sides and the element-size bound are the scene's
// (the constructor's).
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/restart/stream.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <utility>

namespace blast::solid::fracture {

namespace {

/// The per-triangle doubles of the crack band, by name; C: [const] Cracks.
template <class C>
auto double_arrays(C& c) {
  using V = decltype(&c.strength);
  return std::array<std::pair<const char*, V>, 7>{{{"cracks.strength", &c.strength},
                                                   {"cracks.nx", &c.nx},
                                                   {"cracks.ny", &c.ny},
                                                   {"cracks.width", &c.width},
                                                   {"cracks.strain", &c.strain},
                                                   {"cracks.strain_max", &c.strain_max},
                                                   {"cracks.dissipated", &c.dissipated}}};
}

}  // namespace

void Cracks::save(restart::Writer& w) const {
  w.array("cracks.state", state);
  w.array("cracks.flagged", flagged);
  for (const auto& [name, v] : double_arrays(*this)) w.array(name, *v);
  w.scalar("cracks.dissipated_total", dissipated_total);
  w.size("cracks.cracked_count", cracked_count);
  w.array("cracks.ready", ready);
}

void Cracks::load(restart::Reader& r) {
  const std::size_t nt = size();
  state = r.codes("cracks.state", nt, 2);
  flagged = r.codes("cracks.flagged", nt, 2);
  for (const auto& [name, v] : double_arrays(*this)) *v = r.array<double>(name, nt);
  dissipated_total = r.finite("cracks.dissipated_total");
  cracked_count = r.size("cracks.cracked_count");
  const auto found = static_cast<std::size_t>(std::count(state.begin(), state.end(), cracked));
  r.check(cracked_count == found, "cracks.cracked_count",
          fmt::format("is {}, cracks.state has {} cracked triangles", cracked_count, found));
  ready = r.indices("cracks.ready", nt);
}

void Fracture::save(restart::Writer& w) const {
  cracks_.save(w);
  w.array("fracture.boundary.a", boundary_.a);
  w.array("fracture.boundary.b", boundary_.b);
  w.array("fracture.boundary.triangle", boundary_.triangle);
  std::vector<std::uint8_t> side(boundary_.size());
  std::ranges::transform(boundary_.side, side.begin(),
                         [](mesh::Side s) { return static_cast<std::uint8_t>(s); });
  w.array("fracture.boundary.side", side);
  w.array("fracture.boundary.local_edge", boundary_local_);
  w.array("fracture.boundary.wet", boundary_wet_);
  loads::save(w, "fracture.wetted", wetted_);
  loads::save(w, "fracture.mouths", mouths_);
  w.scalar<std::uint64_t>("fracture.wetted_version", wetted_version_);
  std::vector<std::int64_t> start{0};
  std::vector<std::int32_t> fans;
  for (const auto& fan : node_tris_) {
    fans.insert(fans.end(), fan.begin(), fan.end());
    start.push_back(static_cast<std::int64_t>(fans.size()));
  }
  w.array("fracture.fan_start", start);
  w.array("fracture.fans", fans);
  w.array("fracture.edge_mask", edge_mask_);
  w.array("fracture.face_mask", face_mask_);
  std::vector<std::uint64_t> pending(pending_.begin(), pending_.end());
  std::ranges::sort(pending);  // the set's order is not state: split passes only look up
  w.array("fracture.pending", pending);
  w.array("fracture.touched", touched_);
  w.size("fracture.split_nodes", split_nodes_);
  w.size("fracture.crack_faces", crack_faces_);
}

namespace {

/// The boundary edges with their local edge and wet flag, checked against the mesh.
void load_boundary(restart::Reader& r, std::size_t nt, std::size_t nn, mesh::BoundaryEdges& b,
                   std::vector<std::uint8_t>& local, std::vector<std::uint8_t>& wet) {
  b.a = r.indices("fracture.boundary.a", nn);
  const std::size_t n = b.a.size();
  b.b = r.indices("fracture.boundary.b", nn, n);
  b.triangle = r.indices("fracture.boundary.triangle", nt, n);
  const std::vector<std::uint8_t> side = r.codes("fracture.boundary.side", n, mesh::kSides);
  b.side.resize(n);
  std::ranges::transform(side, b.side.begin(), [](std::uint8_t s) { return mesh::Side{s}; });
  local = r.codes("fracture.boundary.local_edge", n, 3);
  wet = r.codes("fracture.boundary.wet", n, 2);
}

/// The triangles around each node, from their compressed rows.
std::vector<std::vector<std::int32_t>> load_fans(restart::Reader& r, std::size_t nt,
                                                 std::size_t nn) {
  const std::vector<std::int64_t> start = r.array<std::int64_t>("fracture.fan_start", nn + 1);
  const std::vector<std::int32_t> fans = r.indices("fracture.fans", nt);
  std::vector<std::vector<std::int32_t>> out(nn);
  r.check(start[0] == 0 && static_cast<std::size_t>(start[nn]) == fans.size(), "fracture.fan_start",
          "does not run from 0 to the length of fracture.fans");
  for (std::size_t n = 0; n < nn; ++n) {
    if (start[n] > start[n + 1]) r.fail("fracture.fan_start", fmt::format("decreases at {}", n));
    out[n].assign(fans.begin() + start[n], fans.begin() + start[n + 1]);
  }
  return out;
}

}  // namespace

void Fracture::load(restart::Reader& r) {
  const std::size_t nt = solid_.triangles(), nn = solid_.nodes();
  cracks_.load(r);
  load_boundary(r, nt, nn, boundary_, boundary_local_, boundary_wet_);
  wetted_ = loads::load_edges(r, "fracture.wetted", nn);
  mouths_ = loads::load_edges(r, "fracture.mouths", nn);
  wetted_version_ = r.scalar<std::uint64_t>("fracture.wetted_version");
  node_tris_ = load_fans(r, nt, nn);
  edge_mask_ = r.codes("fracture.edge_mask", nt, 8);
  face_mask_ = r.codes("fracture.face_mask", nt, 8);
  pending_.clear();
  for (const std::uint64_t k : r.array_any<std::uint64_t>("fracture.pending")) {
    if ((k >> 32) >= nn || (k & 0xffffffffu) >= nn)
      r.fail("fracture.pending",
             fmt::format("edge {}-{} has a node outside [0, {})", k >> 32, k & 0xffffffffu, nn));
    pending_.insert(k);
  }
  touched_ = r.indices("fracture.touched", nn);
  split_nodes_ = r.size("fracture.split_nodes");
  crack_faces_ = r.size("fracture.crack_faces");
}

}  // namespace blast::solid::fracture
