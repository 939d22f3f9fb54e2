#include "render/leaf_triangles.h"

#include <gtest/gtest.h>

#include <set>

namespace penumbra {
namespace {

double area(const std::vector<Vec3>& p, const std::array<int, 3>& t) {
  return 0.5 * length(cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]));
}

/// Every ring point is a triangle vertex, every triangle has area and faces the ring's way (+z), and
/// together they cover the ring's area.
void expectConforming(const std::vector<Vec3>& ring, double ringArea) {
  const auto tris = triangulateLeafRing(ring);
  std::set<int> used;
  double sum = 0;
  for (const auto& t : tris) {
    EXPECT_GT(cross(ring[t[1]] - ring[t[0]], ring[t[2]] - ring[t[0]]).z, 1e-12);
    sum += area(ring, t);
    used.insert(t.begin(), t.end());
  }
  EXPECT_EQ(used.size(), ring.size());
  EXPECT_NEAR(sum, ringArea, 1e-12);
  EXPECT_EQ(tris.size(), ring.size() - 2);
}

TEST(LeafTriangles, QuadWithTVerticesOnEverySide) {
  // A fan from any corner would put the T-vertices of that corner's two sides inside its triangles' edges
  expectConforming({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 0.25, 0}, {1, 0.5, 0}, {1, 0.75, 0}, {1, 1, 0},
                    {0.5, 1, 0}, {0, 1, 0}, {0, 0.5, 0}},
                   1.0);
}

TEST(LeafTriangles, TriangleWithTVerticesOnOneSide) {
  // Cutting the corner opposite the T-vertices first would leave a segment of collinear points
  expectConforming({{0, 0, 0}, {0.25, 0, 0}, {0.5, 0, 0}, {0.75, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 0.5);
}

TEST(LeafTriangles, PlainQuadAndTriangle) {
  expectConforming({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}}, 2.0);
  expectConforming({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 0.5);
}

}  // namespace
}  // namespace penumbra
