// Connected pieces of the mesh: separate rectangles, a mesh cut along a split node line,
// isolated triangles, and the numbering by first appearance.
#include "solid_solver/fragments/label.hpp"

#include "solid_solver/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace blast::solid::fragments {
namespace {

/// Appends `b` to `a`, shifting b's node indices past a's nodes (no node shared).
mesh::Mesh concatenate(mesh::Mesh a, const mesh::Mesh& b) {
  const auto offset = static_cast<std::int32_t>(a.nodes());
  a.x.insert(a.x.end(), b.x.begin(), b.x.end());
  a.y.insert(a.y.end(), b.y.begin(), b.y.end());
  for (const std::int32_t n : b.tri) a.tri.push_back(n + offset);
  return a;
}

/// Splits the nodes on the line x = xs: triangles whose centroid lies right of it get fresh
/// copies of those nodes, as fracture's node splitting does along a crack.
void split_along_x(mesh::Mesh& m, double xs) {
  std::vector<std::int32_t> copy(m.nodes(), -1);
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    const auto t = m.triangle(e);
    const double xc = (m.x[t[0]] + m.x[t[1]] + m.x[t[2]]) / 3;
    if (xc < xs) continue;
    for (int c = 0; c < 3; ++c) {
      const std::int32_t n = t[c];
      if (std::abs(m.x[n] - xs) > 1e-12) continue;
      if (copy[n] < 0) copy[n] = m.add_node(m.x[n], m.y[n]);
      m.tri[3 * e + c] = copy[n];
    }
  }
}

TEST(Label, OneRectangleIsOneFragment) {
  const auto m = mesh::structured_rectangle(0, 0, 2, 1, 8, 4);
  const Labels l = label(m.tri, m.nodes());
  EXPECT_EQ(l.count, 1);
  ASSERT_EQ(l.id.size(), m.triangles());
  for (const auto id : l.id) EXPECT_EQ(id, 0);
}

TEST(Label, TwoSeparateRectanglesAreTwoFragments) {
  const auto a = mesh::structured_rectangle(0, 0, 1, 1, 3, 3);
  const auto b = mesh::structured_rectangle(2, 0, 1, 2, 2, 4);
  const auto m = concatenate(a, b);
  const Labels l = label(m.tri, m.nodes());
  ASSERT_EQ(l.count, 2);
  for (std::size_t e = 0; e < m.triangles(); ++e)
    EXPECT_EQ(l.id[e], e < a.triangles() ? 0 : 1) << "triangle " << e;
}

TEST(Label, ASplitNodeLineCutsTheMeshInTwo) {
  auto m = mesh::structured_rectangle(0, 0, 4, 2, 8, 4);
  EXPECT_EQ(label(m.tri, m.nodes()).count, 1);
  split_along_x(m, 1.5);
  const Labels l = label(m.tri, m.nodes());
  ASSERT_EQ(l.count, 2);
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    const auto t = m.triangle(e);
    const double xc = (m.x[t[0]] + m.x[t[1]] + m.x[t[2]]) / 3;
    EXPECT_EQ(l.id[e], xc < 1.5 ? 0 : 1) << "triangle " << e;
  }
}

TEST(Label, TwoSplitLinesMakeThreePiecesNumberedByFirstAppearance) {
  auto m = mesh::structured_rectangle(0, 0, 3, 1, 6, 2);
  split_along_x(m, 2.0);
  split_along_x(m, 1.0);
  const Labels l = label(m.tri, m.nodes());
  ASSERT_EQ(l.count, 3);
  // Fragment ids appear in increasing order the first time each is met.
  std::int32_t next = 0;
  std::set<std::int32_t> seen;
  for (const auto id : l.id) {
    if (seen.insert(id).second) {
      EXPECT_EQ(id, next++);
    }
  }
}

TEST(Label, IsolatedTrianglesAndUnusedNodes) {
  // Three triangles on nodes 0..8 with no shared node; nodes 9 and 10 unused; then a fourth
  // triangle that joins the first and the third through nodes 1 and 7.
  std::vector<std::int32_t> tri = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  Labels l = label(tri, 11);
  EXPECT_EQ(l.count, 3);
  EXPECT_EQ(l.id, (std::vector<std::int32_t>{0, 1, 2}));
  tri.insert(tri.end(), {1, 7, 10});
  l = label(tri, 11);
  EXPECT_EQ(l.count, 2);
  EXPECT_EQ(l.id, (std::vector<std::int32_t>{0, 1, 0, 0}));
}

TEST(Label, EmptyMeshHasNoFragments) {
  const Labels l = label({}, 0);
  EXPECT_EQ(l.count, 0);
  EXPECT_TRUE(l.id.empty());
}

TEST(Label, DoesNotDependOnTheNodeNumbering) {
  auto m = mesh::structured_rectangle(0, 0, 4, 2, 8, 4);
  split_along_x(m, 2.0);
  const Labels before = label(m.tri, m.nodes());
  mesh::Mesh r = m;
  const std::int32_t n = static_cast<std::int32_t>(r.nodes());
  for (auto& v : r.tri) v = n - 1 - v;  // reverse the node numbering
  const Labels after = label(r.tri, r.nodes());
  EXPECT_EQ(after.count, before.count);
  EXPECT_EQ(after.id, before.id);
}

}  // namespace
}  // namespace blast::solid::fragments
