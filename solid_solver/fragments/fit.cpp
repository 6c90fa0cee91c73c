// Rosin-Rammler and Swebrec fits of the passing curve (see fit.hpp).
#include "solid_solver/fragments/fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace blast::solid::fragments {
namespace {

/// Weighted straight line y = slope x + intercept.
struct Line {
  double slope = 0, intercept = 0;
  bool ok = false;
};

/// Weighted least-squares line through (x_i, y_i) with weights w_i >= 0 (centred sums).
Line fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> w) {
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += w[i];
    sx += w[i] * x[i];
    sy += w[i] * y[i];
  }
  if (!(sw > 0)) return {};
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += w[i] * (x[i] - mx) * (x[i] - mx);
    sxy += w[i] * (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) return {};
  Line l{sxy / sxx, 0, true};
  l.intercept = my - l.slope * mx;
  l.ok = std::isfinite(l.slope) && std::isfinite(l.intercept);
  return l;
}

/// The reason a curve cannot carry a law of `parameters` parameters, or ok.
FitStatus precheck(const PassingCurve& c, std::size_t parameters, std::string& why) {
  if (c.classes() == 0) {
    why = "no fragment of positive size and mass";
    return FitStatus::no_fragments;
  }
  if (c.classes() == 1) {
    why = "all fragments have the same size: the passing curve is one step, it has no slope";
    return FitStatus::one_size;
  }
  if (c.classes() < parameters) {
    why = std::to_string(c.classes()) + " size classes for " + std::to_string(parameters) +
          " parameters";
    return FitStatus::too_few_sizes;
  }
  return FitStatus::ok;
}

/// Mass-weighted RMS of model(x_i) - P_i at the plotting positions.
template <class Model>
double rms_at_plotting_positions(const PassingCurve& c, const Model& model) {
  double s = 0;
  for (std::size_t i = 0; i < c.classes(); ++i) {
    const double r = model(c.size[i]) - c.plotting_position(i);
    s += c.share[i] * r * r;
  }
  return std::sqrt(s);  // the shares sum to 1
}

// --- Swebrec in the unconstrained parameters theta = (s, t, beta) ------------------------
//   x_max = x_N (1 + e^s),  ln(x_max/x50) = e^t,  b = e^beta.

constexpr double kThetaBound = 50.0;  // |theta| <= 50 keeps every exponential finite

struct SwebrecParameters {
  double x_max, l50, b;
};

SwebrecParameters from_theta(const Eigen::Vector3d& th, double x_n) {
  return {x_n * (1 + std::exp(th[0])), std::exp(th[1]), std::exp(th[2])};
}

/// P(x) = 1/(1 + g), ln g = b (ln ln(x_max/x) - ln L50), and d ln g / d theta; computed so that
/// a huge or tiny g gives P = 0 or 1 without overflow.
double swebrec_passing(const SwebrecParameters& p, double x_n, double s, double x,
                       Eigen::Vector3d* dlng) {
  const double l = std::log(p.x_max / x);  // > 0 since x <= x_N < x_max
  const double lng = p.b * (std::log(l) - std::log(p.l50));
  if (dlng != nullptr) {
    (*dlng)[0] = p.b / l * (x_n * std::exp(s) / p.x_max);  // through x_max
    (*dlng)[1] = -p.b;                                     // through ln L50 = t
    (*dlng)[2] = lng;                                      // through b = e^beta
  }
  if (lng > 0) {
    const double e = std::exp(-lng);
    return e / (1 + e);
  }
  return 1 / (1 + std::exp(lng));
}

/// Residuals r_i = sqrt(share_i) (P(x_i) - P_i) and, if asked, their Jacobian.
double swebrec_residuals(const PassingCurve& c, const Eigen::Vector3d& th, Eigen::VectorXd& r,
                         Eigen::MatrixX3d* jac) {
  const double x_n = c.size.back();
  const SwebrecParameters p = from_theta(th, x_n);
  Eigen::Vector3d d;
  for (std::size_t i = 0; i < c.classes(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double w = std::sqrt(c.share[i]);
    const double pm = swebrec_passing(p, x_n, th[0], c.size[i], jac ? &d : nullptr);
    r[k] = w * (pm - c.plotting_position(i));
    if (jac) jac->row(k) = -w * pm * (1 - pm) * d.transpose();  // dP = -P (1-P) d ln g
  }
  return r.squaredNorm();
}

/// The start: for each x_max of a ladder, b and x50 from the line
/// ln(1/P - 1) = b ln ln(x_max/x) - b ln ln(x_max/x50); the one of least cost.
Eigen::Vector3d swebrec_start(const PassingCurve& c) {
  const std::size_t n = c.classes();
  std::vector<double> xs(n), ys(n), ws(n);
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  Eigen::Vector3d best(0, 0, 0);
  double best_cost = swebrec_residuals(c, best, r, nullptr);
  for (const double gap : {1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0}) {
    const double x_max = c.size.back() * (1 + gap);
    for (std::size_t i = 0; i < n; ++i) {
      const double p = c.plotting_position(i);
      xs[i] = std::log(std::log(x_max / c.size[i]));
      ys[i] = std::log(1 / p - 1);
      ws[i] = c.share[i] * (p * (1 - p)) * (p * (1 - p));  // (dP/dy)²: residuals as of P
    }
    const Line l = fit_line(xs, ys, ws);
    if (!l.ok || !(l.slope > 0)) continue;
    Eigen::Vector3d th(std::log(gap), -l.intercept / l.slope, std::log(l.slope));
    th = th.cwiseMax(-kThetaBound).cwiseMin(kThetaBound);
    const double cost = swebrec_residuals(c, th, r, nullptr);
    if (cost < best_cost) {
      best_cost = cost;
      best = th;
    }
  }
  return best;
}

}  // namespace

const char* status_name(FitStatus s) {
  switch (s) {
    case FitStatus::ok:
      return "ok";
    case FitStatus::no_fragments:
      return "no_fragments";
    case FitStatus::one_size:
      return "one_size";
    case FitStatus::too_few_sizes:
      return "too_few_sizes";
    case FitStatus::not_converged:
      return "not_converged";
    case FitStatus::failed:
      return "failed";
  }
  return "unknown";
}

double RosinRammler::operator()(double x) const {
  if (status != FitStatus::ok || !(x > 0)) return 0.0;
  return 1 - std::exp(-std::numbers::ln2 * std::pow(x / x50, n));  // docs/PHYSICS.md §5, Kuz-Ram
}

double Swebrec::operator()(double x) const {
  if ((status != FitStatus::ok && status != FitStatus::not_converged) || !(x > 0)) return 0.0;
  if (x >= x_max) return 1.0;
  const double u = std::log(x_max / x) / std::log(x_max / x50);
  return 1 / (1 + std::pow(u, b));  // docs/PHYSICS.md §5, Swebrec
}

RosinRammler fit_rosin_rammler(const PassingCurve& c) {
  RosinRammler f;
  f.status = precheck(c, 2, f.why);
  if (f.status != FitStatus::ok) return f;
  const std::size_t n = c.classes();
  std::vector<double> xs(n), ys(n), ws(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double p = c.plotting_position(i);  // in (0, 1): P = 0 and P = 1 never enter
    const double q = -std::log1p(-p);         // -ln(1 - P)
    xs[i] = std::log(c.size[i]);
    ys[i] = std::log(q);                                 // ln(-ln(1-P)) = n ln x + c
    ws[i] = c.share[i] * ((1 - p) * q) * ((1 - p) * q);  // (dP/dy)²
  }
  f.points = n;
  const Line l = fit_line(xs, ys, ws);
  const double x50 = std::exp((std::log(std::numbers::ln2) - l.intercept) / l.slope);
  if (!l.ok || !(l.slope > 0) || !std::isfinite(x50) || !(x50 > 0)) {
    f.status = FitStatus::failed;
    f.why = "the linearised fit gave no positive uniformity index";
    return f;
  }
  f.n = l.slope;
  f.x50 = x50;
  f.rms = rms_at_plotting_positions(c, f);
  return f;
}

Swebrec fit_swebrec(const PassingCurve& c) {
  Swebrec f;
  f.status = precheck(c, 3, f.why);
  if (f.status != FitStatus::ok) return f;
  f.points = c.classes();
  const auto m = static_cast<Eigen::Index>(c.classes());
  Eigen::VectorXd r(m), r_try(m);
  Eigen::MatrixX3d jac(m, 3);

  // Levenberg-Marquardt with Marquardt's diagonal scaling.
  Eigen::Vector3d th = swebrec_start(c);
  double cost = swebrec_residuals(c, th, r, &jac);
  double lambda = 1e-3;
  bool converged = false;
  constexpr int kMaxIterations = 500;
  for (f.iterations = 0; f.iterations < kMaxIterations && !converged; ++f.iterations) {
    const Eigen::Matrix3d a = jac.transpose() * jac;
    const Eigen::Vector3d g = jac.transpose() * r;
    bool accepted = false;
    while (!accepted && lambda < 1e16) {
      Eigen::Matrix3d damped = a;
      damped.diagonal() += lambda * a.diagonal().cwiseMax(1e-30);
      const Eigen::Vector3d step = damped.ldlt().solve(-g);
      const Eigen::Vector3d th_try = (th + step).cwiseMax(-kThetaBound).cwiseMin(kThetaBound);
      const double cost_try = swebrec_residuals(c, th_try, r_try, nullptr);
      if (std::isfinite(cost_try) && cost_try < cost) {
        converged = (th_try - th).norm() < 1e-12 * (1 + th.norm()) ||
                    cost - cost_try <= 1e-14 * cost || cost_try < 1e-32;
        th = th_try;
        cost = swebrec_residuals(c, th, r, &jac);
        lambda = std::max(lambda / 3, 1e-12);
        accepted = true;
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) converged = true;  // no step lowers the cost: a minimum to rounding
  }
  const SwebrecParameters p = from_theta(th, c.size.back());
  f.x_max = p.x_max;
  f.x50 = p.x_max * std::exp(-p.l50);  // ln(x_max/x50) = L50
  f.b = p.b;
  if (!std::isfinite(f.x_max) || !std::isfinite(f.x50) || !std::isfinite(f.b) || !(f.x50 > 0)) {
    f = Swebrec{
        FitStatus::failed, "Levenberg-Marquardt left the finite range", 0, 0, 0, 0, f.points,
        f.iterations};
    return f;
  }
  if (!converged) {
    f.status = FitStatus::not_converged;
    f.why = "no convergence in " + std::to_string(kMaxIterations) +
            " Levenberg-Marquardt iterations (x_max or b running away: the curve is not "
            "Swebrec-like)";
  }
  f.rms = rms_at_plotting_positions(c, f);
  return f;
}

}  // namespace blast::solid::fragments
