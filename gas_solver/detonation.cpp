#include "gas_solver/detonation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace blast::gas {
namespace {

/// The burns of one charge, unsorted.
void add_burns(const grid::Grid& g, const Charge& c, std::uint32_t k,
               std::vector<Detonation::Burn>& out) {
  const std::vector<double> share =
      std::visit([&](const auto& region) { return node_integrals(g, region); }, c.region);
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      if (share[n] <= 0.0) continue;
      const double m = c.density * share[n];
      const double d = std::hypot(g.x(i) - c.initiation[0], g.y(j) - c.initiation[1]);
      out.push_back({c.initiation_time + d / c.vod, n, m, c.heat * m, k, share[n]});  // the VOD
    }
}

}  // namespace

Detonation::Detonation(const grid::Grid& g, std::span<const Charge> charges)
    : mass_(g.node_count(), 0.0), charge_mass_(charges.size(), 0.0) {
  for (std::size_t k = 0; k < charges.size(); ++k) {
    add_burns(g, charges[k], static_cast<std::uint32_t>(k), burns_);
    vod_.push_back(charges[k].vod);
  }
  // by time; ties by charge and node, so that the order is the same on every machine
  std::sort(burns_.begin(), burns_.end(), [](const Burn& a, const Burn& b) {
    if (a.time != b.time) return a.time < b.time;
    return a.charge != b.charge ? a.charge < b.charge : a.node < b.node;
  });
  for (const Burn& b : burns_) {
    mass_[b.node] += b.mass;
    charge_mass_[b.charge] += b.mass;
    total_mass_ += b.mass;
    total_energy_ += b.energy;
  }
}

Detonation::Released Detonation::release_until(double t, State& s) {
  Released out;
  while (next_ < burns_.size() && burns_[next_].time <= t) {
    const Burn& b = burns_[next_++];
    s.M[b.node] += b.mass;    // the explosive becomes gas at the node
    s.U[b.node] += b.energy;  // and releases Q_e m
    // in the volume the explosive held, pore volume from now on: step 8 starts from the node's
    // pore volume at p_old without it, so that the freed volume is no work (docs/GAS.md)
    const std::size_t n = b.node;
    s.Vx[n] = std::max(0.0, s.Vx[n] - b.volume);
    s.Vp[n] = std::max(s.V[n] - s.Vx[n] - s.Vs0[n] * s.Es[n], porosity_floor_ * s.V[n]);
    out.mass += b.mass;
    out.energy += b.energy;
    ++out.nodes;
  }
  return out;
}

void Detonation::place_unburnt(State& s, double porosity_floor) {
  porosity_floor_ = porosity_floor;
  std::fill(s.Vx.begin(), s.Vx.end(), 0.0);
  for (std::size_t k = next_; k < burns_.size(); ++k) s.Vx[burns_[k].node] += burns_[k].volume;
}

double Detonation::end_time() const {
  return burns_.empty() ? std::numeric_limits<double>::infinity() : burns_.back().time;
}

}  // namespace blast::gas
