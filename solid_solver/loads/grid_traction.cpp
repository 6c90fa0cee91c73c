#include "solid_solver/loads/grid_traction.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <omp.h>

namespace blast::solid::loads {
namespace {

constexpr double kGauss = 0.57735026918962576;  // 1/sqrt(3)

/// One edge in grid coordinates (cell units from the grid's origin): point(λ) = s0 + λ ds.
struct GridSegment {
  double s0, t0, ds, dt;
};

/// Two doubles side by side (GCC's vector extension, SSE2): the two Gauss points of a piece.
using Pair = double __attribute__((vector_size(16)));

/// Adds ∫ (1 - λ) p_h and ∫ λ p_h over λ in [l0, l1] (the piece lies in cell (i, j), whose
/// nodal pressures are `cp`, TractionWork::cell_p) to `ia`, `ib`: 2-point Gauss, exact because
/// p_h is quadratic along a line inside a cell. The two points side by side: each lane does
/// the scalar loop's operations in its order, and the lanes are added lower point first, as
/// that loop added them.
[[gnu::always_inline]] inline void add_piece(const double* cp, const GridSegment& e, std::int64_t i,
                                             std::int64_t j, double l0, double l1, double& ia,
                                             double& ib) {
  const double half = 0.5 * (l1 - l0), mid = 0.5 * (l0 + l1);
  constexpr Pair xi = {-kGauss, kGauss};
  const Pair l = mid + half * xi;
  const Pair u = e.s0 + l * e.ds - static_cast<double>(i);
  const Pair v = e.t0 + l * e.dt - static_cast<double>(j);
  // eq. 28
  const Pair ph =
      (1 - u) * (1 - v) * cp[0] + u * (1 - v) * cp[1] + (1 - u) * v * cp[2] + u * v * cp[3];
  const Pair pa = half * (1 - l) * ph, pb = half * l * ph;
  ia = (ia + pa[0]) + pa[1];
  ib = (ib + pb[0]) + pb[1];
}

/// Appends the parameters λ in (0, 1) where the coordinate c0 + λ dc crosses an integer line
/// k in [0, n] (the grid's lines, its boundary included so that pieces outside are clipped):
/// the k strictly between the ends, each λ = (k - c0) / dc. The bounds on k by truncations
/// where they are the floor (in [0, n]), not by floor and ceil calls.
void add_crossings(double c0, double dc, std::int64_t n, std::vector<double>& out) {
  if (dc == 0) return;
  const double c1 = c0 + dc, lo_c = std::min(c0, c1), hi_c = std::max(c0, c1);
  const auto nd = static_cast<double>(n);
  if (!(hi_c > 0 && lo_c < nd)) return;  // no line of [0, n] between the ends (or not finite)
  const std::int64_t lo = lo_c < 0 ? 0 : static_cast<std::int64_t>(lo_c) + 1;
  std::int64_t hi = n;  // ceil(hi_c) - 1 for hi_c <= n
  if (hi_c <= nd) {
    const auto t = static_cast<std::int64_t>(hi_c);
    hi = (static_cast<double>(t) < hi_c ? t + 1 : t) - 1;
  }
  for (std::int64_t k = lo; k <= hi; ++k) {
    const double l = (static_cast<double>(k) - c0) / dc;
    if (l > 0 && l < 1) out.push_back(l);
  }
}

/// Sorts the few cut parameters of an edge ascending (an insertion sort: most edges cross one
/// or two lines; std::sort for many).
void sort_cuts(std::vector<double>& cuts) {
  if (cuts.size() > 16) {
    std::sort(cuts.begin(), cuts.end());
    return;
  }
  for (std::size_t k = 1; k < cuts.size(); ++k) {
    const double v = cuts[k];
    std::size_t m = k;
    for (; m > 0 && v < cuts[m - 1]; --m) cuts[m] = cuts[m - 1];
    cuts[m] = v;
  }
}

/// ∫ (1 - λ) p_h dλ and ∫ λ p_h dλ over an edge not inside one cell (single_cell false),
/// cut at the grid lines.
void integrate_cut_edge(const grid::Grid& g, const std::vector<double>& cell_p,
                        const GridSegment& e, std::vector<double>& cuts, double& ia, double& ib) {
  const auto nx = static_cast<double>(g.nx), ny = static_cast<double>(g.ny);
  cuts.clear();
  cuts.push_back(0.0);
  cuts.push_back(1.0);
  add_crossings(e.s0, e.ds, g.nx, cuts);
  add_crossings(e.t0, e.dt, g.ny, cuts);
  sort_cuts(cuts);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double l0 = cuts[k], l1 = cuts[k + 1];
    if (l1 <= l0) continue;
    const double lm = 0.5 * (l0 + l1);
    const double sm = e.s0 + lm * e.ds, tm = e.t0 + lm * e.dt;
    // Outside the grid (ambient), or not finite: nothing. Inside, the truncation is the floor.
    if (!(sm >= 0 && sm <= nx && tm >= 0 && tm <= ny)) continue;
    const auto i = std::min(static_cast<std::int64_t>(sm), g.nx - 1);
    const auto j = std::min(static_cast<std::int64_t>(tm), g.ny - 1);
    add_piece(&cell_p[static_cast<std::size_t>(4 * (i + g.nx * j))], e, i, j, l0, l1, ia, ib);
  }
}

/// Per cell its four nodal pressures side by side (one read per edge) and whether one of them
/// is != 0 (the only cells an edge can take a load from).
void prepare_cells(const grid::Grid& g, std::span<const double> p, TractionWork& work) {
  work.loaded.resize(g.cell_count());
  work.cell_p.resize(4 * g.cell_count());
  for (std::int64_t j = 0; j < g.ny; ++j)
    for (std::int64_t i = 0; i < g.nx; ++i) {
      const auto c = static_cast<std::size_t>(i + g.nx * j);
      double* const q = &work.cell_p[4 * c];
      q[0] = p[g.node(i, j)];
      q[1] = p[g.node(i + 1, j)];
      q[2] = p[g.node(i, j + 1)];
      q[3] = p[g.node(i + 1, j + 1)];
      work.loaded[c] = q[0] != 0 || q[1] != 0 || q[2] != 0 || q[3] != 0;
    }
}

/// floor(v) clamped to [0, n - 1], for a finite v (a truncation where that is the floor).
std::int64_t clamped_floor(double v, std::int64_t n) {
  if (v <= 0) return 0;
  if (v >= static_cast<double>(n - 1)) return n - 1;
  return static_cast<std::int64_t>(v);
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
  const std::int64_t i0 = clamped_floor(s_lo, g.nx), j0 = clamped_floor(t_lo, g.ny);
  const std::int64_t i1 = clamped_floor(s_hi, g.nx), j1 = clamped_floor(t_hi, g.ny);
  for (std::int64_t j = j0; j <= j1; ++j)
    for (std::int64_t i = i0; i <= i1; ++i)
      if (loaded[static_cast<std::size_t>(i + g.nx * j)]) return false;
  return true;
}

/// The largest node of the list + 1.
std::size_t node_count(const WettedEdges& w) {
  std::int32_t top = -1;
  for (std::size_t k = 0; k < w.size(); ++k) top = std::max({top, w.a[k], w.b[k]});
  return static_cast<std::size_t>(top + 1);
}

/// True when the field, the grid and the thickness are the last call's, bit for bit (then an
/// edge whose nodes stayed in place has the last call's integrals); records them.
bool same_field(const grid::Grid& g, std::span<const double> p, double thickness,
                TractionWork& work) {
  const grid::Grid& o = work.grid;
  const bool same = work.p.size() == p.size() &&
                    std::memcmp(work.p.data(), p.data(), p.size() * sizeof(double)) == 0 &&
                    o.nx == g.nx && o.ny == g.ny && o.x0 == g.x0 && o.y0 == g.y0 && o.a == g.a &&
                    work.thickness == thickness;
  if (!same) {
    work.p.assign(p.begin(), p.end());
    work.grid = g;
    work.thickness = thickness;
  }
  return same;
}

/// Flags the nodes [0, work.nodes) at another place (bit for bit) than at the last call, or
/// new since, and records the places; on the calling team, work.any_moved set when one is.
void note_motion(const double* x, const double* y, std::size_t kept, TractionWork& work) {
  const auto nn = static_cast<std::int64_t>(work.nodes);
  bool mine = false;
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < nn; ++k) {
    const auto n = static_cast<std::size_t>(k);
    const bool moved =
        n >= kept ||
        std::bit_cast<std::uint64_t>(x[n]) != std::bit_cast<std::uint64_t>(work.x[n]) ||
        std::bit_cast<std::uint64_t>(y[n]) != std::bit_cast<std::uint64_t>(work.y[n]);
    work.moved[n] = moved;
    work.x[n] = x[n];
    work.y[n] = y[n];
    mine = mine || moved;
  }
  if (mine) {
#pragma omp atomic write
    work.any_moved = 1;
  }
#pragma omp barrier
}

/// What the integrals of an edge read, as values of their own (the products' stores cannot
/// change them): the grid's placement, the cells' pressures and flags, the thickness.
struct EdgeField {
  const grid::Grid& g;
  double x0, y0, inv_a, nx, ny, thickness;
  std::int64_t cells_x;
  const std::uint8_t* loaded;
  const double* cell_p;
  const TractionWork& work;
};

/// True when the edge lies inside one cell of a grid of nx x ny cells, cell (i, j); false for
/// any other (across lines, outside the grid or not finite). Both ends in [0, n) cells, where
/// a truncation is the floor, with the same truncations: the floors' test without a floor.
bool single_cell(double nx, double ny, const GridSegment& e, std::int64_t& i, std::int64_t& j) {
  const double s1 = e.s0 + e.ds, t1 = e.t0 + e.dt;
  if (!(e.s0 >= 0 && e.s0 < nx && s1 >= 0 && s1 < nx && e.t0 >= 0 && e.t0 < ny && t1 >= 0 &&
        t1 < ny))
    return false;
  i = static_cast<std::int64_t>(e.s0);
  j = static_cast<std::int64_t>(e.t0);
  return i == static_cast<std::int64_t>(s1) && j == static_cast<std::int64_t>(t1);
}

/// The integrals of one edge a -> b: the products s_a dy, s_a dx, s_b dy, s_b dx into `c`,
/// with s = -t ∫ φ p_h and n ds = (dy, -dx) dλ (solid on the left of a -> b).
void integrate_edge(const double* x, const double* y, std::size_t a, std::size_t b,
                    const EdgeField& f, std::vector<double>& cuts, double* c) {
  const double dx = x[b] - x[a], dy = y[b] - y[a];
  const GridSegment e{(x[a] - f.x0) * f.inv_a, (y[a] - f.y0) * f.inv_a, dx * f.inv_a, dy * f.inv_a};
  double ia = 0, ib = 0;
  // Most edges lie inside one cell: its flag is all that unloaded() would look at.
  std::int64_t i = 0, j = 0;
  if (single_cell(f.nx, f.ny, e, i, j)) {
    const auto cell = static_cast<std::size_t>(i + f.cells_x * j);
    if (f.loaded[cell]) add_piece(&f.cell_p[4 * cell], e, i, j, 0, 1, ia, ib);
  } else if (!unloaded(f.g, f.work.loaded, e)) {
    integrate_cut_edge(f.g, f.work.cell_p, e, cuts, ia, ib);
  }
  const double sa = -f.thickness * ia, sb = -f.thickness * ib;
  c[0] = sa * dy;
  c[1] = sa * dx;
  c[2] = sb * dy;
  c[3] = sb * dx;
}

/// The integrals of the edges on the calling team, each into its four slots (TractionWork::c); the
/// first `kept` edges keep the last call's where the edge and its nodes' places are those of
/// that call (TractionWork::a and b: its list; the field is the same).
void integrate_edges(const WettedEdges& w, const double* x, const double* y, const grid::Grid& g,
                     double thickness, std::size_t kept, TractionWork& work) {
  const EdgeField f{g,
                    g.x0,
                    g.y0,
                    1.0 / g.a,
                    static_cast<double>(g.nx),
                    static_cast<double>(g.ny),
                    thickness,
                    g.nx,
                    work.loaded.data(),
                    work.cell_p.data(),
                    work};
  const std::int32_t* const wa = w.a.data();
  const std::int32_t* const wb = w.b.data();
  const std::int32_t* const la = work.a.data();
  const std::int32_t* const lb = work.b.data();
  const std::uint8_t* const moved = work.moved.data();
  double* const c = work.c.data();
  const auto ne = static_cast<std::int64_t>(w.size());
  std::vector<double> cuts;  // this thread's, for the edges across grid lines
#pragma omp for schedule(static)
  for (std::int64_t k = 0; k < ne; ++k) {
    const auto q = static_cast<std::size_t>(k);
    const auto a = static_cast<std::size_t>(wa[q]), b = static_cast<std::size_t>(wb[q]);
    if (q < kept && wa[q] == la[q] && wb[q] == lb[q] && !moved[a] && !moved[b]) continue;
    integrate_edge(x, y, a, b, f, cuts, &c[4 * q]);
  }
}

/// The edges' products onto their nodes (f_x += s dy, f_y -= s dx), on the calling team: each
/// thread takes the nodes of its range of [0, work.nodes) and goes through every edge in
/// edge order, the end a before the end b, so each node gets the serial scatter's additions
/// in its order at any thread count.
void add_to_nodes(const WettedEdges& w, const TractionWork& work, double* fx, double* fy) {
  const auto team = static_cast<std::size_t>(omp_get_num_threads());
  const auto me = static_cast<std::size_t>(omp_get_thread_num());
  const auto n0 = static_cast<std::int32_t>(work.nodes * me / team);
  const auto n1 = static_cast<std::int32_t>(work.nodes * (me + 1) / team);
  const double* const c = work.c.data();
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::int32_t a = w.a[k], b = w.b[k];
    if (a >= n0 && a < n1) {
      fx[static_cast<std::size_t>(a)] += c[4 * k];
      fy[static_cast<std::size_t>(a)] -= c[4 * k + 1];
    }
    if (b >= n0 && b < n1) {
      fx[static_cast<std::size_t>(b)] += c[4 * k + 2];
      fy[static_cast<std::size_t>(b)] -= c[4 * k + 3];
    }
  }
}

}  // namespace

void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy, TractionWork& work) {
  assert(p.size() == g.node_count());
  prepare_cells(g, p, work);
  const bool same_list = work.a == w.a && work.b == w.b;
  // Edges below `kept` may keep the last call's integrals (same field, same edge, same places).
  const std::size_t kept =
      same_field(g, p, thickness, work) ? std::min(w.size(), work.a.size()) : 0;
  const std::size_t placed = work.nodes;  // the nodes whose last places are known
  if (!same_list) work.nodes = node_count(w);
  work.x.resize(work.nodes);
  work.y.resize(work.nodes);
  work.moved.resize(work.nodes);
  work.c.resize(4 * w.size());
  work.any_moved = 0;
#pragma omp parallel if (w.size() >= kThreadEdges && !omp_in_parallel())
  {
    note_motion(x, y, std::min(placed, work.nodes), work);
    if (!same_list || kept < w.size() || work.any_moved)
      integrate_edges(w, x, y, g, thickness, kept, work);  // ends at its barrier
    add_to_nodes(w, work, fx, fy);
  }
  if (!same_list) {
    work.a = w.a;
    work.b = w.b;
  }
}

void add_grid_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                              const grid::Grid& g, std::span<const double> p, double thickness,
                              double* fx, double* fy) {
  TractionWork work;
  add_grid_pressure_forces(w, x, y, g, p, thickness, fx, fy, work);
}

}  // namespace blast::solid::loads
