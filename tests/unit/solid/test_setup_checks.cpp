// What the solid refuses at set-up and on reading (issue 12): a mesh estimated too large for
// the memory (before Gmsh) or of no triangle, Lamé constants and contact stiffness that
// overflow, a coupled solid that overlaps no G-cell, and a pressure field from the other
// participant that is not a finite absolute pressure.
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/schema.hpp"
#include "solid_solver/setup.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace blast::solid {
namespace {

using nlohmann::json;

json resolved(const json& input) { return fdem_schema().resolve(input, "solid"); }

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

grid::Grid unit_grid(double x0) {
  grid::Grid g;
  g.nx = g.ny = 4;
  g.a = 0.5;
  g.x0 = x0;
  g.y0 = -1.0;
  return g;
}

const json kRectangle = {{"type", "rectangle"}, {"size", {1.0, 2.0}}, {"centre", {0.0, 0.0}}};

TEST(SolidSetupChecks, TheTriangleEstimateFollowsTheArea) {
  EXPECT_NEAR(estimate_triangles(kRectangle, 0.1), 2.0 / (std::sqrt(3.0) / 4.0 * 0.01), 1e-6);
}

TEST(SolidSetupChecks, AMeshTooLargeForTheMemoryIsRefusedBeforeGmsh) {
  EXPECT_EQ(refusal([] { check_mesh_estimate(kRectangle, 0.05, 1e9); }), "");
  const std::string m = refusal([] { check_mesh_estimate(kRectangle, 1e-6, 1e9); });
  EXPECT_NE(m.find("solid.mesh.element_size = 1e-06"), std::string::npos) << m;
  EXPECT_NE(m.find("4.62e+12 triangles"), std::string::npos) << m;
  EXPECT_NE(m.find("MemAvailable"), std::string::npos) << m;
  const std::string none = refusal([] { check_mesh_estimate(kRectangle, 1e3, 1e9); });
  EXPECT_NE(none.find("fewer than one"), std::string::npos) << none;
}

TEST(SolidSetupChecks, LameConstantsThatOverflowAreRefusedNamingTheKeys) {
  // lambda = E nu / ((1 + nu)(1 - 2 nu)) = 16 E: above the largest double
  const json cfg =
      resolved({{"material", {{"young", 1e308}, {"poisson", 0.49}, {"plane", "strain"}}}});
  const std::string m = refusal([&] { build_model(cfg, 1.0); });
  EXPECT_NE(m.find("solid.material.young = 1e+308 Pa, solid.material.poisson = 0.49"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("lambda = inf"), std::string::npos) << m;
}

TEST(SolidSetupChecks, AnOverflowingContactStiffnessIsRefusedNamingTheKeys) {
  const json cfg = resolved({{"geometry", kRectangle}, {"mesh", {{"element_size", 0.5}}},
                             {"material", {{"young", 1e308}}}});
  const std::string m = refusal([&] { build_model(cfg, 1.0); });
  EXPECT_NE(m.find("solid.contact.penalty_factor = 10"), std::string::npos) << m;
  EXPECT_NE(m.find("solid.material.young = 1e+308"), std::string::npos) << m;
}

TEST(SolidSetupChecks, ACoupledSolidOffTheGridIsRefused) {
  const json cfg = resolved({{"geometry", kRectangle}, {"mesh", {{"element_size", 0.5}}}});
  const Model m = build_model(cfg, 1.0, true);
  EXPECT_EQ(refusal([&] { check_overlaps_grid(*m.solid, unit_grid(-1.0)); }), "");
  const std::string far = refusal([&] { check_overlaps_grid(*m.solid, unit_grid(100.0)); });
  EXPECT_NE(far.find("overlaps no G-cell"), std::string::npos) << far;
  EXPECT_NE(far.find("solid.geometry"), std::string::npos) << far;
}

TEST(SolidSetupChecks, APressureFieldThatIsNoAbsolutePressureIsBlamedOnItsWriter) {
  const grid::Grid g = unit_grid(0.0);  // 5 x 5 nodes
  std::vector<double> p(g.node_count(), 1e5);
  p[7] = -1e-5;  // round-off of a vacuum: within 1e-9 of the ambient 1e5 Pa
  EXPECT_EQ(refusal([&] { loads::check_gas_pressure(g, p, 1e5, 0.0); }), "");
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    p[7] = bad;  // G-node (2, 1)
    const std::string m = refusal([&] { loads::check_gas_pressure(g, p, 1e5, 0.0); });
    EXPECT_NE(m.find("\"pressure\" at G-node (2, 1)"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("The other participant (the gas) wrote it"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace blast::solid
