// The tracer test model: per G-node a quantity z (J) fed by a source and decaying,
//   dz/dt = source - rate z,
// integrated exactly over each sub-step h:  z(t+h) = s/r + (z - s/r) e^{-r h}. What entered
// (source N t), what is stored (sum z) and what decayed (the integral of rate z, also exact)
// balance to round-off: the energy budget of a participant that only writes.
#pragma once

#include <cmath>
#include <string>

namespace blast::testing::tracer {

/// The model's parameters; their defaults are the scene keys' (schema.cpp).
struct Params {
  std::string field = "tracer";  ///< the interface field it writes
  double source = 1.0;           ///< s, W per G-node
  double rate = 100.0;           ///< r, 1/s
  double time_step = 1e-6;       ///< own sub-step, s
};

/// One node over one sub-step: the new z and the integral of rate z over the step.
struct Step {
  double z;
  double decayed;
};

inline Step step(double z0, double s, double r, double h) {
  const double rh = r * h;
  // phi = ∫0^h e^{-r(h-u)} du = (1 - e^{-rh})/r, and h - phi, without cancellation for small rh
  const double phi = rh > 0.0 ? -std::expm1(-rh) / r : h;
  const double h_minus_phi =
      rh < 1e-3 ? h * rh * (0.5 - rh / 6.0 + rh * rh / 24.0 - rh * rh * rh / 120.0) : h - phi;
  const double decay = rh > 0.0 ? -std::expm1(-rh) : 0.0;  // 1 - e^{-rh}
  // ∫ r z = r [z0 phi + s ∫0^h phi(u) du] = z0 (1 - e^{-rh}) + s (h - phi)
  return {z0 * (1.0 - decay) + s * phi, z0 * decay + s * h_minus_phi};
}

}  // namespace blast::testing::tracer
