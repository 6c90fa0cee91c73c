// S1 (docs/PHYSICS.md §4): a smooth pulse travelling along a bar (nu = 0, rollers top and
// bottom: one-dimensional waves) converges at O(h²) in displacement, the time step a fixed
// fraction of the CFL bound.
#include "solid_solver/fem/solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::solid::fem {
namespace {

double bar_error(int nx) {
  const double L = 1.0, E = 1e9, rho = 1000, c = std::sqrt(E / rho);  // nu = 0: c = sqrt(E/rho)
  const double A = 1e-9, w = 0.1, x0 = 0.3, T = 0.3 / c;  // amplitude tiny: linear regime
  auto g = [&](double s) { return A * std::exp(-((s - x0) / w) * ((s - x0) / w)); };
  auto dg = [&](double s) { return -2 * (s - x0) / (w * w) * g(s); };
  const double h = L / nx;
  mesh::Mesh m = mesh::structured_rectangle(0, 0, L, 2 * h, nx, 2);
  Solid s(std::move(m), material::StVenantKirchhoff{material::lame(E, 0.0, material::Plane::strain)},
          rho, 1.0);
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double X = s.mesh().x[n];
    s.x[n] = X + g(X);   // u(X, 0) = g(X), v = -c g'(X): a pulse travelling in +x
    s.vx[n] = -c * dg(X);
    s.constrain(n, false, true);  // rollers: uy = 0 everywhere
  }
  s.compute_forces(0.0, false);
  const int steps = static_cast<int>(std::ceil(T / (0.5 * h / c)));  // Courant 0.5
  const double dt = T / steps;
  for (int k = 1; k <= steps; ++k) s.step(dt, k * dt, false);
  double err = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double X = s.mesh().x[n];
    err = std::max(err, std::abs(s.x[n] - X - g(X - c * T)));
  }
  return err / A;
}

TEST(S1BarWave, DisplacementConvergesAtSecondOrder) {
  const int n[3] = {100, 200, 400};
  double e[3];
  for (int k = 0; k < 3; ++k) e[k] = bar_error(n[k]);
  for (int k = 0; k < 2; ++k) {
    const double order = std::log(e[k] / e[k + 1]) / std::log(2.0);
    std::printf("S1: h = L/%d -> L/%d: max error %.3e -> %.3e, observed order %.3f\n", n[k],
                n[k + 1], e[k], e[k + 1], order);
    EXPECT_NEAR(order, 2.0, 0.2);
  }
}

}  // namespace
}  // namespace blast::solid::fem
