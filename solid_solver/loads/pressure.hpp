// blast::solid::loads — gas pressure on the wetted edges (docs/DESIGN.md §4): the follower traction
// -p n on the current configuration, as consistent nodal forces. Which edges are wetted is the
// scene's choice (solid.gas_load): in a coupled run by default every boundary edge, crack
// faces included, with p the bilinear G-grid pressure (eq. 28) integrated exactly
// (grid_traction.hpp); else the solid.wetted sides and the crack faces joined to them. A
// prescribed pressure (solid-only scenes) is integrated by 2-point Gauss per edge.
#pragma once

#include "common/grid/grid.hpp"
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace blast::solid::loads {

/// Wetted edges, structure of arrays: a -> b with the solid on the left.
struct WettedEdges {
  std::vector<std::int32_t> a, b;
  std::size_t size() const { return a.size(); }
};

/// The restart state of wetted edges (solid_solver/loads/state.cpp): records `name`.a and `name`.b;
/// load_edges checks the nodes against [0, `nodes`).
void save(restart::Writer& w, std::string_view name, const WettedEdges& e);
WettedEdges load_edges(restart::Reader& r, std::string_view name, std::size_t nodes);

/// The boundary edges on the sides marked in `wet` (indexed by mesh::Side).
WettedEdges wetted_edges(const mesh::BoundaryEdges& edges,
                         const std::array<bool, mesh::kSides>& wet);

/// The mouths that close the gas boundary across the cracks: where a chain of wetted
/// boundary edges (a -> b, solid on the left) ends at a node on a crack face whose next
/// boundary edge is dry (a dry crack face at the hole wall; the dry outer boundary where a
/// wetted crack runs through), the segment from that end to the next crack node along the
/// boundary loop where a wetted chain starts. Where the scene's wetted edges enclose the gas
/// (a hole wall), the gas is then bounded by a closed polygon (wetted edges + mouths), so a
/// uniform pressure on it has no resultant and no moment, as before any crack opened
/// (docs/FDEM.md, "Gas boundary"); without the mouths an opening crack leaves the chain open
/// by its gap, and the pressure pushes the free block by p th × gap. Ends of the scene's own
/// (e.g. the corners of a wetted side) are not crack nodes and get no mouth.
/// `a`, `b`: every boundary edge (at most one leaving each node, as after node splitting);
/// `wet`, `crack`: one flag per boundary edge (wetted; a crack face); `nodes` the node count.
WettedEdges gas_boundary_mouths(std::span<const std::int32_t> a, std::span<const std::int32_t> b,
                                std::span<const std::uint8_t> wet,
                                std::span<const std::uint8_t> crack, std::size_t nodes);

/// Adds f_a = ∫ N_a (-p n) t ds for every wetted edge, by 2-point Gauss on the current edge:
/// with n ds = (dy, -dx) dξ/2, f_a = -t/2 Σ_g N_a(ξ_g) p(x_g) (dy, -dx).
template <class Pressure>
void add_pressure_forces(const WettedEdges& w, const double* x, const double* y,
                         const Pressure& pressure, double thickness, double* fx, double* fy) {
  constexpr double g = 0.57735026918962576;                     // 1/sqrt(3)
  constexpr double n_lo = 0.5 * (1 + g), n_hi = 0.5 * (1 - g);  // N_a at the two points
  for (std::size_t k = 0; k < w.size(); ++k) {
    const auto a = static_cast<std::size_t>(w.a[k]), b = static_cast<std::size_t>(w.b[k]);
    const double dx = x[b] - x[a], dy = y[b] - y[a];
    const double p1 = pressure(n_lo * x[a] + n_hi * x[b], n_lo * y[a] + n_hi * y[b]);
    const double p2 = pressure(n_hi * x[a] + n_lo * x[b], n_hi * y[a] + n_lo * y[b]);
    const double sa = -0.5 * thickness * (n_lo * p1 + n_hi * p2);
    const double sb = -0.5 * thickness * (n_hi * p1 + n_lo * p2);
    fx[a] += sa * dy;
    fy[a] -= sa * dx;
    fx[b] += sb * dy;
    fy[b] -= sb * dx;
  }
}

/// A load on wetted edges whose list may grow during a run (crack faces, fracture).
class EdgeLoad : public fem::ExternalLoad {
 public:
  explicit EdgeLoad(WettedEdges edges) : edges_(std::move(edges)) {}
  const WettedEdges& edges() const { return edges_; }
  /// Replaces the wetted edges (after node splitting).
  void set_edges(WettedEdges edges) { edges_ = std::move(edges); }
  /// The restart state: the edges (which follow the splits and the erosion).
  void save(restart::Writer& w) const { loads::save(w, "load.edges", edges_); }
  void load(restart::Reader& r, std::size_t nodes) { edges_ = load_edges(r, "load.edges", nodes); }

 protected:
  WettedEdges edges_;
};

/// The gauge pressure of the G-grid nodes on the wetted edges, integrated exactly along each
/// edge (add_grid_pressure_forces, grid_traction.hpp). `nodal(t, p)` fills the
/// G-node pressures at time t (from the gas, linear in time inside the window); the edges
/// carry p - `ambient` (solid.ambient_pressure: the surroundings act on the whole boundary
/// and are in equilibrium), and 0 outside the G-grid (ambient there). So a gas at ambient
/// pressure loads nothing.
/// Refuses (std::runtime_error naming the field, the G-node (i, j), the value and the writer)
/// a pressure field `p` read from the other participant with a non-finite value or an
/// absolute pressure below -1e-9 max(`ambient`, 1 Pa) (round-off of a vacuum).
void check_gas_pressure(const grid::Grid& g, std::span<const double> p, double ambient, double t);

/// The workspace of add_grid_pressure_forces (grid_traction.hpp), kept between calls: no
/// allocation per step, and an edge's integrals kept from the last call when all they depend
/// on is what that call had.
struct TractionWork {
  std::vector<std::uint8_t> loaded;  ///< per G-cell: one of its four nodes carries p != 0
  std::vector<double> cell_p;        ///< per G-cell: p at (i, j), (i+1, j), (i, j+1), (i+1, j+1)
  std::vector<std::uint8_t> moved;   ///< per node: at another place than at the last call
  std::uint8_t any_moved = 0;        ///< one node moved
  // The last call's inputs and products.
  std::vector<double> p;  ///< the nodal pressures
  grid::Grid grid;
  double thickness = 0;
  std::vector<std::int32_t> a, b;  ///< the edges
  std::size_t nodes = 0;           ///< the largest node of a, b + 1
  std::vector<double> x, y;        ///< the positions of nodes [0, nodes)
  std::vector<double> c;           ///< per edge: s_a dy, s_a dx, s_b dy, s_b dx
};

class GridPressureLoad : public EdgeLoad {
 public:
  using Nodal = std::function<void(double t, std::span<double> p)>;
  GridPressureLoad(WettedEdges edges, const grid::Grid& g, Nodal nodal, double ambient = 0.0)
      : EdgeLoad(std::move(edges)),
        grid_(g),
        nodal_(std::move(nodal)),
        ambient_(ambient),
        p_(g.node_count(), 0.0) {}
  void add(const fem::Solid& s, double t, std::span<double> fx, std::span<double> fy) override;
  /// The gauge pressures of the last add (Pa, per G-node).
  std::span<const double> last_pressure() const { return p_; }
  double ambient() const { return ambient_; }

 private:
  grid::Grid grid_;
  Nodal nodal_;
  double ambient_;
  std::vector<double> p_;
  TractionWork work_;
};

/// A prescribed uniform pressure p(t) on the wetted edges (solid-only scenes). It is an
/// overpressure already: solid.ambient_pressure is not subtracted from it.
class UniformPressureLoad : public EdgeLoad {
 public:
  UniformPressureLoad(WettedEdges edges, std::function<double(double)> p)
      : EdgeLoad(std::move(edges)), p_(std::move(p)) {}
  void add(const fem::Solid& s, double t, std::span<double> fx, std::span<double> fy) override;

 private:
  std::function<double(double)> p_;
};

/// The solid-only pressure history: rises linearly to `peak` over `rise`, then decays as
/// exp(-(t - rise)/decay) (decay 0: stays at peak).
struct PressurePulse {
  double peak = 0, rise = 0, decay = 0;
  double operator()(double t) const {
    if (t <= 0) return rise > 0 ? 0.0 : peak;
    if (t < rise) return peak * t / rise;
    return decay > 0 ? peak * std::exp(-(t - rise) / decay) : peak;
  }
};

}  // namespace blast::solid::loads
