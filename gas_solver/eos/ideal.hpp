// blast::gas::IdealEos — P = R rho T, T = U/(c_v M). For verification and for the ambient
// gas; the Cook law (eq. 33) tends to it as rho -> 0.
#pragma once

#include "gas_solver/eos/cook.hpp"

namespace blast::gas {

class IdealEos {
 public:
  IdealEos(double gas_constant, double cv) : R_(gas_constant), cv_(cv) {}
  double pressure(Density_kg_m3 rho, double T) const { return R_ * rho.value * T; }
  EosPoint evaluate(Density_kg_m3 rho, double T) const {
    return {R_ * rho.value * T, R_ * T, R_ * rho.value};
  }
  double temperature(double U, double M) const { return U / (cv_ * M); }
  double dT_dU(double M) const { return 1.0 / (cv_ * M); }
  double internal_energy(double T, double M) const { return cv_ * T * M; }
  double gas_constant() const { return R_; }
  double cv() const { return cv_; }

 private:
  double R_;
  double cv_;
};

}  // namespace blast::gas
