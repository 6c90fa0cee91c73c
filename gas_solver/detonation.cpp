#include "gas_solver/detonation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace blast::gas {

Detonation::Detonation(const grid::Grid& g, const Charge& c) : heat_(c.heat) {
  const std::vector<double> share =
      std::visit([&](const auto& region) { return node_integrals(g, region); }, c.region);
  mass_.assign(g.node_count(), 0.0);
  std::vector<std::pair<double, std::size_t>> burn;
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) {
      const std::size_t n = g.node(i, j);
      if (share[n] <= 0.0) continue;
      mass_[n] = c.density * share[n];
      const double d = std::hypot(g.x(i) - c.initiation[0], g.y(j) - c.initiation[1]);
      burn.emplace_back(c.initiation_time + d / c.vod, n);  // the burn front at the VOD
    }
  std::sort(burn.begin(), burn.end());
  for (const auto& [t, n] : burn) {
    time_.push_back(t);
    order_.push_back(n);
  }
  total_mass_ = std::accumulate(mass_.begin(), mass_.end(), 0.0);
}

Detonation::Released Detonation::release_until(double t, State& s) {
  Released out;
  while (next_ < order_.size() && time_[next_] <= t) {
    const std::size_t n = order_[next_++];
    s.M[n] += mass_[n];           // the explosive becomes gas at the node
    s.U[n] += heat_ * mass_[n];   // and releases Q_e m_n
    out.mass += mass_[n];
    out.energy += heat_ * mass_[n];
    ++out.nodes;
  }
  return out;
}

double Detonation::end_time() const {
  return time_.empty() ? std::numeric_limits<double>::infinity() : time_.back();
}

}  // namespace blast::gas
