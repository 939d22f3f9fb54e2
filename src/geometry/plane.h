#pragma once
/// An oriented plane n·x = d. The one plane type of the tree (the DM's event tracing, the shaft's hull
/// facets); n is unit wherever value() is read as a distance.
#include "geometry/vec3.h"

namespace penumbra {

struct Plane {
  Vec3 n;
  double d = 0;
  /// n·x − d: the signed distance of x when n is unit, positive on the side n points to.
  double value(const Vec3& x) const { return dot(n, x) - d; }
};

}  // namespace penumbra
