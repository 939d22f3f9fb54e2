#include "render/camera.h"

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace penumbra {

Camera::Camera(const CameraDesc& desc)
    : m_position(desc.position), m_width(desc.width), m_height(desc.height) {
  PENUMBRA_CHECK(desc.width > 0 && desc.height > 0, "camera '" + desc.name + "' has an empty image");
  PENUMBRA_CHECK(desc.fovYDeg > 0 && desc.fovYDeg < 180,
                 "camera '" + desc.name + "' field of view outside (0°, 180°)");
  // Forward axis
  const Vec3 view = desc.lookAt - desc.position;
  const double viewLength = length(view);
  PENUMBRA_CHECK(viewLength > 0 && std::isfinite(viewLength), "camera '" + desc.name + "' looks at itself");
  m_forward = view / viewLength;
  // Right and true up by Gram–Schmidt; up only has to be non-parallel to forward
  const double upLength = length(desc.up);
  PENUMBRA_CHECK(upLength > 0 && std::isfinite(upLength), "camera '" + desc.name + "' has a zero up vector");
  const Vec3 side = cross(m_forward, desc.up / upLength);
  const double sine = length(side);
  PENUMBRA_CHECK(sine >= kCameraUpMinSine, "camera '" + desc.name + "' up vector is parallel to the view");
  m_right = side / sine;
  m_up = normalize(cross(m_right, m_forward));
  // Image plane extent at unit distance; square pixels
  m_tanHalfY = std::tan(0.5 * desc.fovYDeg * std::numbers::pi / 180.0);
  m_tanHalfX = m_tanHalfY * static_cast<double>(desc.width) / static_cast<double>(desc.height);
}

Vec3 Camera::direction(double px, double py) const {
  // Normalised device coordinates in [-1, 1], y up
  const double ndcX = 2.0 * px / static_cast<double>(m_width) - 1.0;
  const double ndcY = 1.0 - 2.0 * py / static_cast<double>(m_height);
  return normalize(m_forward + m_right * (ndcX * m_tanHalfX) + m_up * (ndcY * m_tanHalfY));
}

std::optional<Vec2> Camera::project(const Vec3& p) const {
  const Vec3 d = p - m_position;
  const double z = dot(d, m_forward);
  if (z <= 0) return std::nullopt;
  const double aspect = static_cast<double>(m_width) / m_height;
  const double ndcX = dot(d, m_right) / (z * m_tanHalfY * aspect);
  const double ndcY = dot(d, m_up) / (z * m_tanHalfY);
  return Vec2{(ndcX + 1) * 0.5 * m_width, (1 - ndcY) * 0.5 * m_height};
}

}  // namespace penumbra
