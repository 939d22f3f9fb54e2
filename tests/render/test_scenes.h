#pragma once
/// Small hand-built scenes for the render tests.
#include <string>
#include <vector>

#include "geometry/polygon.h"
#include "scene/scene.h"
#include "support/build_scene.h"

namespace penumbra::test {

// The scene builders shared by all tests.
using penumbra::testing::addMaterial;
using penumbra::testing::addPolygon;

/// An axis-aligned rectangle [x0, x1] × [y0, y1] at height z, facing +z (up) or −z (down).
inline std::vector<Vec3> rectangleZ(double x0, double y0, double x1, double y1, double z, bool facingUp) {
  if (facingUp) return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  return {{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}};
}

}  // namespace penumbra::test
