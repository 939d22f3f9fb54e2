#pragma once
// Hand-built scenes for tests: polygons added directly, no files.
#include <cmath>
#include <numbers>
#include <utility>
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

/// Axis-aligned box [lo, hi] as outward-facing quads (bottom face optional). Returns the first index.
inline int addBox(Scene& s, const Vec3& lo, const Vec3& hi, int material, bool bottom) {
  const int first = static_cast<int>(s.polygons.size());
  if (bottom) addRectZ(s, lo.x, hi.x, lo.y, hi.y, lo.z, false, material);
  addRectZ(s, lo.x, hi.x, lo.y, hi.y, hi.z, true, material);
  addPolygon(s, {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z}}, material);  // −y
  addPolygon(s, {{lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z}}, material);  // +y
  addPolygon(s, {{lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z}}, material);  // −x
  addPolygon(s, {{hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z}}, material);  // +x
  return first;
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

/// A floor (4 × 3, z = 0) with a wall, a table whose top (z = 0.8–0.82) hides a small light from the
/// floor's middle, and under it a box standing on the floor, turned by 30° about z: the box's footprint
/// lies in the table's umbra, so the discontinuity mesh has no edge along it (its bottom edges see no
/// light) and only the contact footprints can make the hierarchy follow it.
struct BoxUnderTable {
  Scene scene;
  int floor = -1;
  std::vector<Vec3> footprint;  ///< the box's bottom on the floor, counter-clockwise about +z
};

inline BoxUnderTable boxUnderTable() {
  BoxUnderTable b;
  Scene& s = b.scene;
  const int grey = addMaterial(s, Rgb(0.6));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(10.0));
  b.floor = addRectZ(s, 0, 4, 0, 3, 0, true, grey);
  addPolygon(s, {{0, 3, 0}, {4, 3, 0}, {4, 3, 2.5}, {0, 3, 2.5}}, grey);  // y = 3, facing −y
  addRectZ(s, 1, 3, 0.5, 2.5, 0.82, true, grey);   // table top
  addRectZ(s, 1, 3, 0.5, 2.5, 0.80, false, grey);  // its underside
  addRectZ(s, 1.8, 2.2, 1.3, 1.7, 2.5, false, lamp);
  const double c = std::cos(std::numbers::pi / 6), sn = std::sin(std::numbers::pi / 6), h = 0.15, z1 = 0.3;
  std::vector<Vec3> bottom, top;
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{{-h, -h}, {h, -h}, {h, h}, {-h, h}}) {
    const Vec3 p{2.1 + c * u - sn * v, 1.4 + sn * u + c * v, 0};
    b.footprint.push_back(p);
    bottom.push_back(p);
    top.push_back(p + Vec3{0, 0, z1});
  }
  addPolygon(s, top, grey);                                                  // counter-clockwise from above: faces up
  addPolygon(s, {bottom[3], bottom[2], bottom[1], bottom[0]}, grey);         // faces down, on the floor
  for (int k = 0; k < 4; ++k)
    addPolygon(s, {bottom[k], bottom[(k + 1) % 4], top[(k + 1) % 4], top[k]}, grey);  // sides, facing out
  return b;
}

}  // namespace penumbra::testing
