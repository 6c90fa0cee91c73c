#include "gas_solver/boundary.hpp"

#include <algorithm>
#include <cmath>

namespace blast::gas {

OpenBoundary::OpenBoundary(const grid::Grid& g, const Params& prm, const Eos& eos) {
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i)
      if (g.on_boundary(i, j)) nodes_.push_back(g.node(i, j));
  rho_a_ = prm.ambient_pressure > 0.0 ? density_at(eos, prm.ambient_pressure, prm.ambient_temperature)
                                      : 0.0;
  u_a_ = cv_of(eos) * prm.ambient_temperature;
}

double OpenBoundary::ambient_mass(const Params& prm, const State& s, std::size_t n) const {
  const double Vs = s.Vs0[n] * std::exp(-prm.ambient_pressure * prm.inv_lambda);  // eq. 34
  return rho_a_ * std::max(s.V[n] - Vs, prm.porosity_floor * s.V[n]);
}

OpenBoundary::Escaped OpenBoundary::apply(const Params& prm, State& s) const {
  Escaped out;
  for (const std::size_t n : nodes_) {
    const double M = ambient_mass(prm, s, n);
    const double U = u_a_ * M;
    out.mass += s.M[n] - M;
    out.energy += s.U[n] - U;
    s.M[n] = M;
    s.U[n] = U;
  }
  return out;
}

}  // namespace blast::gas
