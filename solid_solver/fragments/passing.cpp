// The mass-weighted passing curve and its percentiles (see passing.hpp).
#include "solid_solver/fragments/passing.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::solid::fragments {
namespace {

constexpr double kSameSize = 1e-9;  // relative tolerance within which sizes form one class

/// ln-linear interpolation between (x0, p0) and (x1, p1) at the passing fraction q.
double log_interpolate_size(double x0, double p0, double x1, double p1, double q) {
  if (p1 <= p0) return x1;
  const double s = (q - p0) / (p1 - p0);
  return std::exp(std::log(x0) + s * (std::log(x1) - std::log(x0)));
}

}  // namespace

PassingCurve passing_curve(std::span<const Fragment> fragments) {
  struct Piece {
    double size, mass;
  };
  std::vector<Piece> pieces;
  pieces.reserve(fragments.size());
  PassingCurve c;
  for (const Fragment& f : fragments) {
    if (f.size > 0 && f.mass > 0 && std::isfinite(f.size) && std::isfinite(f.mass)) {
      pieces.push_back({f.size, f.mass});
      c.total_mass += f.mass;
    } else {
      ++c.left_out;
    }
  }
  c.fragments = pieces.size();
  if (pieces.empty()) return c;
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    return a.size < b.size || (a.size == b.size && a.mass < b.mass);
  });

  // Classes of equal size; the passing fraction is the cumulative mass over the total.
  double cumulative = 0, class_start = -1;
  for (const Piece& p : pieces) {
    cumulative += p.mass;
    if (class_start < 0 || p.size > class_start * (1 + kSameSize)) {
      class_start = p.size;
      c.size.push_back(p.size);
      c.passing.push_back(0);
    }
    c.size.back() = p.size;
    c.passing.back() = cumulative / c.total_mass;  // P(x) = M(size <= x) / M
  }
  c.passing.back() = 1.0;  // exactly, whatever the rounding of the sum
  c.share.resize(c.classes());
  for (std::size_t i = 0; i < c.classes(); ++i)
    c.share[i] = c.passing[i] - (i > 0 ? c.passing[i - 1] : 0.0);
  return c;
}

double PassingCurve::operator()(double x) const {
  if (size.empty() || x < size.front()) return 0.0;
  if (x >= size.back()) return 1.0;
  const auto it = std::upper_bound(size.begin(), size.end(), x);  // size[i-1] <= x < size[i]
  const std::size_t i = static_cast<std::size_t>(it - size.begin());
  const double s = std::log(x / size[i - 1]) / std::log(size[i] / size[i - 1]);
  return passing[i - 1] + s * (passing[i] - passing[i - 1]);
}

double PassingCurve::plotting_position(std::size_t i) const {
  assert(i < classes());
  return 0.5 * ((i > 0 ? passing[i - 1] : 0.0) + passing[i]);
}

double percentile(const PassingCurve& c, double q) {
  if (c.size.empty()) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  if (q <= c.passing.front()) return c.size.front();
  // The first class with P >= q; the quantile lies between it and the one before.
  const auto it = std::lower_bound(c.passing.begin(), c.passing.end(), q);
  const std::size_t i = std::min(static_cast<std::size_t>(it - c.passing.begin()), c.classes() - 1);
  if (c.passing[i] <= q) return c.size[i];  // on a class exactly (q = 1 included)
  return log_interpolate_size(c.size[i - 1], c.passing[i - 1], c.size[i], c.passing[i], q);
}

}  // namespace blast::solid::fragments
