// blast::solid::material — elastic constants. F, P are 2x2, row-major: {11, 12, 21, 22}.
#pragma once

#include <string_view>

namespace blast::solid::material {

enum class Plane { strain, stress };

struct Lame {
  double lambda;  ///< Pa (in plane stress: the reduced 2 lambda mu / (lambda + 2 mu))
  double mu;      ///< Pa
};

/// Lamé constants of the in-plane law. Plane stress of St. Venant–Kirchhoff is exactly the
/// 2D law with lambda* = 2 lambda mu / (lambda + 2 mu) (S33 = 0 eliminates E33).
inline Lame lame(double young, double poisson, Plane plane) {
  const double mu = young / (2 * (1 + poisson));
  const double lambda = young * poisson / ((1 + poisson) * (1 - 2 * poisson));
  if (plane == Plane::stress) return {2 * lambda * mu / (lambda + 2 * mu), mu};
  return {lambda, mu};
}

/// P-wave speed of the in-plane law: sqrt((lambda + 2 mu) / rho); plane strain
/// E(1-nu)/((1+nu)(1-2nu)rho), plane stress E/((1-nu²)rho).
double p_wave_speed(const Lame& l, double density);

}  // namespace blast::solid::material
