#include "gas_solver/solver.hpp"

#include "gas_solver/step8.hpp"
#include "gas_solver/update.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace blast::gas {

GasSolver::GasSolver(const grid::Grid& g, const Params& p, const Eos& e,
                     std::span<const Charge> charges)
    : grid(g), prm(p), eos(e), s(g) {
  if (!charges.empty()) detonation = Detonation(g, charges);
  if (prm.open_boundary) open = OpenBoundary(g, prm, eos);
  rho_a_ = prm.ambient_pressure > 0.0
               ? density_at(eos, prm.ambient_pressure, prm.ambient_temperature)
               : 0.0;
}

void GasSolver::set_solid_volume(std::span<const double> Vs0) {
  if (Vs0.size() != s.Vs0.size())
    throw GasError(fmt::format("solid_volume has {} values, the G-mesh {} nodes", Vs0.size(),
                               s.Vs0.size()));
  for (std::size_t n = 0; n < Vs0.size(); ++n) {
    const double v = Vs0[n];
    // Fragments in penalty contact overlap a little (docs/CONTACT.md), so the mapped solid
    // volume of a node can exceed the node's volume by the overlap: it is clamped, and the
    // largest excess is kept for the log. More than kMaxOverlap of a node is not contact
    // but interpenetration (contact off, or a step far too large): an error.
    constexpr double kMaxOverlap = 0.5;
    if (!std::isfinite(v) || v < -1e-12 * s.V[n] || v > s.V[n] * (1.0 + kMaxOverlap))
      throw GasError(fmt::format(
          "the field \"solid_volume\" at G-node ({}, {}) is {:.6e} m³, outside [0, (1 + {}) "
          "V_n = {:.6e}] m³ (V_n = {:.6e} m³); the other participant (the solid) wrote it, the "
          "gas did not compute it{}",
          n % (grid.nx + 1), n / (grid.nx + 1), v, kMaxOverlap, (1.0 + kMaxOverlap) * s.V[n],
          s.V[n], v > s.V[n] ? ": the solid's fragments interpenetrate (is solid.contact off?)" : ""));
    max_overlap_ = std::max(max_overlap_, v / s.V[n] - 1.0);
    s.Vs0[n] = std::clamp(v, 0.0, s.V[n]);  // step 2
  }
}

void GasSolver::initialise(std::span<const double> Vs0, double t0) {
  set_solid_volume(Vs0);
  detonation.place_unburnt(s, prm.porosity_floor);  // docs/GAS.md: the explosive holds its pores
  t = t0;
  const double Ta = prm.ambient_temperature;
  for (std::size_t n = 0; n < s.M.size(); ++n) {  // step 1: ambient gas in the pores
    const double Vs = s.Vs0[n] * std::exp(-prm.ambient_pressure * prm.inv_lambda);  // step 3
    const double Vraw = s.V[n] - Vs - s.Vx[n];  // step 4, the unburnt explosive excluded
    s.Vp[n] = std::max(Vraw, prm.porosity_floor * s.V[n]);
    s.phi[n] = std::max(0.0, Vraw / s.V[n]);
    s.M[n] = rho_a_ * s.Vp[n];
    s.U[n] = std::visit([&](const auto& law) { return law.internal_energy(Ta, s.M[n]); }, eos);
    s.p[n] = prm.ambient_pressure;
  }
  // step 8 at the initial state: consistent rho, T, e, c_e² (and p = p_a to round-off)
  const Step8Stats st = solve_pressures(eos, grid, prm, s);
  if (!st.ok) throw GasError("initial state: " + st.failure);
  balance = Balance{};
  balance.initial_mass = std::accumulate(s.M.begin(), s.M.end(), 0.0);
  balance.initial_energy = std::accumulate(s.U.begin(), s.U.end(), 0.0);
  // charges already burnt at t0 (an initiation time before the start)
  finish_step(t0);
}

void GasSolver::finish_step(double t_new) {
  const Detonation::Released r = detonation.release_until(t_new, s);  // burn front (DESIGN §5)
  balance.released_mass += r.mass;
  balance.released_energy += r.energy;
  if (prm.open_boundary) {  // the boundary at ambient; what came there left
    const OpenBoundary::Escaped e = open.apply(prm, s);
    balance.escaped_mass += e.mass;
    balance.escaped_energy += e.energy;
  }
  const Step8Stats st = solve_pressures(eos, grid, prm, s);  // steps 2-4 and 8
  counters.step8_iterations += st.iterations;
  counters.step8_max_iterations = std::max(counters.step8_max_iterations, st.max_iterations);
  balance.work += st.work;
  counters.step8_isentropic_work += st.isentropic_work_nodes;
  if (st.isentropic_work_nodes > 0 && !warned_isentropic_work_) {  // once per run, in the log
    warned_isentropic_work_ = true;
    fmt::print(
        "gas: at t = {:.6e} s, G-node ({}, {}): the pore volume changed so much in one step that "
        "the work (p_old + p) dVp / 2 has no usable root; such nodes take the work along the "
        "isentrope (docs/GAS.md; counted per window in gas.step8_isentropic_work). Many of them "
        "mean the coupling window is long for the rock's motion: shorten coupling.window\n",
        t_new, st.first_isentropic_node % (grid.nx + 1), st.first_isentropic_node / (grid.nx + 1));
  }
  if (!st.ok) throw GasError(fmt::format("at t = {:.6e} s: {}", t_new, st.failure));
  t = t_new;
}

Diagnostics GasSolver::diagnostics() const {
  Diagnostics d{};
  d.mass = std::accumulate(s.M.begin(), s.M.end(), 0.0);
  d.energy = std::accumulate(s.U.begin(), s.U.end(), 0.0);
  d.work = balance.work;
  d.escaped_mass = balance.escaped_mass;
  d.released_mass = balance.released_mass;
  d.peak_pressure = *std::max_element(s.p.begin(), s.p.end());
  const double m_ref = std::max(balance.initial_mass + balance.released_mass, 1e-300);
  const double e_ref = std::max(balance.initial_energy + balance.released_energy, 1e-300);
  d.mass_error = (d.mass + balance.escaped_mass + balance.clipped_mass - balance.released_mass -
                  balance.initial_mass) / m_ref;
  d.energy_error = (d.energy + balance.work + balance.escaped_energy - balance.released_energy -
                    balance.initial_energy) / e_ref;
  return d;
}

}  // namespace blast::gas
