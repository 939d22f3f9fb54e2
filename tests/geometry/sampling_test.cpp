#include "geometry/sampling.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "core/rng.h"
#include "geometry/polygon.h"
#include "geometry/vec2.h"

namespace penumbra {
namespace {

/// Mean of weight and of weight × point over a stratified grid: ∫ dA and ∫ p dA.
void integrate(const PolygonSampler& s, int n, double& area, Vec3& moment) {
  Rng rng(7);
  area = 0;
  moment = {};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const PolygonSample ps = s.sample((i + rng.uniform()) / n, (j + rng.uniform()) / n);
      area += ps.weight;
      moment += ps.point * ps.weight;
    }
  }
  area /= n * n;
  moment = moment / (n * n);
}

TEST(PolygonSampler, QuadAndFanIntegrateAreaAndCentroid) {
  // A non-parallelogram convex quad and a convex pentagon, in a plane tilted out of the coordinate planes
  const Vec3 o{0.3, -0.2, 1}, e1 = normalize(Vec3{1, 0.2, 0.3}), e2 = normalize(cross(Vec3{0.1, 0.3, 1}, e1));
  auto planar = [&](std::vector<Vec2> uv) {
    std::vector<Vec3> v;
    for (auto [a, b] : uv) v.push_back(o + e1 * a + e2 * b);
    return v;
  };
  const std::vector<std::vector<Vec3>> polygons = {planar({{0, 0}, {2, 0}, {1.5, 1}, {0.2, 1.4}}),
                                                   planar({{0, 0}, {1, 0}, {1.5, 0.8}, {0.6, 1.5}, {-0.3, 0.7}})};
  for (const std::vector<Vec3>& v : polygons) {
    const PolygonSampler s(v);
    double area;
    Vec3 moment;
    integrate(s, 400, area, moment);
    // Stratified jittered estimates of smooth integrands: error O(n^-2) ≈ 1e-5 here
    EXPECT_NEAR(area, polygonArea(v), 1e-3 * polygonArea(v));
    const Vec3 c = moment / area;
    EXPECT_NEAR(distance(c, polygonCentroid(v)), 0, 1e-3);
  }
}

TEST(PolygonSampler, PointsLieOnTheTriangle) {
  const std::vector<Vec3> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const PolygonSampler s(tri);
  Rng rng(3);
  for (int k = 0; k < 1000; ++k) {
    const PolygonSample ps = s.sample(rng.uniform(), rng.uniform());
    EXPECT_GE(ps.point.x, -1e-15);
    EXPECT_GE(ps.point.y, -1e-15);
    EXPECT_LE(ps.point.x + ps.point.y, 1 + 1e-15);
    EXPECT_DOUBLE_EQ(ps.weight, 0.5);
  }
}

}  // namespace
}  // namespace penumbra
