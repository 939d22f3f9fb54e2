#include "geometry/form_factor.h"

#include "geometry/angle.h"
#include "geometry/predicates.h"

#include <cmath>
#include <numbers>

namespace penumbra {

double pointPolygonFormFactor(const Vec3& x, const Vec3& n, std::span<const Vec3> loop) {
  const size_t count = loop.size();
  if (count < 3) return 0;
  double sum = 0;
  Vec3 r0 = loop[count - 1] - x;
  for (size_t i = 0; i < count; ++i) {
    const Vec3 r1 = loop[i] - x;
    // Edge (r0, r1): angle subtended at x times the cosine of the edge plane's normal with n
    const Vec3 c = cross(r1, r0);
    const double s2 = lengthSquared(c);
    if (s2 > 0) sum += angleOverSine(s2, dot(r0, r1)) * dot(n, c);
    r0 = r1;
  }
  return sum / (2 * std::numbers::pi);
}

std::vector<Vec3> clipToHalfSpace(std::span<const Vec3> loop, const Vec3& x, const Vec3& n) {
  std::vector<Vec3> out;
  const size_t count = loop.size();
  if (count < 3) return out;
  out.reserve(count + 2);
  size_t prev = count - 1;
  double dPrev = planeValue(n, x, loop[prev]);
  for (size_t i = 0; i < count; ++i) {
    const double d = planeValue(n, x, loop[i]);
    // An edge crossing the plane strictly contributes its crossing point
    if ((dPrev < 0 && d > 0) || (dPrev > 0 && d < 0)) {
      const double t = dPrev / (dPrev - d);
      out.push_back(loop[prev] + (loop[i] - loop[prev]) * t);
    }
    if (d >= 0) out.push_back(loop[i]);
    prev = i;
    dPrev = d;
  }
  if (out.size() < 3) out.clear();
  return out;
}

double pointPolygonFormFactorClipped(const Vec3& x, const Vec3& n, std::span<const Vec3> loop) {
  // Fast path: the whole loop is in front, nothing to clip
  bool allFront = true;
  for (const Vec3& v : loop) {
    if (dot(n, v - x) < 0) {
      allFront = false;
      break;
    }
  }
  if (allFront) return pointPolygonFormFactor(x, n, loop);
  const std::vector<Vec3> clipped = clipToHalfSpace(loop, x, n);
  return pointPolygonFormFactor(x, n, clipped);
}

double pointRegionFormFactor(const Vec3& x, const Vec3& n, std::span<const std::vector<Vec3>> loops) {
  double sum = 0;
  for (const std::vector<Vec3>& loop : loops) sum += pointPolygonFormFactor(x, n, loop);
  return sum;
}

double pointRegionFormFactorClipped(const Vec3& x, const Vec3& n, std::span<const std::vector<Vec3>> loops) {
  double sum = 0;
  for (const std::vector<Vec3>& loop : loops) sum += pointPolygonFormFactorClipped(x, n, loop);
  return sum;
}

}  // namespace penumbra
