#include "visibility/ray_visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/build_scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;
using testing::addRectZ;

// Means over many seeds against the exact oracle: 4 standard errors of the seed-to-seed spread.
constexpr double kSigmas = 4;
constexpr int kSeeds = 4000;

struct Rig {
  Scene scene;
  int light = -1, floor = -1;
};

/// The §7 occluder configuration, plus a tilted quad occluder and a non-square (trapezoid) second light.
Rig rig() {
  Rig r;
  const int grey = addMaterial(r.scene, Rgb(0.5));
  const int lamp = addMaterial(r.scene, Rgb(0), Rgb(1));
  r.light = addRectZ(r.scene, -1, 1, -1, 1, 2, false, lamp);
  addRectZ(r.scene, -0.25, 0.25, -0.25, 0.25, 1, true, grey);
  addPolygon(r.scene, {{0.4, 0.3, 1.2}, {0.9, 0.35, 1.4}, {0.85, 0.8, 1.5}, {0.35, 0.7, 1.3}}, grey);
  r.floor = addRectZ(r.scene, -3, 3, -3, 3, 0, true, grey);
  addPolygon(r.scene, {{2, -0.5, 2.5}, {2, 0.5, 2.5}, {3.2, 0.9, 2.5}, {3.2, -0.9, 2.5}}, lamp);  // facing −z
  return r;
}

struct Stats {
  double mean = 0, standardError = 0;
};

template <class F>
Stats overSeeds(F f) {
  double s = 0, s2 = 0;
  for (int k = 0; k < kSeeds; ++k) {
    const double v = f(static_cast<uint64_t>(k) * 7919 + 1);
    s += v;
    s2 += v * v;
  }
  const double mean = s / kSeeds;
  return {mean, std::sqrt(std::max(0.0, s2 / kSeeds - mean * mean) / (kSeeds - 1))};
}

TEST(RayVisibility, DeterministicPerSeed) {
  const Rig r = rig();
  const RayCaster caster(r.scene);
  const RayVisibility rays(r.scene, caster);
  EXPECT_FALSE(rays.exact());
  EXPECT_EQ(rays.samplesPerLight(), 16);
  const Vec3 x{0.3, 0.1, 0}, n{0, 0, 1};
  const SourceSample a = rays.evaluate(x, n, r.floor, r.light, 42);
  const SourceSample b = rays.evaluate(x, n, r.floor, r.light, 42);
  EXPECT_EQ(a.formFactor, b.formFactor);
  EXPECT_EQ(a.visibleFraction, b.visibleFraction);
  bool differs = false;
  for (uint64_t s = 0; s < 10; ++s) differs |= rays.evaluate(x, n, r.floor, r.light, s).formFactor != a.formFactor;
  EXPECT_TRUE(differs);
}

TEST(RayVisibility, AgreesWithExactOnAverage) {
  const Rig r = rig();
  const RayCaster caster(r.scene);
  const RayVisibility rays(r.scene, caster);
  const ExactVisibility exact(r.scene, caster);
  const int lights[] = {r.light, static_cast<int>(r.scene.polygons.size()) - 1};
  for (int light : lights) {
    for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.6, 0.3, 0}, Vec3{-0.5, 0, 0}, Vec3{1.1, 0.9, 0}, Vec3{2.5, 0, 0}}) {
      for (const Vec3& n : {Vec3{0, 0, 1}, normalize(Vec3{0.8, 0.1, 0.3})}) {
        const VisibleSource e = exact.visibleSource(x, n, r.floor, light, VisibleSourceDetail::kNumbers);
        const SourceSample first = rays.evaluate(x, n, r.floor, light, 0);
        EXPECT_NEAR(first.unoccludedFormFactor, e.unoccludedFormFactor, 1e-12);
        const Stats f = overSeeds([&](uint64_t s) { return rays.evaluate(x, n, r.floor, light, s).formFactor; });
        EXPECT_NEAR(f.mean, e.formFactor, kSigmas * f.standardError + 1e-12) << light << " " << x.x << "," << x.y;
        // The fraction is an unbiased area ratio on the square light (constant bilinear weight)
        if (light == r.light && n.z == 1) {
          const Stats v = overSeeds([&](uint64_t s) { return rays.evaluate(x, n, r.floor, light, s).visibleFraction; });
          EXPECT_NEAR(v.mean, e.visibleFraction, kSigmas * v.standardError + 1e-12);
        }
      }
    }
  }
}

TEST(RayVisibility, OneSamplePerAxisAndBehindCases) {
  const Rig r = rig();
  const RayCaster caster(r.scene);
  const RayVisibility one(r.scene, caster, RayVisibilityOptions{1});
  EXPECT_EQ(one.samplesPerLight(), 1);
  const SourceSample s = one.evaluate({2, 2, 0}, {0, 0, 1}, r.floor, r.light, 3);
  EXPECT_TRUE(s.visibleFraction == 0 || s.visibleFraction == 1);
  // Light behind the receiver's tangent plane, and receiver above the light
  EXPECT_EQ(one.evaluate({0, 0, 0}, {0, 0, -1}, -1, r.light, 3).formFactor, 0);
  EXPECT_EQ(one.evaluate({0, 0, 3}, {0, 0, 1}, -1, r.light, 3).unoccludedFormFactor, 0);
}

}  // namespace
}  // namespace penumbra
