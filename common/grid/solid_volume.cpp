#include "common/grid/solid_volume.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <immintrin.h>

namespace blast::grid {

namespace {

// Everything below works in grid units, s = (x - x0) / a and t = (y - y0) / a, so that cell
// (i, j) is [i, i+1] x [j, j+1] and its local coordinates are u = s - i, v = t - j.

using detail::NodeInCell;
using detail::Sums;

inline void add(Sums& to, const Sums& m) {
  to.r1 += m.r1;
  to.ru += m.ru;
  to.rv += m.rv;
  to.ruv += m.ruv;
}

/// Adds `w * sums` as ∫N over the four nodes of cell (i, j): eq. 28,
/// N = (1-u)(1-v), u(1-v), (1-u)v, uv at (i,j), (i+1,j), (i,j+1), (i+1,j+1).
inline void scatter(double* out, std::size_t node_ij, std::size_t row, const Sums& m, double w) {
  const double a = w * 0.5 * m.r1, u = w * (1.0 / 6) * m.ru, v = w * (1.0 / 6) * m.rv,
               uv = w * (1.0 / 24) * m.ruv;
  out[node_ij] += a - u - v + uv;
  out[node_ij + 1] += u - uv;
  out[node_ij + row] += v - uv;
  out[node_ij + row + 1] += uv;
}

/// Sums of the triangle (u_k, v_k) (local coordinates), unsigned, in closed form: the
/// 3-point edge-midpoint rule is exact for degree 2, so ∫u = A Σu/3 and
/// ∫uv = A (Σ u_k v_k + Σu Σv)/12.
inline Sums triangle_sums(double u0, double v0, double u1, double v1, double u2, double v2) {
  const double area2 = std::abs((u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0));
  const double su = u0 + u1 + u2, sv = v0 + v1 + v2;
  return {area2, area2 * su, area2 * sv, area2 * (u0 * v0 + u1 * v1 + u2 * v2 + su * sv)};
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

/// Sums of a polygon in cell (i, j) by Green's theorem over its edges (exact for any
/// polygon, signed): with c_k = u_k v_{k+1} - u_{k+1} v_k, ∫1 = Σ c/2, ∫u = Σ (u_k + u_{k+1}) c/6,
/// ∫uv = Σ (2 u_k v_k + u_k v_{k+1} + u_{k+1} v_k + 2 u_{k+1} v_{k+1}) c/24.
inline Sums polygon_sums(const Polygon& p, double di, double dj) {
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
  return {a, su, sv, suv};
}

/// The triangle `tri` (grid units) crosses grid lines or the grid's edge: cut it into
/// strips by the lines s = i, each strip into cells by the lines t = j, and hand each piece
/// inside the grid to `piece(i, j, sums)` (signed as `tri` is oriented). Parts outside the
/// grid are dropped.
template <class Piece>
void add_crossing(const Grid& g, const Polygon& tri, Piece&& piece) {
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
      piece(i, j, polygon_sums(cell, static_cast<double>(i), static_cast<double>(j)));
    }
  }
}

// The node pass, the pass over the triangles inside one cell and the triangles across one
// line run four at a time in SIMD lanes (solid_volume_lanes.inc): AVX2 where the CPU has it, else SSE2.
// Every helper taking or returning lanes is always_inline (also at -O0), so no vector
// crosses a call between AVX2 and default-ISA code: the ABI note does not apply (GCC gives
// it at the end of the file, so it is off from here to the end).
#pragma GCC diagnostic ignored "-Wpsabi"
using v2d = double __attribute__((vector_size(16)));
using v4d = double __attribute__((vector_size(32)));
using v4i = std::int64_t __attribute__((vector_size(32)));  ///< masks: 0 or -1 per lane
using v4si = std::int32_t __attribute__((vector_size(16)));

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
}

/// The state of the pass over the triangles between its batches.
struct InCellPass {
  const NodeInCell* nodes;
  const std::int32_t* tri;
  std::size_t nt;
  Sums* cells;
  std::int32_t* cut;      ///< the batch of triangles across lines
  std::size_t n_cut = 0;
  double cur = 0;         ///< the current cell (0: outside the grid)
  double acc[4][4] = {};  ///< its sums r1, ru, rv, ruv so far, one partial sum per lane
};

/// Hands the current cell's partial sums to the cell, in a fixed order, and starts again
/// from zero.
void flush(InCellPass& p) {
  Sums& c = p.cells[static_cast<std::size_t>(p.cur)];
  c.r1 += (p.acc[0][0] + p.acc[0][1]) + (p.acc[0][2] + p.acc[0][3]);
  c.ru += (p.acc[1][0] + p.acc[1][1]) + (p.acc[1][2] + p.acc[1][3]);
  c.rv += (p.acc[2][0] + p.acc[2][1]) + (p.acc[2][2] + p.acc[2][3]);
  c.ruv += (p.acc[3][0] + p.acc[3][1]) + (p.acc[3][2] + p.acc[3][3]);
  std::fill(&p.acc[0][0], &p.acc[0][0] + 16, 0.0);
}

namespace avx2 {
#pragma GCC push_options
#pragma GCC target("avx2")
#include "common/grid/solid_volume_lanes.inc"
#pragma GCC pop_options
}  // namespace avx2

namespace sse2 {
#include "common/grid/solid_volume_lanes.inc"
}  // namespace sse2

}  // namespace

void cell_integrals(const Grid& g, std::int64_t i, std::int64_t j, const double p[3][2],
                    double out[4]) {
  Polygon tri;
  tri.n = 3;
  for (int k = 0; k < 3; ++k) {
    tri.c[0][k] = (p[k][0] - g.x0) / g.a;
    tri.c[1][k] = (p[k][1] - g.y0) / g.a;
  }
  const Sums m = polygon_sums(tri, static_cast<double>(i), static_cast<double>(j));
  const double w = (m.r1 < 0 ? -1.0 : 1.0) * g.a * g.a;
  double n[4] = {0, 0, 0, 0};
  scatter(n, 0, 2, m, w);  // the four nodes as a 2 x 2 block
  for (int k = 0; k < 4; ++k) out[k] = n[k];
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
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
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
    const double w = area2 < 0 ? -scale : scale;
    add_crossing(g, p, [&](std::int64_t i, std::int64_t j, const Sums& m) {
      scatter(out.data(), g.node(i, j), row, m, w);
    });
  }
}

SolidVolumeMap::SolidVolumeMap(const Grid& g, Lanes lanes)
    : grid_(g), avx2_(lanes == Lanes::best && cpu_has_avx2()), stride_(g.nx + 3) {
  if (g.nx >= std::numeric_limits<std::int32_t>::max() ||
      g.ny >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("interface grid of " + std::to_string(g.nx) + " x " +
                                std::to_string(g.ny) +
                                " cells: the solid-volume mapping takes less than 2^31 a side");
  // Cells i, j in [-1, n] (a ring outside the grid), and one spare column so that cells in
  // the same row and no others differ by 1 (no wrap from the end of a row to the next).
  cells_.resize(static_cast<std::size_t>(stride_ * (g.ny + 2)));
  cut_.resize(kChunks * kBatch);  // the lanes write up to 3 slots past the count: kBatch >= 4
}

void SolidVolumeMap::compute(std::span<const double> x, std::span<const double> y,
                             std::span<const std::int32_t> tri, std::span<double> out) {
  assert(out.size() == grid_.node_count());
  assert(x.size() == y.size());
  assert(tri.size() % 3 == 0);
  locate_nodes(x, y);  // 1. each node's cell, once
  const auto first = static_cast<std::size_t>(box_[0] + 1 + stride_ * (box_[2] + 1));
  const auto last = static_cast<std::size_t>(box_[1] + 1 + stride_ * (box_[3] + 1));
  if (!x.empty()) std::fill(cells_.begin() + first, cells_.begin() + last + 1, Sums{});
  add_triangles(tri);  // 2. every triangle into the sums of its cells
  std::fill(out.begin(), out.end(), 0.0);
  cells_to_nodes(out.data());  // 3. the cells' sums to their nodes
}

void SolidVolumeMap::locate_nodes(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = x.size();
  nodes_.resize(n);
  const double x0 = grid_.x0, y0 = grid_.y0, inv_a = 1.0 / grid_.a;
  const auto nx = static_cast<double>(grid_.nx), ny = static_cast<double>(grid_.ny);
  const auto stride = static_cast<double>(stride_);
  NodeInCell* const r = nodes_.data();
  const auto run = avx2_ ? avx2::locate_here : sse2::locate_here;
  // Ranges of whole fours but the last (a node's record does not depend on its range).
  const std::size_t chunks = n >= kThreadTriangles / 2 ? kChunks : 1;
  double boxes[kChunks][4];
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t k0 = n / 4 * c / chunks * 4;
    const std::size_t k1 = c + 1 == chunks ? n : n / 4 * (c + 1) / chunks * 4;
    double* const box = boxes[c];  // i_min, i_max, j_min, j_max
    box[0] = nx, box[1] = -1.0, box[2] = ny, box[3] = -1.0;
    std::size_t k = k0 + run(x.data() + k0, y.data() + k0, k1 - k0, x0, y0, inv_a, nx, ny,
                             stride, r + k0, box);
    for (; k < k1; ++k) {  // the last n % 4, as the lanes do them
      const double s = (x[k] - x0) * inv_a, t = (y[k] - y0) * inv_a;
      const double i = std::floor(std::min(s > -1.0 ? s : -1.0, nx));
      const double j = std::floor(std::min(t > -1.0 ? t : -1.0, ny));
      r[k] = {s - i, t - j, (i + 1.0) + stride * (j + 1.0)};
      box[0] = std::min(box[0], i);
      box[1] = std::max(box[1], i);
      box[2] = std::min(box[2], j);
      box[3] = std::max(box[3], j);
    }
  }
  for (std::size_t c = 1; c < chunks; ++c) {
    boxes[0][0] = std::min(boxes[0][0], boxes[c][0]);
    boxes[0][1] = std::max(boxes[0][1], boxes[c][1]);
    boxes[0][2] = std::min(boxes[0][2], boxes[c][2]);
    boxes[0][3] = std::max(boxes[0][3], boxes[c][3]);
  }
  for (int c = 0; c < 4; ++c) box_[c] = static_cast<std::int64_t>(boxes[0][c]);
}

void SolidVolumeMap::add_triangles(std::span<const std::int32_t> tri) {
  const std::size_t nt = tri.size() / 3;
  const std::size_t chunks = nt >= kThreadTriangles ? kChunks : 1;
  const auto first = static_cast<std::size_t>(box_[0] + 1 + stride_ * (box_[2] + 1));
  const auto last = static_cast<std::size_t>(box_[1] + 1 + stride_ * (box_[3] + 1));
  for (std::size_t c = 1; c < chunks; ++c) chunk_cells_[c - 1].resize(cells_.size());
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    Sums* const cells = c == 0 ? cells_.data() : chunk_cells_[c - 1].data();
    if (c > 0) std::fill(cells + first, cells + last + 1, Sums{});
    const std::size_t e0 = nt * c / chunks, e1 = nt * (c + 1) / chunks;
    add_range(tri.data() + 3 * e0, e1 - e0, cells, cut_.data() + c * kBatch);
  }
  merge_chunks(chunks, first, last);
}

void SolidVolumeMap::merge_chunks(std::size_t chunks, std::size_t first, std::size_t last) {
  if (chunks < 2) return;
#pragma omp parallel for schedule(static) if (last - first > 4096)
  for (std::size_t k = first; k <= last; ++k)
    for (std::size_t c = 1; c < chunks; ++c) add(cells_[k], chunk_cells_[c - 1][k]);
}

void SolidVolumeMap::add_range(const std::int32_t* tri, std::size_t nt, Sums* cells,
                               std::int32_t* cut) const {
  InCellPass pass{nodes_.data(), tri, nt, cells, cut};
  const auto run = avx2_ ? avx2::add_in_cell_here : sse2::add_in_cell_here;
  std::size_t e = 0;
  while (e + 4 <= pass.nt) {
    e = run(pass, e, kBatch);
    add_cut(pass.tri, pass.cut, pass.n_cut, cells);  // while their nodes are in cache
  }
  flush(pass);
  for (; e < pass.nt; ++e) {  // the last nt % 4
    const NodeInCell& p0 = nodes_[tri[3 * e]];
    const NodeInCell& p1 = nodes_[tri[3 * e + 1]];
    const NodeInCell& p2 = nodes_[tri[3 * e + 2]];
    if (p0.cell == p1.cell && p0.cell == p2.cell)
      add(cells[static_cast<std::size_t>(p0.cell)],
          triangle_sums(p0.u, p0.v, p1.u, p1.v, p2.u, p2.v));
    else {
      cut[0] = static_cast<std::int32_t>(e);
      add_cut(tri, cut, 1, cells);
    }
  }
}

void SolidVolumeMap::add_cut(const std::int32_t* tri, std::int32_t* list, std::size_t n,
                             Sums* cells) const {
  const Grid& g = grid_;
  const NodeInCell* const r = nodes_.data();
  const auto run = avx2_ ? avx2::add_one_cut_here : sse2::add_one_cut_here;
  const std::size_t n_other = run(r, tri, list, n, static_cast<double>(stride_), cells);
  for (std::size_t c = 0; c < n_other; ++c) {  // several lines: strips, then cells
    const auto e = static_cast<std::size_t>(list[c]);
    Polygon p;
    p.n = 3;
    for (int k = 0; k < 3; ++k) {
      const NodeInCell& q = r[tri[3 * e + static_cast<std::size_t>(k)]];
      const auto cell = static_cast<std::int64_t>(q.cell);
      p.c[0][k] = q.u + static_cast<double>(cell % stride_ - 1);
      p.c[1][k] = q.v + static_cast<double>(cell / stride_ - 1);
    }
    const double area2 = (p.c[0][1] - p.c[0][0]) * (p.c[1][2] - p.c[1][0]) -
                         (p.c[0][2] - p.c[0][0]) * (p.c[1][1] - p.c[1][0]);
    const double sign = area2 < 0 ? -1.0 : 1.0;
    add_crossing(g, p, [&](std::int64_t i, std::int64_t j, const Sums& m) {
      add(cells[(i + 1) + stride_ * (j + 1)], {sign * m.r1, sign * m.ru, sign * m.rv, sign * m.ruv});
    });
  }
}

void SolidVolumeMap::cells_to_nodes(double* out) const {
  const Grid& g = grid_;
  const double scale = g.a * g.a * g.thickness;  // local (u, v) area -> volume
  const std::size_t row = static_cast<std::size_t>(g.nx + 1);
  for (std::int64_t j = std::max<std::int64_t>(0, box_[2]);
       j <= std::min(g.ny - 1, box_[3]); ++j)
    for (std::int64_t i = std::max<std::int64_t>(0, box_[0]);
         i <= std::min(g.nx - 1, box_[1]); ++i)
      scatter(out, g.node(i, j), row, cells_[(i + 1) + stride_ * (j + 1)], scale);
}

}  // namespace blast::grid
