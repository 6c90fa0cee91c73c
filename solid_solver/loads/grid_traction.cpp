#include "solid_solver/loads/grid_traction.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include <omp.h>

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

/// True when the edge lies inside one cell of the grid, cell (i, j); false for any other
/// (across lines, outside the grid or not finite).
bool single_cell(const grid::Grid& g, const GridSegment& e, std::int64_t& i, std::int64_t& j) {
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  const double fi = std::floor(e.s0), fj = std::floor(e.t0);
  if (!(fi == std::floor(e.s0 + e.ds) && fj == std::floor(e.t0 + e.dt) && fi >= 0 && fi < nx &&
        fj >= 0 && fj < ny))
    return false;
  i = static_cast<std::int64_t>(fi);
  j = static_cast<std::int64_t>(fj);
  return true;
}

/// ∫ (1 - λ) p_h dλ and ∫ λ p_h dλ over an edge not inside one cell (single_cell false),
/// cut at the grid lines.
void integrate_cut_edge(const grid::Grid& g, std::span<const double> p, const GridSegment& e,
                        std::vector<double>& cuts, double& ia, double& ib) {
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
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

/// Flags the cells with a node of p != 0 (the only ones an edge can take a load from).
void flag_loaded_cells(const grid::Grid& g, std::span<const double> p,
                       std::vector<std::uint8_t>& loaded) {
  loaded.assign(g.cell_count(), 0);
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i)
      loaded[static_cast<std::size_t>(i + g.nx * j)] =
          p[g.node(i, j)] != 0 || p[g.node(i + 1, j)] != 0 || p[g.node(i, j + 1)] != 0 ||
          p[g.node(i + 1, j + 1)] != 0;
}

/// The edge provably takes nothing: every cell of its bounding box (clipped to the grid) has
/// p = 0 at its nodes, or the box lies outside the grid. False for a non-finite edge (it
/// takes the full path and gives what that gives).
bool unloaded(const grid::Grid& g, const std::vector<std::uint8_t>& loaded, const GridSegment& e) {
  const double s_lo = std::min(e.s0, e.s0 + e.ds), s_hi = std::max(e.s0, e.s0 + e.ds);
  const double t_lo = std::min(e.t0, e.t0 + e.dt), t_hi = std::max(e.t0, e.t0 + e.dt);
  if (!(std::isfinite(s_lo) && std::isfinite(s_hi) && std::isfinite(t_lo) && std::isfinite(t_hi)))
    return false;
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  if (s_hi < 0 || t_hi < 0 || s_lo > nx || t_lo > ny) return true;  // outside: ambient
  // A piece on the grid's last line takes the last cell (integrate_cut_edge): clamp to it.
  const auto i0 = std::min(g.nx - 1, static_cast<std::int64_t>(std::max(0.0, std::floor(s_lo))));
  const auto j0 = std::min(g.ny - 1, static_cast<std::int64_t>(std::max(0.0, std::floor(t_lo))));
  const auto i1 = std::min(g.nx - 1, static_cast<std::int64_t>(std::floor(s_hi)));
  const auto j1 = std::min(g.ny - 1, static_cast<std::int64_t>(std::floor(t_hi)));
  for (std::int64_t j = j0; j <= j1; ++j)
    for (std::int64_t i = i0; i <= i1; ++i)
      if (loaded[static_cast<std::size_t>(i + g.nx * j)]) return false;
  return true;
}

/// The edges' integrals `s` onto their nodes, f = -t ∫ φ p_h n ds with n ds = (dy, -dx) dλ
/// (solid on the left of a -> b), on the calling team: each thread takes the ends whose
/// node lies in its runs of kOwnedRun nodes (run r on thread r mod team size), every edge in
/// edge order, so each node gets the serial loop's additions in its order at any thread count.
void add_to_owned_nodes(const WettedEdges& w, const double* x, const double* y, const double* s,
                        double* fx, double* fy) {
  constexpr std::uint32_t kOwnedRun = 256;  // nodes: 2 kB of fx, no two threads in a line
  const auto team = static_cast<std::uint32_t>(omp_get_num_threads());
  const auto me = static_cast<std::uint32_t>(omp_get_thread_num());
  const auto mine = [&](std::int32_t n) {
    return static_cast<std::uint32_t>(n) / kOwnedRun % team == me;
  };
  for (std::size_t k = 0; k < w.size(); ++k) {
    const bool own_a = mine(w.a[k]), own_b = mine(w.b[k]);
    if (!own_a && !own_b) continue;
    const auto a = static_cast<std::size_t>(w.a[k]), b = static_cast<std::size_t>(w.b[k]);
    const double dx = x[b] - x[a], dy = y[b] - y[a];
    if (own_a) fx[a] += s[2 * k] * dy, fy[a] -= s[2 * k] * dx;
    if (own_b) fx[b] += s[2 * k + 1] * dy, fy[b] -= s[2 * k + 1] * dx;
  }
}

}  // namespace

void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy, TractionWork& work) {
  assert(p.size() == g.node_count());
  flag_loaded_cells(g, p, work.loaded);
  work.s.resize(2 * w.size());
  const double inv_a = 1.0 / g.a;
  const auto ne = static_cast<std::int64_t>(w.size());
  double* const s = work.s.data();
#pragma omp parallel if (w.size() >= kThreadEdges)
  {
    std::vector<double> cuts;
    cuts.reserve(16);
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < ne; ++k) {
      const auto q = static_cast<std::size_t>(k);
      const auto a = static_cast<std::size_t>(w.a[q]), b = static_cast<std::size_t>(w.b[q]);
      const GridSegment e{(x[a] - g.x0) * inv_a, (y[a] - g.y0) * inv_a, (x[b] - x[a]) * inv_a,
                          (y[b] - y[a]) * inv_a};
      double ia = 0, ib = 0;
      // Most edges lie inside one cell: its flag is all that unloaded() would look at.
      std::int64_t i = 0, j = 0;
      if (single_cell(g, e, i, j)) {
        if (work.loaded[static_cast<std::size_t>(i + g.nx * j)])
          add_piece(g, p, e, i, j, 0, 1, ia, ib);
      } else if (!unloaded(g, work.loaded, e)) {
        integrate_cut_edge(g, p, e, cuts, ia, ib);
      }
      s[2 * q] = -thickness * ia;
      s[2 * q + 1] = -thickness * ib;
    }
    add_to_owned_nodes(w, x, y, s, fx, fy);  // after the loop's barrier
  }
}

void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy) {
  TractionWork work;
  add_grid_pressure_forces(w, x, y, g, p, thickness, fx, fy, work);
}

}  // namespace blast::solid::loads
