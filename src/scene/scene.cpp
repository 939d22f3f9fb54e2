#include "scene/scene.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace penumbra {

Bounds3 Scene::bounds() const {
  Bounds3 b;
  for (const Polygon& p : polygons)
    for (const Vec3& v : p.vertices) b.extend(v);
  return b;
}

double Scene::totalArea() const {
  double a = 0;
  for (const Polygon& p : polygons) a += p.area;
  return a;
}

int Scene::distinctEdgeCount() const {
  using Key = std::tuple<double, double, double>;
  std::map<Key, int> ids;
  auto id = [&](const Vec3& v) {
    auto [it, inserted] = ids.emplace(Key{v.x, v.y, v.z}, static_cast<int>(ids.size()));
    return it->second;
  };
  std::set<std::pair<int, int>> edges;
  for (const Polygon& p : polygons) {
    const size_t n = p.vertices.size();
    for (size_t i = 0; i < n; ++i) {
      int a = id(p.vertices[i]), b = id(p.vertices[(i + 1) % n]);
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  }
  return static_cast<int>(edges.size());
}

}  // namespace penumbra
