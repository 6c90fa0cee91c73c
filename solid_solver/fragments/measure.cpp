// Per-fragment area, mass, size, centre of mass and mean velocity (see measure.hpp).
#include "solid_solver/fragments/measure.hpp"

#include "solid_solver/fem/solid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::solid::fragments {
namespace {

/// Twice the signed area of the triangle (i, j, k) with coordinates (x, y).
double twice_area(std::span<const double> x, std::span<const double> y, std::int32_t i,
                  std::int32_t j, std::int32_t k) {
  return (x[j] - x[i]) * (y[k] - y[i]) - (x[k] - x[i]) * (y[j] - y[i]);
}

}  // namespace

double equivalent_size(double area) {
  return std::sqrt(std::max(area, 0.0));
}  // x = sqrt(A)

std::vector<Fragment> measure(const Labels& labels, std::span<const std::int32_t> tri,
                              const NodalState& s, double density, double thickness) {
  assert(labels.id.size() * 3 == tri.size() && "one label per triangle");
  assert(s.x0.size() == s.x.size() && s.y0.size() == s.x.size() && s.y.size() == s.x.size());
  assert(s.vx.size() == s.x.size() && s.vy.size() == s.x.size());
  std::vector<Fragment> f(static_cast<std::size_t>(labels.count));
  for (std::size_t k = 0; k < f.size(); ++k) f[k].id = static_cast<std::int32_t>(k);

  // Sums over the triangles: area, mass, first moments of mass and momentum.
  for (std::size_t e = 0; e < labels.id.size(); ++e) {
    const std::int32_t i = tri[3 * e], j = tri[3 * e + 1], k = tri[3 * e + 2];
    Fragment& g = f[static_cast<std::size_t>(labels.id[e])];
    const double m = density * thickness * 0.5 * twice_area(s.x0, s.y0, i, j, k);  // rho t A₀
    g.triangles += 1;
    g.area += 0.5 * twice_area(s.x, s.y, i, j, k);
    g.mass += m;
    g.x += m * (s.x[i] + s.x[j] + s.x[k]) / 3;  // centroid of the current triangle
    g.y += m * (s.y[i] + s.y[j] + s.y[k]) / 3;
    g.vx += m * (s.vx[i] + s.vx[j] + s.vx[k]) / 3;  // = sum of (m/3) v over its nodes
    g.vy += m * (s.vy[i] + s.vy[j] + s.vy[k]) / 3;
  }
  for (Fragment& g : f) {
    assert(g.triangles > 0 && "labels numbered 0..count-1 are all used");
    const double inv = g.mass > 0 ? 1.0 / g.mass : 0.0;
    g.x *= inv;
    g.y *= inv;
    g.vx *= inv;
    g.vy *= inv;
    g.size = equivalent_size(g.area);
  }
  return f;
}

std::vector<Fragment> measure(const fem::Solid& s, const Labels& labels) {
  const mesh::Mesh& m = s.mesh();
  return measure(labels, m.tri, NodalState{m.x, m.y, s.x, s.y, s.vx, s.vy}, s.density(),
                 s.thickness());
}

Labels label(const fem::Solid& s) {
  return label(s.mesh().tri, s.nodes());
}

}  // namespace blast::solid::fragments
