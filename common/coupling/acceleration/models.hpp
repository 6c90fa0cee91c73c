// blast::coupling::acceleration — the three accelerators of accelerator.hpp, one file each
// (constant.cpp, aitken.cpp, iqn_ils.cpp), made by make_accelerator (accelerator.cpp).
#pragma once

#include "common/coupling/acceleration/accelerator.hpp"

#include <cstddef>
#include <deque>
#include <vector>

namespace blast::coupling::acceleration {

class ConstantRelaxation final : public Accelerator {
 public:
  explicit ConstantRelaxation(double omega);
  void begin_window() override {}
  void next(std::span<const double> in, std::span<const double> out,
            std::span<double> result) override;
  double last_omega() const override { return omega_; }

 private:
  double omega_;
};

class AitkenRelaxation final : public Accelerator {
 public:
  explicit AitkenRelaxation(double omega);
  void begin_window() override;
  void next(std::span<const double> in, std::span<const double> out,
            std::span<double> result) override;
  double last_omega() const override { return omega_; }

 private:
  double omega0_, omega_;
  bool first_ = true;
  std::vector<double> r_, r_prev_;  // this and the last iteration's residual
};

/// Interface quasi-Newton with an inverse Jacobian from least squares (IQN-ILS).
class IqnIls final : public Accelerator {
 public:
  IqnIls(double omega, std::size_t reuse_windows, double qr_filter);
  void begin_window() override;
  void next(std::span<const double> in, std::span<const double> out,
            std::span<double> result) override;
  void end_window() override;
  double last_omega() const override { return last_omega_; }
  /// Columns the last next() used after the filter (for tests and the report).
  std::size_t columns_used() const { return used_; }

 private:
  /// Differences of residuals (v) and of outputs (w) between two successive iterations.
  struct Column {
    std::vector<double> v, w;
  };
  std::vector<const Column*> columns() const;  ///< this window's, then older ones, newest first
  /// Orthonormalises the columns newest first, dropping nearly dependent ones; fills q_, r_
  /// and kept_.
  void factor(const std::vector<const Column*>& cols);
  /// alpha = -R^{-1} Q^T res over the kept columns.
  std::vector<double> coefficients(const std::vector<double>& res) const;

  double omega_;
  std::size_t reuse_windows_;
  double qr_filter_;
  double last_omega_ = 0.0;
  std::size_t used_ = 0;
  bool have_previous_ = false;
  std::vector<double> res_prev_, out_prev_, res_;
  std::deque<Column> window_;             ///< this window's columns, newest first
  std::deque<std::deque<Column>> older_;  ///< converged windows' columns, newest first
  std::vector<std::vector<double>> q_;    ///< orthonormal basis of the kept columns
  std::vector<std::vector<double>> r_;    ///< R, r_[k][j] for j <= k (column k)
  std::vector<const Column*> kept_;
};

}  // namespace blast::coupling::acceleration
