// S3 (docs/PHYSICS.md §4): the Lamé thick cylinder, plane strain, quarter model (rollers on the
// symmetry planes), inner pressure on the wetted hole wall, meshed by Gmsh. Static answer
// by dynamic relaxation (mass-proportional damping): observed displacement order 2 ± 0.3
// over three refinements. Dynamic: the front reaches r at (r - a)/c_p within 2 element sizes.
#include "common/config/scene.hpp"
#include "solid_solver/schema.hpp"
#include "solid_solver/setup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::solid {
namespace {

constexpr double a = 1.0, b = 2.0, E = 1e9, nu = 0.25, rho = 1000.0;
constexpr double p = 1e3;  // p/E = 1e-6: the finite-strain model is linear to 1e-6

Model lame_model(double h, double damping) {
  nlohmann::json scene = {
      {"scene", {{"name", "s3"}, {"end_time", 1.0}}},
      {"grid", {{"cell_size", 0.5}, {"cells", {5, 5}}}},
      {"coupling", {{"window", 1e-3}}},
      {"solid",
       {{"model", "fdem"},
        {"executable", "solid_solver"},
        {"geometry", {{"type", "quarter_ring"}, {"inner_radius", a}, {"outer_radius", b}}},
        {"mesh", {{"element_size", h}}},
        {"material", {{"young", E}, {"poisson", nu}, {"density", rho}}},
        {"boundary", {{"left", "roller"}, {"bottom", "roller"}}},
        {"wetted", {{"hole", true}}},
        {"prescribed_pressure", {{"peak", p}}},
        {"damping", damping}}}};
  const config::InProcessDescriber describer({{"solid_solver", description()}});
  const nlohmann::json resolved = config::resolve_scene(scene, "S3", describer);
  return build_model(resolved.at("solid"), 1.0);
}

double u_exact(double r) {  // docs/PHYSICS.md §4, S3
  return (1 + nu) * p * a * a / (E * (b * b - a * a)) * ((1 - 2 * nu) * r + b * b / r);
}

struct StaticError {
  double l2;      ///< mass-weighted RMS of |u - u_exact| over the nodes, / u(a)
  double max;     ///< largest |u - u_exact|, / u(a) (O(h² log h) in 2D)
  double h_mesh;  ///< sqrt(area / triangles) of the mesh Gmsh made
};

StaticError static_error(double h) {
  Model m = lame_model(h, 0.0);
  fem::Solid& s = *m.solid;
  s.set_load(std::make_unique<loads::UniformPressureLoad>(m.wetted, m.prescribed));
  // Dynamic relaxation: damping about twice the lowest frequency c_s / b, for a fixed number
  // of relaxation times so that the remaining transient is far below the discretisation error.
  const double cs = std::sqrt(E / (2 * (1 + nu)) / rho);
  s.damping = 2.0 * cs / b;
  const double dt = 0.9 * s.critical_time_step();
  const int steps = static_cast<int>(std::ceil(40.0 / s.damping / dt));
  s.compute_forces(0.0, false);
  for (int k = 1; k <= steps; ++k) s.step(dt, k * dt, false);
  double err = 0, sum = 0, mass = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double X = s.mesh().x[n], Y = s.mesh().y[n], R = std::hypot(X, Y);
    const double ux = s.x[n] - X - u_exact(R) * X / R, uy = s.y[n] - Y - u_exact(R) * Y / R;
    err = std::max(err, std::hypot(ux, uy));
    sum += s.mass[n] * (ux * ux + uy * uy);
    mass += s.mass[n];
  }
  const StaticError e{std::sqrt(sum / mass) / u_exact(a), err / u_exact(a),
                      std::sqrt(mass / rho / static_cast<double>(s.triangles()))};
  std::printf("S3 static: element_size %.4f (mesh %.4f), %zu triangles, %d steps: |u - u_exact| "
              "/ u(a) L2 %.3e, max %.3e (kinetic energy left %.1e J)\n",
              h, e.h_mesh, s.triangles(), steps, e.l2, e.max, s.diagnostics().kinetic);
  return e;
}

TEST(S3Lame, StaticDisplacementConvergesAtSecondOrder) {
  // Three refinements of the element size; the order is taken in the nodal L2 norm against
  // the size of the meshes Gmsh made (the max norm, printed too, is O(h² log h) for linear
  // triangles on unstructured meshes).
  const double h[4] = {0.2, 0.1, 0.05, 0.025};
  StaticError e[4];
  for (int k = 0; k < 4; ++k) e[k] = static_error(h[k]);
  for (int k = 0; k < 3; ++k) {
    const double r = std::log(e[k].h_mesh / e[k + 1].h_mesh);
    const double order = std::log(e[k].l2 / e[k + 1].l2) / r;
    std::printf("S3 static: element_size %.4f -> %.4f, observed order %.3f (max norm %.3f)\n",
                h[k], h[k + 1], order, std::log(e[k].max / e[k + 1].max) / r);
    EXPECT_NEAR(order, 2.0, 0.3);
  }
}

TEST(S3Lame, DynamicFrontArrivesAtTheWaveSpeed) {
  const double h = 0.02;
  Model m = lame_model(h, 0.0);
  fem::Solid& s = *m.solid;
  // a step in pressure at t = 0
  s.set_load(std::make_unique<loads::UniformPressureLoad>(m.wetted, m.prescribed));
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const double cp = std::sqrt((lambda + 2 * mu) / rho);
  const double T = 0.5 / cp;  // the front should be at r = 1.5
  const int steps = static_cast<int>(std::ceil(T / (0.9 * s.critical_time_step())));
  const double dt = T / steps;
  s.compute_forces(0.0, false);
  for (int k = 1; k <= steps; ++k) s.step(dt, k * dt, false);
  // Front: the largest radius where the radial velocity reaches half the jump of a
  // cylindrical step wave, p / (rho c_p) sqrt(a / r).
  double front = a;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double X = s.mesh().x[n], Y = s.mesh().y[n], R = std::hypot(X, Y);
    const double vr = (s.vx[n] * X + s.vy[n] * Y) / R;
    if (vr >= 0.5 * p / (rho * cp) * std::sqrt(a / R)) front = std::max(front, R);
  }
  const double expected = a + cp * T;
  std::printf("S3 dynamic: front at r = %.4f, expected %.4f, difference %.2f element sizes\n",
              front, expected, (front - expected) / h);
  EXPECT_NEAR(front, expected, 2 * h);
}

}  // namespace
}  // namespace blast::solid
