#include "solid_solver/fem/erosion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace blast::solid::fem {

namespace {

/// Twice the reference area of triangle e, from its shape-function gradients.
double reference_two_a(const ElementData& el, std::size_t e) {
  return 1.0 / (el.b0[e] * el.c1[e] - el.b1[e] * el.c0[e]);
}

/// The live triangles that share an edge with e get a free edge (contact takes them in).
void expose_neighbours(Solid& s, std::size_t e) {
  const std::vector<std::int32_t>& tri = s.mesh().tri;
  const std::int32_t* a = &tri[3 * e];
  for (std::size_t t = 0; t < s.triangles(); ++t) {
    if (t == e || s.eroded()[t]) continue;
    int shared = 0;
    for (std::size_t c = 0; c < 3; ++c)
      shared += tri[3 * t + c] == a[0] || tri[3 * t + c] == a[1] || tri[3 * t + c] == a[2];
    if (shared == 2) s.mark_free_edge(t);
  }
}

/// The directed edge a -> b as one key.
std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32 |
         static_cast<std::uint32_t>(b);
}

}  // namespace

void live_boundary(const Solid& s, std::vector<std::int32_t>& a, std::vector<std::int32_t>& b) {
  const std::vector<std::int32_t>& tri = s.mesh().tri;
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(3 * s.triangles());
  for (std::size_t e = 0; e < s.triangles(); ++e)
    if (!s.eroded()[e])
      for (std::size_t c = 0; c < 3; ++c)
        edges.insert(edge_key(tri[3 * e + c], tri[3 * e + (c + 1) % 3]));
  a.clear();
  b.clear();
  for (std::size_t e = 0; e < s.triangles(); ++e)
    if (!s.eroded()[e])
      for (std::size_t c = 0; c < 3; ++c) {
        const std::int32_t i = tri[3 * e + c], j = tri[3 * e + (c + 1) % 3];
        if (edges.count(edge_key(j, i)) == 0) a.push_back(i), b.push_back(j);
      }
}

Erosion::Erosion(const Solid& s, ErosionParams p) : p_(p) {
  assert(p_.time_step_ratio > 0 && p_.time_step_ratio < 1);
  double h2 = std::numeric_limits<double>::infinity(), two_a = 0;
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    const auto [i, j, k] = s.mesh().triangle(e);
    h2 = std::min(h2, altitude_squared(s.x.data(), s.y.data(), i, j, k, two_a));
  }
  h0_ = std::sqrt(h2);
}

Erosion::Scan Erosion::scan(const Solid& s) {
  const ElementData el = s.elements();
  const double limit = p_.time_step_ratio;
  const auto nt = static_cast<std::int64_t>(s.triangles());
  failed_.resize(s.triangles());
  std::uint8_t* const failed = failed_.data();
  Scan total{.weakest = {.ratio = std::numeric_limits<double>::infinity()}};
  // Each thread's weakest, then the least (ratio, index) of all: the serial loop's first
  // smallest ratio at every thread count; the failures flagged per triangle.
#pragma omp parallel if (nt >= kThreadTriangles)
  {
    Scan mine{.weakest = {.ratio = std::numeric_limits<double>::infinity()}};
#pragma omp for schedule(static) nowait
    for (std::int64_t t = 0; t < nt; ++t) {
      const auto e = static_cast<std::size_t>(t);
      failed[e] = 0;
      if (s.eroded()[e]) continue;
      const auto [i, j, k] = s.mesh().triangle(e);
      double two_a = 0;
      const double ratio =
          std::sqrt(altitude_squared(s.x.data(), s.y.data(), i, j, k, two_a)) / h0_;
      const double area_ratio = two_a / reference_two_a(el, e);
      if (ratio >= limit && area_ratio >= limit) {
        if (ratio < mine.weakest.ratio) mine.weakest = {e, ratio, area_ratio};
      } else {
        failed[e] = 1;
        ++mine.failed;
      }
    }
#pragma omp critical(blast_erosion_scan)
    {
      const Weakest& a = total.weakest;
      const Weakest& b = mine.weakest;
      if (b.ratio < a.ratio || (b.ratio == a.ratio && b.triangle < a.triangle)) total.weakest = b;
      total.failed += mine.failed;
    }
  }
  return total;
}

std::size_t Erosion::apply(Solid& s, double t, std::uint64_t step) {
  const Scan found = scan(s);
  std::size_t eroded = 0;
  // In element order, as one loop over the triangles did: erode() and expose_neighbours()
  // change no position, so what the scan saw holds.
  for (std::size_t e = 0; found.failed > 0 && e < s.triangles(); ++e) {
    if (!failed_[e]) continue;
    if (!p_.erode) {
      const auto [i, j, k] = s.mesh().triangle(e);
      double two_a = 0;
      const double ratio =
          std::sqrt(altitude_squared(s.x.data(), s.y.data(), i, j, k, two_a)) / h0_;
      throw std::runtime_error(
          stop_message(s, {e, ratio, two_a / reference_two_a(s.elements(), e)}, t, step));
    }
    s.erode(e);
    expose_neighbours(s, e);
    ++eroded;
  }
  count_ += eroded;
  // The contact forces of the eroded triangles' pairs go with their energy (Solid::erode), and
  // the neighbours they expose are seen now, at their current overlap (docs/CONTACT.md §11).
  if (eroded > 0 && s.contact_searching()) s.refresh_boundary_forces(t);
  if (count_ == s.triangles())
    throw std::runtime_error(fmt::format(
        "every triangle of the rock is eroded at t = {:.6e} s (solid.erosion.time_step_ratio "
        "= {}): the load crushes the whole mesh; lower the load or stiffen the rock",
        t, p_.time_step_ratio));
  weakest_ = found.weakest;
  return eroded;
}

std::string Erosion::stop_message(const Solid& s, const Weakest& w, double t,
                                  std::uint64_t step) const {
  const auto [i, j, k] = s.mesh().triangle(w.triangle);
  const double cx = (s.x[static_cast<std::size_t>(i)] + s.x[static_cast<std::size_t>(j)] +
                     s.x[static_cast<std::size_t>(k)]) /
                    3;
  const double cy = (s.y[static_cast<std::size_t>(i)] + s.y[static_cast<std::size_t>(j)] +
                     s.y[static_cast<std::size_t>(k)]) /
                    3;
  return fmt::format(
      "triangle {} (centre ({:.4g}, {:.4g}) m) has collapsed at t = {:.6e} s, sub-step {}: "
      "its altitude is {:.3g} and its area {:.3g} times the reference, below "
      "solid.erosion.time_step_ratio = {}, so its stable step is {:.3e} s of the initial "
      "{:.3e} s; with solid.erosion.model = \"off\" the run stops here instead of crawling. "
      "Set solid.erosion.model = \"time_step\" to erode such triangles, or lower the load "
      "(gas.explosive.density), stiffen the rock (solid.material.young) or refine it "
      "(solid.mesh.element_size)",
      w.triangle, cx, cy, t, step, w.ratio, w.area_ratio, p_.time_step_ratio,
      w.ratio * h0_ / s.p_wave_speed(), h0_ / s.p_wave_speed());
}

std::span<const std::int32_t> Erosion::remaining(const Solid& s) {
  if (count_ == 0) return s.mesh().tri;
  remaining_.clear();
  const std::vector<std::int32_t>& tri = s.mesh().tri;
  for (std::size_t e = 0; e < s.triangles(); ++e)
    if (!s.eroded()[e]) remaining_.insert(remaining_.end(), &tri[3 * e], &tri[3 * e] + 3);
  return remaining_;
}

}  // namespace blast::solid::fem
