// blast::solid::fragments — what each fragment is: its area, mass, size, centre of mass and
// mean velocity at the current state (docs/FRAGMENTS.md).
#pragma once

#include "solid_solver/fragments/label.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::fem {
class Solid;
}

namespace blast::solid::fragments {

/// One fragment, measured at the current configuration.
struct Fragment {
  std::int32_t id = 0;         ///< the label (Labels::id) of its triangles
  std::int32_t triangles = 0;  ///< number of triangles
  double area = 0;             ///< m², current (deformed) area, sum of signed triangle areas
  double mass = 0;             ///< kg, rho t A₀ summed over its triangles (exactly conserved)
  double size = 0;             ///< m, equivalent sieve size: sqrt(area), see equivalent_size
  double x = 0, y = 0;         ///< m, centre of mass in the current configuration
  double vx = 0, vy = 0;       ///< m/s, mass-weighted mean velocity (momentum / mass)
};

/// The equivalent sieve size of a 2-D fragment of area `area` (m²): the side of the square
/// of equal area, sqrt(A). A square sieve of aperture s passes a square block of side s, and
/// blasted fragments are blocky rather than round (docs/FRAGMENTS.md); the diameter of the
/// circle of equal area is 2/sqrt(pi) = 1.128 times larger. Negative areas (an inverted
/// element, a bug upstream) count as 0.
double equivalent_size(double area);

/// Reference and current nodal fields, one value per node (all of the same length).
struct NodalState {
  std::span<const double> x0, y0;  ///< m, reference coordinates (masses come from these)
  std::span<const double> x, y;    ///< m, current coordinates
  std::span<const double> vx, vy;  ///< m/s, velocities
};

/// Measures every fragment of `labels` (from label(tri, nodes)). Triangle e, with nodes
/// tri[3e..3e+2] (counter-clockwise), has mass rho t A₀(e) — the three thirds the lumped mass
/// gives its nodes — its centre of mass at the mean of its current nodes (an affine map
/// carries the centroid to the centroid) and momentum m_e times the mean of its nodal
/// velocities, which equals sum(lumped m v) over the fragment's nodes. One pass over the
/// triangles, no allocation besides the result. Returns `labels.count` fragments, by id.
/// Preconditions: labels.id.size() == tri.size() / 3; node indices within `state`.
std::vector<Fragment> measure(const Labels& labels, std::span<const std::int32_t> tri,
                              const NodalState& state, double density, double thickness);

/// The same for the solid's mesh and current state (density and thickness from `s`).
std::vector<Fragment> measure(const fem::Solid& s, const Labels& labels);

/// label() on the solid's current triangles.
Labels label(const fem::Solid& s);

}  // namespace blast::solid::fragments
