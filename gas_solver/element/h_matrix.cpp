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

ElementMatrix h_closed_form_tensor(double thickness, double rho_e, const Tensor2& K) {
  const double c = thickness * rho_e;  // docs/CRACK-FLOW.md §2: no a², like eq. 30 corrected
  ElementMatrix h{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      h[i][j] = c * (K.xx * kPatternXX[i][j] + K.yy * kPatternYY[i][j] + K.xy * kPatternXY[i][j]);
  return h;
}

ElementMatrix h_line(double thickness, double rho_e, const LineMoments& m) {
  const double c = 0.25 * thickness * rho_e;  // docs/CRACK-FLOW.md §2
  ElementMatrix h{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double si = kXi[i] * kEta[i], sj = kXi[j] * kEta[j];
      h[i][j] = c * (m.xx * kXi[i] * kXi[j] + m.yy * kEta[i] * kEta[j] +
                     m.xy * (kXi[i] * kEta[j] + kEta[i] * kXi[j]) +
                     sj * (kXi[i] * m.px + kEta[i] * m.py) + si * (kXi[j] * m.px + kEta[j] * m.py) +
                     si * sj * m.ss);
    }
  return h;
}

ElementMatrix h_gauss(double thickness, double a, const std::array<double, 4>& rho,
                      const std::array<double, 4>& K) {
  return h_gauss_tensor(thickness, a, rho, K, Tensor2{});
}

ElementMatrix h_gauss_tensor(double thickness, double a, const std::array<double, 4>& rho,
                             const std::array<double, 4>& K, const Tensor2& Kc) {
  const double g = std::sqrt(0.6);
  const std::array<double, 3> pt{-g, 0.0, g};
  const std::array<double, 3> wt{5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double jac = 0.25 * a * a;  // eq. 29 with the element mapped to [-1, 1]²: dΩ = (a/2)² dxi deta
  const double inv = 2.0 / a;       // d xi / dx
  const bool tensor = Kc.xx != 0.0 || Kc.yy != 0.0 || Kc.xy != 0.0;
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
      const double w = wt[qx] * wt[qy] * jac * thickness * rq;  // eq. 27, mu_g folded into K
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          h[i][j] += w * kq * (dx[i] * dx[j] + dy[i] * dy[j]);
          if (tensor)  // the cracks' tensor (docs/CRACK-FLOW.md §2)
            h[i][j] += w * (Kc.xx * dx[i] * dx[j] + Kc.yy * dy[i] * dy[j] +
                            Kc.xy * (dx[i] * dy[j] + dy[i] * dx[j]));
        }
    }
  return h;
}

}  // namespace blast::gas
