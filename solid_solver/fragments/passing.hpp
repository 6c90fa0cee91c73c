// blast::solid::fragments — the mass-weighted passing curve P(x) and its percentiles
// P20/P50/P80 (docs/PHYSICS.md §5, docs/FRAGMENTS.md).
#pragma once

#include "solid_solver/fragments/measure.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace blast::solid::fragments {

/// The passing curve as sieve classes: distinct sizes ascending and the fraction of the mass
/// in fragments of size <= each. Sizes that agree to a relative 1e-9 form one class (equal
/// pieces measured by sums in different orders differ in the last bits), whose size is the
/// largest of them. Fragments with size <= 0 or mass <= 0 are left out and counted.
struct PassingCurve {
  std::vector<double> size;     ///< m, class sizes, strictly increasing
  std::vector<double> passing;  ///< P(size[i]) in (0, 1], non-decreasing, last = 1
  std::vector<double> share;    ///< mass fraction of class i: passing[i] - passing[i-1]
  double total_mass = 0;        ///< kg, of the fragments on the curve
  std::size_t fragments = 0;    ///< fragments on the curve
  std::size_t left_out = 0;     ///< fragments with size <= 0 or mass <= 0

  std::size_t classes() const { return size.size(); }
  /// P(x): 0 below the smallest class, 1 from the largest, linear in ln x in between (the
  /// same interpolation as percentile()).
  double operator()(double x) const;
  /// Where the mass of class i is centred on the curve: (passing[i-1] + passing[i]) / 2
  /// (Hazen's plotting position). The fits use these, so the largest class (P = 1) counts.
  double plotting_position(std::size_t i) const;
};

/// The mass-weighted passing curve of `fragments` (any order). O(N log N) for the sort.
PassingCurve passing_curve(std::span<const Fragment> fragments);

/// The size x_q passed by a fraction q of the mass: the inverse of the curve interpolated
/// linearly in ln x between consecutive classes, (x_{i-1}, P_{i-1}) to (x_i, P_i). For
/// q <= P(smallest class) it is the smallest size (the step there is not resolved below),
/// q is clamped to [0, 1]. An empty curve gives 0.
double percentile(const PassingCurve& curve, double q);

}  // namespace blast::solid::fragments
