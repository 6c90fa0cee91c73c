// blast::gas::GasSolver — the gas on the G-mesh: state, parameters, equation of state,
// charge and boundary, and the common tail of every step (release the charge, open
// boundary, step 8). The integrators (integrators/) decide how the fluxes are taken.
//
// One step from t to t + h, the paper's steps 1-14 (numbers in the code):
//   5-7  element density, permeability (eq. 16) and mean specific energy
//   6    H_e (eq. 30 corrected, docs/PHYSICS.md §1.1, or Gauss)
//   13   M -= h H p (eq. 26/31);  14  U -= h Ubar H p (eq. 32)
//        the charge nodes the burn front reached release their mass and Q_e m
//        the open boundary returns to ambient (escaped mass counted)
//   2-4, 8  the new porosity (solid volume from the solid, eq. 34) and the new pressure
#pragma once

#include "common/grid/grid.hpp"
#include "gas_solver/boundary.hpp"
#include "gas_solver/detonation.hpp"
#include "gas_solver/eos/eos.hpp"
#include "gas_solver/params.hpp"
#include "gas_solver/state.hpp"

#include <optional>
#include <span>
#include <stdexcept>

namespace blast::gas {

/// A failure of the gas computation (step 8 did not converge, a negative mass, a step
/// above the stability bound...). The message says what, where and what to change.
class GasError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The running balance of mass and energy (for the histories).
struct Balance {
  double initial_mass = 0.0, initial_energy = 0.0;
  double released_mass = 0.0, released_energy = 0.0;
  double escaped_mass = 0.0, escaped_energy = 0.0;
  double work = 0.0;          ///< work done by the gas on the solid (J), cumulative
  double clipped_mass = 0.0;  ///< round-off negatives set to zero by the implicit update
};

struct Diagnostics {
  double mass, energy, work, escaped_mass, released_mass, peak_pressure;
  double mass_error;    ///< (M + escaped + clipped - released - M0) / (M0 + released)
  double energy_error;  ///< (U + W + escaped - released - U0) / (U0 + released)
};

/// Counters of the current window (reset by the caller).
struct Counters {
  long substeps = 0;
  long long step8_iterations = 0;
  int step8_max_iterations = 0;
  long step8_isentropic_work = 0;  ///< node solves that took the work along the isentrope
  long newton_iterations = 0;  ///< implicit only
  long linear_iterations = 0;  ///< implicit only
  double min_step = 0.0;
  double last_bound = 0.0;     ///< explicit bound at the last step (s)
  double window_start = 0.0;   ///< t at the window's first sub-step (s; explicit)
};

class GasSolver {
 public:
  GasSolver(const grid::Grid& g, const Params& prm, const Eos& eos,
            std::span<const Charge> charges);
  /// None or one charge.
  GasSolver(const grid::Grid& g, const Params& p, const Eos& e, const std::optional<Charge>& charge)
      : GasSolver(g, p, e, charge ? std::span<const Charge>(&*charge, 1) : std::span<const Charge>{}) {}

  /// Step 1: the ambient state everywhere (p_a, T_a) for the solid volume Vs0 at time t0.
  void initialise(std::span<const double> Vs0, double t0);
  /// Steps 2 and 12: the solid volume at zero pressure per node, for the following steps.
  /// Values above the node volume (fragments overlapping in penalty contact) are clamped to
  /// it; throws GasError if a value is negative, non-finite or more than 1.5 times the node
  /// volume (interpenetration, not contact).
  void set_solid_volume(std::span<const double> Vs0);
  /// Largest (solid volume / node volume - 1) clamped so far (0: none).
  double max_overlap() const { return max_overlap_; }
  /// The tail of every step, after the fluxes of [t, t_new] were applied to M and U:
  /// release the charge up to t_new, open boundary, step 8. Throws GasError on failure.
  void finish_step(double t_new);

  Diagnostics diagnostics() const;
  double ambient_density() const { return rho_a_; }
  /// The once-per-run warning of step 8's isentropic work was printed (the restart state of
  /// gas_solver/checkpoint.hpp keeps it, with max_overlap()).
  bool warned_isentropic_work() const { return warned_isentropic_work_; }
  void restore_log_state(double max_overlap, bool warned_isentropic_work) {
    max_overlap_ = max_overlap;
    warned_isentropic_work_ = warned_isentropic_work;
  }

  grid::Grid grid;
  Params prm;
  Eos eos;
  State s;
  Detonation detonation;
  OpenBoundary open;
  Balance balance;
  Counters counters;
  double t = 0.0;

 private:
  double rho_a_ = 0.0;
  double max_overlap_ = 0.0;
  bool warned_isentropic_work_ = false;
};

}  // namespace blast::gas
