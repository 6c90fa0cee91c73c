// blast::solid::fragments — the size distribution a blasting engineer reads: the passing
// curve, P20/P50/P80 and the Rosin-Rammler and Swebrec fits, in one call (docs/FRAGMENTS.md).
#pragma once

#include "solid_solver/fragments/fit.hpp"
#include "solid_solver/fragments/passing.hpp"

#include <nlohmann/json.hpp>

#include <span>
#include <string>

namespace blast::solid::fragments {

struct Distribution {
  std::size_t fragments = 0;         ///< all fragments given, on the curve or not
  PassingCurve curve;                ///< mass-weighted passing curve
  double p20 = 0, p50 = 0, p80 = 0;  ///< m, sizes passed by 20/50/80 % of the mass
  RosinRammler rosin_rammler;        ///< Kuz-Ram form
  Swebrec swebrec;
};

/// The passing curve of `fragments`, its percentiles (percentile()) and both fits. Never NaN:
/// with no fragment every figure is 0; a fit that has no meaning says so in its status.
Distribution distribution(std::span<const Fragment> fragments);

/// One line for the log: count, mass, P20/P50/P80 and the fitted parameters with their RMS.
std::string summary(const Distribution& d);

/// The same as JSON (for run.json): sizes in m, mass in kg, each fit with status and why.
nlohmann::json to_json(const Distribution& d);

}  // namespace blast::solid::fragments
