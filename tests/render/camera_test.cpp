#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace penumbra;

namespace {

/// Directions are normalised double vectors: agreement to 1e-12 is rounding, not approximation.
constexpr double kDirectionTolerance = 1e-12;

double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

CameraDesc testCamera() {
  return {.position = {1, 2, 3}, .lookAt = {1, 2, 13},
          .up = {0, 1, 0}, .fovYDeg = 60, .width = 400, .height = 200};
}

}  // namespace

TEST(Camera, CentreLooksAtLookAt) {
  CameraDesc desc = testCamera();
  desc.lookAt = {4, -1, 9};
  desc.up = {0.3, 1, 0.2};  // not orthogonal to the view: only fixes the roll
  Camera camera(desc);
  Vec3 d = camera.direction(desc.width / 2.0, desc.height / 2.0);
  Vec3 expected = normalize(desc.lookAt - desc.position);
  EXPECT_NEAR(d.x, expected.x, kDirectionTolerance);
  EXPECT_NEAR(d.y, expected.y, kDirectionTolerance);
  EXPECT_NEAR(d.z, expected.z, kDirectionTolerance);
}

TEST(Camera, DirectionsAreUnit) {
  Camera camera(testCamera());
  for (double px : {0.0, 17.25, 200.0, 399.99})
    for (double py : {0.0, 50.5, 199.99})
      EXPECT_NEAR(length(camera.direction(px, py)), 1.0, kDirectionTolerance);
}

TEST(Camera, VerticalEdgesSubtendHalfFov) {
  CameraDesc desc = testCamera();
  Camera camera(desc);
  const double halfFov = desc.fovYDeg / 2 * std::numbers::pi / 180;
  Vec3 centre = camera.direction(200, 100);
  Vec3 top = camera.direction(200, 0);
  Vec3 bottom = camera.direction(200, 200);
  EXPECT_NEAR(angleBetween(centre, top), halfFov, kDirectionTolerance);
  EXPECT_NEAR(angleBetween(centre, bottom), halfFov, kDirectionTolerance);
  // Top of the image is up in the world (y up), bottom is down
  EXPECT_GT(top.y, 0);
  EXPECT_LT(bottom.y, 0);
  // Corners: their vertical angle (in the plane of forward and up) is ±fov/2
  for (double px : {0.0, 400.0}) {
    Vec3 corner = camera.direction(px, 0);
    double vertical = std::atan2(dot(corner, camera.upImage()), dot(corner, camera.forward()));
    EXPECT_NEAR(vertical, halfFov, kDirectionTolerance);
    corner = camera.direction(px, 200);
    vertical = std::atan2(dot(corner, camera.upImage()), dot(corner, camera.forward()));
    EXPECT_NEAR(vertical, -halfFov, kDirectionTolerance);
  }
}

TEST(Camera, AspectGivesSquarePixels) {
  CameraDesc desc = testCamera();  // 400 × 200, aspect 2
  Camera camera(desc);
  const double tanHalfY = std::tan(desc.fovYDeg / 2 * std::numbers::pi / 180);
  Vec3 left = camera.direction(0, 100);
  Vec3 right = camera.direction(400, 100);
  // Horizontal half-extent on the unit-distance image plane is aspect × tan(fovY/2)
  EXPECT_NEAR(dot(right, camera.right()) / dot(right, camera.forward()), 2 * tanHalfY, kDirectionTolerance);
  EXPECT_NEAR(dot(left, camera.right()) / dot(left, camera.forward()), -2 * tanHalfY, kDirectionTolerance);
  // One pixel step is the same length horizontally and vertically on the image plane
  auto plane = [&](double px, double py) {
    Vec3 d = camera.direction(px, py);
    return d / dot(d, camera.forward());
  };
  double dx = length(plane(101, 50) - plane(100, 50));
  double dy = length(plane(100, 51) - plane(100, 50));
  EXPECT_NEAR(dx, dy, kDirectionTolerance);
}

TEST(Camera, RightHandedFrame) {
  // Looking along +z with +y up, image right is world −x (as in the Cornell box: +x is the viewer's left)
  CameraDesc desc = testCamera();
  Camera camera(desc);
  EXPECT_NEAR(camera.right().x, -1, kDirectionTolerance);
  EXPECT_LT(camera.direction(399, 100).x, 0);
  EXPECT_GT(camera.direction(1, 100).x, 0);
}

TEST(CameraDeathTest, UpParallelToViewIsAContractViolation) {
  CameraDesc desc = testCamera();
  desc.up = {0, 0, 2};
  EXPECT_DEATH(Camera{desc}, "parallel");
}

TEST(Camera, ProjectInvertsDirection) {
  // project is the inverse of direction: the pixel a ray leaves through is where any point on it
  // projects (an independent check: direction() is the generating map). Pixel positions of a few
  // hundred come from O(10) operations on unit vectors: 1e-9 pixels is rounding.
  CameraDesc desc = testCamera();
  desc.lookAt = {4, -1, 9};
  desc.up = {0.3, 1, 0.2};
  const Camera camera(desc);
  for (double px : {0.0, 13.5, 200.0, 399.9})
    for (double py : {0.0, 77.25, 100.0, 199.0})
      for (double t : {0.5, 3.0, 1000.0}) {
        const Vec3 p = desc.position + camera.direction(px, py) * t;
        const auto q = camera.project(p);
        ASSERT_TRUE(q.has_value());
        EXPECT_NEAR((*q)[0], px, 1e-9);
        EXPECT_NEAR((*q)[1], py, 1e-9);
      }
  // lookAt is the image centre; points behind the camera, or in its plane, have no pixel
  const auto c = camera.project(desc.lookAt);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR((*c)[0], desc.width / 2.0, 1e-9);
  EXPECT_NEAR((*c)[1], desc.height / 2.0, 1e-9);
  EXPECT_FALSE(camera.project(desc.position - camera.forward()).has_value());
  EXPECT_FALSE(camera.project(desc.position + camera.right()).has_value());
}
