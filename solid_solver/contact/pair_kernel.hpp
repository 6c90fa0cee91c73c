// blast::solid::contact — the narrow phase: the penalty force between two overlapping
// triangles from Munjiza's potentials (Munjiza 2004, §2.6–2.8; docs/CONTACT.md §1–2), one
// short function with no allocation, called from one loop over candidate pairs.
//
// The contact energy of contactor c and target t, overlap Omega = c ∩ t, penalty p (Pa),
// thickness th (per unit thickness the integrals are per metre; times th they are J and N):
//
//   E = p th ∫_Omega (phi_c + phi_t) dA                                         (C1)
//
// and every nodal force is its exact derivative, f = -dE/dx (so the pair is conservative,
// equal and opposite, and moment-free). For the term ∫ phi_t, the domain moves with c's
// edges and phi_t moves with t's nodes (phi is affine-invariant, so d phi_t/dx_b =
// -lambda_b grad phi_t):
//
//   c's nodes a:  f_a = -p th ∮_{∂c ∩ t} phi_t N_a n_c ds                         (C2)
//   t's nodes b:  f_b = +p th ∮_{∂c ∩ t} phi_t lambda_b n_c ds - p th grad(lambda_b) ∫_Omega phi_t
//   (C3)
//
// and the same with c and t swapped for ∫ phi_c. (C2) and the first term of (C3) are
// Munjiza's boundary integral (each edge of one triangle clipped against the other, the
// force applied both ways); the last term of (C3) is a self-equilibrated correction (zero
// net force and moment) that makes the forces the exact gradient of (C1): Munjiza's book
// distributes the target's share by lambda_b only (docs/CONTACT.md §7).
// The integral of phi_t over Omega needs no clipping of areas: inside t,
// div(phi_t (x - G_t)) = 3 phi_t - 1 on every sub-triangle, so
//
//   ∫_Omega phi_t dA = (|Omega| + ∮_{∂c ∩ t} phi_t (x - G_t)·n_c ds) / 3          (C4)
//
// (phi_t = 0 on ∂t), and |Omega| from the polygon c ∩ t (robust when edges coincide, as
// across a freshly split crack: docs/CONTACT.md §2).
#pragma once

#include "solid_solver/contact/potential.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace blast::solid::contact {

/// Nodal forces and integrals of one pair. Nodes 0..2 are the contactor's, 3..5 the target's.
struct PairForces {
  double fx[6], fy[6];  ///< N
  double energy;        ///< J, (C1)
  double area;          ///< m², |Omega|
  double mx, my;        ///< m³, ∫_Omega (x - G_t) dA (first moments about the target's centroid)
};

namespace detail {

/// |lambda| below this at both ends of an edge: the edge lies on the other triangle's edge
/// line (meshes with straight faces make such pairs: bars side by side, fragments of one
/// block). 1e-12 of an altitude is far below any penetration that matters.
inline constexpr double kOnLine = 1e-12;

/// Sums of one direction (the edges of one triangle clipped against the other).
struct EdgeSums {
  double s_phi = 0;  ///< ∮ phi (x - G)·n ds over the clipped edges (C4)
};

/// |Omega| and its first moments about the target's centroid, ∫ (x - G_t) dA, from the
/// polygon c ∩ t itself (c clipped by t's three half-planes lambda_k >= 0, Sutherland–
/// Hodgman on the barycentrics lam[j][k] = lambda^t_k(c_j), which are linear along c's
/// edges). Not from ½∮(x - X0)·n ds over the clipped edges of both triangles: that sum
/// cancels only if both clippings classify every piece of ∂Omega alike, and for edges that
/// (nearly) coincide — the two sides of a freshly split crack, moved by round-off — one
/// piece counted without its opposite gives (distance of X0 to the edge) × length, O(A),
/// from a true overlap of zero. The polygon's area is continuous in the vertices: O(eps h²).
struct Overlap {
  double area = 0, mx = 0, my = 0;
};

inline Overlap overlap_polygon(const TriangleGeometry& c, const TriangleGeometry& t,
                               const double lam[3][3]) {
  // A triangle clipped by three half-planes has at most 6 vertices; 9 leave room.
  double px[2][9], py[2][9], pl[2][9][3];
  int n = 3, cur = 0;
  for (int j = 0; j < 3; ++j) {
    px[0][j] = c.x[j], py[0][j] = c.y[j];
    for (int k = 0; k < 3; ++k) pl[0][j][k] = lam[j][k];
  }
  for (int k = 0; k < 3 && n > 0; ++k) {
    const int nxt = 1 - cur;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int q = i + 1 == n ? 0 : i + 1;
      const double u = pl[cur][i][k], v = pl[cur][q][k];
      if (u >= 0) {
        px[nxt][m] = px[cur][i], py[nxt][m] = py[cur][i];
        for (int r = 0; r < 3; ++r) pl[nxt][m][r] = pl[cur][i][r];
        ++m;
      }
      if ((u >= 0) != (v >= 0)) {  // the edge crosses lambda_k = 0
        const double s = u / (u - v);
        px[nxt][m] = px[cur][i] + s * (px[cur][q] - px[cur][i]);
        py[nxt][m] = py[cur][i] + s * (py[cur][q] - py[cur][i]);
        for (int r = 0; r < 3; ++r)
          pl[nxt][m][r] = pl[cur][i][r] + s * (pl[cur][q][r] - pl[cur][i][r]);
        pl[nxt][m][k] = 0.0;
        ++m;
      }
    }
    n = m;
    cur = nxt;
  }
  Overlap o;
  if (n < 3) return o;
  // Shoelace about the first vertex O: A = ½ Σ cross_i, ∫ x' dA = ⅙ Σ (x'_i + x'_{i+1}) cross_i.
  const double ox = px[cur][0], oy = py[cur][0];
  double a2 = 0, sx = 0, sy = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double ax = px[cur][i] - ox, ay = py[cur][i] - oy;
    const double bx = px[cur][i + 1] - ox, by = py[cur][i + 1] - oy;
    const double cr = ax * by - ay * bx;
    a2 += cr;
    sx += (ax + bx) * cr;
    sy += (ay + by) * cr;
  }
  o.area = 0.5 * a2;
  o.mx = sx / 6.0 + (ox - t.gx) * o.area;  // ∫ (x - G_t) dA
  o.my = sy / 6.0 + (oy - t.gy) * o.area;
  return o;
}

/// phi of the other triangle at parameter s of an edge whose end barycentrics are l0, l1.
inline double phi_on_edge(const double* l0, const double* l1, double s) {
  const double r = 1.0 - s;
  return 3.0 * std::min({r * l0[0] + s * l1[0], r * l0[1] + s * l1[1], r * l0[2] + s * l1[2]});
}

/// The edges of `c` clipped against `t` (lam[j][k] = lambda^t_k at c's vertex j): adds
/// (C2) to c's forces (fcx, fcy), the boundary term of (C3) to t's (ftx, fty) and the sums.
/// `pt` is p times the thickness; `second`: the second of the two directions (it counts edges lying
/// on each other).
inline void clip_edges(const TriangleGeometry& c, const TriangleGeometry& t, const double lam[3][3],
                       double pt, bool second, double* fcx, double* fcy, double* ftx, double* fty,
                       EdgeSums& sums) {
  for (int e = 0; e < 3; ++e) {
    const int f = e == 2 ? 0 : e + 1;
    const double* l0 = lam[e];
    const double* l1 = lam[f];
    // n ds = (dy, -dx) ds_param on the counter-clockwise edge P -> Q.
    const double dx = c.x[f] - c.x[e], dy = c.y[f] - c.y[e];
    // The part s in [lo, hi] of P + s (Q - P) inside t: every lambda_k(s) >= 0.
    double lo = 0.0, hi = 1.0;
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      const double u = l0[k], v = l1[k];
      if (std::abs(u) <= kOnLine && std::abs(v) <= kOnLine) {
        // The edge lies on the line of t's edge k. Same orientation (both triangles on one
        // side): that piece of ∂Omega is t's edge as much as c's, counted in the second
        // direction only; opposite orientation: the triangles only touch there.
        const bool same = dy * t.b[k] - dx * t.c[k] < 0;  // n_c · n_t > 0, n_t ∝ -grad lambda_k
        if (!(second && same)) outside = true;
        if (outside) break;
        continue;
      }
      if (u < 0) {
        if (v <= 0) {
          outside = true;
          break;
        }
        lo = std::max(lo, u / (u - v));
      } else if (v < 0) {
        hi = std::min(hi, u / (u - v));
      }
    }
    if (outside || hi <= lo) continue;
    // phi_t = 3 min lambda_k is linear between the points where two lambdas cross (the
    // segment crosses a sub-triangle boundary of t there): at most three such points.
    double br[5];
    int nb = 0;
    br[nb++] = lo;
    constexpr int pi[3] = {0, 1, 0}, pj[3] = {1, 2, 2};
    for (int q = 0; q < 3; ++q) {
      const int i = pi[q], j = pj[q];
      const double slope = (l1[i] - l0[i]) - (l1[j] - l0[j]);
      if (slope == 0) continue;
      const double s = (l0[j] - l0[i]) / slope;
      if (s > lo && s < hi) br[nb++] = s;
    }
    br[nb++] = hi;
    for (int i = 2; i < nb - 1; ++i)  // insertion sort of the inner points
      for (int j = i; j > 1 && br[j] < br[j - 1]; --j) std::swap(br[j], br[j - 1]);
    // I_P = ∫ phi (1 - s) ds, I_Q = ∫ phi s ds (exact: phi linear on each piece).
    double ip = 0, iq = 0;
    double sa = br[0], fa = phi_on_edge(l0, l1, sa);
    for (int i = 1; i < nb; ++i) {
      const double sb = br[i], fb = phi_on_edge(l0, l1, sb);
      const double w = (sb - sa) / 6.0;
      ip += w * (2 * fa * (1 - sa) + fa * (1 - sb) + fb * (1 - sa) + 2 * fb * (1 - sb));
      iq += w * (2 * fa * sa + fa * sb + fb * sa + 2 * fb * sb);
      sa = sb;
      fa = fb;
    }
    fcx[e] -= pt * dy * ip;  // (C2)
    fcy[e] += pt * dx * ip;
    fcx[f] -= pt * dy * iq;
    fcy[f] += pt * dx * iq;
    for (int b = 0; b < 3; ++b) {  // (C3), boundary term: lambda_b linear along the edge
      const double w = l0[b] * ip + l1[b] * iq;
      ftx[b] += pt * dy * w;
      fty[b] -= pt * dx * w;
    }
    // (x - G)·n ds is constant along the edge: (P - G)·(dy, -dx) ds_param.
    sums.s_phi += ((c.x[e] - t.gx) * dy - (c.y[e] - t.gy) * dx) * (ip + iq);  // (C4)
  }
}

}  // namespace detail

/// How far (m) every vertex of the pair (vertices 0..2 the contactor's, 3..5 the target's,
/// counter-clockwise, with their node indices) may move, each in its own way, while the
/// separation test of pair_forces is sure to reject the pair: a side line x_i -> x_j of one
/// triangle with every vertex of the other strictly outside it — vertices that are that
/// side's own nodes (a common node) stay on it — and the triangle's third vertex strictly
/// inside (so its barycentrics keep their sign). With u = x_j - x_i and w = v - x_i for a
/// vertex v, the margin m = |cross(u, w)| changes by at most 2 delta (|u| + |w|) + 4 delta²
/// <= 4 delta D + 4 delta² when every vertex moves by at most delta (D >= any distance
/// between two vertices: the L1 size of the pair's box), so the pair stays rejected while
/// delta < m / (2 D + sqrt(4 D² + 4 m)), m the least margin of the best side. 0 when no side
/// separates with a margin (touching, overlapping, a common node not on the side). The pair's
/// "witness" (docs/CONTACT.md §3): Contact skips it until its nodes may have moved this far.
inline double apart_travel(const double px[6], const double py[6], const std::int32_t node[6]) {
  const double dsize = *std::max_element(px, px + 6) - *std::min_element(px, px + 6) +
                       *std::max_element(py, py + 6) - *std::min_element(py, py + 6);
  double best = 1e-12 * dsize * dsize;  // margins below this are the cross products' round-off
  bool found = false;
  for (int side = 0; side < 2; ++side) {
    const int a0 = 3 * side, b0 = 3 - a0;
    for (int e = 0; e < 3; ++e) {
      const int i = a0 + e, j = a0 + (e + 1) % 3, k = a0 + (e + 2) % 3;
      const double ux = px[j] - px[i], uy = py[j] - py[i];
      double m = ux * (py[k] - py[i]) - uy * (px[k] - px[i]);  // the third vertex: inside
      for (int v = b0; v < b0 + 3; ++v) {
        if (node[v] == node[i] || node[v] == node[j]) continue;  // on the line, always
        const double out = uy * (px[v] - px[i]) - ux * (py[v] - py[i]);  // -cross(u, w)
        m = node[v] == node[k] ? 0.0 : std::min(m, out);
      }
      found = found || m > best;
      best = std::max(best, m);
    }
  }
  if (!found) return 0.0;
  return best / (2 * dsize + std::sqrt(4 * dsize * dsize + 4 * best));
}

/// The distance (m) between the pair's two triangles (vertices 0..2 and 3..5, counter-
/// clockwise) when they are disjoint: a side line of one with every vertex of the other
/// outside it by more than the cross products' round-off (1e-12 of the squared size of the
/// pair's box); then the distance is the least of the 18 vertex-to-side distances (two
/// disjoint convex polygons are closest at a vertex of one). 0 otherwise (touching,
/// overlapping, a common node). Every point of a triangle is a convex combination of its
/// vertices, so while the vertices of each triangle have moved by at most tau_c and tau_t
/// the distance has fallen by at most tau_c + tau_t: the pair stays disjoint, and the
/// separation test of pair_forces rejects it (a strictly separating side of one triangle
/// exists). Contact's witness for pairs apart (docs/CONTACT.md §3); apart_travel below is
/// the one for pairs with a common node.
inline double apart_distance(const double px[6], const double py[6]) {
  const double dsize = *std::max_element(px, px + 6) - *std::min_element(px, px + 6) +
                       *std::max_element(py, py + 6) - *std::min_element(py, py + 6);
  const double tiny = 1e-12 * dsize * dsize;
  bool apart = false;
  for (int side = 0; side < 2 && !apart; ++side) {
    const int a0 = 3 * side, b0 = 3 - a0;
    for (int e = 0; e < 3 && !apart; ++e) {
      const int i = a0 + e, j = a0 + (e + 1) % 3;
      const double ux = px[j] - px[i], uy = py[j] - py[i];
      double out = 1e300;  // least -cross(u, v - x_i) over the other's vertices v
      for (int v = b0; v < b0 + 3; ++v)
        out = std::min(out, uy * (px[v] - px[i]) - ux * (py[v] - py[i]));
      apart = out > tiny;
    }
  }
  if (!apart) return 0.0;
  double d2 = 1e300;
  for (int side = 0; side < 2; ++side) {
    const int a0 = 3 * side, b0 = 3 - a0;
    for (int e = 0; e < 3; ++e) {
      const int i = a0 + e, j = a0 + (e + 1) % 3;
      const double ux = px[j] - px[i], uy = py[j] - py[i];
      const double inv_uu = 1.0 / (ux * ux + uy * uy);  // one division a side, not three
      for (int v = b0; v < b0 + 3; ++v) {
        const double wx = px[v] - px[i], wy = py[v] - py[i];
        const double s = std::clamp((wx * ux + wy * uy) * inv_uu, 0.0, 1.0);
        const double dx = wx - s * ux, dy = wy - s * uy;
        d2 = std::min(d2, dx * dx + dy * dy);
      }
    }
  }
  return std::sqrt(d2);
}

/// The penalty forces of the pair (c, t) into `out`; `pt` = penalty (Pa) times thickness (m).
/// Returns false (and leaves `out` undefined) when the triangles do not overlap: then there
/// is no force. Exact separation test first: a side of either triangle with all three
/// vertices of the other strictly outside (2D separating axes of two triangles). Always
/// inlined into the narrow phase (Contact::evaluate_hit), as it was before a second caller.
[[gnu::always_inline]] inline bool pair_forces(const TriangleGeometry& c, const TriangleGeometry& t,
                                               double pt, PairForces& out) {
  double lt[3][3], lc[3][3];  // lt[j][k] = lambda^t_k(c_j), lc[j][k] = lambda^c_k(t_j)
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      lt[j][k] = t.lambda(k, c.x[j], c.y[j]);
      lc[j][k] = c.lambda(k, t.x[j], t.y[j]);
    }
  constexpr double on = detail::kOnLine;  // a vertex within this of a line is on it
  for (int k = 0; k < 3; ++k) {
    if (lt[0][k] <= on && lt[1][k] <= on && lt[2][k] <= on) return false;
    if (lc[0][k] <= on && lc[1][k] <= on && lc[2][k] <= on) return false;
  }
  for (int i = 0; i < 6; ++i) out.fx[i] = out.fy[i] = 0.0;
  detail::EdgeSums sc, st;
  const detail::Overlap omega = detail::overlap_polygon(c, t, lt);
  const double area = omega.area;
  if (!(area > 0)) return false;
  detail::clip_edges(c, t, lt, pt, false, out.fx, out.fy, out.fx + 3, out.fy + 3, sc);
  detail::clip_edges(t, c, lc, pt, true, out.fx + 3, out.fy + 3, out.fx, out.fy, st);
  const double int_phi_t = (area + sc.s_phi) / 3.0;  // (C4)
  const double int_phi_c = (area + st.s_phi) / 3.0;
  for (int b = 0; b < 3; ++b) {  // (C3), the correction term, both ways
    out.fx[3 + b] -= pt * int_phi_t * t.b[b];
    out.fy[3 + b] -= pt * int_phi_t * t.c[b];
    out.fx[b] -= pt * int_phi_c * c.b[b];
    out.fy[b] -= pt * int_phi_c * c.c[b];
  }
  out.energy = pt * (int_phi_t + int_phi_c);  // (C1)
  out.area = area;
  out.mx = omega.mx;
  out.my = omega.my;
  return true;
}

}  // namespace blast::solid::contact
