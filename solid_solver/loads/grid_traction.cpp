#include "solid_solver/loads/grid_traction.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace blast::solid::loads {
namespace {

constexpr double kGauss = 0.57735026918962576;  // 1/sqrt(3)

/// One edge in grid coordinates (cell units from the grid's origin): point(λ) = s0 + λ ds.
struct GridSegment {
  double s0, t0, ds, dt;
};

/// Adds ∫ (1 - λ) p_h and ∫ λ p_h over λ in [l0, l1] (the piece lies in cell (i, j)) to
/// `ia`, `ib`: 2-point Gauss, exact because p_h is quadratic along a line inside a cell.
void add_piece(const grid::Grid& g, std::span<const double> p, const GridSegment& e, std::int64_t i,
               std::int64_t j, double l0, double l1, double& ia, double& ib) {
  const double p00 = p[g.node(i, j)], p10 = p[g.node(i + 1, j)];
  const double p01 = p[g.node(i, j + 1)], p11 = p[g.node(i + 1, j + 1)];
  const double half = 0.5 * (l1 - l0), mid = 0.5 * (l0 + l1);
  for (const double xi : {-kGauss, kGauss}) {
    const double l = mid + half * xi;
    const double u = e.s0 + l * e.ds - static_cast<double>(i);
    const double v = e.t0 + l * e.dt - static_cast<double>(j);
    const double ph =
        (1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + (1 - u) * v * p01 + u * v * p11;  // eq. 28
    ia += half * (1 - l) * ph;
    ib += half * l * ph;
  }
}

/// Appends the parameters λ in (0, 1) where the coordinate c0 + λ dc crosses an integer line
/// k in [0, n] (the grid's lines, its boundary included so that pieces outside are clipped).
void add_crossings(double c0, double dc, std::int64_t n, std::vector<double>& out) {
  if (dc == 0) return;
  const double c1 = c0 + dc;
  const auto lo =
      std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(std::min(c0, c1))) + 1);
  const auto hi =
      std::min<std::int64_t>(n, static_cast<std::int64_t>(std::ceil(std::max(c0, c1))) - 1);
  for (std::int64_t k = lo; k <= hi; ++k) {
    const double l = (static_cast<double>(k) - c0) / dc;
    if (l > 0 && l < 1) out.push_back(l);
  }
}

/// ∫ (1 - λ) p_h dλ and ∫ λ p_h dλ over the edge, cut at the grid lines.
void integrate_edge(const grid::Grid& g, std::span<const double> p, const GridSegment& e,
                    std::vector<double>& cuts, double& ia, double& ib) {
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  const double s1 = e.s0 + e.ds, t1 = e.t0 + e.dt;
  const double fi = std::floor(e.s0), fj = std::floor(e.t0);
  if (fi == std::floor(s1) && fj == std::floor(t1) && fi >= 0 && fi < nx && fj >= 0 && fj < ny) {
    // Most edges: inside one cell.
    add_piece(g, p, e, static_cast<std::int64_t>(fi), static_cast<std::int64_t>(fj), 0, 1, ia, ib);
    return;
  }
  cuts.assign({0.0, 1.0});
  add_crossings(e.s0, e.ds, g.nx, cuts);
  add_crossings(e.t0, e.dt, g.ny, cuts);
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double l0 = cuts[k], l1 = cuts[k + 1];
    if (l1 <= l0) continue;
    const double lm = 0.5 * (l0 + l1);
    const double sm = e.s0 + lm * e.ds, tm = e.t0 + lm * e.dt;
    if (sm < 0 || sm > nx || tm < 0 || tm > ny) continue;  // outside the grid: ambient
    const auto i = std::min(static_cast<std::int64_t>(std::floor(sm)), g.nx - 1);
    const auto j = std::min(static_cast<std::int64_t>(std::floor(tm)), g.ny - 1);
    add_piece(g, p, e, i, j, l0, l1, ia, ib);
  }
}

}  // namespace

void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy) {
  assert(p.size() == g.node_count());
  const double inv_a = 1.0 / g.a;
  std::vector<double> cuts;
  cuts.reserve(16);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const auto a = static_cast<std::size_t>(w.a[k]), b = static_cast<std::size_t>(w.b[k]);
    const double dx = x[b] - x[a], dy = y[b] - y[a];
    const GridSegment e{(x[a] - g.x0) * inv_a, (y[a] - g.y0) * inv_a, dx * inv_a, dy * inv_a};
    double ia = 0, ib = 0;
    integrate_edge(g, p, e, cuts, ia, ib);
    // f = -t ∫ φ p_h n ds with n ds = (dy, -dx) dλ (solid on the left of a -> b).
    const double sa = -thickness * ia, sb = -thickness * ib;
    fx[a] += sa * dy;
    fy[a] -= sa * dx;
    fx[b] += sb * dy;
    fy[b] -= sb * dx;
  }
}

}  // namespace blast::solid::loads
