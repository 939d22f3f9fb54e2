#pragma once
/// Pinhole camera: maps continuous pixel coordinates to world-space ray directions.
#include <optional>

#include "geometry/vec2.h"
#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

/// Smallest sine of the angle between the view direction and `up` that still defines the camera's roll;
/// closer to parallel is a contract violation (the scene loader must reject such cameras).
inline constexpr double kCameraUpMinSine = 1e-9;

/// A pinhole camera built from a CameraDesc.
///
/// Image plane conventions: pixel coordinates are continuous, px in [0, width) to the right, py in
/// [0, height) downwards; (0, 0) is the top-left corner of the top-left pixel and (width/2, height/2)
/// the image centre, which looks at `lookAt`. Pixels are square: the vertical field of view is fovYDeg
/// (full angle, degrees) and the horizontal one follows from the aspect ratio width/height.
///
/// Camera frame (right-handed world): forward = normalize(lookAt − position), right = normalize(forward
/// × up), upImage = right × forward. `up` need not be orthogonal to forward; it only fixes the roll.
class Camera {
 public:
  /// Preconditions (PENUMBRA_CHECK): position != lookAt; up not parallel to the view direction (sine of
  /// the angle >= kCameraUpMinSine); 0 < fovYDeg < 180; width, height > 0.
  explicit Camera(const CameraDesc& desc);

  /// Unit world-space direction of the ray through continuous pixel position (px, py).
  Vec3 direction(double px, double py) const;

  /// The continuous pixel position of world point p: the inverse of direction (direction(project(p))
  /// points at p), nullopt when p is not in front of the camera (on or behind the plane through the
  /// position orthogonal to forward).
  std::optional<Vec2> project(const Vec3& p) const;

  const Vec3& position() const { return m_position; }
  const Vec3& forward() const { return m_forward; }
  const Vec3& right() const { return m_right; }
  const Vec3& upImage() const { return m_up; }
  int width() const { return m_width; }
  int height() const { return m_height; }

 private:
  Vec3 m_position;
  Vec3 m_forward;  ///< unit, towards lookAt
  Vec3 m_right;    ///< unit, image +x
  Vec3 m_up;       ///< unit, image −y (up on screen)
  double m_tanHalfY = 0;  ///< tan(fovY / 2): half-height of the image plane at distance 1
  double m_tanHalfX = 0;  ///< m_tanHalfY × width / height
  int m_width = 0;
  int m_height = 0;
};

}  // namespace penumbra
