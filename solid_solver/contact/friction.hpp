// blast::solid::contact — regularised Coulomb friction (docs/CONTACT.md §4).
//
//   f_t = -mu |f_n| v_t / sqrt(|v_t|² + v_s²)
//
// v_t is the tangential relative (sliding) velocity, v_s the regularisation speed: for
// |v_t| >> v_s this is Coulomb's law (|f_t| -> mu |f_n|, opposite to the slip), near zero
// slip a stiff viscous law (no discontinuity at v_t = 0, no chattering in an explicit
// scheme). |f_t| < mu |f_n| always. Sticking is approximated by slow creep at
// |v_t| ~ v_s |f_t| / (mu |f_n|).
#pragma once

#include <cmath>

namespace blast::solid::contact {

/// The friction force (fx, fy) for normal force magnitude `normal` (N), relative velocity
/// (vx, vy) (m/s) and the unit normal (nx, ny): the tangential part of the velocity is used.
inline void friction_force(double mu, double normal, double nx, double ny, double vx, double vy,
                           double slip_velocity, double& fx, double& fy) {
  const double vn = vx * nx + vy * ny;
  const double tx = vx - vn * nx, ty = vy - vn * ny;  // v_t = v - (v·n) n
  const double s = -mu * normal / std::sqrt(tx * tx + ty * ty + slip_velocity * slip_velocity);
  fx = s * tx;
  fy = s * ty;
}

}  // namespace blast::solid::contact
