// blast::solid::fracture — Rankine strain softening with a crack band (paper §4, Fig. 4;
// docs/PHYSICS.md §1.2; docs/FRACTURE.md), per triangle, in structure of arrays.
//
// Stress measure: the second Piola–Kirchhoff stress S in the material frame, so a rigid
// rotation (S = 0) never cracks anything. A crack starts where the major principal value of S
// reaches f_t; its normal N (material frame) is fixed then. The Green strain is split as
// E = E_e + e N⊗N (e >= 0, the crack strain), S = C : E_e, and the crack's normal traction
//   sigma_n = N·S·N = f_t (1 - w / w_c),  w = h e,  w_c = 2 G_f / f_t      (linear softening)
// on loading, secant to the origin on unloading, 0 once w >= w_c, and e = 0 when the trial
// normal stress is compressive (closure: compression and shear are transmitted).
// h is the triangle's width across the crack (its projection on N, the crack band), so a
// band of triangles dissipates G_f per unit of crack area whatever the element size.
#pragma once

#include "solid_solver/fem/triangle_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace blast::solid::restart {
class Writer;
class Reader;
}

namespace blast::solid::fracture {

/// The crack state of the triangles (structure of arrays, element index outermost).
struct Cracks {
  enum State : std::uint8_t { intact = 0, cracked = 1 };

  // parameters
  double fracture_energy = 250;  ///< G_f (N/m)
  double split_at = 1;           ///< splitting when w >= split_at w_c
  double lambda = 0, mu = 0;     ///< Lamé constants of the in-plane law (Pa)

  // per triangle
  std::vector<std::uint8_t> state;    ///< intact | cracked
  std::vector<std::uint8_t> flagged;  ///< 1 once queued for splitting
  std::vector<double> strength;       ///< f_t (Pa), per triangle (imperfections)
  std::vector<double> nx, ny;         ///< crack normal N, material frame
  std::vector<double> width;          ///< h (m), projection of the reference triangle on N
  std::vector<double> strain;         ///< e, crack strain at the last force evaluation
  std::vector<double> strain_max;     ///< the largest e so far (history)
  std::vector<double> dissipated;     ///< J dissipated in the triangle

  // totals and the split queue
  double dissipated_total = 0;      ///< J
  std::size_t cracked_count = 0;    ///< triangles with a crack
  std::vector<std::int32_t> ready;  ///< triangles whose opening reached split_at w_c

  /// Sizes every array for `triangles` intact elements of strength `ft`.
  void resize(std::size_t triangles, double ft) {
    state.assign(triangles, intact);
    flagged.assign(triangles, 0);
    strength.assign(triangles, ft);
    for (auto* v : {&nx, &ny, &width, &strain, &strain_max, &dissipated}) v->assign(triangles, 0.0);
  }
  std::size_t size() const { return state.size(); }
  /// w_c = 2 G_f / f_t of triangle e (m).
  double critical_opening(std::size_t e) const { return 2 * fracture_energy / strength[e]; }
  /// Crack opening w = h e of triangle e (m).
  double opening(std::size_t e) const { return width[e] * strain[e]; }
  /// Damage: the largest opening over w_c, in [0, 1].
  double damage(std::size_t e) const {
    return std::min(1.0, width[e] * strain_max[e] / critical_opening(e));
  }
  /// The restart state (solid_solver/fracture/state.cpp): the per-triangle arrays, the
  /// totals and the queue; the parameters are the scene's. load() needs size() already the
  /// mesh's.
  void save(restart::Writer& w) const;
  void load(restart::Reader& r);
};

/// Width of triangle e across the unit direction (nx, ny): the largest projection of an
/// edge on N. The edges follow from the shape-function gradients: X_k - X_j = 2A (c_a, -b_a)
/// for the edge opposite node a, with 2A = 1 / (b0 c1 - b1 c0).
inline double band_width(const fem::ElementData& el, std::size_t e, double nx, double ny) {
  const double two_a = 1.0 / (el.b0[e] * el.c1[e] - el.b1[e] * el.c0[e]);
  const double p0 = std::abs(el.c0[e] * nx - el.b0[e] * ny);
  const double p1 = std::abs(el.c1[e] * nx - el.b1[e] * ny);
  const double p2 = std::abs(el.c2[e] * nx - el.b2[e] * ny);
  return two_a * std::max({p0, p1, p2});
}

/// Rankine criterion without a square root: the major principal value of S = {S11, S22,
/// S12} reaches f_t iff f_t - m <= 0 or r² >= (f_t - m)², m the mean, r the radius of Mohr.
inline bool rankine_reached(const double S[3], double ft) {
  const double m = 0.5 * (S[0] + S[1]), d = ft - m, h = 0.5 * (S[0] - S[1]);
  return d <= 0 || h * h + S[2] * S[2] >= d * d;
}

/// What the crack path of one triangle does to the band's totals (the cracked count, the
/// dissipated total, the split queue), kept apart from them: the triangles may then be done
/// on several threads (crack_path_local) and their effects booked after, in element order
/// (book), which makes the same additions in the same order as crack_path on one thread.
struct PathEffect {
  enum Flag : std::uint8_t { initiated = 1, loaded = 2, queued = 4 };
  double dissipated = 0;  ///< J to add to dissipated_total (with `loaded`)
  std::uint8_t flags = 0;
  void mark(Flag x) { flags = static_cast<std::uint8_t>(flags | x); }
};

/// Adds the effect `f` of triangle e's crack path to the totals of `c`.
inline void book(Cracks& c, std::size_t e, const PathEffect& f) {
  if (f.flags & PathEffect::initiated) ++c.cracked_count;
  if (f.flags & PathEffect::loaded) c.dissipated_total += f.dissipated;
  if (f.flags & PathEffect::queued) c.ready.push_back(static_cast<std::int32_t>(e));
}

/// Starts a crack in triangle e: N the major principal direction of S (material frame).
inline void initiate(Cracks& c, const fem::ElementData& el, std::size_t e, const double S[3],
                     PathEffect& f) {
  const double theta = 0.5 * std::atan2(2 * S[2], S[0] - S[1]);  // major principal axis
  c.nx[e] = std::cos(theta);
  c.ny[e] = std::sin(theta);
  c.width[e] = band_width(el, e, c.nx[e], c.ny[e]);
  c.state[e] = Cracks::cracked;
  f.mark(PathEffect::initiated);
}

/// The crack strain of triangle e for the trial (elastic) stress S, from the softening law;
/// updates the history and the triangle's dissipated energy, puts its change and the split
/// queue's into `f`, and corrects S to C : (E - e N⊗N). Returns e.
inline double soften(Cracks& c, const fem::ElementData& el, std::size_t e, double S[3],
                     PathEffect& f) {
  const double nx = c.nx[e], ny = c.ny[e], ft = c.strength[e], h = c.width[e];
  const double D = c.lambda + 2 * c.mu;  // N·C:(N⊗N)·N, the normal stiffness across the crack
  const double st = S[0] * nx * nx + S[1] * ny * ny + 2 * S[2] * nx * ny;  // trial sigma_n
  const double ec = c.critical_opening(e) / h;  // crack strain at w = w_c
  const double emax = c.strain_max[e];
  double ecr = 0.0;
  if (st <= 0) {
    ecr = 0.0;  // closed: compression transmitted
  } else if (emax >= ec) {
    ecr = st / D;  // fully softened: no tension
  } else {
    // secant unloading/reloading: sigma_n = ft (1 - emax/ec) e / emax
    const double ks = emax > 0 ? ft * (1 - emax / ec) / emax : 0.0;
    const double e_secant = emax > 0 ? st / (D + ks) : 0.0;
    const bool loading = emax > 0 ? e_secant > emax : st > ft;
    ecr = e_secant;
    if (loading) {
      // on the softening line: st - D e = ft (1 - e / ec)  (paper Fig. 4, linear softening)
      const double denom = D - ft / ec;  // > 0 iff h < 2 D G_f / ft² (else snap-back)
      ecr = denom > 0 ? (st - ft) / denom : ec;
      if (ecr >= ec) ecr = std::max(st / D, ec);  // past w_c: sigma_n = 0
      c.strain_max[e] = ecr;
      // Dissipated per unit crack area: the area under the law up to w_max minus the
      // recoverable secant triangle, = ft w_max / 2 (G_f at w_max = w_c); area = V0 / h.
      const double wmax = std::min(ecr * h, c.critical_opening(e));
      const double d = 0.5 * ft * wmax * el.vol[e] / h;
      f.dissipated = d - c.dissipated[e];
      f.mark(PathEffect::loaded);
      c.dissipated[e] = d;
      if (!c.flagged[e] && ecr * h >= c.split_at * c.critical_opening(e)) {
        c.flagged[e] = 1;
        f.mark(PathEffect::queued);
      }
    }
  }
  c.strain[e] = ecr;
  // S = C : (E - e N⊗N) = S_trial - e (lambda I + 2 mu N⊗N)
  S[0] -= ecr * (c.lambda + 2 * c.mu * nx * nx);
  S[1] -= ecr * (c.lambda + 2 * c.mu * ny * ny);
  S[2] -= ecr * 2 * c.mu * nx * ny;
  return ecr;
}

/// Triangle e takes the crack path for its trial stress S = pk2(F): it is cracked, or S
/// reaches Rankine. Reads only: safe from several threads (fem::Solid's force loop).
inline bool takes_crack_path(const Cracks& c, std::size_t e, const double S[3]) {
  return c.state[e] != Cracks::intact || rankine_reached(S, c.strength[e]);
}

/// Triangle e on the crack path, trial stress S = pk2(F): starts its crack where S reaches
/// Rankine, softens it and corrects S to C : (E - e N⊗N); returns e sigma_n / 2 (J/m³), the
/// recoverable crack energy to take from W(F): Psi = W(E - e N⊗N) + sigma_n e / 2 =
/// W(E) - e st / 2 (exact for St. Venant–Kirchhoff). Writes only triangle e's entries and
/// `f` (what to book into the totals): safe from several threads, one triangle each.
inline double crack_path_local(Cracks& c, const fem::ElementData& el, std::size_t e, double S[3],
                               PathEffect& f) {
  double ecr = 0.0, st = 0.0;
  if (c.state[e] == Cracks::intact && rankine_reached(S, c.strength[e])) initiate(c, el, e, S, f);
  if (c.state[e] != Cracks::intact) {
    const double nx = c.nx[e], ny = c.ny[e];
    st = S[0] * nx * nx + S[1] * ny * ny + 2 * S[2] * nx * ny;
    ecr = soften(c, el, e, S, f);
  }
  return 0.5 * ecr * st;
}

/// crack_path_local with its effect booked at once: one thread, triangles in increasing
/// order (fem::Solid's force loop on one thread).
inline double crack_path(Cracks& c, const fem::ElementData& el, std::size_t e, double S[3]) {
  PathEffect f;
  const double q = crack_path_local(c, el, e, S, f);
  book(c, e, f);
  return q;
}

}  // namespace blast::solid::fracture
