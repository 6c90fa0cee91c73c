// Constant under-relaxation: x~_{i+1} = x~_i + omega (H(x~_i) - x~_i) (accelerator.hpp).
#include "common/coupling/acceleration/models.hpp"

namespace blast::coupling::acceleration {

ConstantRelaxation::ConstantRelaxation(double omega) : omega_(omega) {}

void ConstantRelaxation::next(std::span<const double> in, std::span<const double> out,
                              std::span<double> result) {
  for (std::size_t j = 0; j < in.size(); ++j) result[j] = in[j] + omega_ * (out[j] - in[j]);
}

}  // namespace blast::coupling::acceleration
