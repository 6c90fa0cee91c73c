// The pair forces (solid_solver/contact/pair_kernel.hpp) on known triangles: a case by hand, random
// pairs against the area-clipping reference (reference.hpp), finite differences of the energy,
// equal-and-opposite and moment-free forces, no force without overlap.
#include "solid_solver/contact/pair_kernel.hpp"

#include "reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace blast::solid::contact {
namespace {

using test::Polygon;

TriangleGeometry geometry(const Polygon& p) {
  double x[3], y[3];
  for (int k = 0; k < 3; ++k) x[k] = p[k][0], y[k] = p[k][1];
  return triangle_geometry(x, y);
}

/// A random counter-clockwise triangle of size ~`size` around (cx, cy).
Polygon random_triangle(std::mt19937_64& rng, double cx, double cy, double size) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    Polygon p;
    for (int k = 0; k < 3; ++k) p.push_back({cx + size * u(rng), cy + size * u(rng)});
    const double a2 =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    if (std::abs(a2) < 0.2 * size * size) continue;  // not too flat
    if (a2 < 0) std::swap(p[1], p[2]);
    return p;
  }
}

TEST(ContactPair, VertexPokingIntoAnEdgeByHand) {
  // Target (-1,0), (1,0), (0,1); contactor (-a,-b), (a,-b), (0,d) pokes its apex a depth d
  // through the target's bottom edge. Omega: base 2w = 2 d a/(b+d) on y = 0, apex (0, d),
  // area A = a d²/(b+d), inside the target's bottom sub-triangle (phi_t = 3y) and the
  // contactor's two side sub-triangles (d phi_c/dy = -3/(2(b+d)), x parts cancel):
  //   f_c = p th A (-3/(2(b+d)) - 3) e_y,   E = p th A (d + d/(2(b+d))).
  const double a = 1.0, b = 1.0, d = 0.05, pt = 2.5e9;
  const Polygon t = {{-1, 0}, {1, 0}, {0, 1}}, c = {{-a, -b}, {a, -b}, {0, d}};
  PairForces f;
  ASSERT_TRUE(pair_forces(geometry(c), geometry(t), pt, f));
  const double A = a * d * d / (b + d);
  const double fy = pt * A * (-3 / (2 * (b + d)) - 3), E = pt * A * (d + d / (2 * (b + d)));
  EXPECT_NEAR(f.area, A, 1e-15);
  EXPECT_NEAR(f.fx[0] + f.fx[1] + f.fx[2], 0.0, 1e-9 * std::abs(fy));
  EXPECT_NEAR(f.fy[0] + f.fy[1] + f.fy[2], fy, 1e-12 * std::abs(fy));
  EXPECT_NEAR(f.fy[3] + f.fy[4] + f.fy[5], -fy, 1e-12 * std::abs(fy));
  EXPECT_NEAR(f.energy, E, 1e-12 * E);
  std::printf("by hand: f_c,y = %.12e N (expected %.12e), E = %.12e J (expected %.12e)\n",
              f.fy[0] + f.fy[1] + f.fy[2], fy, f.energy, E);
}

TEST(ContactPair, RandomPairsMatchTheAreaClippingReference) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double pt = 1e10;
  int tested = 0;
  double worst_f = 0, worst_e = 0, worst_a = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Polygon t = random_triangle(rng, 0, 0, 1.0);
    const Polygon c = random_triangle(rng, 0.8 * u(rng), 0.8 * u(rng), 0.3 + 0.7 * (u(rng) + 1));
    const test::Reference r = test::reference(c, t, pt);
    PairForces f;
    const bool hit = pair_forces(geometry(c), geometry(t), pt, f);
    if (r.area < 1e-12) {
      if (hit) {
        EXPECT_LT(f.area, 1e-10);
      }
      continue;
    }
    ASSERT_TRUE(hit) << trial;
    ++tested;
    // ~ |f| (gradients are O(1) for unit triangles); for slivers of overlap below 1e-4 the
    // reference's own round-off (areas of clipped polygons) is ~1e-16 p th L², so the
    // error is measured against p th 1e-4 there.
    const double scale = pt * std::max(r.area, 1e-4);
    const double fx = f.fx[0] + f.fx[1] + f.fx[2], fy = f.fy[0] + f.fy[1] + f.fy[2];
    worst_f = std::max({worst_f, std::abs(fx - r.fx) / scale, std::abs(fy - r.fy) / scale});
    worst_e = std::max(worst_e, std::abs(f.energy - r.energy) / scale);
    worst_a = std::max(worst_a, std::abs(f.area - r.area));
  }
  std::printf(
      "%d overlapping random pairs: worst |f - f_ref| / (p th max(|Omega|, 1e-4)) = %.2e, "
      "energy %.2e, area %.2e\n",
      tested, worst_f, worst_e, worst_a);
  EXPECT_GT(tested, 500);
  EXPECT_LT(worst_f, 1e-10);
  EXPECT_LT(worst_e, 1e-10);
  EXPECT_LT(worst_a, 1e-12);
}

TEST(ContactPair, NodalForcesAreMinusTheGradientOfTheEnergy) {
  // Central differences of the reference energy (an independent code path) with respect
  // to each of the 12 coordinates.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double pt = 1.0, h = 1e-6;
  int tested = 0;
  double worst = 0;
  for (int trial = 0; trial < 300 && tested < 100; ++trial) {
    const Polygon t = random_triangle(rng, 0, 0, 1.0);
    const Polygon c = random_triangle(rng, 0.7 * u(rng), 0.7 * u(rng), 0.8);
    PairForces f;
    if (test::reference(c, t, pt).area < 1e-3 || !pair_forces(geometry(c), geometry(t), pt, f))
      continue;
    ++tested;
    double fmax = 0;
    for (int i = 0; i < 6; ++i) fmax = std::max({fmax, std::abs(f.fx[i]), std::abs(f.fy[i])});
    for (int i = 0; i < 6; ++i)
      for (int dim = 0; dim < 2; ++dim) {
        auto energy = [&](double shift) {
          Polygon cc = c, tt = t;
          (i < 3 ? cc[static_cast<std::size_t>(i)]
                 : tt[static_cast<std::size_t>(i - 3)])[static_cast<std::size_t>(dim)] += shift;
          return test::reference(cc, tt, pt).energy;
        };
        const double fd = -(energy(h) - energy(-h)) / (2 * h);
        const double got = dim == 0 ? f.fx[i] : f.fy[i];
        worst = std::max(worst, std::abs(got - fd) / fmax);
      }
  }
  std::printf("%d pairs: worst |f - (-dE/dx)_fd| / max|f| = %.2e\n", tested, worst);
  EXPECT_GE(tested, 100);
  EXPECT_LT(worst, 1e-6);
}

TEST(ContactPair, EqualOppositeAndMomentFreeForAnyPair) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int tested = 0;
  double worst_f = 0, worst_m = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const double scale = std::pow(10.0, 3 * u(rng));                    // mm to km
    const double ox = 100 * scale * u(rng), oy = 100 * scale * u(rng);  // away from the origin
    const Polygon t = random_triangle(rng, ox, oy, scale);
    const Polygon c = random_triangle(rng, ox + scale * u(rng), oy + scale * u(rng), scale);
    // Contact::add_forces takes coordinates relative to the target's first node (round-off
    // independent of the distance to the origin); so does this test.
    Polygon cl = c, tl = t;
    for (auto* p : {&cl, &tl})
      for (auto& q : *p) q = {q[0] - t[0][0], q[1] - t[0][1]};
    PairForces f;
    if (!pair_forces(geometry(cl), geometry(tl), 3e10, f)) continue;
    ++tested;
    double sx = 0, sy = 0, m = 0, fmax = 0;
    for (int i = 0; i < 6; ++i) {
      const auto& p = i < 3 ? c[static_cast<std::size_t>(i)] : t[static_cast<std::size_t>(i - 3)];
      sx += f.fx[i];
      sy += f.fy[i];
      m += (p[0] - ox) * f.fy[i] - (p[1] - oy) * f.fx[i];  // moment about a point near the pair
      fmax = std::max({fmax, std::abs(f.fx[i]), std::abs(f.fy[i])});
    }
    if (fmax == 0) continue;
    worst_f = std::max(worst_f, std::hypot(sx, sy) / fmax);
    worst_m = std::max(worst_m, std::abs(m) / (fmax * scale));
  }
  std::printf("%d random pairs: worst |sum f| / max|f| = %.2e, |sum x × f| / (max|f| L) = %.2e\n",
              tested, worst_f, worst_m);
  EXPECT_GT(tested, 1000);
  EXPECT_LT(worst_f, 1e-13);
  EXPECT_LT(worst_m, 1e-12);
}

TEST(ContactPair, NoForceWithoutOverlap) {
  const Polygon t = {{0, 0}, {1, 0}, {0, 1}};
  PairForces f;
  // Apart; touching along the hypotenuse; touching at a vertex; touching an edge from below.
  EXPECT_FALSE(pair_forces(geometry({{2, 0}, {3, 0}, {2, 1}}), geometry(t), 1e9, f));
  EXPECT_FALSE(pair_forces(geometry({{1, 0}, {1, 1}, {0, 1}}), geometry(t), 1e9, f));
  EXPECT_FALSE(pair_forces(geometry({{1, 0}, {2, 0}, {2, 1}}), geometry(t), 1e9, f));
  EXPECT_FALSE(pair_forces(geometry({{0, -1}, {1, -1}, {0.5, 0}}), geometry(t), 1e9, f));
  // Boxes overlap, triangles do not (the separating axis is an edge of t).
  EXPECT_FALSE(pair_forces(geometry({{0.6, 0.6}, {1.0, 0.6}, {1.0, 1.0}}), geometry(t), 1e9, f));
}

TEST(ContactPair, EdgesOnOneLineAreCountedOnce) {
  // Faces of straight-sided bodies: both triangles have an edge on y = 0 (the bottom faces
  // of two bars end to end), on the same side: that piece of the overlap's boundary belongs
  // to both; on opposite sides they only touch. Also an edge on a slanted line.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const double a0 = u(rng), a1 = a0 + 0.3 + u(rng), b0 = a0 + (a1 - a0) * u(rng) - 0.5;
    const double b1 = b0 + 0.3 + u(rng), ht = 0.2 + u(rng), hc = 0.2 + u(rng);
    const double ang = trial % 2 ? 0.0 : 0.7 * u(rng), cs = std::cos(ang), sn = std::sin(ang);
    auto rot = [&](double x, double y) {
      return std::array<double, 2>{cs * x - sn * y, sn * x + cs * y};
    };
    const Polygon t = {rot(a0, 0), rot(a1, 0), rot(a0 + (a1 - a0) * u(rng), ht)};
    const Polygon c = {rot(b0, 0), rot(b1, 0), rot(b0 + (b1 - b0) * u(rng), hc)};
    const test::Reference r = test::reference(c, t, 1.0);
    PairForces f;
    ASSERT_TRUE(pair_forces(geometry(c), geometry(t), 1.0, f) || r.area < 1e-12) << trial;
    if (r.area < 1e-12) continue;
    worst = std::max({worst, std::abs(f.area - r.area), std::abs(f.energy - r.energy),
                      std::abs(f.fx[0] + f.fx[1] + f.fx[2] - r.fx),
                      std::abs(f.fy[0] + f.fy[1] + f.fy[2] - r.fy)});
    const Polygon below = {rot(b1, 0), rot(b0, 0), rot(b0 + (b1 - b0) * 0.5, -hc)};  // other side
    EXPECT_FALSE(pair_forces(geometry(below), geometry(t), 1.0, f)) << trial;
  }
  std::printf("500 pairs with edges on one line: worst difference from the reference %.2e\n",
              worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(ContactPair, TriangleInsideAnother) {
  // c wholly inside t: Omega = c, every edge of c is inside t, none of t inside c.
  const Polygon t = {{0, 0}, {4, 0}, {0, 4}}, c = {{0.5, 0.5}, {1.0, 0.6}, {0.7, 1.1}};
  PairForces f;
  ASSERT_TRUE(pair_forces(geometry(c), geometry(t), 1.0, f));
  const test::Reference r = test::reference(c, t, 1.0);
  EXPECT_NEAR(f.area, r.area, 1e-15);
  EXPECT_NEAR(f.fx[0] + f.fx[1] + f.fx[2], r.fx, 1e-14);
  EXPECT_NEAR(f.fy[0] + f.fy[1] + f.fy[2], r.fy, 1e-14);
  EXPECT_NEAR(f.energy, r.energy, 1e-14);
}

}  // namespace
}  // namespace blast::solid::contact
