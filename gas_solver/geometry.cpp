#include "gas_solver/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace blast::gas {
namespace {

/// ∫_lo^hi of max(0, 1 - |s|) ds, lo <= hi, in units of the half-width.
double unit_hat_integral(double lo, double hi) {
  // antiderivative of the unit hat, continuous, F(-1) = 0, F(1) = 1
  auto F = [](double s) {
    s = std::clamp(s, -1.0, 1.0);
    return s <= 0.0 ? 0.5 * (1.0 + s) * (1.0 + s) : 1.0 - 0.5 * (1.0 - s) * (1.0 - s);
  };
  return F(hi) - F(lo);
}

// 8-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 8> kGx{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                    -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                    0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGw{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                    0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                    0.2223810344533745, 0.1012285362903763};

}  // namespace

double hat_integral(double xn, double a, double lo, double hi) {
  if (hi <= lo) return 0.0;
  return a * unit_hat_integral((lo - xn) / a, (hi - xn) / a);
}

std::vector<double> node_integrals(const grid::Grid& g, const Rectangle& r) {
  std::vector<double> out(g.node_count(), 0.0);
  const double xl = r.centre[0] - 0.5 * r.size[0], xh = r.centre[0] + 0.5 * r.size[0];
  const double yl = r.centre[1] - 0.5 * r.size[1], yh = r.centre[1] + 0.5 * r.size[1];
  // the grid's own extent clips the hats of boundary nodes
  const double gxl = g.x(0), gxh = g.x(g.nx), gyl = g.y(0), gyh = g.y(g.ny);
  std::vector<double> fx(g.nx + 1), fy(g.ny + 1);
  for (std::int64_t i = 0; i <= g.nx; ++i)
    fx[i] = hat_integral(g.x(i), g.a, std::max(xl, gxl), std::min(xh, gxh));
  for (std::int64_t j = 0; j <= g.ny; ++j)
    fy[j] = hat_integral(g.y(j), g.a, std::max(yl, gyl), std::min(yh, gyh));
  for (std::int64_t j = 0; j <= g.ny; ++j)
    for (std::int64_t i = 0; i <= g.nx; ++i) out[g.node(i, j)] = fx[i] * fy[j] * g.thickness;
  return out;
}

std::vector<double> node_integrals(const grid::Grid& g, const Circle& c) {
  std::vector<double> out(g.node_count(), 0.0);
  const double R = c.radius, xc = c.centre[0], yc = c.centre[1];
  const double gyl = g.y(0), gyh = g.y(g.ny);
  // one column of cells [x_i, x_i+1] at a time; nodes i and i+1 get h_i(x), h_i+1(x)
  for (std::int64_t i = 0; i < g.nx; ++i) {
    const double lo = std::max(g.x(i), xc - R), hi = std::min(g.x(i + 1), xc + R);
    if (hi <= lo) continue;
    // x = xc + R sin(theta): dx = R cos(theta) dtheta, smooth at the circle's extremes
    const double t0 = std::asin(std::clamp((lo - xc) / R, -1.0, 1.0));
    const double t1 = std::asin(std::clamp((hi - xc) / R, -1.0, 1.0));
    constexpr int kSub = 4;
    for (int s = 0; s < kSub; ++s) {
      const double ta = t0 + (t1 - t0) * s / kSub, tb = t0 + (t1 - t0) * (s + 1) / kSub;
      for (std::size_t q = 0; q < kGx.size(); ++q) {
        const double th = 0.5 * (ta + tb) + 0.5 * (tb - ta) * kGx[q];
        const double w = 0.5 * (tb - ta) * kGw[q] * R * std::cos(th);
        const double x = xc + R * std::sin(th);
        const double half = R * std::cos(th);
        const double ylo = std::max(yc - half, gyl), yhi = std::min(yc + half, gyh);
        if (yhi <= ylo) continue;
        const double hx0 = (g.x(i + 1) - x) / g.a, hx1 = (x - g.x(i)) / g.a;
        // the hats in y that overlap [ylo, yhi]
        const auto jlo = static_cast<std::int64_t>(std::max(0.0, std::floor((ylo - g.y0) / g.a)));
        const auto jhi = std::min(g.ny, static_cast<std::int64_t>(std::ceil((yhi - g.y0) / g.a)));
        for (std::int64_t j = jlo; j <= jhi; ++j) {
          const double fy = hat_integral(g.y(j), g.a, ylo, yhi) * w * g.thickness;
          out[g.node(i, j)] += hx0 * fy;
          out[g.node(i + 1, j)] += hx1 * fy;
        }
      }
    }
  }
  return out;
}

bool contains(const Rectangle& r, double x, double y) {
  return std::abs(x - r.centre[0]) <= 0.5 * r.size[0] && std::abs(y - r.centre[1]) <= 0.5 * r.size[1];
}

bool contains(const Circle& c, double x, double y) {
  return std::hypot(x - c.centre[0], y - c.centre[1]) <= c.radius;
}

bool overlap(const Rectangle& a, const Rectangle& b) {
  return std::abs(a.centre[0] - b.centre[0]) < 0.5 * (a.size[0] + b.size[0]) &&
         std::abs(a.centre[1] - b.centre[1]) < 0.5 * (a.size[1] + b.size[1]);
}

bool overlap(const Circle& a, const Circle& b) {
  return std::hypot(a.centre[0] - b.centre[0], a.centre[1] - b.centre[1]) < a.radius + b.radius;
}

bool overlap(const Rectangle& r, const Circle& c) {
  // the rectangle's point nearest to the circle's centre
  const double px = std::clamp(c.centre[0], r.centre[0] - 0.5 * r.size[0], r.centre[0] + 0.5 * r.size[0]);
  const double py = std::clamp(c.centre[1], r.centre[1] - 0.5 * r.size[1], r.centre[1] + 0.5 * r.size[1]);
  return std::hypot(px - c.centre[0], py - c.centre[1]) < c.radius;
}

}  // namespace blast::gas
