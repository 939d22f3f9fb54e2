#include "render/leaf_triangles.h"

#include <algorithm>

#include "geometry/tolerances.h"

namespace penumbra {
namespace {

/// Whether triangle abc passes the loader's zero-area test; `quality`: its area over its squared edges.
bool hasArea(const Vec3& a, const Vec3& b, const Vec3& c, double* quality = nullptr) {
  const double doubleArea = length(cross(b - a, c - a));
  const double d2 = std::max({lengthSquared(b - a), lengthSquared(c - b), lengthSquared(a - c)});
  if (quality) *quality = doubleArea / (lengthSquared(b - a) + lengthSquared(c - b) + lengthSquared(a - c));
  return 0.5 * doubleArea > 4 * tol::kDegenerateArea * d2;
}

}  // namespace

std::vector<std::array<int, 3>> triangulateLeafRing(const std::vector<Vec3>& ring) {
  std::vector<std::array<int, 3>> out;
  std::vector<int> left(ring.size());
  for (size_t k = 0; k < ring.size(); ++k) left[k] = static_cast<int>(k);
  size_t start = 0;
  while (left.size() > 3) {
    const size_t m = left.size();
    // The ear at position i is valid when its triangle has area and some other point of what remains lies
    // off the new edge (else the rest is a segment whose inner points would sit inside that edge).
    auto valid = [&](size_t i, double* quality) {
      const int p = left[(i + m - 1) % m], c = left[i], n = left[(i + 1) % m];
      if (!hasArea(ring[p], ring[c], ring[n], quality)) return false;
      for (size_t k = 2; k + 1 < m; ++k)
        if (hasArea(ring[p], ring[n], ring[left[(i + k) % m]])) return true;
      return false;
    };
    size_t best = m;
    double bestQuality = -1;
    for (size_t j = 0; j < m; ++j) {
      const size_t i = (start + j) % m;
      double q = 0;
      if (!valid(i, &q)) continue;
      if (q > bestQuality) best = i, bestQuality = q;
      if (m > 32) break;  // long rings: the first ear, to stay linear per cut
    }
    if (best == m) return out;  // nothing with area is left
    out.push_back({left[(best + m - 1) % m], left[best], left[(best + 1) % m]});
    left.erase(left.begin() + static_cast<long>(best));
    start = best % left.size();
  }
  if (left.size() == 3 && hasArea(ring[left[0]], ring[left[1]], ring[left[2]])) out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace penumbra
