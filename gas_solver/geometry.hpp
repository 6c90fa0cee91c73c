// blast::gas — node integrals of simple regions: ∫ N_n over a region times the thickness,
// N_n the bilinear hat of node n (eq. 28). Used for the prescribed solid volume Vs,n(0) of a
// gas-only scene and for the charge mass of each node (rho_e times the node's share of the
// charge region).
//
// Rectangles (axis-aligned) are integrated exactly: N_n = h_i(x) h_j(y) is separable and
// the integral of a hat over an interval is a closed-form piecewise quadratic. Circles are
// integrated as ∫ h_i(x) [∫ h_j over the chord at x] dy dx: the inner integral exactly, the
// outer one with 8-point Gauss-Legendre on each cell column cut at the circle's extremes,
// after the substitution x = xc + r sin(theta) that removes the square-root endpoint
// singularity. The sum over nodes of a circle inside the grid equals pi r² t to ~1e-12
// (tests/unit/gas/test_geometry.cpp).
#pragma once

#include "common/grid/grid.hpp"

#include <array>
#include <vector>

namespace blast::gas {

struct Rectangle {
  std::array<double, 2> centre;
  std::array<double, 2> size;
};
struct Circle {
  std::array<double, 2> centre;
  double radius;
};

/// ∫ h over [lo, hi] of the 1D hat centred at xn with half-width a.
double hat_integral(double xn, double a, double lo, double hi);

/// ∫ N_n over the rectangle (clipped to the grid), times the thickness; nodes() values.
std::vector<double> node_integrals(const grid::Grid& g, const Rectangle& r);
std::vector<double> node_integrals(const grid::Grid& g, const Circle& c);

/// True if the point lies in the closed region.
bool contains(const Rectangle& r, double x, double y);
bool contains(const Circle& c, double x, double y);

/// True if the two regions share an area (touching edges do not count): two charges that
/// overlap would put the explosive of both into the shared part.
bool overlap(const Rectangle& a, const Rectangle& b);
bool overlap(const Circle& a, const Circle& b);
bool overlap(const Rectangle& r, const Circle& c);
inline bool overlap(const Circle& c, const Rectangle& r) { return overlap(r, c); }

}  // namespace blast::gas
