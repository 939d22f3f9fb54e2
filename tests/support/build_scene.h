#pragma once
// Hand-built scenes for tests: polygons added directly, no files.
#include <vector>

#include "geometry/polygon.h"
#include "scene/scene.h"

namespace penumbra::testing {

inline int addMaterial(Scene& s, const Rgb& kd, const Rgb& ke = Rgb()) {
  Material m;
  m.name = "m";
  m.name += std::to_string(s.materials.size());  // (GCC 12 -Wrestrict false positive on operator+)
  m.reflectance = kd;
  m.emission = ke;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

/// Adds a polygon (counter-clockwise about its front side) and records it as a light if it emits.
inline int addPolygon(Scene& s, std::vector<Vec3> v, int material) {
  Polygon p;
  p.normal = normalize(newellNormal(v));
  p.area = polygonArea(v);
  p.vertices = std::move(v);
  p.material = material;
  s.polygons.push_back(p);
  const int id = static_cast<int>(s.polygons.size()) - 1;
  if (s.materials[material].isEmitter()) s.lights.push_back(id);
  return id;
}

/// Axis-aligned rectangle at height z over [x0,x1]×[y0,y1], facing +z (up) or -z.
inline int addRectZ(Scene& s, double x0, double x1, double y0, double y1, double z, bool up, int material) {
  if (up) return addPolygon(s, {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}, material);
  return addPolygon(s, {{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}, material);
}

/// The inside of the box [0,1]³ (six faces facing inward) with reflectance rho everywhere; the ceiling
/// (z = 1) is split into a 3×3 grid whose centre cell also emits `ke`.
inline Scene closedBox(double rho, double ke) {
  Scene s;
  const int wall = addMaterial(s, Rgb(rho));
  const int lamp = addMaterial(s, Rgb(rho), Rgb(ke));
  addRectZ(s, 0, 1, 0, 1, 0, true, wall);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      addRectZ(s, i / 3.0, (i + 1) / 3.0, j / 3.0, (j + 1) / 3.0, 1, false, (i == 1 && j == 1) ? lamp : wall);
  addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, wall);  // y = 0, facing +y
  addPolygon(s, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}}, wall);  // y = 1, facing -y
  addPolygon(s, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, wall);  // x = 0, facing +x
  addPolygon(s, {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}}, wall);  // x = 1, facing -x
  return s;
}

}  // namespace penumbra::testing
