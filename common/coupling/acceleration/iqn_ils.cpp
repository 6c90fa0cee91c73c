// IQN-ILS (accelerator.hpp): the inverse Jacobian of the residual from least squares over the
// differences of past iterations; converges in at most n + 1 iterations on an affine fixed
// point of dimension n.
#include "common/coupling/acceleration/models.hpp"

#include <cassert>
#include <cmath>

namespace blast::coupling::acceleration {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) s += a[j] * b[j];
  return s;
}

}  // namespace

IqnIls::IqnIls(double omega, std::size_t reuse_windows, double qr_filter)
    : omega_(omega), reuse_windows_(reuse_windows), qr_filter_(qr_filter) {}

void IqnIls::begin_window() {
  have_previous_ = false;
  window_.clear();
}

void IqnIls::end_window() {
  if (reuse_windows_ == 0 || window_.empty()) return;
  older_.push_front(std::move(window_));
  window_.clear();
  while (older_.size() > reuse_windows_) older_.pop_back();
}

std::vector<const IqnIls::Column*> IqnIls::columns() const {
  std::vector<const Column*> cols;
  for (const Column& c : window_) cols.push_back(&c);
  for (const auto& w : older_)
    for (const Column& c : w) cols.push_back(&c);
  return cols;
}

void IqnIls::factor(const std::vector<const Column*>& cols) {
  q_.clear();
  r_.clear();
  kept_.clear();
  for (const Column* c : cols) {
    std::vector<double> v = c->v;
    const double norm0 = std::sqrt(dot(v, v));
    std::vector<double> rk;
    for (const auto& q : q_) {  // modified Gram-Schmidt
      const double p = dot(q, v);
      for (std::size_t j = 0; j < v.size(); ++j) v[j] -= p * q[j];
      rk.push_back(p);
    }
    const double norm = std::sqrt(dot(v, v));
    if (!(norm > qr_filter_ * norm0)) continue;  // QR1 filter: (nearly) dependent on newer ones
    for (double& x : v) x /= norm;
    rk.push_back(norm);
    q_.push_back(std::move(v));
    r_.push_back(std::move(rk));
    kept_.push_back(c);
  }
}

std::vector<double> IqnIls::coefficients(const std::vector<double>& res) const {
  const std::size_t m = q_.size();
  std::vector<double> b(m), alpha(m);
  for (std::size_t k = 0; k < m; ++k) b[k] = -dot(q_[k], res);
  for (std::size_t k = m; k-- > 0;) {  // back substitution, R alpha = b
    double s = b[k];
    for (std::size_t j = k + 1; j < m; ++j) s -= r_[j][k] * alpha[j];
    alpha[k] = s / r_[k][k];
  }
  return alpha;
}

void IqnIls::next(std::span<const double> in, std::span<const double> out,
                  std::span<double> result) {
  const std::size_t n = in.size();
  res_.resize(n);
  for (std::size_t j = 0; j < n; ++j) res_[j] = out[j] - in[j];
  if (have_previous_) {
    Column c{std::vector<double>(n), std::vector<double>(n)};
    for (std::size_t j = 0; j < n; ++j) {
      c.v[j] = res_[j] - res_prev_[j];
      c.w[j] = out[j] - out_prev_[j];
    }
    window_.push_front(std::move(c));
  }
  res_prev_ = res_;
  out_prev_.assign(out.begin(), out.end());
  have_previous_ = true;
  factor(columns());
  used_ = kept_.size();
  if (kept_.empty()) {
    last_omega_ = omega_;
    for (std::size_t j = 0; j < n; ++j) result[j] = in[j] + omega_ * res_[j];
    return;
  }
  last_omega_ = 0.0;
  const std::vector<double> alpha = coefficients(res_);
  for (std::size_t j = 0; j < n; ++j) {
    double s = out_prev_[j];
    for (std::size_t k = 0; k < kept_.size(); ++k) s += kept_[k]->w[j] * alpha[k];
    result[j] = s;
  }
}

}  // namespace blast::coupling::acceleration
