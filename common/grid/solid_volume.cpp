#include "common/grid/solid_volume.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
inline void scatter(double* out, std::size_t node_ij, std::size_t row, const Moments& m, double w) {
  const double a = w * m.m1, u = w * m.mu, v = w * m.mv, uv = w * m.muv;
  out[node_ij] += a - u - v + uv;
  out[node_ij + 1] += u - uv;
  out[node_ij + row] += v - uv;
  out[node_ij + row + 1] += uv;
}

/// The same moments in the local coordinates of a cell `du`, `dv` cells further on:
/// u' = u - du, v' = v - dv.
inline Moments shifted(const Moments& m, double du, double dv) {
  return {m.m1, m.mu - du * m.m1, m.mv - dv * m.m1, m.muv - du * m.mv - dv * m.mu + du * dv * m.m1};
}

/// Moments of the triangle (u_k, v_k) (local coordinates), unsigned, in closed form: the
/// 3-point edge-midpoint rule is exact for degree 2, so ∫u = A Σu/3 and
/// ∫uv = A (Σ u_k v_k + Σu Σv)/12.
inline Moments triangle_moments(double u0, double v0, double u1, double v1, double u2, double v2) {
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

/// The same in 32 bits (vectorises with SSE2), for s in [-1, n] with n < 2^31.
inline std::int32_t floor32(double s) {
  const auto i = static_cast<std::int32_t>(s);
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
/// next one along `axis` (0: x, 1: y); bit k of `mask` says whether vertex k is in the next
/// one (mask in 1..6). The vertex alone on its side cuts off a small triangle at the line
/// u = 1 (or v = 1), whose moments are taken from the whole triangle's to give the other
/// part's (no clipping). Unsigned moments, times `w`. Selections, no branches: the axis
/// and the lone vertex are as good as random from one triangle to the next.
void add_one_cut(const double u[3], const double v[3], int mask, int axis, std::size_t node_ij,
                 std::size_t row, double w, double* out) {
  assert(mask >= 1 && mask <= 6 && (axis == 0 || axis == 1));
  static constexpr int kLone[8] = {0, 0, 1, 2, 2, 1, 0, 0};  // the vertex alone, by mask
  static constexpr int kNext[3] = {1, 2, 0}, kPrev[3] = {2, 0, 1};
  const int iso = kLone[mask];
  const bool iso_above = ((mask >> iso) & 1) != 0;
  const int k1 = kNext[iso], k2 = kPrev[iso];
  const double ui = u[iso], vi = v[iso];
  const bool y = axis != 0;
  const double ci = (y ? vi : ui) - 1;  // signed distances to the line
  const double c1 = (y ? v[k1] : u[k1]) - 1, c2 = (y ? v[k2] : u[k2]) - 1;
  const double l1 = ci / (ci - c1), l2 = ci / (ci - c2);  // the crossings, exactly on the line:
  const double x1u = y ? ui + l1 * (u[k1] - ui) : 1.0, x1v = y ? 1.0 : vi + l1 * (v[k1] - vi);
  const double x2u = y ? ui + l2 * (u[k2] - ui) : 1.0, x2v = y ? 1.0 : vi + l2 * (v[k2] - vi);
  const Moments whole = triangle_moments(u[0], v[0], u[1], v[1], u[2], v[2]);
  const Moments lone = triangle_moments(ui, vi, x1u, x1v, x2u, x2v);
  const Moments rest = {whole.m1 - lone.m1, whole.mu - lone.mu, whole.mv - lone.mv,
                        whole.muv - lone.muv};
  const Moments& here = iso_above ? rest : lone;
  const Moments& there = iso_above ? lone : rest;
  scatter(out, node_ij, row, here, w);
  scatter(out, node_ij + (y ? row : 1), row, shifted(there, y ? 0.0 : 1.0, y ? 1.0 : 0.0), w);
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

void solid_volume_clipped(const Grid& g, std::span<const double> x, std::span<const double> y,
                          std::span<const std::int32_t> tri, std::span<double> out) {
  assert(out.size() == g.node_count());
  std::fill(out.begin(), out.end(), 0.0);
  const double scale = g.a * g.a * g.thickness;
  for (std::size_t e = 0; e < tri.size() / 3; ++e) {
    Polygon p;
    p.n = 3;
    for (int k = 0; k < 3; ++k) {
      const auto n = static_cast<std::size_t>(tri[3 * e + static_cast<std::size_t>(k)]);
      p.c[0][k] = (x[n] - g.x0) / g.a;
      p.c[1][k] = (y[n] - g.y0) / g.a;
    }
    const double area2 = (p.c[0][1] - p.c[0][0]) * (p.c[1][2] - p.c[1][0]) -
                         (p.c[0][2] - p.c[0][0]) * (p.c[1][1] - p.c[1][0]);
    add_crossing(g, p, area2 < 0 ? -scale : scale, out.data());
  }
}

SolidVolumeMap::SolidVolumeMap(const Grid& g) : grid_(g) {
  if (g.nx >= std::numeric_limits<std::int32_t>::max() ||
      g.ny >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("interface grid of " + std::to_string(g.nx) + " x " +
                                std::to_string(g.ny) +
                                " cells: the solid-volume mapping takes less than 2^31 a side");
}

void SolidVolumeMap::compute(std::span<const double> x, std::span<const double> y,
                             std::span<const std::int32_t> tri, std::span<double> out) {
  assert(out.size() == grid_.node_count());
  assert(x.size() == y.size());
  assert(tri.size() % 3 == 0);
  std::fill(out.begin(), out.end(), 0.0);
  locate_nodes(x, y);                                      // 1. each node's cell, once
  const std::size_t n_cut = add_in_cell(tri, out.data());  // 2. triangles inside one cell
  add_cut(tri, n_cut, out.data());                         // 3. the listed rest
}

namespace {
inline std::int64_t pack(std::int32_t i, std::int32_t j) {
  return static_cast<std::int64_t>(static_cast<std::uint32_t>(i)) |
         static_cast<std::int64_t>(static_cast<std::uint64_t>(static_cast<std::uint32_t>(j)) << 32);
}
inline std::int32_t cell_i(std::int64_t ij) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(ij));
}
inline std::int32_t cell_j(std::int64_t ij) {
  return static_cast<std::int32_t>(
      static_cast<std::uint32_t>(static_cast<std::uint64_t>(ij) >> 32));
}
}  // namespace

void SolidVolumeMap::locate_nodes(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = x.size();
  nodes_.resize(n);
  const double x0 = grid_.x0, y0 = grid_.y0, inv_a = 1.0 / grid_.a;
  const auto nx = static_cast<double>(grid_.nx), ny = static_cast<double>(grid_.ny);
  const double* const px = x.data();
  const double* const py = y.data();
  NodeInCell* const r = nodes_.data();
  std::size_t k = 0;
#if defined(__SSE2__)
  // (s, t) as one pair: clamp, truncate, floor, local coordinates; the two int32 of the
  // floor are the packed cell i + 2^32 j as they stand (little-endian, as pack()).
  const __m128d origin = _mm_set_pd(y0, x0), scale = _mm_set1_pd(inv_a);
  const __m128d lo = _mm_set1_pd(-1.0), hi = _mm_set_pd(ny, nx), one = _mm_set1_pd(1.0);
  for (; k < n; ++k) {
    const __m128d st = _mm_mul_pd(_mm_sub_pd(_mm_set_pd(py[k], px[k]), origin), scale);
    const __m128d c = _mm_min_pd(_mm_max_pd(st, lo), hi);  // a NaN becomes -1 (max_pd)
    const __m128d tr = _mm_cvtepi32_pd(_mm_cvttpd_epi32(c));
    const __m128d fl = _mm_sub_pd(tr, _mm_and_pd(_mm_cmplt_pd(c, tr), one));
    _mm_storeu_pd(&r[k].u, _mm_sub_pd(st, fl));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(&r[k].ij), _mm_cvttpd_epi32(fl));
  }
#endif
  for (; k < n; ++k) {
    const double s = (px[k] - x0) * inv_a, t = (py[k] - y0) * inv_a;
    const std::int32_t i = floor32(std::min(std::max(s, -1.0), nx));
    const std::int32_t j = floor32(std::min(std::max(t, -1.0), ny));
    r[k] = {s - static_cast<double>(i), t - static_cast<double>(j), pack(i, j)};
  }
}

std::size_t SolidVolumeMap::add_in_cell(std::span<const std::int32_t> tri, double* out) {
  const Grid& g = grid_;
  const std::size_t nt = tri.size() / 3;
  if (cut_.size() < nt) cut_.resize(nt);         // once: the triangle count does not grow
  const double scale = g.a * g.a * g.thickness;  // local (u, v) area -> volume
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  const NodeInCell* const r = nodes_.data();
  const std::int32_t* const pt = tri.data();
  std::int32_t* const cut = cut_.data();
  std::size_t n_cut = 0;

  // The sums 2A, 2A Σu, 2A Σv, 2A (Σ u_k v_k + Σu Σv) of the triangles inside the current
  // cell (triangle_moments), handed to its four nodes when another cell begins.
  std::int64_t cur = pack(-1, -1);  // the current cell, outside the grid
  double a1 = 0, au = 0, av = 0, auv = 0;
  const auto flush = [&] {
    const std::int32_t i = cell_i(cur), j = cell_j(cur);
    if (i >= 0 && j >= 0 && i < g.nx && j < g.ny)  // not outside the grid
      scatter(out, g.node(i, j), row, {a1 * 0.5, au * (1.0 / 6), av * (1.0 / 6), auv * (1.0 / 24)},
              scale);
    a1 = au = av = auv = 0;
  };
  for (std::size_t e = 0; e < nt; ++e) {
    const NodeInCell& p0 = r[pt[3 * e]];
    const NodeInCell& p1 = r[pt[3 * e + 1]];
    const NodeInCell& p2 = r[pt[3 * e + 2]];
    // Integer tests only, one branch (taken when the cell changes: rarely, in mesh order);
    // a triangle across lines must not branch (one in ten, at random).
    const std::int64_t across = (p0.ij ^ p1.ij) | (p0.ij ^ p2.ij);  // 0: all in one cell
    cut[n_cut] = static_cast<std::int32_t>(e);  // kept if the triangle crosses a line
    n_cut += static_cast<std::size_t>(across != 0);
    if ((across | static_cast<std::int64_t>(p0.ij == cur)) == 0) [[unlikely]] {
      flush();  // the triangles have moved on to another cell
      cur = p0.ij;
    }
    // Closed-form moments (triangle_moments), times 0 for a triangle across lines.
    const double d = std::abs((p1.u - p0.u) * (p2.v - p0.v) - (p2.u - p0.u) * (p1.v - p0.v));
    const double area2 = d * static_cast<double>(across == 0);
    const double su = p0.u + p1.u + p2.u, sv = p0.v + p1.v + p2.v;
    a1 += area2;
    au += area2 * su;
    av += area2 * sv;
    auv += area2 * (p0.u * p0.v + p1.u * p1.v + p2.u * p2.v + su * sv);
  }
  flush();
  return n_cut;
}

void SolidVolumeMap::add_cut(std::span<const std::int32_t> tri, std::size_t n_cut, double* out) {
  const Grid& g = grid_;
  const double scale = g.a * g.a * g.thickness;
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  const NodeInCell* const r = nodes_.data();
  // Four interleaved runs through the list: consecutive cut triangles share nodes (they
  // lie along the same grid line), and adding them one after the other would chain each
  // update of `out` to the previous one's store.
  const std::size_t quarter = (n_cut + 3) / 4;
  for (std::size_t c4 = 0; c4 < 4 * quarter; ++c4) {
    const std::size_t c = (c4 & 3) * quarter + (c4 >> 2);
    if (c >= n_cut) continue;
    const auto e = static_cast<std::size_t>(cut_[c]);
    const NodeInCell* q[3];
    std::int32_t ci[3], cj[3];
    for (int k = 0; k < 3; ++k) {
      q[k] = &r[tri[3 * e + static_cast<std::size_t>(k)]];
      ci[k] = cell_i(q[k]->ij);
      cj[k] = cell_j(q[k]->ij);
    }
    const std::int32_t imin = std::min({ci[0], ci[1], ci[2]});
    const std::int32_t imax = std::max({ci[0], ci[1], ci[2]});
    const std::int32_t jmin = std::min({cj[0], cj[1], cj[2]});
    const std::int32_t jmax = std::max({cj[0], cj[1], cj[2]});
    // Local coordinates in cell (imin, jmin).
    double u[3], v[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = q[k]->u + (ci[k] - imin);
      v[k] = q[k]->v + (cj[k] - jmin);
    }
    const bool inside = imin >= 0 && jmin >= 0 && imax < g.nx && jmax < g.ny;
    if (inside && (imax - imin) + (jmax - jmin) == 1) [[likely]] {  // across one line
      // above[k]: node k is in the next cell, (i + 1, j) or (i, j + 1).
      const int base = imin + jmin;
      const int mask =
          (ci[0] + cj[0] - base) | (ci[1] + cj[1] - base) << 1 | (ci[2] + cj[2] - base) << 2;
      add_one_cut(u, v, mask, jmax - jmin, imin + row * static_cast<std::size_t>(jmin), row, scale,
                  out);
    } else {  // several lines, the grid's edge: strips, then cells
      Polygon p;
      p.n = 3;
      for (int k = 0; k < 3; ++k) p.c[0][k] = u[k] + imin, p.c[1][k] = v[k] + jmin;
      const double area2 = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
      add_crossing(g, p, area2 < 0 ? -scale : scale, out);
    }
  }
}

}  // namespace blast::grid
