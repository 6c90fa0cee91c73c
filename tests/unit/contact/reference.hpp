// An independent path to the pair's force and energy for the tests: Omega = c ∩ t by
// Sutherland–Hodgman polygon clipping, cut into the pieces where both potentials are linear
// (sub-triangle of c × sub-triangle of t), each integrated in closed form:
//   f_c = p th ∫_Omega (grad phi_c - grad phi_t) dA,  E = p th ∫_Omega (phi_c + phi_t) dA.
#pragma once

#include "solid_solver/contact/potential.hpp"

#include <array>
#include <vector>

namespace blast::solid::contact::test {

using Polygon = std::vector<std::array<double, 2>>;

/// The part of `poly` on the left of the directed line a -> b.
inline Polygon clip(const Polygon& poly, std::array<double, 2> a, std::array<double, 2> b) {
  Polygon out;
  auto side = [&](const std::array<double, 2>& p) {
    return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
  };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    const double sp = side(p), sq = side(q);
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) {
      const double s = sp / (sp - sq);
      out.push_back({p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])});
    }
  }
  return out;
}

inline Polygon clip_triangle(Polygon poly, const Polygon& tri) {
  for (int k = 0; k < 3 && !poly.empty(); ++k) poly = clip(poly, tri[k], tri[(k + 1) % 3]);
  return poly;
}

/// Area and centroid of a polygon (counter-clockwise).
inline double area(const Polygon& p, double& cx, double& cy) {
  double a = 0, mx = 0, my = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    const double w = u[0] * v[1] - v[0] * u[1];
    a += w;
    mx += (u[0] + v[0]) * w;
    my += (u[1] + v[1]) * w;
  }
  a *= 0.5;
  cx = a != 0 ? mx / (6 * a) : 0;
  cy = a != 0 ? my / (6 * a) : 0;
  return a;
}

/// The three sub-triangles (edge k -> k+1, centroid) of a triangle.
inline std::array<Polygon, 3> sub_triangles(const Polygon& t) {
  const std::array<double, 2> g = {(t[0][0] + t[1][0] + t[2][0]) / 3,
                                   (t[0][1] + t[1][1] + t[2][1]) / 3};
  return {Polygon{t[0], t[1], g}, Polygon{t[1], t[2], g}, Polygon{t[2], t[0], g}};
}

struct Reference {
  double fx = 0, fy = 0;  ///< total force on the contactor (N)
  double energy = 0;      ///< J
  double area = 0;        ///< |Omega|
};

inline Reference reference(const Polygon& c, const Polygon& t, double pt) {
  double xc[3], yc[3], xt[3], yt[3];
  for (int k = 0; k < 3; ++k) xc[k] = c[k][0], yc[k] = c[k][1], xt[k] = t[k][0], yt[k] = t[k][1];
  const TriangleGeometry gc = triangle_geometry(xc, yc), gt = triangle_geometry(xt, yt);
  Reference r;
  double cx, cy;
  r.area = area(clip_triangle(c, t), cx, cy);
  for (const Polygon& sc : sub_triangles(c))
    for (const Polygon& st : sub_triangles(t)) {
      const Polygon piece = clip_triangle(sc, st);  // sc ⊂ c, st ⊂ t: piece ⊂ Omega
      const double a = area(piece, cx, cy);
      if (a <= 0) continue;
      double gcx, gcy, gtx, gty;
      potential_gradient(gc, cx, cy, gcx, gcy);  // phi linear on the piece: values at the
      potential_gradient(gt, cx, cy, gtx, gty);  // centroid give exact integrals
      r.fx += pt * a * (gcx - gtx);
      r.fy += pt * a * (gcy - gty);
      r.energy += pt * a * (potential(gc, cx, cy) + potential(gt, cx, cy));
    }
  return r;
}

}  // namespace blast::solid::contact::test
