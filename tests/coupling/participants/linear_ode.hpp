// The linear test model of the coupling runtime: per interface node n,
//   solid:  dx_n/dt = -a_n x_n + b_n y_n        (x is the field "solid_volume")
//   gas:    dy_n/dt =  c_n x_n - d_n y_n        (y is the field "pressure")
// with rate_n = rate (1 + spread n / (N - 1)) and gain_n likewise. Each participant
// integrates its own equation exactly for a partner value that is constant or linear in
// time over a sub-step, so the only error left in a coupled run is the coupling error,
// first order in the window for the explicit schemes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

namespace blast::testing {

struct LinearOde {
  double rate = 0.0;    ///< decay rate r >= 0 (1/s)
  double gain = 0.0;    ///< coupling gain g (1/s)
  double spread = 0.0;  ///< node-to-node variation of rate and gain

  double scale(std::size_t node, std::size_t nodes) const {
    return nodes > 1 ? 1.0 + spread * static_cast<double>(node) / static_cast<double>(nodes - 1)
                     : 1.0;
  }

  /// Exact solution of u' = -r u + g f(t) over [0, h], f linear from f0 to f1.
  static double step(double u0, double r, double g, double f0, double f1, double h) {
    const double rh = r * h;
    double phi1, phi2;  // ∫0^h e^{-r(h-s)} ds  and  ∫0^h e^{-r(h-s)} s/h ds
    if (rh < 1e-4) {
      phi1 = h * (1.0 - rh / 2.0 + rh * rh / 6.0 - rh * rh * rh / 24.0);
      phi2 = h * (0.5 - rh / 6.0 + rh * rh / 24.0 - rh * rh * rh / 120.0);
    } else {
      phi1 = -std::expm1(-rh) / r;
      phi2 = (h - phi1) / rh;
    }
    return u0 * std::exp(-rh) + g * (f0 * phi1 + (f1 - f0) * phi2);
  }

  /// What a constant source S switched on at t_s adds to u over [t0, t0 + h] (exact):
  /// S ∫ e^{-r(t0 + h - s)} ds over the part of the sub-step after t_s.
  static double source_step(double r, double S, double t_s, double t0, double h) {
    const double on = std::min(h, t0 + h - t_s);  // the sub-step's time after t_s
    if (S == 0.0 || on <= 0.0) return 0.0;
    return S * (r * on < 1e-8 ? on : -std::expm1(-r * on) / r);
  }
};

/// Exact solution of the coupled pair z' = A z, A = [[-a, b], [c, -d]], at time t from
/// z0 = (x0, y0): exp(A t) = e^{m t} [cosh(s t) I + sinh(s t)/s (A - m I)], s complex when
/// b c is negative.
inline std::array<double, 2> coupled_exact(double a, double b, double c, double d, double x0,
                                           double y0, double t) {
  const double m = -(a + d) / 2.0;
  const std::complex<double> s = std::sqrt(std::complex<double>((a - d) * (a - d) / 4.0 + b * c));
  const double ch = std::cosh(s * t).real(), sh_s = (std::sinh(s * t) / s).real();
  const double e = std::exp(m * t);
  return {e * (ch * x0 + sh_s * ((-a - m) * x0 + b * y0)),
          e * (ch * y0 + sh_s * (c * x0 + (-d - m) * y0))};
}

/// The same pair with the sources (sx, sy) switched on at t_s <= t (exact): z(t) = e^{At} z0 +
/// A^{-1} (e^{A (t - t_s)} - I) s.
inline std::array<double, 2> coupled_exact_with_source(double a, double b, double c, double d,
                                                       double x0, double y0, double sx,
                                                       double sy, double t_s, double t) {
  const auto z = coupled_exact(a, b, c, d, x0, y0, t);
  const auto e = coupled_exact(a, b, c, d, sx, sy, t - t_s);
  const double det = a * d - b * c;  // det A
  const double ux = e[0] - sx, uy = e[1] - sy;  // (e^{A(t - t_s)} - I) s
  // A^{-1} = [[-d, -b], [-c, -a]] / det A
  return {z[0] + (-d * ux - b * uy) / det, z[1] + (-c * ux - a * uy) / det};
}

}  // namespace blast::testing
