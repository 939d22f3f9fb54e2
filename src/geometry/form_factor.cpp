#include "geometry/form_factor.h"

#include "geometry/angle.h"
#include "geometry/clip.h"
#include "geometry/predicates.h"

#include <algorithm>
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
  if (loop.size() < 3) return {};
  std::vector<Vec3> out = clipLoopToHalfSpace(loop, [&](const Vec3& v) { return planeValue(n, x, v); });
  if (out.size() < 3) return {};
  // Start at the crossing point of the edge entering loop[0] when there is one (the order in which
  // Lambert's sum over the clipped loop has always been taken; the sum's rounding depends on it)
  const double dLast = planeValue(n, x, loop.back()), dFirst = planeValue(n, x, loop.front());
  if ((dLast < 0 && dFirst > 0) || (dLast > 0 && dFirst < 0)) std::rotate(out.begin(), out.end() - 1, out.end());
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
