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

/// The triangle with local coordinates (u_k, v_k) in cell (i, j) lies in that cell and the
/// next one along `axis` (0: x, 1: y); `above[k]` says which vertices are in the next one.
/// The vertex alone on its side cuts off a small triangle at the line u = 1 (or v = 1),
/// whose moments are taken from the whole triangle's to give the other part's (no
/// clipping). Unsigned moments, times `w`.
void add_one_cut(const double u[3], const double v[3], const bool above[3], int axis,
                 std::size_t node_ij, std::size_t row, double w, double* out) {
  static constexpr int kLone[8] = {0, 0, 1, 2, 2, 1, 0, 0};  // by the mask of `above`
  const int mask = int{above[0]} | int{above[1]} << 1 | int{above[2]} << 2;
  const int iso = kLone[mask];
  const bool iso_above = above[iso];
  const int k1 = iso == 2 ? 0 : iso + 1, k2 = iso == 0 ? 2 : iso - 1;
  const double* c = axis == 0 ? u : v;  // the coordinate across the line
  double x[2][2];                        // the crossing points, exactly on the line
  for (int e = 0; e < 2; ++e) {
    const int k = e == 0 ? k1 : k2;
    const double d0 = c[iso] - 1, d1 = c[k] - 1;  // opposite signs (or d0 = 0)
    const double lam = d0 / (d0 - d1);
    x[e][0] = u[iso] + lam * (u[k] - u[iso]);
    x[e][1] = v[iso] + lam * (v[k] - v[iso]);
    x[e][axis] = 1.0;
  }
  const Moments whole = triangle_moments(u[0], v[0], u[1], v[1], u[2], v[2]);
  const Moments lone = triangle_moments(u[iso], v[iso], x[0][0], x[0][1], x[1][0], x[1][1]);
  const Moments rest = {whole.m1 - lone.m1, whole.mu - lone.mu, whole.mv - lone.mv,
                        whole.muv - lone.muv};
  const std::size_t n_next = node_ij + (axis == 0 ? 1 : row);
  const double du = axis == 0 ? 1.0 : 0.0, dv = axis == 0 ? 0.0 : 1.0;
  scatter(out, node_ij, row, iso_above ? rest : lone, w);
  scatter(out, n_next, row, shifted(iso_above ? lone : rest, du, dv), w);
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
  SolidVolumeMap(g).compute(x, y, tri, out);
}

void SolidVolumeMap::compute(std::span<const double> x, std::span<const double> y,
                             std::span<const std::int32_t> tri, std::span<double> out) {
  const Grid& g = grid_;
  assert(out.size() == g.node_count());
  assert(x.size() == y.size());
  assert(tri.size() % 3 == 0);
  std::fill(out.begin(), out.end(), 0.0);
  const double scale = g.a * g.a * g.thickness;  // local (u, v) area -> volume
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  double* const o = out.data();

  // 1. Each mesh node's cell (i, j) = floor of its grid coordinates, clamped to [-1, n]
  //    (-1 and n: outside the grid), and its local coordinates in that cell.
  nodes_.resize(x.size());
  {
    const double x0 = g.x0, y0 = g.y0, inv_a = 1.0 / g.a;
    const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
    NodeInCell* const r = nodes_.data();
    for (std::size_t n = 0; n < x.size(); ++n) {
      const double s = (x[n] - x0) * inv_a, t = (y[n] - y0) * inv_a;
      const std::int64_t i = floor_index(std::clamp(s, -1.0, nx));
      const std::int64_t j = floor_index(std::clamp(t, -1.0, ny));
      r[n] = {s - static_cast<double>(i), t - static_cast<double>(j), static_cast<std::int32_t>(i),
              static_cast<std::int32_t>(j)};
    }
  }

  // 2. Triangles whose nodes are in one cell (most of them) add their moments to those of
  //    the current cell, the cell of the previous such triangle, until the cell changes
  //    (meshes are ordered for locality); then the moments go to the cell's four nodes.
  //    The sums are 2A, 2A Σu, 2A Σv and 2A (Σ u_k v_k + Σu Σv) (triangle_moments).
  std::int32_t ci = -1, cj = -1;  // the current cell, none yet
  double a1 = 0, au = 0, av = 0, auv = 0;
  const auto flush = [&] {
    if (ci >= 0)
      scatter(o, g.node(ci, cj), row, {a1 * 0.5, au * (1.0 / 6), av * (1.0 / 6), auv * (1.0 / 24)},
              scale);
    a1 = au = av = auv = 0;
  };
  const NodeInCell* const r = nodes_.data();
  const std::int32_t* const pt = tri.data();
  const std::size_t nt = tri.size() / 3;
  for (std::size_t e = 0; e < nt; ++e) {
    const NodeInCell& p0 = r[pt[3 * e]];
    const NodeInCell& p1 = r[pt[3 * e + 1]];
    const NodeInCell& p2 = r[pt[3 * e + 2]];
    if (((p0.i ^ ci) | (p1.i ^ ci) | (p2.i ^ ci) | (p0.j ^ cj) | (p1.j ^ cj) | (p2.j ^ cj)) != 0) {
      const std::int32_t imin = std::min({p0.i, p1.i, p2.i}), imax = std::max({p0.i, p1.i, p2.i});
      const std::int32_t jmin = std::min({p0.j, p1.j, p2.j}), jmax = std::max({p0.j, p1.j, p2.j});
      const bool inside = imin >= 0 && jmin >= 0 && imax < g.nx && jmax < g.ny;
      if (imin == imax && jmin == jmax) {  // in another cell: it becomes the current one
        if (!inside) continue;             // or outside the grid
        flush();
        ci = imin, cj = jmin;
      } else {
        // Local coordinates in cell (imin, jmin).
        const NodeInCell* q[3] = {&p0, &p1, &p2};
        double u[3], v[3];
        for (int k = 0; k < 3; ++k) {
          u[k] = q[k]->u + (q[k]->i - imin);
          v[k] = q[k]->v + (q[k]->j - jmin);
        }
        const std::size_t n_ij = static_cast<std::size_t>(imin) + row * static_cast<std::size_t>(jmin);
        if (inside && jmin == jmax && imax == imin + 1) {  // across one line x = i + 1
          const bool above[3] = {p0.i != imin, p1.i != imin, p2.i != imin};
          add_one_cut(u, v, above, 0, n_ij, row, scale, o);
        } else if (inside && imin == imax && jmax == jmin + 1) {  // across y = j + 1
          const bool above[3] = {p0.j != jmin, p1.j != jmin, p2.j != jmin};
          add_one_cut(u, v, above, 1, n_ij, row, scale, o);
        } else {  // several lines, the grid's edge: strips, then cells
          Polygon p;
          p.n = 3;
          for (int k = 0; k < 3; ++k) p.c[0][k] = u[k] + imin, p.c[1][k] = v[k] + jmin;
          const double area2 = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
          add_crossing(g, p, area2 < 0 ? -scale : scale, o);
        }
        continue;
      }
    }
    // The closed-form moments in the current cell.
    const double area2 = std::abs((p1.u - p0.u) * (p2.v - p0.v) - (p2.u - p0.u) * (p1.v - p0.v));
    const double su = p0.u + p1.u + p2.u, sv = p0.v + p1.v + p2.v;
    a1 += area2;
    au += area2 * su;
    av += area2 * sv;
    auv += area2 * (p0.u * p0.v + p1.u * p1.v + p2.u * p2.v + su * sv);
  }
  flush();
}

}  // namespace blast::grid
