// The one polygon clipper (geometry/clip.h) and the dominant-axis frame (geometry/vec2.h), against
// independent answers: analytic areas of cut squares and discs, and brute-force point-in-polygon counts.
#include "geometry/clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "geometry/polygon.h"
#include "geometry/vec2.h"

namespace penumbra {
namespace {

double shoelace(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += p[i][0] * p[(i + 1) % p.size()][1] - p[(i + 1) % p.size()][0] * p[i][1];
  return 0.5 * a;
}

/// Brute-force point in convex counter-clockwise polygon: on the left of every edge (no clipping involved).
bool insideConvex(const std::vector<Vec2>& p, const Vec2& q) {
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % p.size()];
    if ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]) < 0) return false;
  }
  return true;
}

// Areas of a few units are computed from O(10) double operations: 1e-14 is rounding.
constexpr double kAreaRounding = 1e-14;

TEST(Clip, UnitSquareCutByLinesHasTheAnalyticArea) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  // Keep x ≤ c: area c
  for (double c : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const auto out = clipLoopToHalfSpace(square, [&](const Vec2& p) { return c - p[0]; });
    EXPECT_NEAR(shoelace(out), c, kAreaRounding) << c;
  }
  // Keep x + y ≤ s: area s²/2 for s ≤ 1, 1 − (2 − s)²/2 above
  for (double s : {0.3, 1.0, 1.5}) {
    const auto out = clipLoopToHalfSpace(square, [&](const Vec2& p) { return s - p[0] - p[1]; });
    const double expected = s <= 1 ? s * s / 2 : 1 - (2 - s) * (2 - s) / 2;
    EXPECT_NEAR(shoelace(out), expected, kAreaRounding) << s;
  }
}

TEST(Clip, OutputOrderAndSharedCrossings) {
  // Each kept vertex, then the crossing on its outgoing edge, from loop[0]; the two sides of a cut share
  // the crossing points bit for bit.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  auto left = [](const Vec2& p) { return 0.25 - p[0]; };  // dyadic: every crossing is exact
  auto right = [](const Vec2& p) { return p[0] - 0.25; };
  const auto a = clipLoopToHalfSpace(square, left), b = clipLoopToHalfSpace(square, right);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(a[0], (Vec2{0, 0}));
  EXPECT_EQ(a[1], (Vec2{0.25, 0}));
  EXPECT_EQ(a[3], (Vec2{0, 1}));
  EXPECT_EQ(b[0], (Vec2{0.25, 0}));  // the crossing of edge (0, 1), then vertex 1
  EXPECT_EQ(b[1], (Vec2{1, 0}));
  EXPECT_EQ(a[1], b[0]);
  EXPECT_EQ(a[2], b[3]);
}

TEST(Clip, EpsKeepsNearVerticesAndAddsNoCrossingWithinIt) {
  const std::vector<Vec2> tri{{0, 0}, {1, 0}, {0, 1}};
  // Vertex (1, 0) is 1e-9 on the wrong side of x ≤ 1 − 1e-9: within eps = 1e-8 it is kept, and the edges
  // into it cross nothing.
  auto value = [](const Vec2& p) { return (1 - 1e-9) - p[0]; };
  EXPECT_EQ(clipLoopToHalfSpace(tri, value, 1e-8).size(), 3u);
  EXPECT_EQ(clipLoopToHalfSpace(tri, value, 0.0).size(), 4u);
  // Wholly outside: nothing; wholly inside: the loop itself
  EXPECT_TRUE(clipLoopToHalfSpace(tri, [](const Vec2& p) { return -1 - p[0]; }).empty());
  EXPECT_EQ(clipLoopToHalfSpace(tri, [](const Vec2& p) { return 2 - p[0]; }), tri);
}

TEST(Clip, RandomConvexPolygonsCutByHalfPlanesAgreeWithPointSampling) {
  // A regular 12-gon cut by random lines: the clipped area against the fraction of 20 000 uniform points
  // of the bounding square that lie in both (brute force, no clipping). Binomial σ of the fraction
  // ≤ sqrt(0.25 / 20 000) = 0.0035 of the square's area 4: 5σ = 0.07.
  std::vector<Vec2> poly;
  for (int k = 0; k < 12; ++k) {
    const double t = 2 * std::numbers::pi * k / 12;
    poly.push_back({std::cos(t), std::sin(t)});
  }
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const double t = 2 * std::numbers::pi * rng.uniform(), c = 1.6 * rng.uniform() - 0.8;
    const Vec2 m{std::cos(t), std::sin(t)};
    auto value = [&](const Vec2& p) { return c - (m[0] * p[0] + m[1] * p[1]); };
    const auto out = clipLoopToHalfSpace(poly, value);
    int hits = 0;
    const int samples = 20000;
    for (int s = 0; s < samples; ++s) {
      const Vec2 q{2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
      hits += insideConvex(poly, q) && value(q) >= 0;
    }
    EXPECT_NEAR(shoelace(out), 4.0 * hits / samples, 0.07) << trial;
  }
}

TEST(Clip, DiscCutByAChordHasTheCircularSegmentArea) {
  // A 4096-gon inscribed in the unit circle, cut at x ≤ c: the circular segment's area
  // acos(−c) + c sqrt(1 − c²), less the polygon's shortfall from the disc (≤ π − area(4096-gon) ≈ 1.2e-6).
  std::vector<Vec3> poly;
  const int n = 4096;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    poly.push_back({std::cos(t), std::sin(t), 0.5});
  }
  for (double c : {-0.5, 0.0, 0.7}) {
    const auto out = clipLoopToHalfSpace(poly, [&](const Vec3& p) { return c - p.x; });
    const double expected = std::acos(-c) + c * std::sqrt(1 - c * c);
    EXPECT_NEAR(polygonArea(out), expected, 1.3e-6) << c;
    for (const Vec3& p : out) EXPECT_EQ(p.z, 0.5);  // the cut stays in the loop's plane
  }
}

TEST(AxisFrame, OrientedFrameSeesPolygonsFromTheFront) {
  // A triangle counter-clockwise about each of many normals (the six axis directions and random ones)
  // has positive area in the oriented frame; the unoriented frame mirrors it exactly when the dropped
  // component is negative; lift inverts the map on the plane.
  Rng rng(3);
  std::vector<Vec3> normals{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 50; ++k)
    normals.push_back(normalize(Vec3{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1}));
  for (const Vec3& n : normals) {
    const Vec3 a = anyOrthogonal(n), b = cross(n, a);  // (a, b, n) right-handed
    const Vec3 o{0.3, -0.2, 0.7};
    const std::vector<Vec3> tri{o, o + a, o + b};  // counter-clockwise about n
    const AxisFrame f = AxisFrame::oriented(n), g = AxisFrame::unoriented(n);
    EXPECT_GT(cross2(f(tri[0]), f(tri[1]), f(tri[2])), 0);
    const double gArea = cross2(g(tri[0]), g(tri[1]), g(tri[2]));
    EXPECT_EQ(gArea < 0, n[g.drop] < 0);
    EXPECT_EQ(g.mirrored(n), n[g.drop] < 0);
    EXPECT_FALSE(f.mirrored(n));
    // The projected area is the true area times |n[drop]| (the dropped axis is the dominant one, so the
    // projection never degenerates: |n[drop]| ≥ 1/√3)
    EXPECT_NEAR(0.5 * std::fabs(gArea), 0.5 * std::fabs(n[g.drop]), 1e-14);
    EXPECT_GE(std::fabs(n[g.drop]), 1 / std::sqrt(3.0) - 1e-15);
    const double offset = dot(n, o);
    for (const Vec3& p : tri) {
      for (const AxisFrame& h : {f, g}) {
        const Vec3 q = h.lift(h(p), n, offset);
        EXPECT_NEAR(distance(q, p), 0, 1e-14);  // coordinates copied, the dropped one recomputed
      }
    }
  }
}

}  // namespace
}  // namespace penumbra
