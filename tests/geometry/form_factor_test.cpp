#include "geometry/form_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "geometry/angle.h"
#include "geometry/polygon.h"
#include "core/rng.h"

namespace penumbra {
namespace {

// ARCHITECTURE §7 gives the oracle values rounded to 6 decimals (0.138532 is 0.13853161 exactly): they can
// only be matched to half a unit of the sixth decimal, 5e-7 (1e-6 relative for values near 0.5, 9e-6 for
// 0.055734). Where a closed form exists (Howell's catalogue) the computed value is also checked against
// it to 1e-9 relative, which is what "1e-6 relative" is meant to guarantee and more.
constexpr double kOracleRounding = 5e-7;
double oracleTolerance(double /*value*/) { return kOracleRounding; }
constexpr double kClosedFormRel = 1e-9;

/// Howell C-11: identical directly opposed parallel rectangles a × b at distance c.
double parallelRectangles(double a, double b, double c) {
  const double x = a / c, y = b / c, x2 = x * x, y2 = y * y;
  return 2 / (std::numbers::pi * x * y) *
         (0.5 * std::log((1 + x2) * (1 + y2) / (1 + x2 + y2)) + x * std::sqrt(1 + y2) * std::atan(x / std::sqrt(1 + y2)) +
          y * std::sqrt(1 + x2) * std::atan(y / std::sqrt(1 + x2)) - x * std::atan(x) - y * std::atan(y));
}

/// Howell C-14: from a w × l rectangle to an h × l rectangle sharing its edge of length l, at 90°.
double perpendicularRectangles(double w, double h, double l) {
  const double W = w / l, H = h / l, W2 = W * W, H2 = H * H, r = std::sqrt(W2 + H2);
  const double logTerm = std::log((1 + W2) * (1 + H2) / (1 + W2 + H2)) +
                         W2 * std::log(W2 * (1 + W2 + H2) / ((1 + W2) * (W2 + H2))) +
                         H2 * std::log(H2 * (1 + H2 + W2) / ((1 + H2) * (H2 + W2)));
  return (W * std::atan(1 / W) + H * std::atan(1 / H) - r * std::atan(1 / r) + 0.25 * logTerm) /
         (std::numbers::pi * W);
}
// Identities between two evaluations of the formula in double (additivity, orientation): rounding only.
constexpr double kRounding = 1e-13;

/// Axis-aligned rectangle [x0,x1]×[y0,y1] at height z, counter-clockwise about +z (up) or -z (down).
std::vector<Vec3> rectZ(double x0, double x1, double y0, double y1, double z, bool up) {
  if (up) return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  return {{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}};
}

std::vector<Vec3> reversed(std::vector<Vec3> v) { return {v.rbegin(), v.rend()}; }

/// Gauss–Legendre nodes and weights on [0, 1] (Newton on P_n from the Chebyshev guesses).
struct Gauss {
  std::vector<double> x, w;
};
Gauss gaussLegendre(int n) {
  Gauss g;
  g.x.resize(n);
  g.w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = 0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2 * k - 1) * z * p1 - (k - 1) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1);
      const double dz = p0 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    g.x[i] = 0.5 * (1 - z);
    g.w[i] = 1.0 / ((1 - z * z) * dp * dp);  // = 2/((1-z²)P'²) on [-1,1], halved for [0,1]
  }
  return g;
}

/// Area-to-area form factor F(A1 → A2) = (1/A1) ∫_{A1} F(dA_x → A2) dA_x over the rectangle
/// origin + s·u + t·v, (s, t) ∈ [0,1]², with normal n, by an n×n Gauss–Legendre rule. `gradeT` squares
/// the t coordinate (t = τ²) to smooth the integrand's t log t behaviour at an edge shared with A2.
double areaFormFactor(const Vec3& origin, const Vec3& u, const Vec3& v, const Vec3& n,
                      const std::vector<Vec3>& target, int order, bool gradeT = false) {
  const Gauss g = gaussLegendre(order);
  double sum = 0;
  for (int i = 0; i < order; ++i) {
    for (int j = 0; j < order; ++j) {
      double t = g.x[j], wt = g.w[j];
      if (gradeT) {
        wt *= 2 * t;
        t *= t;
      }
      sum += g.w[i] * wt * pointPolygonFormFactorClipped(origin + u * g.x[i] + v * t, n, target);
    }
  }
  return sum;  // the rule integrates over the unit square: the mean over A1
}

TEST(GaussLegendre, IntegratesPolynomialsExactly) {
  const Gauss g = gaussLegendre(8);
  double s = 0;
  for (int i = 0; i < 8; ++i) s += g.w[i] * std::pow(g.x[i], 15);
  EXPECT_NEAR(s, 1.0 / 16, 1e-15);
}

TEST(FormFactor, SignConventionLightFacingPoint) {
  // A light above x facing down, listed counter-clockwise about its own normal (−z): positive
  const std::vector<Vec3> light = rectZ(0, 1, 0, 1, 1, /*up=*/false);
  EXPECT_LT(newellNormal(light).z, 0);
  const double f = pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, light);
  EXPECT_GT(f, 0);
  EXPECT_NEAR(pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, reversed(light)), -f, kRounding);
  // Rotating the start vertex changes nothing
  std::vector<Vec3> rotated = {light[2], light[3], light[0], light[1]};
  EXPECT_NEAR(pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rotated), f, kRounding);
}

TEST(FormFactor, PointToCornerSquareHowellB3) {
  // Unit square at distance 1, receiver normal through a corner: 0.138532
  const double f = pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rectZ(0, 1, 0, 1, 1, false));
  EXPECT_NEAR(f, 0.138532, oracleTolerance(0.138532));
  // Closed form (Howell B-3): (1/2π)(X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²)))
  const double a = 1 / std::sqrt(2.0) * std::atan(1 / std::sqrt(2.0));
  EXPECT_NEAR(f, 2 * a / (2 * std::numbers::pi), kRounding);
}

TEST(FormFactor, PointToCentredSquare) {
  const double f = pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rectZ(-1, 1, -1, 1, 1, false));
  EXPECT_NEAR(f, 0.554126, oracleTolerance(0.554126));
  EXPECT_NEAR(f, 4 * pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rectZ(0, 1, 0, 1, 1, false)), kRounding);
}

TEST(FormFactor, FloorPointToPerpendicularWall) {
  // Element at the origin facing +z; wall y = 1, x ∈ [0,1], z ∈ [0,1], facing −y: 0.055734
  const std::vector<Vec3> wall = {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}};
  EXPECT_LT(newellNormal(wall).y, 0);
  const double f = pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, wall);
  EXPECT_NEAR(f, 0.055734, oracleTolerance(0.055734));
  // Closed form (Howell B-2 with X = a/b = 1, Y = c/b = 1): (1/2π)(atan(1/Y) − Y/√(X²+Y²) atan(1/√(X²+Y²)))
  const double closed = (std::atan(1.0) - std::atan(1 / std::sqrt(2.0)) / std::sqrt(2.0)) / (2 * std::numbers::pi);
  EXPECT_NEAR(f, closed, kClosedFormRel * f);
}

TEST(FormFactor, ParallelOpposedSquaresHowellC11) {
  struct Case {
    double a, b, d, expected;
  };
  for (const Case& c : {Case{1, 1, 1, 0.199825}, Case{2, 1, 1, 0.285875}, Case{1, 1, 0.5, 0.415253}}) {
    // Receiver [0,a]×[0,b] at z = 0 facing up, emitter directly above facing down
    const std::vector<Vec3> target = rectZ(0, c.a, 0, c.b, c.d, false);
    const double f = areaFormFactor({0, 0, 0}, {c.a, 0, 0}, {0, c.b, 0}, {0, 0, 1}, target, 64);
    EXPECT_NEAR(f, c.expected, oracleTolerance(c.expected)) << c.a << "x" << c.b << " at " << c.d;
    EXPECT_NEAR(f, parallelRectangles(c.a, c.b, c.d), kClosedFormRel * f);
  }
}

TEST(FormFactor, PerpendicularRectanglesSharingAnEdgeHowellC14) {
  struct Case {
    double w, h, l, expected;
  };
  for (const Case& c : {Case{1, 1, 1, 0.200044}, Case{1, 2, 1, 0.232853}, Case{2, 1, 1, 0.116426}}) {
    // A1: x ∈ [0,l], y ∈ [0,w] at z = 0 facing +z; A2: x ∈ [0,l], z ∈ [0,h] at y = 0 facing +y.
    const std::vector<Vec3> a2 = {{0, 0, 0}, {0, 0, c.h}, {c.l, 0, c.h}, {c.l, 0, 0}};
    EXPECT_GT(newellNormal(a2).y, 0);
    const double f = areaFormFactor({0, 0, 0}, {c.l, 0, 0}, {0, c.w, 0}, {0, 0, 1}, a2, 64, /*gradeT=*/true);
    EXPECT_NEAR(f, c.expected, oracleTolerance(c.expected)) << c.w << "," << c.h << "," << c.l;
    // The integrand is singular (t log t) along the shared edge and at its ends: even graded, the 64²
    // rule is good to ~2e-8 relative here
    EXPECT_NEAR(f, perpendicularRectangles(c.w, c.h, c.l), 1e-7 * f);
  }
}

TEST(FormFactor, ReciprocityOfPerpendicularRectangles) {
  // A1 F12 = A2 F21 for A1 = 1×1 (z = 0) and A2 = 1×2 (y = 0)
  const std::vector<Vec3> a1 = rectZ(0, 1, 0, 1, 0, true);
  const std::vector<Vec3> a2 = {{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 0}};
  const double f12 = areaFormFactor({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, a2, 64, true);
  const double f21 = areaFormFactor({0, 0, 0}, {1, 0, 0}, {0, 0, 2}, {0, 1, 0}, a1, 64, true);
  EXPECT_NEAR(1 * f12, 2 * f21, 1e-7);
}

TEST(FormFactor, OccluderConfigurationAsRegionWithHole) {
  // The §7 occluder configuration, from the region V = source minus the occluder's central projection:
  // at the origin the occluder [−¼,¼]² at z = 1 projects to the hole [−½,½]² on the source plane z = 2.
  const std::vector<Vec3> source = rectZ(-1, 1, -1, 1, 2, false);
  const std::vector<std::vector<Vec3>> atOrigin = {source, reversed(rectZ(-0.5, 0.5, -0.5, 0.5, 2, false))};
  EXPECT_NEAR(pointRegionFormFactor({0, 0, 0}, {0, 0, 1}, atOrigin), 0.165979, oracleTolerance(0.165979));
  // At (0.6, 0.3, 0) it projects to [−1.1,−0.1]×[−0.8,0.2]: a notch cut from the source's edge x = −1
  const Vec3 p{0.6, 0.3, 0};
  const double f = pointPolygonFormFactor(p, {0, 0, 1}, source) -
                   pointPolygonFormFactor(p, {0, 0, 1}, rectZ(-1, -0.1, -0.8, 0.2, 2, false));
  EXPECT_NEAR(f, 0.175585, oracleTolerance(0.175585));
}

TEST(FormFactor, PolygonWithHoleEqualsDifference) {
  // 2×2 square minus a centred 1×1 square, at several points and normals
  const std::vector<Vec3> outer = rectZ(-1, 1, -1, 1, 1.5, false);
  const std::vector<Vec3> inner = rectZ(-0.5, 0.5, -0.5, 0.5, 1.5, false);
  const std::vector<std::vector<Vec3>> region = {outer, reversed(inner)};
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.3, -0.7, 0.2}, Vec3{2, 1, -1}}) {
    for (const Vec3& n : {Vec3{0, 0, 1}, normalize(Vec3{0.3, 0.2, 1}), normalize(Vec3{-1, 0, 0.5})}) {
      const double expected = pointPolygonFormFactorClipped(x, n, outer) - pointPolygonFormFactorClipped(x, n, inner);
      EXPECT_NEAR(pointRegionFormFactorClipped(x, n, region), expected, kRounding);
    }
  }
  // The same region as one non-convex loop (a slit from the outer to the inner boundary): equal too
  const std::vector<Vec3> slit = {outer[0], inner[0], inner[3], inner[2], inner[1], inner[0],
                                  outer[0], outer[1], outer[2], outer[3]};
  EXPECT_NEAR(pointPolygonFormFactor({0.1, 0.2, 0}, {0, 0, 1}, slit),
              pointRegionFormFactor({0.1, 0.2, 0}, {0, 0, 1}, region), kRounding);
}

TEST(FormFactor, NonConvexLoopEqualsSumOfParts) {
  // An L-shape = [0,2]×[0,1] ∪ [0,1]×[1,2] at z = 1, facing down
  const std::vector<Vec3> l = {{0, 0, 1}, {0, 2, 1}, {1, 2, 1}, {1, 1, 1}, {2, 1, 1}, {2, 0, 1}};
  EXPECT_LT(newellNormal(l).z, 0);
  const Vec3 x{0.4, 0.3, 0}, n = normalize(Vec3{0.1, -0.2, 1});
  const double parts = pointPolygonFormFactor(x, n, rectZ(0, 2, 0, 1, 1, false)) +
                       pointPolygonFormFactor(x, n, rectZ(0, 1, 1, 2, 1, false));
  EXPECT_NEAR(pointPolygonFormFactor(x, n, l), parts, kRounding);
}

TEST(FormFactor, EdgeCollinearWithPointContributesZero) {
  // x on the line of an edge (in the polygon's plane extension): no NaN, and equal to the value from
  // a point a hair away
  // Receiver point x = (0,0,0) and an edge whose line passes through x: (0,1,0)→(0,2,0) points away
  const std::vector<Vec3> tri = {{0, 1, 0}, {0, 2, 0}, {0, 1.5, 1}};
  const double f0 = pointPolygonFormFactor({0, 0, 0}, {1, 0, 0}, tri);
  const double f1 = pointPolygonFormFactor({1e-9, 0, 0}, {1, 0, 0}, tri);
  EXPECT_TRUE(std::isfinite(f0));
  EXPECT_NEAR(f0, f1, 1e-8);
  // A degenerate (zero-area) loop through x gives 0
  EXPECT_EQ(pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), 0.0);
  // A vertex at x itself: its two edges pass through x and contribute 0; the opposite edge the rest
  const double atVertex = pointPolygonFormFactor({0, 0, 0}, {0, 0, 1}, std::vector<Vec3>{{0, 0, 0}, {1, 0, 1}, {0, 1, 1}});
  EXPECT_TRUE(std::isfinite(atVertex));
}

TEST(ClipToHalfSpace, KeepsFrontPartAndOnPlaneVertices) {
  const Vec3 x{0, 0, 0}, n{0, 0, 1};
  // Wholly in front: unchanged; wholly behind: empty
  const std::vector<Vec3> front = rectZ(0, 1, 0, 1, 1, false);
  EXPECT_EQ(clipToHalfSpace(front, x, n), front);
  EXPECT_TRUE(clipToHalfSpace(rectZ(0, 1, 0, 1, -1, false), x, n).empty());
  // A vertical square z ∈ [−1, 1]: the upper half, with its two crossing points
  const std::vector<Vec3> wall = {{0, 1, -1}, {0, 1, 1}, {1, 1, 1}, {1, 1, -1}};
  const std::vector<Vec3> clipped = clipToHalfSpace(wall, x, n);
  ASSERT_EQ(clipped.size(), 4u);
  EXPECT_NEAR(polygonArea(clipped), 1.0, kRounding);
  for (const Vec3& v : clipped) EXPECT_GE(v.z, 0);
  // Vertices exactly on the plane are kept once, not duplicated
  const std::vector<Vec3> touching = {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}};
  EXPECT_EQ(clipToHalfSpace(touching, x, n), touching);
  // An edge lying in the plane with the rest behind: nothing of positive area
  const std::vector<Vec3> below = {{0, 1, 0}, {1, 1, 0}, {1, 1, -1}, {0, 1, -1}};
  EXPECT_TRUE(clipToHalfSpace(below, x, n).empty());
}

TEST(FormFactor, PolygonStraddlingTheTangentPlane) {
  // The wall of FloorPointToPerpendicularWall extended below the floor to z = −1: only z ≥ 0 counts
  const std::vector<Vec3> wall = {{0, 1, -1}, {1, 1, -1}, {1, 1, 1}, {0, 1, 1}};
  const double f = pointPolygonFormFactorClipped({0, 0, 0}, {0, 0, 1}, wall);
  EXPECT_NEAR(f, 0.055734, oracleTolerance(0.055734));
  // A light straddling a tilted receiver's tangent plane, against a Gauss–Legendre rule over its front
  // part: with n ∝ (1, 0, 0.4) at x = (0.2, 0.1, 0), the horizon on the light plane z = 1 is the line
  // y.x = −0.2, so the front part is [−0.2, 1] × [−1, 1] and the integrand is smooth there.
  const std::vector<Vec3> light = rectZ(-1, 1, -1, 1, 1, false);
  const Vec3 x{0.2, 0.1, 0}, n = normalize(Vec3{1, 0, 0.4});
  const Gauss g = gaussLegendre(64);
  double quad = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Vec3 y{-0.2 + 1.2 * g.x[i], -1 + 2 * g.x[j], 1};
      const Vec3 d = y - x;
      const double r2 = lengthSquared(d);
      // cosθ_x = n·d / r; the light faces −z, so cosθ_y = (x − y)·(−z) / r = d.z / r
      quad += 1.2 * 2 * g.w[i] * g.w[j] * dot(n, d) * d.z / (std::numbers::pi * r2 * r2);
    }
  }
  EXPECT_NEAR(pointPolygonFormFactorClipped(x, n, light), quad, 1e-12);
  EXPECT_LT(pointPolygonFormFactorClipped(x, n, light), pointPolygonFormFactor(x, {0, 0, 1}, light));
}

// subtendedAngle replaces glibc's atan2 in Lambert's formula: it must agree with it to a few units in
// the last place of π (1e-15 absolute; measured 4.4e-16) over every range reduction branch, eight decades
// of s/c both signs of c, and the special values.
TEST(SubtendedAngle, AgreesWithAtan2) {
  Rng rng(15);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double s = rng.uniform() * std::pow(10.0, 8 * rng.uniform() - 4);
    const double c = (2 * rng.uniform() - 1) * std::pow(10.0, 2 * rng.uniform() - 1);
    worst = std::max(worst, std::fabs(subtendedAngle(s, c) - std::atan2(s, c)));
  }
  EXPECT_LT(worst, 1e-15);
  for (double t : {0.0, 1e-300, 1e-8, 0.5, 0.66, 0.6600000001, 1.0, 2.41421356237309504880, 2.5, 1e8, 1e300}) {
    EXPECT_NEAR(subtendedAngle(t, 1.0), std::atan2(t, 1.0), 1e-15) << t;
    EXPECT_NEAR(subtendedAngle(t, -1.0), std::atan2(t, -1.0), 1e-15) << t;
  }
  EXPECT_EQ(subtendedAngle(0, 1), 0.0);
  EXPECT_EQ(subtendedAngle(0, -1), std::numbers::pi);
  EXPECT_EQ(subtendedAngle(1, 0), std::numbers::pi / 2);
}

// angleOverSine (γ/s without a square root for edges under 33°) against atan2(s, c)/s: 1e-15 relative,
// on both sides of its branch (t = s/c = 0.66) and over eight decades of s/c.
TEST(SubtendedAngle, AngleOverSineAgreesWithAtan2) {
  Rng rng(17);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double s = rng.uniform() * std::pow(10.0, 8 * rng.uniform() - 4);
    const double c = (2 * rng.uniform() - 1) * std::pow(10.0, 2 * rng.uniform() - 1);
    if (!(s > 0)) continue;
    const double reference = std::atan2(s, c) / s;
    worst = std::max(worst, std::fabs(angleOverSine(s * s, c) - reference) / reference);
  }
  EXPECT_LT(worst, 1e-15);
  for (double t : {1e-8, 0.5, 0.6599999999, 0.66, 0.6600000001, 1.0})
    EXPECT_NEAR(angleOverSine(t * t, 1.0), std::atan2(t, 1.0) / t, 1e-15 * std::atan2(t, 1.0) / t) << t;
}

// Lambert's formula with subtendedAngle against the same sum with std::atan2, on random quads near and
// far (the form factors of the solver's links): 1e-11 relative, the rounding of a sum that cancels to (size/distance)² of its terms at 100 m.
TEST(FormFactor, SubtendedAngleMatchesAtan2Lambert) {
  Rng rng(16);
  for (int i = 0; i < 2000; ++i) {
    const double dist = std::pow(10.0, 3 * rng.uniform() - 1);
    std::vector<Vec3> loop;
    const double z = dist, w = 0.1 + rng.uniform(), h = 0.1 + rng.uniform(), ox = rng.uniform() - 0.5;
    loop = rectZ(ox, ox + w, -h / 2, h / 2, z, false);
    const Vec3 x{0, 0, 0}, n{0, 0, 1};
    double reference = 0;
    for (size_t k = 0; k < loop.size(); ++k) {
      const Vec3 r0 = loop[(k + loop.size() - 1) % loop.size()] - x, r1 = loop[k] - x;
      const Vec3 c = cross(r1, r0);
      const double s = length(c);
      reference += std::atan2(s, dot(r0, r1)) * dot(n, c) / s;
    }
    reference /= 2 * std::numbers::pi;
    EXPECT_NEAR(pointPolygonFormFactor(x, n, loop), reference, 1e-11 * std::fabs(reference)) << i;
  }
}

}  // namespace
}  // namespace penumbra
