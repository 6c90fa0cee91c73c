// Test helper: nodal forces whose sum must vanish (a uniform pressure on closed contours).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace blast::solid::testing {

/// Expects |Σ f| below 1e-14 Σ |f| in both directions.
inline void expect_no_net_force(const std::vector<double>& fx, const std::vector<double>& fy) {
  double sx = 0, sy = 0, mag = 0;
  for (std::size_t n = 0; n < fx.size(); ++n) {
    sx += fx[n];
    sy += fy[n];
    mag += std::hypot(fx[n], fy[n]);
  }
  EXPECT_GT(mag, 0.0) << "no force at all";
  EXPECT_LT(std::abs(sx), 1e-14 * mag) << "sum of |f| " << mag;
  EXPECT_LT(std::abs(sy), 1e-14 * mag) << "sum of |f| " << mag;
}

}  // namespace blast::solid::testing
