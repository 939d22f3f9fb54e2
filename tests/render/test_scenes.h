#pragma once
/// Small hand-built scenes for the render tests.
#include <string>
#include <vector>

#include "geometry/polygon.h"
#include "scene/scene.h"

namespace penumbra::test {

/// Adds a material and returns its index.
inline int addMaterial(Scene& scene, const Rgb& reflectance, const Rgb& emission = Rgb()) {
  Material m;
  m.name = std::to_string(scene.materials.size());  // "m" + ... trips a false GCC 12 -Wrestrict warning
  m.reflectance = reflectance;
  m.emission = emission;
  scene.materials.push_back(std::move(m));
  return static_cast<int>(scene.materials.size()) - 1;
}

/// Adds a polygon (counter-clockwise seen from its front) and registers it as a light if its material
/// emits. Returns its index.
inline int addPolygon(Scene& scene, std::vector<Vec3> vertices, int material) {
  Polygon p;
  p.normal = normalize(newellNormal(vertices));
  p.area = polygonArea(vertices);
  p.vertices = std::move(vertices);
  p.material = material;
  scene.polygons.push_back(std::move(p));
  const int index = static_cast<int>(scene.polygons.size()) - 1;
  if (scene.materials[material].isEmitter()) scene.lights.push_back(index);
  return index;
}

/// An axis-aligned rectangle [x0, x1] × [y0, y1] at height z, facing +z (up) or −z (down).
inline std::vector<Vec3> rectangleZ(double x0, double y0, double x1, double y1, double z, bool facingUp) {
  if (facingUp) return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  return {{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}};
}

}  // namespace penumbra::test
