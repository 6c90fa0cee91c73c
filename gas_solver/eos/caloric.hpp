// blast::gas::ConstantCvGas — the caloric part shared by the Cook and the ideal-gas laws:
// a gas constant R and a constant specific heat c_v, with T = U/(c_v M) (paper, step-8
// item 2). The thermal law (pressure) is the deriving class's own.
#pragma once

namespace blast::gas {

class ConstantCvGas {
 public:
  ConstantCvGas(double gas_constant, double cv) : R_(gas_constant), cv_(cv) {}

  /// T = U/(c_v M), for a double or lanes (gas_solver/lanes.hpp).
  template <class L>
  [[gnu::always_inline]] L temperature(L U, L M) const {
    return U / (cv_ * M);
  }
  /// dT/dU = 1/(c_v M).
  template <class L>
  [[gnu::always_inline]] L dT_dU(L M) const {
    return 1.0 / (cv_ * M);
  }
  double internal_energy(double T, double M) const { return cv_ * T * M; }
  double gas_constant() const { return R_; }
  double cv() const { return cv_; }

 protected:
  double R_;   ///< J/(kg K)
  double cv_;  ///< J/(kg K)
};

}  // namespace blast::gas
