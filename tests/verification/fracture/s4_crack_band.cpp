// S4 (docs/PHYSICS.md §4): a bar in uniaxial tension (nu = 0, y fixed: one-dimensional), one
// column of triangles 2 % weaker to localise, pulled slowly at its right end with light
// mass-proportional damping (quasi-static). The dissipated energy equals G_f times the crack
// area whatever the element size (three sizes spanning 4x), and the post-peak branch follows
// u = sigma L / E + (1 - sigma / f_t) 2 G_f / f_t. Splitting is on: the crack inserted when
// the band is fully softened runs straight along one line of vertical edges.
#include "solid_solver/fracture/fracture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace blast::solid::fracture {
namespace {

struct BarResult {
  double dissipated = 0, expected = 0;
  double max_deviation = 0;  ///< |sigma - sigma_exact(u)| / f_t on the softening branch
  int points = 0;            ///< softening-branch samples compared
  std::size_t cracked = 0, faces = 0, new_nodes = 0;
  double face_x_spread = 0;  ///< largest |x - x_0| of the crack faces' reference nodes
  std::string mesh_check;
};

BarResult pull_bar(int nx) {
  const double L = 0.25, H = 0.025, E = 28e9, rho = 4200, ft = 5e6, Gf = 250;
  const double weak = 0.98 * ft, wc = 2 * Gf / weak;  // the weak column's law
  const int ny = std::max(1, nx / 10);
  const double dx = L / nx;
  mesh::Mesh m = mesh::structured_rectangle(0, 0, L, H, nx, ny);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(m, nullptr);
  fem::Solid s(std::move(m),
               material::StVenantKirchhoff{material::lame(E, 0.0, material::Plane::strain)}, rho,
               1.0);
  Fracture frac(s, Params{ft, Gf, 1.0, false, E}, edges, {});
  const double xc = dx * (nx / 2);  // the weak column [xc, xc + dx]
  for (std::size_t e = 0; e < s.triangles(); ++e) {
    const auto [i, j, k] = s.mesh().triangle(e);
    const double cx = (s.mesh().x[i] + s.mesh().x[j] + s.mesh().x[k]) / 3;
    if (cx > xc && cx < xc + dx) frac.cracks().strength[e] = weak;
  }
  std::vector<std::size_t> left, right;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    s.constrain(n, false, true);
    if (s.mesh().x[n] < 1e-12) left.push_back(n), s.constrain(n, true, true);
    if (s.mesh().x[n] > L - 1e-12) right.push_back(n), s.constrain(n, true, true);
  }
  const double c = std::sqrt(E / rho), T = 500 * L / c, u_end = 1.15 * (weak * L / E + wc);
  const double v = u_end / (0.95 * T), ramp = 0.05 * T;  // velocity ramps up over 5 % of T
  s.damping = 5000;
  s.compute_forces(0, false);
  const double dt = 0.9 * s.critical_time_step();
  const int steps = static_cast<int>(std::ceil(T / dt));
  BarResult r;
  bool past_peak = false;
  double peak = 0;
  for (int k = 1; k <= steps; ++k) {
    const double tm = (k - 0.5) * dt;  // mid-step velocity of the pulled end
    for (const std::size_t n : right) s.vx[n] = v * std::min(1.0, tm / ramp);
    s.step(dt, k * dt, false);
    frac.split(k * dt);
    double fl = 0, fr = 0;
    for (const std::size_t n : left) fl += s.fx[n];
    for (const std::size_t n : right) fr -= s.fx[n];
    const double sigma = 0.5 * (fl + fr) / H;  // mean of the two reactions
    const double u = s.x[right[0]] - L;
    peak = std::max(peak, sigma);
    if (sigma < 0.97 * peak && peak > 0.9 * weak) past_peak = true;
    if (past_peak && k % 20 == 0) {
      const double sigma_exact = (u - wc) / (L / E - wc / weak);  // u = sL/E + (1 - s/ft) wc
      if (sigma_exact > 0.1 * weak && sigma_exact < 0.9 * weak) {
        r.max_deviation = std::max(r.max_deviation, std::abs(sigma - sigma_exact) / ft);
        ++r.points;
      }
    }
  }
  r.dissipated = s.diagnostics().dissipated;
  r.expected = Gf * H * 1.0;  // crack area = cross-section H times thickness 1
  r.cracked = frac.cracks().cracked_count;
  r.faces = frac.crack_faces();
  r.new_nodes = frac.split_nodes();
  const auto& b = frac.boundary();
  double x0 = -1;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.side[k] == mesh::Side::crack)
      for (const std::int32_t n : {b.a[k], b.b[k]}) {
        const double xn = s.mesh().x[static_cast<std::size_t>(n)];
        if (x0 < 0) x0 = xn;
        r.face_x_spread = std::max(r.face_x_spread, std::abs(xn - x0));
      }
  r.mesh_check = check_mesh(s, b);
  return r;
}

TEST(S4CrackBand, DissipationIsGfTimesAreaAndThePostPeakBranchIsExact) {
  for (const int nx : {10, 20, 40}) {
    const BarResult r = pull_bar(nx);
    const int ny = std::max(1, nx / 10);
    std::printf(
        "S4: h = L/%d: dissipated %.6f J for G_f A = %.6f J (error %.2e); post-peak max "
        "|sigma - exact| / f_t = %.4f over %d points; %zu cracked triangles, %zu crack "
        "faces, %zu new nodes\n",
        nx, r.dissipated, r.expected, r.dissipated / r.expected - 1, r.max_deviation, r.points,
        r.cracked, r.faces, r.new_nodes);
    EXPECT_NEAR(r.dissipated / r.expected, 1.0, 0.02) << nx;
    EXPECT_GT(r.points, 20) << nx;
    EXPECT_LT(r.max_deviation, 0.02) << nx;
    EXPECT_EQ(r.cracked, static_cast<std::size_t>(2 * ny)) << "only the weak column cracks";
    EXPECT_EQ(r.faces, static_cast<std::size_t>(2 * ny)) << "one straight line of edges, two faces";
    EXPECT_EQ(r.new_nodes, static_cast<std::size_t>(ny + 1)) << nx;
    EXPECT_LT(r.face_x_spread, 1e-12) << "the crack zigzags";
    EXPECT_EQ(r.mesh_check, "");
  }
}

}  // namespace
}  // namespace blast::solid::fracture
