#include "common/grid/solid_volume.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::grid {

namespace {

// Everything below works in grid units, s = (x - x0) / a and t = (y - y0) / a, so that cell
// (i, j) is [i, i+1] x [j, j+1] and its local coordinates are u = s - i, v = t - j.

/// The moments ∫1, ∫u, ∫v, ∫uv of a piece of solid over its cell's local coordinates
/// (signed as the triangle is oriented). The bilinear N_k (eq. 28) are combinations of them.
struct Moments {
  double m1 = 0, mu = 0, mv = 0, muv = 0;
};

/// Adds `w * moments` as ∫N over the four nodes of cell (i, j): eq. 28,
/// N = (1-u)(1-v), u(1-v), (1-u)v, uv at (i,j), (i+1,j), (i,j+1), (i+1,j+1).
inline void scatter(double* out, std::size_t node_ij, std::size_t row, const Moments& m,
                    double w) {
  const double a = w * m.m1, u = w * m.mu, v = w * m.mv, uv = w * m.muv;
  out[node_ij] += a - u - v + uv;
  out[node_ij + 1] += u - uv;
  out[node_ij + row] += v - uv;
  out[node_ij + row + 1] += uv;
}

/// The same moments in the local coordinates of a cell `du`, `dv` cells further on:
/// u' = u - du, v' = v - dv.
inline Moments shifted(const Moments& m, double du, double dv) {
  return {m.m1, m.mu - du * m.m1, m.mv - dv * m.m1,
          m.muv - du * m.mv - dv * m.mu + du * dv * m.m1};
}

/// Moments of the triangle (u_k, v_k) (local coordinates), unsigned, in closed form: the
/// 3-point edge-midpoint rule is exact for degree 2, so ∫u = A Σu/3 and
/// ∫uv = A (Σ u_k v_k + Σu Σv)/12.
inline Moments triangle_moments(double u0, double v0, double u1, double v1, double u2,
                                double v2) {
  const double area = 0.5 * std::abs((u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0));
  const double su = u0 + u1 + u2, sv = v0 + v1 + v2;
  return {area, area * su * (1.0 / 3), area * sv * (1.0 / 3),
          area * (u0 * v0 + u1 * v1 + u2 * v2 + su * sv) * (1.0 / 12)};
}

/// floor(s) for s in [-1, n + 1] (the callers clamp first: no overflow, no NaN).
inline std::int64_t floor_index(double s) {
  const auto i = static_cast<std::int64_t>(s);
  return i - (s < static_cast<double>(i) ? 1 : 0);
}

/// A convex polygon in grid units. A triangle cut by two parallel lines has at most 5
/// vertices, then by two lines across them at most 7.
struct Polygon {
  static constexpr int kMax = 8;
  double c[2][kMax];  ///< c[0] = s, c[1] = t
  int n = 0;
};

/// Splits `in` by the line c[axis] = cut into the part below (`lo`) and above (`hi`),
/// Sutherland–Hodgman for both sides at once; the crossing points are computed once and
/// shared, so the two parts add up to `in` to round-off.
inline void split(const Polygon& in, int axis, double cut, Polygon& lo, Polygon& hi) {
  const int other = 1 - axis;
  lo.n = hi.n = 0;
  for (int k = 0; k < in.n; ++k) {
    const int l = k + 1 == in.n ? 0 : k + 1;
    const double dk = in.c[axis][k] - cut, dl = in.c[axis][l] - cut;
    if (dk <= 0) {
      lo.c[0][lo.n] = in.c[0][k];
      lo.c[1][lo.n] = in.c[1][k];
      ++lo.n;
    }
    if (dk >= 0) {
      hi.c[0][hi.n] = in.c[0][k];
      hi.c[1][hi.n] = in.c[1][k];
      ++hi.n;
    }
    if ((dk < 0 && dl > 0) || (dk > 0 && dl < 0)) {  // the edge crosses the line
      const double q = in.c[other][k] + (in.c[other][l] - in.c[other][k]) * (dk / (dk - dl));
      lo.c[axis][lo.n] = hi.c[axis][hi.n] = cut;  // exactly on the line
      lo.c[other][lo.n] = hi.c[other][hi.n] = q;
      ++lo.n;
      ++hi.n;
    }
  }
  assert(lo.n <= Polygon::kMax && hi.n <= Polygon::kMax);
}

/// Moments of a polygon in cell (i, j) by Green's theorem over its edges (exact for any
/// polygon): with c_k = u_k v_{k+1} - u_{k+1} v_k, ∫1 = Σ c/2, ∫u = Σ (u_k + u_{k+1}) c/6,
/// ∫uv = Σ (2 u_k v_k + u_k v_{k+1} + u_{k+1} v_k + 2 u_{k+1} v_{k+1}) c/24.
inline Moments polygon_moments(const Polygon& p, double di, double dj) {
  double a = 0, su = 0, sv = 0, suv = 0;
  double u0 = p.c[0][p.n - 1] - di, v0 = p.c[1][p.n - 1] - dj;
  for (int k = 0; k < p.n; ++k) {
    const double u1 = p.c[0][k] - di, v1 = p.c[1][k] - dj;
    const double c = u0 * v1 - u1 * v0;
    a += c;
    su += (u0 + u1) * c;
    sv += (v0 + v1) * c;
    suv += (u0 * (2 * v0 + v1) + u1 * (v0 + 2 * v1)) * c;
    u0 = u1;
    v0 = v1;
  }
  return {0.5 * a, su * (1.0 / 6), sv * (1.0 / 6), suv * (1.0 / 24)};
}

/// The triangle `tri` (grid units) crosses grid lines or the grid's edge: cut it into
/// strips by the lines s = i, each strip into cells by the lines t = j, and add each
/// piece's share. Parts outside the grid are dropped. `w`: volume per unit of local area,
/// signed so that the result is positive.
void add_crossing(const Grid& g, const Polygon& tri, double w, double* out) {
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  const double smin = std::min({tri.c[0][0], tri.c[0][1], tri.c[0][2]});
  const double smax = std::max({tri.c[0][0], tri.c[0][1], tri.c[0][2]});
  const std::int64_t ihi = floor_index(std::min(nx + 1, smax));
  std::int64_t i = floor_index(std::max(-1.0, smin));
  Polygon rest = tri, strip, next, cell, up;
  if (i < 0) {  // drop the part left of the grid
    split(tri, 0, 0.0, strip, rest);
    i = 0;
  }
  for (; i <= std::min(ihi, g.nx - 1) && rest.n >= 3; ++i) {
    if (i < ihi) {
      split(rest, 0, static_cast<double>(i + 1), strip, next);
      rest = next;
    } else {
      strip = rest;
      rest.n = 0;
    }
    if (strip.n < 3) continue;
    double tmin = strip.c[1][0], tmax = strip.c[1][0];
    for (int k = 1; k < strip.n; ++k) {
      tmin = std::min(tmin, strip.c[1][k]);
      tmax = std::max(tmax, strip.c[1][k]);
    }
    const std::int64_t jhi = floor_index(std::min(ny + 1, tmax));
    std::int64_t j = floor_index(std::max(-1.0, tmin));
    if (j < 0) {  // drop the part below the grid
      split(strip, 1, 0.0, cell, up);
      strip = up;
      j = 0;
    }
    for (; j <= std::min(jhi, g.ny - 1) && strip.n >= 3; ++j) {
      if (j < jhi) {
        split(strip, 1, static_cast<double>(j + 1), cell, up);
        strip = up;
      } else {
        cell = strip;
        strip.n = 0;
      }
      if (cell.n < 3) continue;
      const Moments m = polygon_moments(cell, static_cast<double>(i), static_cast<double>(j));
      scatter(out, g.node(i, j), row, m, w);
    }
  }
}

/// The triangle (grid units) lies in cell (i, j) and the next one along `axis` (0: x,
/// 1: y), crossing the line c[axis] = cut between them once: the vertex alone on its side
/// cuts off a small triangle, whose moments are taken from the whole triangle's to give the
/// other part's (no clipping). Unsigned moments, times `w`.
void add_one_cut(const double c[2][3], int axis, double cut, std::int64_t i, std::int64_t j,
                 double w, const Grid& g, double* out) {
  const auto di = static_cast<double>(i), dj = static_cast<double>(j);
  double u[3], v[3];  // local coordinates in cell (i, j)
  for (int k = 0; k < 3; ++k) u[k] = c[0][k] - di, v[k] = c[1][k] - dj;
  const int below = (c[axis][0] < cut) + (c[axis][1] < cut) + (c[axis][2] < cut);
  const bool iso_below = below == 1;  // the lone vertex is in cell (i, j)
  int iso = 0;
  while ((c[axis][iso] < cut) != iso_below) ++iso;
  const int k1 = iso == 2 ? 0 : iso + 1, k2 = iso == 0 ? 2 : iso - 1;
  // The crossing points on the edges from the lone vertex, exactly on the line.
  double x[2][2];
  const double local_cut = cut - (axis == 0 ? di : dj);
  for (int e = 0; e < 2; ++e) {
    const int k = e == 0 ? k1 : k2;
    const double d0 = c[axis][iso] - cut, d1 = c[axis][k] - cut;  // opposite signs
    const double lam = d0 / (d0 - d1);
    double p[2] = {u[iso] + lam * (u[k] - u[iso]), v[iso] + lam * (v[k] - v[iso])};
    p[axis] = local_cut;
    x[e][0] = p[0], x[e][1] = p[1];
  }
  const Moments whole = triangle_moments(u[0], v[0], u[1], v[1], u[2], v[2]);
  const Moments lone = triangle_moments(u[iso], v[iso], x[0][0], x[0][1], x[1][0], x[1][1]);
  const Moments rest = {whole.m1 - lone.m1, whole.mu - lone.mu, whole.mv - lone.mv,
                        whole.muv - lone.muv};
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  const std::size_t n_ij = g.node(i, j), n_next = n_ij + (axis == 0 ? 1 : row);
  const double du = axis == 0 ? 1.0 : 0.0, dv = axis == 0 ? 0.0 : 1.0;
  scatter(out, n_ij, row, iso_below ? lone : rest, w);
  scatter(out, n_next, row, shifted(iso_below ? rest : lone, du, dv), w);
}

}  // namespace

void cell_integrals(const Grid& g, std::int64_t i, std::int64_t j, const double p[3][2],
                    double out[4]) {
  Polygon tri;
  tri.n = 3;
  for (int k = 0; k < 3; ++k) {
    tri.c[0][k] = (p[k][0] - g.x0) / g.a;
    tri.c[1][k] = (p[k][1] - g.y0) / g.a;
  }
  const Moments m = polygon_moments(tri, static_cast<double>(i), static_cast<double>(j));
  const double w = (m.m1 < 0 ? -1.0 : 1.0) * g.a * g.a;
  out[0] = w * (m.m1 - m.mu - m.mv + m.muv);
  out[1] = w * (m.mu - m.muv);
  out[2] = w * (m.mv - m.muv);
  out[3] = w * m.muv;
}

void solid_volume(const Grid& g, std::span<const double> x, std::span<const double> y,
                  std::span<const std::int32_t> tri, std::span<double> out) {
  assert(out.size() == g.node_count());
  assert(tri.size() % 3 == 0);
  std::fill(out.begin(), out.end(), 0.0);
  // Locals, not g's members: the stores into `out` could alias them.
  const double x0 = g.x0, y0 = g.y0, inv_a = 1.0 / g.a;
  const double scale = g.a * g.a * g.thickness;  // local (u, v) area -> volume
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  double* const o = out.data();
  const double* const px = x.data();
  const double* const py = y.data();
  const std::int32_t* const pt = tri.data();

  // Triangles inside one cell (most of them) add their moments to those of the current
  // cell, the cell of the previous such triangle, until the cell changes (meshes are
  // ordered for locality); then the moments go to the cell's four nodes. The sums are
  // A, A Σu, A Σv and A (Σ u_k v_k + Σu Σv) (see triangle_moments), divided at the end.
  std::size_t current = 0;      // node (i, j) of the current cell
  double di = -1e9, dj = -1e9;  // its lower-left corner (none yet: no triangle is inside)
  double a1 = 0, au = 0, av = 0, auv = 0;
  const auto flush = [&](std::size_t next, double next_i, double next_j) {
    if (di >= 0) scatter(o, current, row, {a1, au * (1.0 / 3), av * (1.0 / 3), auv * (1.0 / 12)}, scale);
    a1 = au = av = auv = 0;
    current = next, di = next_i, dj = next_j;
  };

  const std::size_t nt = tri.size() / 3;
  for (std::size_t e = 0; e < nt; ++e) {
    const auto n0 = static_cast<std::size_t>(pt[3 * e]);
    const auto n1 = static_cast<std::size_t>(pt[3 * e + 1]);
    const auto n2 = static_cast<std::size_t>(pt[3 * e + 2]);
    const double s0 = (px[n0] - x0) * inv_a, s1 = (px[n1] - x0) * inv_a, s2 = (px[n2] - x0) * inv_a;
    const double t0 = (py[n0] - y0) * inv_a, t1 = (py[n1] - y0) * inv_a, t2 = (py[n2] - y0) * inv_a;
    // 1. Inside the current cell: the closed-form moments.
    double u0 = s0 - di, u1 = s1 - di, u2 = s2 - di;
    double v0 = t0 - dj, v1 = t1 - dj, v2 = t2 - dj;
    const double umin = std::min(std::min(u0, u1), u2), umax = std::max(std::max(u0, u1), u2);
    const double vmin = std::min(std::min(v0, v1), v2), vmax = std::max(std::max(v0, v1), v2);
    if (!(umin >= 0 && vmin >= 0 && umax < 1 && vmax < 1)) {
      const double smin = umin + di, smax = umax + di, tmin = vmin + dj, tmax = vmax + dj;
      if (!(smax > 0 && tmax > 0 && smin < nx && tmin < ny)) continue;  // outside the grid
      const std::int64_t i = floor_index(std::max(-1.0, std::min({s0, s1, s2})));
      const std::int64_t j = floor_index(std::max(-1.0, std::min({t0, t1, t2})));
      const double c[2][3] = {{s0, s1, s2}, {t0, t1, t2}};
      const auto i1 = static_cast<double>(i + 1), j1 = static_cast<double>(j + 1);
      const bool in_column = i >= 0 && std::max({s0, s1, s2}) < i1;
      const bool in_row = j >= 0 && std::max({t0, t1, t2}) < j1;
      if (!(in_column && in_row)) {
        if (i >= 0 && in_row && i + 1 < g.nx && std::max({s0, s1, s2}) < i1 + 1) {
          add_one_cut(c, 0, i1, i, j, scale, g, o);  // 3. across one line x = i + 1
        } else if (j >= 0 && in_column && j + 1 < g.ny && std::max({t0, t1, t2}) < j1 + 1) {
          add_one_cut(c, 1, j1, i, j, scale, g, o);  // 3. across one line y = j + 1
        } else {  // 4. anything else (several lines, the grid's edge): strips, then cells
          const double area2 = (s1 - s0) * (t2 - t0) - (s2 - s0) * (t1 - t0);
          Polygon p;
          p.n = 3;
          for (int k = 0; k < 3; ++k) p.c[0][k] = c[0][k], p.c[1][k] = c[1][k];
          add_crossing(g, p, area2 < 0 ? -scale : scale, o);
        }
        continue;
      }
      // 2. Inside another cell: it becomes the current one.
      flush(g.node(i, j), static_cast<double>(i), static_cast<double>(j));
      u0 = s0 - di, u1 = s1 - di, u2 = s2 - di;
      v0 = t0 - dj, v1 = t1 - dj, v2 = t2 - dj;
    }
    const double area = 0.5 * std::abs((u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0));
    const double su = u0 + u1 + u2, sv = v0 + v1 + v2;
    a1 += area;
    au += area * su;
    av += area * sv;
    auv += area * (u0 * v0 + u1 * v1 + u2 * v2 + su * sv);
  }
  flush(0, -1e9, -1e9);
}

}  // namespace blast::grid
