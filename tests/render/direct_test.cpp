#include "render/direct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scenes.h"

using namespace penumbra;
using namespace penumbra::test;

namespace {

/// Point-to-parallel-rectangle form factors (Cohen & Wallace 1993, table of analytic form factors):
/// a unit square at distance 1 with the receiver's normal through a corner, and a 2 × 2 square centred
/// above the receiver at distance 1 (four such corner squares).
constexpr double kCornerUnitSquare = 0.138532;
constexpr double kCentred2x2Square = 0.554126;
/// The constants above are given to 6 digits.
constexpr double kOracleDigits = 1e-6;

/// Receiver: a floor tile at z = 0 facing up, and a point on it.
struct LightRig {
  Scene scene;
  int receiver = -1;
  int light = -1;
  Rgb ke{2, 3, 5};
  SurfacePoint at(const Vec3& p) const { return SurfacePoint{receiver, p, {0, 0, 1}, true}; }
};

LightRig rig(double x0, double y0, double x1, double y1, bool lightFacingDown = true) {
  LightRig r;
  int floorMat = addMaterial(r.scene, Rgb(0.5));
  int lightMat = addMaterial(r.scene, Rgb(0), r.ke);
  r.receiver = addPolygon(r.scene, rectangleZ(-3, -3, 3, 3, 0, true), floorMat);
  r.light = addPolygon(r.scene, rectangleZ(x0, y0, x1, y1, 1, !lightFacingDown), lightMat);
  return r;
}

/// Mean and standard error of the mean of `runs` independent estimates of channel 0 divided by Ke.r.
struct Estimate {
  double mean = 0, standardError = 0;
};
/// Lambert's contour formula for the form factor from a point with normal n to an unoccluded polygon
/// wholly in front of it: F = (1/2π) |Σ_i β_i n · (R_i × R_{i+1}) / |R_i × R_{i+1}||, β_i the angle
/// between R_i and R_{i+1} (Sillion & Puech 1994, eq. 3.53).
double lambertFormFactor(const Vec3& p, const Vec3& n, const std::vector<Vec3>& polygon) {
  double sum = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    Vec3 a = polygon[i] - p, b = polygon[(i + 1) % polygon.size()] - p;
    Vec3 c = cross(a, b);
    double beta = std::atan2(length(c), dot(a, b));
    sum += beta * dot(n, c) / length(c);
  }
  return std::fabs(sum) / (2 * std::numbers::pi);
}

Estimate estimateFormFactor(const LightRig& r, const RayCaster& caster, const Vec3& p, int samplesPerAxis,
                            int runs) {
  double sum = 0, sumSq = 0;
  for (int k = 0; k < runs; ++k) {
    Rng rng(mixSeed(1234, k));
    double f = directIrradiance(r.scene, caster, r.at(p), samplesPerAxis, rng).r / r.ke.r;
    sum += f;
    sumSq += f * f;
  }
  Estimate e;
  e.mean = sum / runs;
  double variance = (sumSq - sum * sum / runs) / (runs - 1);
  e.standardError = std::sqrt(std::fmax(variance, 0.0) / runs);
  return e;
}

}  // namespace

TEST(DirectIrradiance, AnalyticOracleValues) {
  // F = (1/2π) Σ [a/√(1+a²) atan(b/√(1+a²)) + ...] for a = b = 1 at unit height
  const double f = (1 / std::sqrt(2.0)) * std::atan(1 / std::sqrt(2.0)) / std::numbers::pi;
  EXPECT_NEAR(f, kCornerUnitSquare, kOracleDigits);
  EXPECT_NEAR(4 * f, kCentred2x2Square, kOracleDigits);
}

TEST(DirectIrradiance, CornerOfUnitSquareIsUnbiased) {
  // One sample per estimate: the mean of many must be within 4 standard errors of the exact value
  LightRig r = rig(0, 0, 1, 1);
  RayCaster caster(r.scene);
  Estimate e = estimateFormFactor(r, caster, {0, 0, 0}, 1, 20000);
  EXPECT_NEAR(e.mean, kCornerUnitSquare, 4 * e.standardError + kOracleDigits);
  EXPECT_GT(e.standardError, 0);
}

TEST(DirectIrradiance, CornerOfUnitSquareStratified) {
  LightRig r = rig(0, 0, 1, 1);
  RayCaster caster(r.scene);
  Estimate e = estimateFormFactor(r, caster, {0, 0, 0}, 16, 64);
  EXPECT_NEAR(e.mean, kCornerUnitSquare, 4 * e.standardError + kOracleDigits);
  // Stratification: 256 samples give well under 1% error in a single estimate
  EXPECT_LT(e.standardError * std::sqrt(64.0), 0.01 * kCornerUnitSquare);
  // All channels scale with Ke
  Rng rng(7);
  Rgb irradiance = directIrradiance(r.scene, caster, r.at({0, 0, 0}), 16, rng);
  EXPECT_NEAR(irradiance.g / r.ke.g, irradiance.r / r.ke.r, 1e-15);
  EXPECT_NEAR(irradiance.b / r.ke.b, irradiance.r / r.ke.r, 1e-15);
}

TEST(DirectIrradiance, CentredUnder2x2Square) {
  LightRig r = rig(-1, -1, 1, 1);
  RayCaster caster(r.scene);
  Estimate e = estimateFormFactor(r, caster, {0, 0, 0}, 16, 64);
  EXPECT_NEAR(e.mean, kCentred2x2Square, 4 * e.standardError + kOracleDigits);
  Estimate unbiased = estimateFormFactor(r, caster, {0, 0, 0}, 1, 20000);
  EXPECT_NEAR(unbiased.mean, kCentred2x2Square, 4 * unbiased.standardError + kOracleDigits);
}

TEST(DirectIrradiance, TriangleAndPentagonLightsAreUnbiased) {
  // The 2 × 2 square as a pentagon (an extra vertex mid-edge) and as two triangles: same irradiance
  LightRig r;
  int floorMat = addMaterial(r.scene, Rgb(0.5));
  int lightMat = addMaterial(r.scene, Rgb(0), r.ke);
  r.receiver = addPolygon(r.scene, rectangleZ(-3, -3, 3, 3, 0, true), floorMat);
  addPolygon(r.scene, {{-1, -1, 1}, {-1, 1, 1}, {1, 1, 1}, {1, 0.2, 1}, {1, -1, 1}}, lightMat);
  RayCaster caster(r.scene);
  Estimate e = estimateFormFactor(r, caster, {0, 0, 0}, 1, 20000);
  EXPECT_NEAR(e.mean, kCentred2x2Square, 4 * e.standardError + kOracleDigits);

  LightRig t;
  floorMat = addMaterial(t.scene, Rgb(0.5));
  lightMat = addMaterial(t.scene, Rgb(0), t.ke);
  t.receiver = addPolygon(t.scene, rectangleZ(-3, -3, 3, 3, 0, true), floorMat);
  addPolygon(t.scene, {{-1, -1, 1}, {-1, 1, 1}, {1, 1, 1}}, lightMat);
  addPolygon(t.scene, {{-1, -1, 1}, {1, 1, 1}, {1, -1, 1}}, lightMat);
  RayCaster tcaster(t.scene);
  Estimate te = estimateFormFactor(t, tcaster, {0, 0, 0}, 8, 64);
  EXPECT_NEAR(te.mean, kCentred2x2Square, 4 * te.standardError + kOracleDigits);
}

TEST(DirectIrradiance, MatchesLambertOnRandomConvexLights) {
  // Random convex lights (triangles, general quads, hexagons) tilted above a point: the stratified
  // estimate must agree with the exact contour integral to 4 standard errors
  Rng shape(2024);
  for (int trial = 0; trial < 12; ++trial) {
    const int sides = trial % 3 == 0 ? 3 : (trial % 3 == 1 ? 4 : 6);
    // A convex polygon: increasing angles on an ellipse, then tilted and lifted
    std::vector<Vec3> v;
    const double rx = 0.3 + shape.uniform(), ry = 0.3 + shape.uniform();
    const double cx = shape.uniform() - 0.5, cy = shape.uniform() - 0.5, h = 0.8 + shape.uniform();
    const double tilt = 0.6 * (shape.uniform() - 0.5);
    for (int k = 0; k < sides; ++k) {
      double angle = -2 * std::numbers::pi * (k + 0.8 * shape.uniform()) / sides;  // clockwise from above
      double x = rx * std::cos(angle), y = ry * std::sin(angle);
      v.push_back({cx + x, cy + y, h + tilt * x});
    }
    LightRig r;
    int floorMat = addMaterial(r.scene, Rgb(0.5));
    int lightMat = addMaterial(r.scene, Rgb(0), r.ke);
    r.receiver = addPolygon(r.scene, rectangleZ(-3, -3, 3, 3, 0, true), floorMat);
    r.light = addPolygon(r.scene, v, lightMat);
    ASSERT_LT(r.scene.polygons[r.light].normal.z, 0) << "light must face the receiver";
    RayCaster caster(r.scene);
    const double exact = lambertFormFactor({0, 0, 0}, {0, 0, 1}, v);
    Estimate e = estimateFormFactor(r, caster, {0, 0, 0}, 4, 400);
    EXPECT_NEAR(e.mean, exact, 4 * e.standardError) << "trial " << trial << ", " << sides << " sides";
  }
}

TEST(DirectIrradiance, LambertOracleAgreesWithTheTable) {
  EXPECT_NEAR(lambertFormFactor({0, 0, 0}, {0, 0, 1}, rectangleZ(0, 0, 1, 1, 1, false)), kCornerUnitSquare,
              kOracleDigits);
  EXPECT_NEAR(lambertFormFactor({0, 0, 0}, {0, 0, 1}, rectangleZ(-1, -1, 1, 1, 1, false)), kCentred2x2Square,
              kOracleDigits);
}

TEST(DirectIrradiance, OccludedPointIsBlack) {
  LightRig r = rig(-1, -1, 1, 1);
  int blocker = addMaterial(r.scene, Rgb(0.5));
  addPolygon(r.scene, rectangleZ(-2, -2, 2, 2, 0.5, false), blocker);
  RayCaster caster(r.scene);
  Rng rng(3);
  EXPECT_TRUE(directIrradiance(r.scene, caster, r.at({0, 0, 0}), 8, rng).isZero());
}

TEST(DirectIrradiance, OnlyFacingSidesContribute) {
  // A light facing up emits away from the receiver below it
  LightRig up = rig(-1, -1, 1, 1, false);
  RayCaster upCaster(up.scene);
  Rng rng(5);
  EXPECT_TRUE(directIrradiance(up.scene, upCaster, up.at({0, 0, 0}), 4, rng).isZero());
  // A receiver facing down does not see a light above it
  LightRig r = rig(-1, -1, 1, 1);
  RayCaster caster(r.scene);
  SurfacePoint below{r.receiver, {0, 0, 0}, {0, 0, -1}, true};
  EXPECT_TRUE(directIrradiance(r.scene, caster, below, 4, rng).isZero());
  // The light does not light itself
  SurfacePoint onLight{r.light, {0, 0, 1}, {0, 0, -1}, true};
  EXPECT_TRUE(directIrradiance(r.scene, caster, onLight, 4, rng).isZero());
}

TEST(DirectRadiance, DiffuseAndEmitterRadiance) {
  LightRig r = rig(-1, -1, 1, 1);
  RayCaster caster(r.scene);
  RadianceFunction radiance = directRadiance(r.scene, caster, 16);
  // Floor: Kd E / π, deterministic per point (16² samples: relative standard deviation 0.4%)
  SurfacePoint sp = r.at({0, 0, 0});
  Rgb l = radiance(sp);
  EXPECT_EQ(l, radiance(sp));
  EXPECT_NEAR(l.b, 0.5 * r.ke.b * kCentred2x2Square / std::numbers::pi, 0.02 * l.b);
  // Back side: black
  sp.frontFacing = false;
  EXPECT_TRUE(radiance(sp).isZero());
  // Light: Ke / π (it receives nothing from itself)
  Rgb le = radiance(SurfacePoint{r.light, {0, 0, 1}, {0, 0, -1}, true});
  EXPECT_DOUBLE_EQ(le.g, r.ke.g / std::numbers::pi);
}
