// blast::solid::fragments — fits of the passing curve by the two laws blasting engineers
// quote (docs/PHYSICS.md §5): Rosin-Rammler in the Kuz-Ram form and Swebrec. We fit the simulated
// curve; we do not predict it from the blast design (docs/FRAGMENTS.md).
#pragma once

#include "solid_solver/fragments/passing.hpp"

#include <string>

namespace blast::solid::fragments {

/// Whether a fit has a meaning. Anything but `ok` leaves the parameters at 0 (never NaN)
/// and says why in `why`, except `not_converged`, which keeps the best finite parameters.
enum class FitStatus {
  ok,
  no_fragments,   ///< nothing on the curve
  one_size,       ///< every fragment of the same size: a single step, no slope to fit
  too_few_sizes,  ///< fewer size classes than the law has parameters
  not_converged,  ///< the iteration stopped before converging; parameters are the best seen
  failed,         ///< the fitted values were not usable (non-positive slope, non-finite)
};
const char* status_name(FitStatus s);

/// Kuz-Ram's Rosin-Rammler law (Cunningham): P(x) = 1 - exp(-ln2 (x/x50)^n).
struct RosinRammler {
  FitStatus status = FitStatus::no_fragments;
  std::string why;  ///< empty when ok
  double x50 = 0;   ///< m, median size
  double n = 0;     ///< uniformity index
  double rms = 0;   ///< mass-weighted RMS of (P_fit - P) at the plotting positions
  std::size_t points = 0;
  double operator()(double x) const;  ///< P(x); 0 unless status is ok
};

/// Ouchterlony's Swebrec law: P(x) = 1 / (1 + [ln(x_max/x) / ln(x_max/x50)]^b), x < x_max,
/// and 1 from x_max on.
struct Swebrec {
  FitStatus status = FitStatus::no_fragments;
  std::string why;   ///< empty when ok
  double x50 = 0;    ///< m, median size
  double x_max = 0;  ///< m, the largest size, > the largest fragment
  double b = 0;      ///< curve-undulation exponent
  double rms = 0;    ///< mass-weighted RMS of (P_fit - P) at the plotting positions
  std::size_t points = 0;
  int iterations = 0;                 ///< Levenberg-Marquardt iterations
  double operator()(double x) const;  ///< P(x); 0 unless status is ok or not_converged
};

/// Rosin-Rammler by weighted linear least squares on ln(-ln(1-P)) = n ln x + c, with
/// x50 = exp((ln ln2 - c) / n). One point per size class at its plotting position
/// P = (P_{i-1}+P_i)/2, which is in (0, 1) (so neither P = 0 nor P = 1 enters), weighted by
/// its mass share times [(1-P) ln(1/(1-P))]², the squared derivative dP/dy, so that the
/// linearised residuals weigh like residuals of P and the stretched tails do not dominate.
/// Needs 2 size classes.
RosinRammler fit_rosin_rammler(const PassingCurve& curve);

/// Swebrec by mass-weighted nonlinear least squares in P at the plotting positions,
/// Levenberg-Marquardt over (ln(x_max/x_N - 1), ln ln(x_max/x50), ln b) — x_N the largest
/// class, so x_max > x_N, x50 < x_max and b > 0 hold by construction — started from the best
/// of linearised fits ln(1/P - 1) = b ln ln(x_max/x) - b ln ln(x_max/x50) over a ladder of
/// x_max. Needs 3 size classes.
Swebrec fit_swebrec(const PassingCurve& curve);

}  // namespace blast::solid::fragments
