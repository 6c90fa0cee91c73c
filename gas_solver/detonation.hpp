// blast::gas::Detonation — programmed burn of one charge (docs/DESIGN.md §5).
//
// The burn front runs from the initiation point at the velocity of detonation; node n burns
// at t_n = t_0 + |x_n - x_init| / VOD. Its charge is the explosive's density times its share
// of the charge region, m_n = rho_e ∫ N_n over the region times the thickness (exact for
// rectangles, quadrature for circles: geometry.hpp), so the charges sum to rho_e times the
// region's area and thickness. When the front reaches a node the node gains m_n and
// Q_e m_n (the heat of explosion) as internal energy.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/geometry.hpp"
#include "gas_solver/state.hpp"

#include <array>
#include <variant>
#include <vector>

namespace blast::gas {

struct Charge {
  std::variant<Rectangle, Circle> region;
  double density = 850.0;    ///< kg/m³
  double vod = 1725.0;       ///< m/s
  double heat = 3.7e6;       ///< Q_e, J/kg
  std::array<double, 2> initiation{0.0, 0.0};  ///< m
  double initiation_time = 0.0;                ///< s
};

class Detonation {
 public:
  Detonation() = default;
  Detonation(const grid::Grid& g, const Charge& c);

  struct Released {
    double mass = 0.0;
    double energy = 0.0;
    std::size_t nodes = 0;
  };
  /// Releases every node whose burn time is <= t (once each).
  Released release_until(double t, State& s);

  double total_mass() const { return total_mass_; }
  double total_energy() const { return total_mass_ * heat_; }
  std::size_t burnt() const { return next_; }
  std::size_t charge_nodes() const { return order_.size(); }
  /// Burn time of the last charge node (inf without a charge).
  double end_time() const;
  const std::vector<double>& node_mass() const { return mass_; }

 private:
  std::vector<std::size_t> order_;  ///< charge nodes by burn time
  std::vector<double> time_;        ///< their burn times, ascending
  std::vector<double> mass_;        ///< m_n for every node (0 outside the charge)
  std::size_t next_ = 0;
  double heat_ = 0.0;
  double total_mass_ = 0.0;
};

}  // namespace blast::gas
