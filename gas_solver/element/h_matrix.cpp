#include "gas_solver/element/h_matrix.hpp"

#include <cmath>

namespace blast::gas {
namespace {

constexpr std::array<double, 4> kXi{-1.0, 1.0, -1.0, 1.0};   // eq. 28 node order
constexpr std::array<double, 4> kEta{-1.0, -1.0, 1.0, 1.0};

}  // namespace

ElementMatrix h_closed_form(double thickness, double rho_e, double K_e) {
  const double c = thickness * rho_e * K_e;  // eq. 30, without the spurious a² (docs/PHYSICS.md §1.1)
  ElementMatrix h{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) h[i][j] = c * kClosedFormPattern[i][j];
  return h;
}

ElementMatrix h_gauss(double thickness, double a, const std::array<double, 4>& rho,
                      const std::array<double, 4>& K) {
  const double g = std::sqrt(0.6);
  const std::array<double, 3> pt{-g, 0.0, g};
  const std::array<double, 3> wt{5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double jac = 0.25 * a * a;  // eq. 29 with the element mapped to [-1, 1]²: dΩ = (a/2)² dxi deta
  const double inv = 2.0 / a;       // d xi / dx
  ElementMatrix h{};
  for (int qx = 0; qx < 3; ++qx)
    for (int qy = 0; qy < 3; ++qy) {
      const double xi = pt[qx], eta = pt[qy];
      std::array<double, 4> N{}, dx{}, dy{};
      for (int k = 0; k < 4; ++k) {  // eq. 28
        N[k] = 0.25 * (1 + kXi[k] * xi) * (1 + kEta[k] * eta);
        dx[k] = 0.25 * kXi[k] * (1 + kEta[k] * eta) * inv;
        dy[k] = 0.25 * kEta[k] * (1 + kXi[k] * xi) * inv;
      }
      double rq = 0.0, kq = 0.0;
      for (int k = 0; k < 4; ++k) {
        rq += N[k] * rho[k];
        kq += N[k] * K[k];
      }
      const double w = wt[qx] * wt[qy] * jac * thickness * rq * kq;  // eq. 27, mu_g = 1
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) h[i][j] += w * (dx[i] * dx[j] + dy[i] * dy[j]);
    }
  return h;
}

}  // namespace blast::gas
