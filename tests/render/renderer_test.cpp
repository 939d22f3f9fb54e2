#include "render/renderer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "render/direct.h"
#include "render/tonemap.h"
#include "test_scenes.h"

using namespace penumbra;
using namespace penumbra::test;

namespace {

/// Averages of identical double values: a few ulps.
constexpr double kAverageTolerance = 1e-14;
/// Hit points are recomputed in double on the polygon's plane.
constexpr double kPlaneTolerance = 1e-9;

/// A floor (−2..2)² at z = 0 facing up, a 1 × 1 light at z = 2 facing down, and a small box-top occluder
/// at z = 0.5; a camera above looking down at the floor.
struct TinyScene {
  Scene scene;
  CameraDesc camera;
  int floor = -1, light = -1, blocker = -1;
  TinyScene() {
    int grey = addMaterial(scene, Rgb(0.6, 0.5, 0.4));
    int lamp = addMaterial(scene, Rgb(0.1), Rgb(10, 9, 8));
    floor = addPolygon(scene, rectangleZ(-2, -2, 2, 2, 0, true), grey);
    light = addPolygon(scene, rectangleZ(-0.5, -0.5, 0.5, 0.5, 2, false), lamp);
    blocker = addPolygon(scene, rectangleZ(-0.3, 0.2, 0.4, 0.7, 0.5, true), grey);
    camera.position = {0.3, -3, 3};
    camera.lookAt = {0, 0, 0};
    camera.up = {0, 0, 1};
    camera.fovYDeg = 70;
    camera.width = 40;
    camera.height = 30;
  }
};

CameraDesc topDown(int width, int height) {
  CameraDesc c;
  c.position = {1.2, -1.2, 1};
  c.lookAt = {1.2, -1.2, 0};
  c.up = {0, 1, 0};
  c.fovYDeg = 60;  // sees 1.2 ± 0.58 of the floor at most: inside the floor, clear of the blocker
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace

TEST(Renderer, ConstantRadianceFillsTheImage) {
  TinyScene t;
  RayCaster caster(t.scene);
  RenderOptions options;
  Image image = renderImage(t.scene, caster, topDown(8, 6), options, [&](const SurfacePoint& sp) {
    return sp.polygon == t.floor ? Rgb(1, 2, 3) : Rgb(-100);
  });
  ASSERT_EQ(image.width, 8);
  ASSERT_EQ(image.height, 6);
  for (const Rgb& p : image.pixels) {
    EXPECT_NEAR(p.r, 1, kAverageTolerance);
    EXPECT_NEAR(p.g, 2, kAverageTolerance);
    EXPECT_NEAR(p.b, 3, kAverageTolerance);
  }
}

TEST(Renderer, SurfacePointDescribesTheHit) {
  TinyScene t;
  RayCaster caster(t.scene);
  // From below the floor: the back side is seen, and the function is still asked
  CameraDesc below = topDown(4, 4);
  below.position = {1.2, -1.2, -1};
  RenderOptions options;
  options.samplesPerAxis = 2;
  Image image = renderImage(t.scene, caster, below, options, [&](const SurfacePoint& sp) {
    bool onPlane = std::fabs(sp.point.z) < kPlaneTolerance && sp.polygon == t.floor;
    bool normalOk = sp.normal == t.scene.polygons[t.floor].normal;
    return Rgb(sp.frontFacing ? 1 : 0.5, onPlane ? 1 : 0, normalOk ? 1 : 0);
  });
  for (const Rgb& p : image.pixels) EXPECT_EQ(p, Rgb(0.5, 1, 1));
  // From above: the front side
  image = renderImage(t.scene, caster, topDown(4, 4), options, [&](const SurfacePoint& sp) {
    return Rgb(sp.frontFacing ? 1 : 0.5);
  });
  for (const Rgb& p : image.pixels) EXPECT_EQ(p, Rgb(1));
}

TEST(Renderer, MissesAreBlack) {
  TinyScene t;
  RayCaster caster(t.scene);
  CameraDesc away = topDown(5, 5);
  away.position = {3, 0, 1};  // beyond the floor's edge, looking away from everything
  away.lookAt = {6, 0, 1};
  Image image =
      renderImage(t.scene, caster, away, RenderOptions{}, [](const SurfacePoint&) { return Rgb(1); });
  for (const Rgb& p : image.pixels) EXPECT_TRUE(p.isZero());
}

TEST(Renderer, ImageRowZeroIsTheTop) {
  // Looking down with image-up = world +y: the top row sees y above the centre's, the bottom row below
  TinyScene t;
  RayCaster caster(t.scene);
  Image image = renderImage(t.scene, caster, topDown(4, 4), RenderOptions{},
                            [](const SurfacePoint& sp) { return Rgb(sp.point.y > -1.2 ? 1 : 0); });
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(image.at(x, 0).r, 1);
    EXPECT_EQ(image.at(x, 3).r, 0);
  }
}

TEST(Renderer, EmitterShowsKeOverPi) {
  TinyScene t;
  RayCaster caster(t.scene);
  CameraDesc up;
  up.position = {0, 0, 1.5};
  up.lookAt = {0, 0, 2};
  up.up = {0, 1, 0};
  up.fovYDeg = 20;  // sees only the light
  up.width = up.height = 3;
  Image image = renderImage(t.scene, caster, up, RenderOptions{}, directRadiance(t.scene, caster, 2));
  for (const Rgb& p : image.pixels) EXPECT_NEAR(p.r, 10 / std::numbers::pi, kAverageTolerance);
}

TEST(Renderer, DirectRenderIsDeterministic) {
  TinyScene t;
  RayCaster caster(t.scene);
  RenderOptions options;
  options.samplesPerAxis = 2;
  options.seed = 99;
  RadianceFunction radiance = directRadiance(t.scene, caster, 2);
  Image a = renderImage(t.scene, caster, t.camera, options, radiance);
  Image b = renderImage(t.scene, caster, t.camera, options, radiance);
  EXPECT_EQ(a.pixels, b.pixels);
  std::vector<uint8_t> bytes = toneMap(a, 0);
  EXPECT_EQ(bytes, toneMap(b, 0));
  // Something is lit, and the blocker's shadow makes the image non-uniform
  double lo = INFINITY, hi = 0;
  for (const Rgb& p : a.pixels) {
    lo = std::fmin(lo, p.r);
    hi = std::fmax(hi, p.r);
  }
  EXPECT_GT(hi, lo);
  // Independent of the thread count
  Image one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = renderImage(t.scene, caster, t.camera, options, radiance);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = renderImage(t.scene, caster, t.camera, options, radiance);
  }
  EXPECT_EQ(one.pixels, a.pixels);
  EXPECT_EQ(two.pixels, a.pixels);
  EXPECT_EQ(toneMap(one, 0), bytes);
  // Another seed gives another (noisy) image
  options.seed = 100;
  EXPECT_NE(renderImage(t.scene, caster, t.camera, options, radiance).pixels, a.pixels);
}
