// Meshes from Gmsh: each geometry, its area, boundary classification, and clear errors for
// missing, unreadable and unsupported mesh files.
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace blast::solid::mesh {
namespace {

using nlohmann::json;

double area(const Mesh& m) {
  double a = 0;
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    const auto [i, j, k] = m.triangle(e);
    const double a2 = (m.x[j] - m.x[i]) * (m.y[k] - m.y[i]) - (m.x[k] - m.x[i]) * (m.y[j] - m.y[i]);
    EXPECT_GT(a2, 0) << "triangle " << e << " is not counter-clockwise";
    a += 0.5 * a2;
  }
  return a;
}

double wetted_length(const Mesh& m, const BoundaryEdges& b, Side s) {
  double l = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.side[k] == s) l += std::hypot(m.x[b.b[k]] - m.x[b.a[k]], m.y[b.b[k]] - m.y[b.a[k]]);
  return l;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

TEST(GmshMesh, RectangleWithSquareHole) {
  json geo = {{"type", "block_with_hole"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}},
              {"hole", {{"shape", "square"}, {"size", 0.33}, {"offset", {0.0, 0.0}}}}};
  const GeneratedMesh g = make_mesh(geo, 0.05, true);
  EXPECT_NEAR(area(g.mesh), 1.0 - 0.33 * 0.33, 1e-12);
  const BoundaryEdges b = boundary_edges(g.mesh, g.is_hole);
  EXPECT_NEAR(wetted_length(g.mesh, b, Side::hole), 4 * 0.33, 1e-12);
  EXPECT_NEAR(wetted_length(g.mesh, b, Side::left), 1.0, 1e-12);
  EXPECT_NEAR(wetted_length(g.mesh, b, Side::other), 0.0, 1e-12);
}

TEST(GmshMesh, CircularHoleAreaConvergesAtSecondOrder) {
  json geo = {{"type", "block_with_hole"}, {"size", {1.0, 1.0}}, {"centre", {0.5, 0.5}},
              {"hole", {{"shape", "circle"}, {"size", 0.4}, {"offset", {0.0, 0.0}}}}};
  const double exact = 1.0 - M_PI * 0.04;
  const double e1 = std::abs(area(make_mesh(geo, 0.04, true).mesh) - exact);
  const double e2 = std::abs(area(make_mesh(geo, 0.02, true).mesh) - exact);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3);
}

TEST(GmshMesh, WalledChamberAndQuarterRing) {
  json chamber = {{"type", "walled_chamber"}, {"inner_size", {1.0, 0.1}}, {"wall", 0.02},
                  {"centre", {0.0, 0.0}}, {"open_end", "right"}};
  const GeneratedMesh c = make_mesh(chamber, 0.01, true);
  // open right end: the cavity (1.02 x 0.1 inside the walls) runs through the right wall
  EXPECT_NEAR(area(c.mesh), 1.04 * 0.14 - 1.02 * 0.1, 1e-12);
  const BoundaryEdges cb = boundary_edges(c.mesh, c.is_hole);
  EXPECT_NEAR(wetted_length(c.mesh, cb, Side::hole), 0.1 + 2 * 1.02, 1e-9);
  json ring = {{"type", "quarter_ring"}, {"inner_radius", 1.0}, {"outer_radius", 2.0}};
  const GeneratedMesh r = make_mesh(ring, 0.1, true);
  EXPECT_NEAR(area(r.mesh), M_PI * 3 / 4, 2e-2);
  const BoundaryEdges rb = boundary_edges(r.mesh, r.is_hole);
  EXPECT_NEAR(wetted_length(r.mesh, rb, Side::hole), M_PI / 2, 1e-2);
  EXPECT_NEAR(wetted_length(r.mesh, rb, Side::left), 1.0, 1e-12);
}

TEST(GmshMesh, ReadsAUserMeshAndRejectsBadOnes) {
  const auto dir = std::filesystem::temp_directory_path() / "blast_test_mesh";
  std::filesystem::create_directories(dir);
  // A valid 2-triangle mesh (MSH 2.2).
  const auto good = dir / "square.msh";
  std::ofstream(good) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n"
                         "3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n2\n1 2 2 0 1 1 2 3\n"
                         "2 2 2 0 1 1 4 3\n$EndElements\n";
  const Mesh m = read_msh(good, "solid.geometry.file");
  EXPECT_EQ(m.triangles(), 2u);
  EXPECT_NEAR(area(m), 1.0, 1e-14);  // the clockwise one was flipped
  // Missing.
  std::string msg = message_of([&] { read_msh(dir / "nope.msh", "solid.geometry.file"); });
  EXPECT_NE(msg.find("solid.geometry.file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  // Garbage.
  const auto bad = dir / "garbage.msh";
  std::ofstream(bad) << "this is not a mesh\n";
  msg = message_of([&] { read_msh(bad, "solid.geometry.file"); });
  EXPECT_NE(msg.find("garbage.msh"), std::string::npos) << msg;
  // Quadrangles are unsupported.
  const auto quad = dir / "quad.msh";
  std::ofstream(quad) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n"
                         "3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n1\n1 3 2 0 1 1 2 3 4\n$EndElements\n";
  msg = message_of([&] { read_msh(quad, "solid.geometry.file"); });
  EXPECT_NE(msg.find("unsupported"), std::string::npos) << msg;
}

TEST(GmshMesh, HoleTooLargeIsAUserError) {
  json geo = {{"type", "block_with_hole"}, {"size", {1.0, 1.0}}, {"centre", {0.0, 0.0}},
              {"hole", {{"shape", "square"}, {"size", 1.2}, {"offset", {0.0, 0.0}}}}};
  const std::string msg = message_of([&] { make_mesh(geo, 0.1, false); });
  EXPECT_NE(msg.find("solid.geometry.hole"), std::string::npos) << msg;
}

/// A bench: a 2.4 x 1 m block minus three circular holes of 0.1 m in a row and one square.
json three_holes() {
  json holes = json::array();
  for (const double x : {-0.8, 0.0, 0.8})
    holes.push_back({{"shape", "circle"}, {"size", 0.1}, {"offset", {x, 0.1}}});
  return {{"type", "block_with_holes"}, {"size", {2.4, 1.0}}, {"centre", {0.0, 0.0}},
          {"holes", holes}};
}

TEST(GmshMesh, ABlockWithThreeHolesHasEachHoleWallWetted) {
  const GeneratedMesh g = make_mesh(three_holes(), 0.02, true);
  const double exact = 2.4 - 3 * std::acos(-1.0) * 0.05 * 0.05;
  EXPECT_NEAR(area(g.mesh), exact, 2e-3 * exact);
  const BoundaryEdges b = boundary_edges(g.mesh, g.is_hole);
  // each hole's wall: the hole edges around it add up to its perimeter (polygon: a bit less)
  for (const double x : {-0.8, 0.0, 0.8}) {
    double l = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) {
      const double mx = 0.5 * (g.mesh.x[b.a[k]] + g.mesh.x[b.b[k]]);
      if (b.side[k] == Side::hole && std::abs(mx - x) < 0.1)
        l += std::hypot(g.mesh.x[b.b[k]] - g.mesh.x[b.a[k]], g.mesh.y[b.b[k]] - g.mesh.y[b.a[k]]);
    }
    EXPECT_NEAR(l, std::acos(-1.0) * 0.1, 0.01 * std::acos(-1.0) * 0.1) << "hole at x = " << x;
  }
  EXPECT_NEAR(wetted_length(g.mesh, b, Side::hole), 3 * std::acos(-1.0) * 0.1, 0.01);
  EXPECT_NEAR(wetted_length(g.mesh, b, Side::top), 2.4, 1e-9);
  EXPECT_EQ(wetted_length(g.mesh, b, Side::other), 0.0);
}

TEST(GmshMesh, HolesThatOverlapOrLeaveTheBlockAreUserErrors) {
  json geo = three_holes();
  geo["holes"][1]["offset"] = {-0.75, 0.1};  // 0.05 m from the first: the circles overlap
  std::string msg = message_of([&] { make_mesh(geo, 0.05, false); });
  EXPECT_NE(msg.find("solid.geometry.holes[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("solid.geometry.holes[1]"), std::string::npos) << msg;
  geo = three_holes();
  geo["holes"][2]["offset"] = {1.19, 0.0};
  msg = message_of([&] { make_mesh(geo, 0.05, false); });
  EXPECT_NE(msg.find("solid.geometry.holes[2]: a hole of size 0.1 m"), std::string::npos) << msg;
}

}  // namespace
}  // namespace blast::solid::mesh
