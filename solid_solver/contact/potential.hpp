// blast::solid::contact — Munjiza's contact potential of a triangle (Munjiza 2004, §2.4–2.6;
// docs/CONTACT.md §1).
//
//   phi(p) = min_i 3 A_i(p) / A = 3 min_k lambda_k(p)
//
// A_i is the area of the sub-triangle made of p and edge i, lambda_k the barycentric
// coordinates: phi is 1 at the centroid, 0 on the edges, linear on each of the three
// sub-triangles (centroid + edge) and invariant under affine maps of the triangle.
#pragma once

#include <algorithm>

namespace blast::solid::contact {

/// A triangle's current geometry: vertices (counter-clockwise), centroid and the barycentric
/// coordinates as linear functions lambda_k(p) = a_k + b_k p_x + c_k p_y (1 at vertex k,
/// 0 on the opposite edge).
struct TriangleGeometry {
  double x[3], y[3];
  double gx, gy;
  double a[3], b[3], c[3];
  double lambda(int k, double px, double py) const { return a[k] + b[k] * px + c[k] * py; }
};

/// The geometry of the triangle (x[k], y[k]), k = 0..2, counter-clockwise, non-degenerate.
inline TriangleGeometry triangle_geometry(const double x[3], const double y[3]) {
  TriangleGeometry g;
  for (int k = 0; k < 3; ++k) g.x[k] = x[k], g.y[k] = y[k];
  g.gx = (x[0] + x[1] + x[2]) / 3.0;
  g.gy = (y[0] + y[1] + y[2]) / 3.0;
  const double inv2a = 1.0 / ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]));
  for (int k = 0; k < 3; ++k) {
    const int i = k == 2 ? 0 : k + 1, j = i == 2 ? 0 : i + 1;  // edge i -> j opposite k
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    // lambda_k(p) = cross(x_j - x_i, p - x_i) / 2A = 2 A_k(p) / 2A.
    g.b[k] = -dy * inv2a;
    g.c[k] = dx * inv2a;
    g.a[k] = (dy * x[i] - dx * y[i]) * inv2a;
  }
  return g;
}

/// Munjiza's potential phi(p) = 3 min_k lambda_k(p): 1 at the centroid, 0 on the edges,
/// negative outside.
inline double potential(const TriangleGeometry& g, double px, double py) {
  return 3.0 * std::min({g.lambda(0, px, py), g.lambda(1, px, py), g.lambda(2, px, py)});
}

/// grad phi at p: 3 grad lambda_m with m the smallest barycentric coordinate at p (the
/// sub-triangle of edge m contains p). Constant on each sub-triangle.
inline void potential_gradient(const TriangleGeometry& g, double px, double py, double& dx,
                               double& dy) {
  int m = 0;
  for (int k = 1; k < 3; ++k)
    if (g.lambda(k, px, py) < g.lambda(m, px, py)) m = k;
  dx = 3.0 * g.b[m];
  dy = 3.0 * g.c[m];
}

}  // namespace blast::solid::contact
