// blast::gas::Detonation — programmed burn of the scene's charges (docs/DESIGN.md §5,
// docs/CHARGES.md).
//
// Each charge k has its own region, explosive, initiation point x_k and initiation time t_k.
// Its burn front runs from x_k at the charge's velocity of detonation: node n burns for
// charge k at t_nk = t_k + |x_n - x_k| / VOD_k, never before t_k. Its charge is the
// explosive's density times its share of the charge region, m_nk = rho_k ∫ N_n over the
// region times the thickness (exact for rectangles, quadrature for circles: geometry.hpp),
// so the charges of k sum to rho_k times the region's area and thickness. When the front of
// charge k reaches node n the node gains m_nk and Q_k m_nk (the heat of explosion) as
// internal energy. The charges burn independently: a node shared by two charges (decks in
// neighbouring cells) receives each one's share at that charge's own burn time.
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/geometry.hpp"
#include "gas_solver/state.hpp"

#include <array>
#include <cassert>
#include <cstdint>
#include <span>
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
  Detonation(const grid::Grid& g, std::span<const Charge> charges);
  Detonation(const grid::Grid& g, const Charge& c) : Detonation(g, std::span<const Charge>(&c, 1)) {}

  /// One node's burn for one charge: when, where, how much.
  struct Burn {
    double time;          ///< s
    std::size_t node;
    double mass;          ///< kg
    double energy;        ///< J
    std::uint32_t charge; ///< index into the charges given
    double volume;        ///< m³ of explosive at the node (its share of the region)
  };
  struct Released {
    double mass = 0.0;
    double energy = 0.0;
    std::size_t nodes = 0;
  };
  /// Releases every burn whose time is <= t (once each): the node gains the mass and energy,
  /// and its explosive's volume becomes pore volume (s.Vx, s.Vp; docs/GAS.md, "The peak
  /// pressure under refinement").
  Released release_until(double t, State& s);
  /// s.Vx = the explosive volume of every burn not yet released; the gas's porosity floor
  /// (gas.porosity_floor) for the pore volumes release_until sets.
  void place_unburnt(State& s, double porosity_floor);

  double total_mass() const { return total_mass_; }
  double total_energy() const { return total_energy_; }
  /// Node burns released so far (all charges).
  std::size_t burnt() const { return next_; }
  /// Node burns in all (a node in two charges' regions counts twice).
  std::size_t charge_nodes() const { return burns_.size(); }
  std::size_t charges() const { return charge_mass_.size(); }
  /// The explosive mass of charge k (kg).
  double charge_mass(std::size_t k) const { return charge_mass_[k]; }
  /// The velocity of detonation of charge k (m/s).
  double vod(std::size_t k) const { return vod_[k]; }
  /// Burn time of the last node of all charges (inf without a charge).
  double end_time() const;
  /// The burns in the order they happen (time ascending).
  const std::vector<Burn>& burns() const { return burns_; }
  /// Explosive mass per node, all charges summed (0 outside every charge).
  const std::vector<double>& node_mass() const { return mass_; }
  /// The porosity floor place_unburnt was given.
  double porosity_floor() const { return porosity_floor_; }
  /// The restart state (gas_solver/checkpoint.hpp): `burnt` burns released, in burns() order
  /// (at most charge_nodes()), and place_unburnt's porosity floor.
  void restore(std::size_t burnt, double porosity_floor) {
    assert(burnt <= burns_.size() && "the caller checks the restart file's count");
    next_ = burnt;
    porosity_floor_ = porosity_floor;
  }

 private:
  std::vector<Burn> burns_;
  std::vector<double> mass_;
  std::vector<double> charge_mass_;
  std::vector<double> vod_;  ///< per charge, m/s
  std::size_t next_ = 0;
  double porosity_floor_ = 0.0;
  double total_mass_ = 0.0;
  double total_energy_ = 0.0;
};

}  // namespace blast::gas
