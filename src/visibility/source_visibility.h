#pragma once
/// What part of a light source a receiving point sees: the seam between the radiosity solver and its
/// visibility strategies (ray casting, the exact oracle, backprojections). The solver only talks to this
/// interface for links to light sources.
#include <cstdint>

#include "geometry/vec3.h"

namespace penumbra {

/// The answer for one receiving point and one light polygon.
struct SourceSample {
  /// Point-to-polygon form factor F(dA_x → visible part of the light): the fraction of the flux leaving
  /// a differential area at x... more usefully, the irradiance at x from the light is Ke × formFactor.
  double formFactor = 0;
  /// The same without occluders (the light clipped to the receiver's tangent half-space only).
  double unoccludedFormFactor = 0;
  /// Visible area of the light / its whole area, in [0, 1] (of the part in front of the receiver).
  double visibleFraction = 0;
};

class SourceVisibility {
 public:
  virtual ~SourceVisibility() = default;

  /// The light polygon `light` (a Scene::polygons index) as seen from point x with unit normal n lying
  /// on polygon `receiver` (-1 when x is on no polygon; the receiver and the light themselves never
  /// occlude). `seed` makes sampled implementations deterministic per query; exact ones ignore it.
  /// Thread-safe.
  virtual SourceSample evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const = 0;

  /// True when the answers are exact (not sampled): the solver then classifies links exactly.
  virtual bool exact() const = 0;
};

}  // namespace penumbra
