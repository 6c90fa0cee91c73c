// S2 (docs/PHYSICS.md §4): the patch test on an unstructured Gmsh mesh — a linear displacement
// field leaves interior residuals at round-off — and the large-rotation check: a 90° rigid
// rotation gives zero stress, a stretch followed by it gives the rotated stress.
#include "solid_solver/fem/solid.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::solid::fem {
namespace {

Solid patch(const material::Law& law) {
  nlohmann::json geo = {{"type", "block_with_hole"}, {"size", {1.0, 0.8}}, {"centre", {0.2, -0.1}},
                        {"hole", {{"shape", "circle"}, {"size", 0.3}, {"offset", {0.1, 0.0}}}}};
  return Solid(mesh::make_mesh(geo, 0.06, true).mesh, law, 2500, 1.0);
}

/// x = M X + b at every node.
void map_linear(Solid& s, const double M[4], double bx, double by) {
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double X = s.mesh().x[n], Y = s.mesh().y[n];
    s.x[n] = M[0] * X + M[1] * Y + bx;
    s.y[n] = M[2] * X + M[3] * Y + by;
  }
}

void check_patch(const material::Law& law, const char* name) {
  Solid s = patch(law);
  const double M[4] = {1.0012, 0.0004, -0.0007, 0.9991};
  map_linear(s, M, 0.01, -0.02);
  s.compute_forces(0.0, false);
  const mesh::BoundaryEdges b = mesh::boundary_edges(s.mesh(), nullptr);
  std::vector<std::uint8_t> on_boundary(s.nodes(), 0);
  for (std::size_t k = 0; k < b.size(); ++k) on_boundary[b.a[k]] = on_boundary[b.b[k]] = 1;
  // Scale: the force one element puts on a node, |P| h t with h the mean element size.
  std::vector<double> sig(3 * s.triangles());
  s.cauchy_stress(sig);
  const double stress = std::hypot(sig[0], sig[1], sig[2]);
  double area = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) area += s.mass[n] / s.density();
  const double scale = stress * std::sqrt(area / static_cast<double>(s.triangles()));
  double worst = 0, boundary = 0;
  std::size_t interior = 0;
  for (std::size_t n = 0; n < s.nodes(); ++n) {
    const double r = std::hypot(s.fx[n], s.fy[n]) / scale;
    if (on_boundary[n]) {
      boundary = std::max(boundary, r);
    } else {
      worst = std::max(worst, r);
      ++interior;
    }
  }
  std::printf("S2 %s: %zu interior nodes, largest relative residual %.3e (boundary %.3e)\n", name,
              interior, worst, boundary);
  EXPECT_GT(interior, 50u);
  EXPECT_GT(boundary, 1e-3);  // the check can fail: boundary nodes do carry forces
  EXPECT_LT(worst, 1e-10);
  // Every triangle has the same stress.
  for (std::size_t e = 1; e < s.triangles(); ++e)
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(sig[3 * e + c], sig[c], 1e-9 * stress) << "triangle " << e;
}

TEST(S2Patch, LinearFieldLeavesNoInteriorResidual) {
  check_patch(material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)}, "SVK");
  check_patch(material::NeoHookean{material::lame(28e9, 0.3, material::Plane::stress)}, "neo-Hookean");
}

TEST(S2Patch, RigidRotationOf90DegreesGivesNoStress) {
  const double E = 28e9;
  for (const material::Law& law :
       {material::Law{material::StVenantKirchhoff{material::lame(E, 0.1, material::Plane::strain)}},
        material::Law{material::NeoHookean{material::lame(E, 0.1, material::Plane::strain)}}}) {
    Solid s = patch(law);
    const double R[4] = {0, -1, 1, 0};  // 90°
    map_linear(s, R, 0.3, 0.1);
    std::vector<double> sig(3 * s.triangles());
    s.cauchy_stress(sig);
    double worst = 0;
    for (double v : sig) worst = std::max(worst, std::abs(v) / E);
    std::printf("S2: largest |stress| / E after a 90° rotation: %.3e\n", worst);
    EXPECT_LT(worst, 1e-9);

    // Stretch U, then the rotation: sigma = R sigma_U Rᵀ.
    const double U[4] = {1.002, 0.0, 0.0, 0.999};
    map_linear(s, U, 0, 0);
    std::vector<double> su(3 * s.triangles());
    s.cauchy_stress(su);
    const double RU[4] = {0, -0.999, 1.002, 0};
    map_linear(s, RU, 0, 0);
    s.cauchy_stress(sig);
    const double ref = std::hypot(su[0], su[1]);
    // R = [[0,-1],[1,0]]: R sigma Rᵀ swaps xx and yy and negates xy.
    EXPECT_NEAR(sig[0], su[1], 1e-9 * ref);
    EXPECT_NEAR(sig[1], su[0], 1e-9 * ref);
    EXPECT_NEAR(sig[2], -su[2], 1e-9 * ref);
  }
}

}  // namespace
}  // namespace blast::solid::fem
