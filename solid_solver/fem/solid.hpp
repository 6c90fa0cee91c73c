// blast::solid::fem — the deformable rock: total-Lagrangian triangles with lumped mass,
// advanced by central differences (DESIGN.md §6).
//
// State as structure of arrays, one contiguous array per component, sized from the mesh
// (node splitting will grow them). The integrator is the central-difference scheme in its
// kick–drift–kick form, which gives velocities at whole steps for the energies:
//   v^{n+1/2} = v^n + dt/2 a^n;  x^{n+1} = x^n + dt v^{n+1/2};  a^{n+1} = M⁻¹ f(x^{n+1});
//   v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}
// with the optional mass-proportional damping force -alpha M v taken at the step's end
// velocity (implicitly, so it never destabilises).
#pragma once

#include "solid_solver/fem/triangle_kernel.hpp"
#include "solid_solver/fracture/cracks.hpp"
#include "solid_solver/material/law.hpp"
#include "solid_solver/mesh/mesh.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::fem {

class Solid;

/// Forces applied from outside (pressure on wetted edges, ...), evaluated at time t on the
/// current configuration and added to (fx, fy).
class ExternalLoad {
 public:
  virtual ~ExternalLoad() = default;
  virtual void add(const Solid& s, double t, std::span<double> fx, std::span<double> fy) = 0;
};

/// What the solver reports per window (histories.csv).
struct Diagnostics {
  double kinetic = 0;  ///< J, (1/2) v M v at the whole step
  /// J, (1/2) v^{n-1/2} M v^{n+1/2} = (1/2) Σ m (v² - (dt/2)² a²): the kinetic part of the
  /// energy that central differences conserve exactly for a linear system (Hughes 1987,
  /// §9.1); the whole-step one fluctuates by O((w dt)²) in the highest modes.
  double kinetic_midstep = 0;
  double strain = 0;         ///< J (from the last force evaluation with energy)
  double external_work = 0;  ///< J, accumulated since the start
  double damping_work = 0;   ///< J dissipated by the damping, accumulated
  double dissipated = 0;     ///< J dissipated by fracture (crack band), accumulated
  double momentum_x = 0;     ///< kg m/s
  double momentum_y = 0;
};

class Solid {
 public:
  Solid(mesh::Mesh mesh, material::Law law, double density, double thickness);

  const mesh::Mesh& mesh() const { return mesh_; }
  const material::Lame& lame() const { return lame_; }
  const material::Law& law() const { return law_; }
  double density() const { return density_; }
  double thickness() const { return thickness_; }
  std::size_t nodes() const { return x.size(); }
  std::size_t triangles() const { return mesh_.triangles(); }
  ElementData elements() const;

  // --- set-up ------------------------------------------------------------------------------
  /// Constrains the x and/or y displacement of `node` (fixed, roller); its velocity there is 0.
  void constrain(std::size_t node, bool cx, bool cy);
  void set_load(ExternalLoad* load) { load_ = load; }  ///< not owned; nullptr: none
  /// Turns the Rankine crack band on (`c` sized to triangles(), not owned; nullptr: off).
  /// Without it the forces are the elastic kernel's and no crack is ever checked.
  void set_fracture(fracture::Cracks* c);
  fracture::Cracks* cracks() { return cracks_; }
  const fracture::Cracks* cracks() const { return cracks_; }
  /// Reference volume A₀ t of triangle e (m³).
  double volume(std::size_t e) const { return vol_[e]; }
  /// Node splitting: appends a copy of `node` (same reference and current position,
  /// velocity and constraints), re-points the listed triangles (which use `node`) to it and
  /// moves their lumped share rho V₀ / 3 of the mass; mass and momentum are conserved.
  /// Forces of both nodes are stale until the next compute_forces. Returns the new index.
  std::int32_t split_node(std::int32_t node, std::span<const std::int32_t> triangles);
  double damping = 0.0;  ///< mass-proportional damping alpha (1/s)

  // --- stepping ----------------------------------------------------------------------------
  /// Smallest element altitude over the P-wave speed, in the current configuration
  /// (PHYSICS.md §3: dt <= h_min / c_p); multiply by a safety factor < 1.
  double critical_time_step() const;
  /// Evaluates internal and external forces at the current positions and time t (call once
  /// before the first step). With `energy` it also updates diagnostics().strain.
  void compute_forces(double t, bool energy);
  /// One central-difference step of size dt, the external load taken at t_new = t + dt.
  void step(double dt, double t_new, bool energy);

  // --- results -----------------------------------------------------------------------------
  /// Kinetic energy and momentum at the current velocities; strain and works as accumulated.
  Diagnostics diagnostics() const;
  /// Cauchy stress sigma = P Fᵀ / J per triangle (xx, yy, xy), 3 per triangle into `out`.
  void cauchy_stress(std::span<double> out) const;
  /// Largest |value| of positions and velocities is finite (no NaN or inf anywhere).
  bool finite() const;

  // --- state (structure of arrays) ---------------------------------------------------------
  std::vector<double> x, y;      ///< current positions (m)
  std::vector<double> vx, vy;    ///< velocities (m/s)
  std::vector<double> fx, fy;    ///< total nodal force at the current state (N)
  std::vector<double> fex, fey;  ///< its external part (N)
  std::vector<double> mass;      ///< lumped mass (kg): rho V₀ / 3 from each triangle
  std::vector<double> imx, imy;  ///< inverse mass, 0 on a constrained component

 private:
  mesh::Mesh mesh_;
  material::Law law_;
  double density_;
  double thickness_;
  material::Lame lame_;
  double c_p_;
  std::vector<double> b0_, b1_, b2_, c0_, c1_, c2_, vol_;
  ExternalLoad* load_ = nullptr;
  fracture::Cracks* cracks_ = nullptr;
  double strain_ = 0, external_work_ = 0, damping_work_ = 0;
  double last_dt_ = 0;
};

}  // namespace blast::solid::fem
