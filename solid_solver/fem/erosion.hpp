// blast::solid::fem — erosion of the triangles that collapse under an extreme load
// (docs/STRESS.md), the FDEM practice: a triangle whose own stable step has fallen below
// solid.erosion.time_step_ratio times the initial CFL step (its altitude below that fraction
// of the smallest initial altitude), or whose area ratio J fell below the same fraction,
// stops carrying force, bounding the step and taking part in contact. Its nodes keep their
// mass and momentum (free particles where no live triangle is left); the strain energy it
// held is booked in Solid::diagnostics().eroded, so that the energy balance still closes.
// With solid.erosion.model = "off" the first such triangle stops the run with a message
// instead of letting the step collapse (a run that crawls at 1e-14 s steps never ends).
#pragma once

#include "solid_solver/fem/solid.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace blast::solid::fem {

/// Squared altitude on the longest edge of the triangle (i, j, k) of positions (x, y), and
/// twice its signed area (`two_a`): the length that bounds the triangle's stable step.
inline double altitude_squared(const double* x, const double* y, std::int32_t i, std::int32_t j,
                               std::int32_t k, double& two_a) {
  two_a = (x[j] - x[i]) * (y[k] - y[i]) - (x[k] - x[i]) * (y[j] - y[i]);
  const double lij = (x[j] - x[i]) * (x[j] - x[i]) + (y[j] - y[i]) * (y[j] - y[i]);
  const double ljk = (x[k] - x[j]) * (x[k] - x[j]) + (y[k] - y[j]) * (y[k] - y[j]);
  const double lki = (x[i] - x[k]) * (x[i] - x[k]) + (y[i] - y[k]) * (y[i] - y[k]);
  const double l2 = lij > ljk ? (lij > lki ? lij : lki) : (ljk > lki ? ljk : lki);
  return two_a * two_a / l2;
}

/// Steps between the solid's checks inside a window (elements deform): the erosion scan and
/// the stable step (solid_solver/main.cpp; bench_fdem steps the same way).
inline constexpr std::uint64_t kCheckEvery = 8;

/// What the solid does when its step collapses (solid.erosion, solid.max_substeps).
struct ErosionParams {
  /// solid.erosion.model: "time_step" erodes, "off" stops the run at the first collapse.
  bool erode = true;
  /// solid.erosion.time_step_ratio: the limit on h_e / h0_min (= dt_e / dt0) and on J. 0.1:
  /// it bounds a window's sub-steps by 10x the initial count (before contact), and none of
  /// the stress scenes at Example 2's load erodes a triangle (docs/STRESS.md).
  double time_step_ratio = 0.1;
  /// solid.max_substeps: sub-steps allowed in one coupling window. 1e5: ten times what a
  /// 1e-4 s window takes at the finest shipped step (solid.mesh.element_size 0.002 m, E x 100:
  /// about 1e4), a few seconds of a 2-core machine on the examples' meshes.
  std::int64_t max_substeps = 100000;
};

/// The triangle with the smallest own stable step among those left, at a check.
struct Weakest {
  std::size_t triangle = 0;
  double ratio = 1;       ///< its h_e / h0_min
  double area_ratio = 1;  ///< its J (current over reference area)
};

/// The boundary edges of the live triangles, a -> b with the live rock on the left (an edge
/// of a counter-clockwise triangle whose reverse no live triangle has), into `a` and `b`:
/// every face the gas can load once triangles are eroded (solid.gas_load all_faces).
void live_boundary(const Solid& s, std::vector<std::int32_t>& a, std::vector<std::int32_t>& b);

class Erosion {
 public:
  /// Records the smallest initial altitude of `s` (the reference for the ratio).
  Erosion(const Solid& s, ErosionParams p);

  /// Erodes every live triangle past the limit (erode) or throws std::runtime_error naming
  /// the first one, the time `t`, the step `step` and the keys to change (off). Returns the
  /// number eroded by this call.
  std::size_t apply(Solid& s, double t, std::uint64_t step);
  /// The live triangle with the smallest ratio at the last apply().
  const Weakest& weakest() const { return weakest_; }
  /// The triangles that remain (3 node indices each, the mesh's connectivity without the
  /// eroded ones): what the solid-volume mapping takes. Rebuilt on each call when some are
  /// eroded (splits re-point nodes); the mesh's own array when none is.
  std::span<const std::int32_t> remaining(const Solid& s);
  std::size_t count() const { return count_; }
  const ErosionParams& params() const { return p_; }
  double initial_altitude() const { return h0_; }
  /// The restart state (solid_solver/fem/state.cpp): the reference altitude, the count and
  /// the weakest triangle; load() checks the count against `s`, already loaded.
  void save(restart::Writer& w) const;
  void load(restart::Reader& r, const Solid& s);

 private:
  ErosionParams p_;
  double h0_;              ///< m, the smallest altitude of the initial mesh
  std::size_t count_ = 0;  ///< triangles eroded so far
  Weakest weakest_;
  std::vector<std::int32_t> remaining_;
  std::vector<std::uint8_t> failed_;  ///< per triangle: past the limit at the last scan

  /// What one pass over the live triangles finds: the weakest of those within the limits,
  /// and how many are past them (flagged in failed_).
  struct Scan {
    Weakest weakest;
    std::size_t failed = 0;
  };
  /// The pass of apply(), on the threads from kThreadTriangles (triangle_kernel.hpp): the
  /// same weakest (the first smallest ratio) and flags at every thread count.
  Scan scan(const Solid& s);

  std::string stop_message(const Solid& s, const Weakest& w, double t, std::uint64_t step) const;
};

}  // namespace blast::solid::fem
