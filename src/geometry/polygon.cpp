#include "geometry/polygon.h"

#include <algorithm>
#include <cmath>

#include "geometry/vec2.h"

namespace penumbra {

Vec3 newellNormal(const std::vector<Vec3>& v) {
  Vec3 n;
  const size_t count = v.size();
  for (size_t i = 0; i < count; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % count];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

double polygonArea(const std::vector<Vec3>& v) { return 0.5 * length(newellNormal(v)); }

Vec3 polygonCentroid(const std::vector<Vec3>& v) {
  // Fan of triangles from vertex 0, each weighted by its signed area along the normal.
  Vec3 n = newellNormal(v);
  double total = 0;
  Vec3 c;
  for (size_t i = 1; i + 1 < v.size(); ++i) {
    double w = dot(cross(v[i] - v[0], v[i + 1] - v[0]), n);
    c += (v[0] + v[i] + v[i + 1]) * (w / 3.0);
    total += w;
  }
  if (total == 0) {
    Vec3 mean;
    for (const Vec3& p : v) mean += p;
    return mean / static_cast<double>(v.size());
  }
  return c / total;
}

double polygonDiameter(const std::vector<Vec3>& v) {
  double d = 0;
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = i + 1; j < v.size(); ++j) d = std::fmax(d, distance(v[i], v[j]));
  return d;
}

double planarityDeviation(const std::vector<Vec3>& v) {
  Vec3 n = newellNormal(v);
  double len = length(n);
  if (len == 0) return 0;
  n = n / len;
  Vec3 c;
  for (const Vec3& p : v) c += p;
  c = c / static_cast<double>(v.size());
  double dev = 0;
  for (const Vec3& p : v) dev = std::fmax(dev, std::fabs(dot(p - c, n)));
  return dev;
}

bool isConvex(const std::vector<Vec3>& v) {
  Vec3 n = newellNormal(v);
  const size_t count = v.size();
  for (size_t i = 0; i < count; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % count];
    const Vec3& c = v[(i + 2) % count];
    if (dot(cross(b - a, c - b), n) < 0) return false;
  }
  return true;
}

std::optional<std::vector<std::array<int, 3>>> triangulatePolygon(const std::vector<Vec3>& v) {
  const int count = static_cast<int>(v.size());
  std::vector<std::array<int, 3>> tris;
  if (count < 3) return std::nullopt;
  Vec3 n = newellNormal(v);
  // Project to the plane of the dominant axis, oriented so that the loop is counter-clockwise.
  const AxisFrame frame = AxisFrame::oriented(n);
  std::vector<Vec2> p(count);
  for (int i = 0; i < count; ++i) p[i] = frame(v[i]);
  auto turn = [&](int i, int j, int k) { return cross2(p[i], p[j], p[k]); };
  std::vector<int> idx(count);
  for (int i = 0; i < count; ++i) idx[i] = i;
  int guard = 0;
  while (idx.size() > 3) {
    bool clipped = false;
    const int m = static_cast<int>(idx.size());
    for (int e = 0; e < m; ++e) {
      int i = idx[(e + m - 1) % m], j = idx[e], k = idx[(e + 1) % m];
      if (turn(i, j, k) <= 0) continue;  // reflex or flat corner: not an ear
      bool inside = false;
      for (int q : idx) {
        // Copies of the corners (a polygon with a hole joined by a bridge visits the bridge ends twice)
        // lie on the ear, not inside it.
        if (q == i || q == j || q == k || v[q] == v[i] || v[q] == v[j] || v[q] == v[k]) continue;
        if (turn(i, j, q) >= 0 && turn(j, k, q) >= 0 && turn(k, i, q) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.push_back({i, j, k});
      idx.erase(idx.begin() + e);
      clipped = true;
      break;
    }
    if (!clipped || ++guard > 4 * count) return std::nullopt;
  }
  if (turn(idx[0], idx[1], idx[2]) <= 0) return std::nullopt;
  tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

bool nearLoopBoundary(const std::vector<Vec2>& loop, const Vec2& q, double tolerance) {
  const size_t n = loop.size();
  const double tol2 = tolerance * tolerance;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = loop[i];
    const Vec2& b = loop[(i + 1) % n];
    const double ex = b[0] - a[0], ey = b[1] - a[1], px = q[0] - a[0], py = q[1] - a[1];
    const double len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = px - t * ex, dy = py - t * ey;
    if (dx * dx + dy * dy <= tol2) return true;
  }
  return false;
}

}  // namespace penumbra
