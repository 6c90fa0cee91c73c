#include "common/grid/crack_permeability.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

namespace blast::grid {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Liang–Barsky: the parameter range [lo, hi] of P0 + s (P1 - P0), s in [0, 1], inside the
/// grid's rectangle; false when the segment misses it.
bool clip_to_grid(const Grid& g, const CrackSegment& c, double& lo, double& hi) {
  const double d[2] = {c.x1 - c.x0, c.y1 - c.y0};
  const double p0[2] = {c.x0, c.y0};
  const double box_lo[2] = {g.x0, g.y0}, box_hi[2] = {g.x_max(), g.y_max()};
  lo = 0.0;
  hi = 1.0;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p0[k] < box_lo[k] || p0[k] > box_hi[k]) return false;
      continue;
    }
    double s0 = (box_lo[k] - p0[k]) / d[k], s1 = (box_hi[k] - p0[k]) / d[k];
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  return lo < hi;
}

/// The grid lines x = origin + a k crossed by origin-relative coordinate p + s d, in the
/// order the walk meets them: the parameter of the next one after `s`.
struct LineWalk {
  double p, d, origin, a;
  std::int64_t k = 0;
  std::int64_t step = 0;
  void start(double s) {
    if (d == 0.0) return;
    const double u = (p + s * d - origin) / a;
    step = d > 0 ? 1 : -1;
    k = d > 0 ? static_cast<std::int64_t>(std::floor(u)) + 1
              : static_cast<std::int64_t>(std::ceil(u)) - 1;
  }
  double next() const {
    return d == 0.0 ? kInf : (origin + a * static_cast<double>(k) - p) / d;
  }
};

/// Calls visit(i, j, s0, s1) for every piece [s0, s1] of the segment (parameters in [0, 1])
/// inside a cell of the grid.
template <class Visit>
void walk_cells(const Grid& g, const CrackSegment& c, Visit&& visit) {
  double lo = 0.0, hi = 0.0;
  if (!clip_to_grid(g, c, lo, hi)) return;
  const double dx = c.x1 - c.x0, dy = c.y1 - c.y0;
  LineWalk wx{c.x0, dx, g.x0, g.a}, wy{c.y0, dy, g.y0, g.a};
  wx.start(lo);
  wy.start(lo);
  double s = lo;
  while (s < hi) {
    const double sx = wx.next(), sy = wy.next();
    const double s_next = std::min({sx, sy, hi});
    if (s_next > s) {
      const double sm = 0.5 * (s + s_next);  // the piece's cell: the one of its midpoint
      const auto i = std::clamp(
          static_cast<std::int64_t>(std::floor((c.x0 + sm * dx - g.x0) / g.a)), std::int64_t{0},
          g.nx - 1);
      const auto j = std::clamp(
          static_cast<std::int64_t>(std::floor((c.y0 + sm * dy - g.y0) / g.a)), std::int64_t{0},
          g.ny - 1);
      visit(i, j, s, s_next);
    }
    if (sx <= s_next) wx.k += wx.step;
    if (sy <= s_next) wy.k += wy.step;
    s = s_next;
  }
}

/// A segment's direction, length and cubic-law conductance per unit length over a cell;
/// none for a closed (w <= 0) or empty segment.
struct SegmentFrame {
  double dx, dy, length, tx, ty, per_length;
};
std::optional<SegmentFrame> frame(const Grid& g, const CrackSegment& c) {
  const double dx = c.x1 - c.x0, dy = c.y1 - c.y0;
  const double length = std::hypot(dx, dy);
  if (!(c.aperture_cubed > 0.0) || !(length > 0.0)) return std::nullopt;
  return SegmentFrame{dx, dy, length, dx / length, dy / length,
                      c.aperture_cubed / (12.0 * g.a * g.a)};  // cubic law over the cell
}

}  // namespace

void add_crack_segment(const Grid& g, const CrackSegment& c, std::span<double> kxx,
                       std::span<double> kyy, std::span<double> kxy) {
  assert(kxx.size() == g.node_count() && kyy.size() == g.node_count() &&
         kxy.size() == g.node_count());
  const std::optional<SegmentFrame> fr = frame(g, c);
  if (!fr) return;  // closed or empty: nothing flows
  const auto [dx, dy, length, tx, ty, per_length] = *fr;
  walk_cells(g, c, [&](std::int64_t i, std::int64_t j, double s0, double s1) {
    const std::size_t n = g.node(i, j);
    const double f = per_length * (s1 - s0) * length;
    kxx[n] += f * tx * tx;
    kyy[n] += f * ty * ty;
    kxy[n] += f * tx * ty;
  });
}

void crack_permeability(const Grid& g, std::span<const CrackSegment> segments,
                        std::span<double> kxx, std::span<double> kyy, std::span<double> kxy) {
  std::fill(kxx.begin(), kxx.end(), 0.0);
  std::fill(kyy.begin(), kyy.end(), 0.0);
  std::fill(kxy.begin(), kxy.end(), 0.0);
  for (const CrackSegment& c : segments) add_crack_segment(g, c, kxx, kyy, kxy);
}

namespace {

/// One segment's six moments (docs/CRACK-FLOW.md §2), added into m.
void add_crack_moments(const Grid& g, const CrackSegment& c, const CrackMoments& m) {
  const std::optional<SegmentFrame> fr = frame(g, c);
  if (!fr) return;  // closed or empty: nothing flows
  const auto [dx, dy, length, tx, ty, per_length] = *fr;
  walk_cells(g, c, [&](std::int64_t i, std::int64_t j, double s0, double s1) {
    const std::size_t n = g.node(i, j);
    const double xc = g.x(i) + 0.5 * g.a, yc = g.y(j) + 0.5 * g.a;  // the cell's centre
    // the piece's ends in the cell's local coordinates, and v = tx eta + ty xi there
    const double xi0 = 2 * (c.x0 + s0 * dx - xc) / g.a, eta0 = 2 * (c.y0 + s0 * dy - yc) / g.a;
    const double xi1 = 2 * (c.x0 + s1 * dx - xc) / g.a, eta1 = 2 * (c.y0 + s1 * dy - yc) / g.a;
    const double v0 = tx * eta0 + ty * xi0, v1 = tx * eta1 + ty * xi1;
    const double f = per_length * (s1 - s0) * length;
    const double vm = 0.5 * (v0 + v1);  // ∫ v ds / l: v is linear along the piece
    m.xx[n] += f * tx * tx;
    m.yy[n] += f * ty * ty;
    m.xy[n] += f * tx * ty;
    m.px[n] += f * tx * vm;
    m.py[n] += f * ty * vm;
    m.ss[n] += f * (v0 * v0 + v0 * v1 + v1 * v1) / 3;  // ∫ v² ds / l, exact for linear v
  });
}

}  // namespace

void crack_moments(const Grid& g, std::span<const CrackSegment> segments, const CrackMoments& m) {
  for (const std::span<double> f : {m.xx, m.yy, m.xy, m.px, m.py, m.ss}) {
    assert(f.size() == g.node_count());
    std::fill(f.begin(), f.end(), 0.0);
  }
  for (const CrackSegment& c : segments) add_crack_moments(g, c, m);
}

double length_in_cell(const Grid& g, const CrackSegment& c, std::int64_t i, std::int64_t j) {
  double sum = 0.0;
  const double length = std::hypot(c.x1 - c.x0, c.y1 - c.y0);
  walk_cells(g, c, [&](std::int64_t ci, std::int64_t cj, double s0, double s1) {
    if (ci == i && cj == j) sum += (s1 - s0) * length;
  });
  return sum;
}

}  // namespace blast::grid
