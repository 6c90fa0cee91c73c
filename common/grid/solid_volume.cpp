#include "common/grid/solid_volume.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::grid {

namespace {

/// A convex polygon in the local coordinates (u, v) in [0, 1]² of one cell. A triangle
/// clipped by the four sides of a square has at most 7 vertices.
struct Polygon {
  static constexpr int kMax = 10;
  double u[kMax];
  double v[kMax];
  int n = 0;
};

/// Sutherland–Hodgman against one half-plane: keep the side where sign * (coord - c) >= 0,
/// coord being u (axis 0) or v (axis 1).
void clip(const Polygon& in, Polygon& out, int axis, double c, double sign) {
  out.n = 0;
  if (in.n == 0) return;
  for (int k = 0; k < in.n; ++k) {
    const int l = (k + 1) % in.n;
    const double ck = axis == 0 ? in.u[k] : in.v[k];
    const double cl = axis == 0 ? in.u[l] : in.v[l];
    const double dk = sign * (ck - c), dl = sign * (cl - c);
    if (dk >= 0) {
      out.u[out.n] = in.u[k];
      out.v[out.n] = in.v[k];
      ++out.n;
    }
    if ((dk >= 0) != (dl >= 0)) {  // the edge crosses the line: add the intersection
      const double s = dk / (dk - dl);
      double iu = in.u[k] + s * (in.u[l] - in.u[k]);
      double iv = in.v[k] + s * (in.v[l] - in.v[k]);
      if (axis == 0) iu = c; else iv = c;  // exactly on the line
      out.u[out.n] = iu;
      out.v[out.n] = iv;
      ++out.n;
    }
  }
  assert(out.n <= Polygon::kMax);
}

/// Adds ∫ N_k over the triangle (local coordinates) times `scale` to out[0..3], with the
/// 3-point edge-midpoint rule, exact for the bilinear (degree 2) N_k. Signed area.
inline void add_triangle(double u0, double v0, double u1, double v1, double u2, double v2,
                         double scale, double out[4]) {
  const double area = 0.5 * ((u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0));
  const double w = scale * area / 3.0;
  const double mu[3] = {0.5 * (u0 + u1), 0.5 * (u1 + u2), 0.5 * (u2 + u0)};
  const double mv[3] = {0.5 * (v0 + v1), 0.5 * (v1 + v2), 0.5 * (v2 + v0)};
  for (int q = 0; q < 3; ++q) {
    const double u = mu[q], v = mv[q];
    out[0] += w * (1 - u) * (1 - v);  // eq. 28, node (i, j)
    out[1] += w * u * (1 - v);        //          node (i+1, j)
    out[2] += w * (1 - u) * v;        //          node (i, j+1)
    out[3] += w * u * v;              //          node (i+1, j+1)
  }
}

/// Integrals over a convex polygon by a fan from its first vertex.
inline void add_polygon(const Polygon& p, double scale, double out[4]) {
  for (int k = 1; k + 1 < p.n; ++k)
    add_triangle(p.u[0], p.v[0], p.u[k], p.v[k], p.u[k + 1], p.v[k + 1], scale, out);
}

inline void scatter(const Grid& g, std::int64_t i, std::int64_t j, const double w[4],
                    std::span<double> out) {
  out[g.node(i, j)] += w[0];
  out[g.node(i + 1, j)] += w[1];
  out[g.node(i, j + 1)] += w[2];
  out[g.node(i + 1, j + 1)] += w[3];
}

}  // namespace

void cell_integrals(const Grid& g, std::int64_t i, std::int64_t j, const double p[3][2],
                    double out[4]) {
  out[0] = out[1] = out[2] = out[3] = 0.0;
  double u[3], v[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = (p[k][0] - g.x0) / g.a - static_cast<double>(i);
    v[k] = (p[k][1] - g.y0) / g.a - static_cast<double>(j);
  }
  const double a2 = g.a * g.a;
  add_triangle(u[0], v[0], u[1], v[1], u[2], v[2], a2, out);
  const double sign = out[0] + out[1] + out[2] + out[3] < 0 ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k) out[k] *= sign;
}

void solid_volume(const Grid& g, std::span<const double> x, std::span<const double> y,
                  std::span<const std::int32_t> tri, std::span<double> out) {
  assert(out.size() == g.node_count());
  assert(tri.size() % 3 == 0);
  std::fill(out.begin(), out.end(), 0.0);
  const double inv_a = 1.0 / g.a;
  const double scale = g.a * g.a * g.thickness;  // local (u, v) area -> volume
  const std::size_t nt = tri.size() / 3;
  for (std::size_t e = 0; e < nt; ++e) {
    double s[3], t[3];  // grid coordinates: (x - x0) / a
    for (int k = 0; k < 3; ++k) {
      const auto n = static_cast<std::size_t>(tri[3 * e + static_cast<std::size_t>(k)]);
      s[k] = (x[n] - g.x0) * inv_a;
      t[k] = (y[n] - g.y0) * inv_a;
    }
    const double signed_area = (s[1] - s[0]) * (t[2] - t[0]) - (s[2] - s[0]) * (t[1] - t[0]);
    const double orient = signed_area < 0 ? -scale : scale;  // unsigned result either way
    const double smin = std::min({s[0], s[1], s[2]}), smax = std::max({s[0], s[1], s[2]});
    const double tmin = std::min({t[0], t[1], t[2]}), tmax = std::max({t[0], t[1], t[2]});
    // Cells overlapped by the bounding box, restricted to the grid.
    const auto i0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(smin)));
    const auto i1 = std::min<std::int64_t>(g.nx - 1, static_cast<std::int64_t>(std::floor(smax)));
    const auto j0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(tmin)));
    const auto j1 = std::min<std::int64_t>(g.ny - 1, static_cast<std::int64_t>(std::floor(tmax)));
    if (i0 > i1 || j0 > j1) continue;  // entirely outside the grid
    double w[4];
    const bool inside_grid = smin >= 0 && tmin >= 0 && smax <= static_cast<double>(g.nx) &&
                             tmax <= static_cast<double>(g.ny);
    if (i0 == i1 && j0 == j1 && inside_grid) {  // fast path: the triangle lies in one cell
      const auto di = static_cast<double>(i0), dj = static_cast<double>(j0);
      w[0] = w[1] = w[2] = w[3] = 0.0;
      add_triangle(s[0] - di, t[0] - dj, s[1] - di, t[1] - dj, s[2] - di, t[2] - dj, orient, w);
      scatter(g, i0, j0, w, out);
      continue;
    }
    for (std::int64_t j = j0; j <= j1; ++j)
      for (std::int64_t i = i0; i <= i1; ++i) {
        const auto di = static_cast<double>(i), dj = static_cast<double>(j);
        Polygon a, b;
        a.n = 3;
        for (int k = 0; k < 3; ++k) {
          a.u[k] = s[k] - di;
          a.v[k] = t[k] - dj;
        }
        clip(a, b, 0, 0.0, 1.0);   // u >= 0
        clip(b, a, 0, 1.0, -1.0);  // u <= 1
        clip(a, b, 1, 0.0, 1.0);   // v >= 0
        clip(b, a, 1, 1.0, -1.0);  // v <= 1
        if (a.n < 3) continue;
        w[0] = w[1] = w[2] = w[3] = 0.0;
        add_polygon(a, orient, w);
        scatter(g, i, j, w, out);
      }
  }
}

}  // namespace blast::grid
