#include "geometry/sampling.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace penumbra {

PolygonSampler::PolygonSampler(std::span<const Vec3> vertices) : m_v(vertices.begin(), vertices.end()) {
  PENUMBRA_CHECK(m_v.size() >= 3, "PolygonSampler needs at least 3 vertices");
  for (size_t k = 1; k + 1 < m_v.size(); ++k) {
    m_fanArea.push_back(0.5 * length(cross(m_v[k] - m_v[0], m_v[k + 1] - m_v[0])));
    m_area += m_fanArea.back();
  }
}

PolygonSample PolygonSampler::sample(double u1, double u2) const {
  const std::vector<Vec3>& v = m_v;
  if (v.size() == 4) {
    // Bilinear patch: weight = |∂p/∂u1 × ∂p/∂u2|
    const Vec3 p =
        v[0] * ((1 - u1) * (1 - u2)) + v[1] * (u1 * (1 - u2)) + v[2] * (u1 * u2) + v[3] * ((1 - u1) * u2);
    const Vec3 dpdu1 = (v[1] - v[0]) * (1 - u2) + (v[2] - v[3]) * u2;
    const Vec3 dpdu2 = (v[3] - v[0]) * (1 - u1) + (v[2] - v[1]) * u1;
    return {p, length(cross(dpdu1, dpdu2))};
  }
  // Walk the area CDF; the last triangle takes any rounding remainder
  double target = u1 * m_area;
  size_t k = 0;
  while (k + 1 < m_fanArea.size() && target >= m_fanArea[k]) target -= m_fanArea[k++];
  const double area = m_fanArea[k];
  const double w = area > 0 ? std::clamp(target / area, 0.0, 1.0) : 0.0;
  const double s = std::sqrt(w);
  return {v[0] * (1 - s) + v[k + 1] * (s * (1 - u2)) + v[k + 2] * (s * u2), m_area};
}

}  // namespace penumbra
