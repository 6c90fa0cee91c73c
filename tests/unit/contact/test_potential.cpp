// Munjiza's potential phi = 3 min lambda_k on known triangles: 1 at the centroid, 0 on the
// edges, the closed form 3 A_i / A, its gradient per sub-triangle, affine invariance.
#include "solid_solver/contact/potential.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace blast::solid::contact {
namespace {

TEST(ContactPotential, OneAtCentroidZeroOnEdgesNegativeOutside) {
  const double x[3] = {0.0, 2.0, 0.5}, y[3] = {0.0, 0.0, 1.5};
  const TriangleGeometry g = triangle_geometry(x, y);
  EXPECT_NEAR(potential(g, g.gx, g.gy), 1.0, 1e-15);
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3;
    for (double s : {0.0, 0.3, 0.5, 1.0})
      EXPECT_NEAR(potential(g, x[k] + s * (x[j] - x[k]), y[k] + s * (y[j] - y[k])), 0.0, 1e-15);
  }
  EXPECT_LT(potential(g, 1.0, -0.1), 0.0);
  EXPECT_LT(potential(g, -1.0, 1.0), 0.0);
}

TEST(ContactPotential, EqualsThreeSubAreasOverArea) {
  // Right triangle (0,0), (1,0), (0,1): the sub-triangle on the edge y = 0 has area y/2,
  // the one on x = 0 area x/2, the hypotenuse's (1 - x - y)/2; A = 1/2.
  const double x[3] = {0.0, 1.0, 0.0}, y[3] = {0.0, 0.0, 1.0};
  const TriangleGeometry g = triangle_geometry(x, y);
  for (const auto& p : {std::array<double, 2>{0.1, 0.2}, {0.5, 0.1}, {0.2, 0.7}, {0.3, 0.3}}) {
    const double expect = 3 * std::min({p[1], p[0], 1 - p[0] - p[1]});
    EXPECT_NEAR(potential(g, p[0], p[1]), expect, 1e-15) << p[0] << ", " << p[1];
  }
  double dx, dy;
  potential_gradient(g, 0.4, 0.05, dx, dy);  // nearest the edge y = 0: phi = 3 y
  EXPECT_NEAR(dx, 0.0, 1e-15);
  EXPECT_NEAR(dy, 3.0, 1e-15);
  potential_gradient(g, 0.05, 0.4, dx, dy);  // edge x = 0: phi = 3 x
  EXPECT_NEAR(dx, 3.0, 1e-15);
  EXPECT_NEAR(dy, 0.0, 1e-15);
  potential_gradient(g, 0.45, 0.45, dx, dy);  // hypotenuse: phi = 3 (1 - x - y)
  EXPECT_NEAR(dx, -3.0, 1e-15);
  EXPECT_NEAR(dy, -3.0, 1e-15);
}

TEST(ContactPotential, GradientIsThreeOverAltitudeTowardsTheInside) {
  const double x[3] = {0.2, 1.7, 0.9}, y[3] = {-0.3, 0.1, 1.2};
  const TriangleGeometry g = triangle_geometry(x, y);
  const double two_a = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3, opp = (k + 2) % 3;
    // A point just inside the middle of edge k -> j: the gradient is 3/h n_in.
    const double len = std::hypot(x[j] - x[k], y[j] - y[k]), h = two_a / len;
    const double nx = -(y[j] - y[k]) / len, ny = (x[j] - x[k]) / len;  // inward normal
    const double px = 0.5 * (x[k] + x[j]) + 1e-3 * nx, py = 0.5 * (y[k] + y[j]) + 1e-3 * ny;
    double dx, dy;
    potential_gradient(g, px, py, dx, dy);
    EXPECT_NEAR(dx, 3 / h * nx, 1e-12);
    EXPECT_NEAR(dy, 3 / h * ny, 1e-12);
    EXPECT_NEAR(g.lambda(opp, px, py), 1e-3 / h, 1e-14);
  }
}

TEST(ContactPotential, InvariantUnderAffineMaps) {
  const double x[3] = {0.0, 1.0, 0.2}, y[3] = {0.0, 0.1, 0.8};
  const double A[4] = {1.3, 0.4, -0.2, 0.7}, b[2] = {3.0, -1.0};
  double X[3], Y[3];
  for (int k = 0; k < 3; ++k) {
    X[k] = A[0] * x[k] + A[1] * y[k] + b[0];
    Y[k] = A[2] * x[k] + A[3] * y[k] + b[1];
  }
  const TriangleGeometry g = triangle_geometry(x, y), G = triangle_geometry(X, Y);
  for (const auto& p : {std::array<double, 2>{0.3, 0.2}, {0.5, 0.3}, {0.25, 0.6}, {2.0, 2.0}}) {
    const double qx = A[0] * p[0] + A[1] * p[1] + b[0], qy = A[2] * p[0] + A[3] * p[1] + b[1];
    EXPECT_NEAR(potential(G, qx, qy), potential(g, p[0], p[1]), 1e-13);
  }
}

}  // namespace
}  // namespace blast::solid::contact
