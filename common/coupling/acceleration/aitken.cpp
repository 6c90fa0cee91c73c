// Aitken's dynamic relaxation (accelerator.hpp): the relaxation factor of each iteration
// from the last two residuals, omega_i = -omega_{i-1} r_{i-1}.(r_i - r_{i-1}) / |r_i - r_{i-1}|^2,
// which is the secant step of the fixed point along the residual; omega_0 = omega.
#include "common/coupling/acceleration/models.hpp"

namespace blast::coupling::acceleration {

AitkenRelaxation::AitkenRelaxation(double omega) : omega0_(omega), omega_(omega) {}

void AitkenRelaxation::begin_window() {
  first_ = true;
}

void AitkenRelaxation::next(std::span<const double> in, std::span<const double> out,
                            std::span<double> result) {
  r_.resize(in.size());
  for (std::size_t j = 0; j < in.size(); ++j) r_[j] = out[j] - in[j];
  if (first_) {
    omega_ = omega0_;
  } else {
    double num = 0.0, den = 0.0;
    for (std::size_t j = 0; j < r_.size(); ++j) {
      const double dr = r_[j] - r_prev_[j];
      num += r_prev_[j] * dr;
      den += dr * dr;
    }
    if (den > 0.0) omega_ = -omega_ * num / den;  // den 0: the residual did not change
  }
  first_ = false;
  for (std::size_t j = 0; j < in.size(); ++j) result[j] = in[j] + omega_ * r_[j];
  r_prev_.swap(r_);
}

}  // namespace blast::coupling::acceleration
