#pragma once
/// Ray casting over Embree 3: closest-hit and occlusion queries against the polygons of a Scene, single
/// and batched, safe to call from many threads at once (the Embree scene is read-only after build).
/// Float precision only: use it for sampled visibility and for finding candidates, never for exact
/// decisions.
#include <memory>
#include <span>

#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

struct Hit {
  int polygon = -1;  ///< index into Scene::polygons, -1 when nothing was hit
  double t = 0;      ///< distance along the (normalised) ray direction
  Vec3 point;
};

/// A shadow segment from `from` to `to`. The polygons `ignoreA` / `ignoreB` (or -1) are not counted as
/// occluders: they are the surfaces the end points lie on, so a ray leaving a surface never hits it.
struct Segment {
  Vec3 from;
  Vec3 to;
  int ignoreA = -1;
  int ignoreB = -1;
};

class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Closest hit along origin + t·dir (dir need not be unit), t in (tMin, tMax] measured in units of
  /// |dir|, skipping polygon `ignore`. Returns Hit{polygon = -1} on a miss.
  Hit closestHit(const Vec3& origin, const Vec3& dir, double tMin = 0, double tMax = INFINITY,
                 int ignore = -1) const;

  /// True when something other than the ignored polygons blocks the open segment.
  bool occluded(const Segment& s) const;

  /// Batched occlusion: out[i] = occluded(segments[i]). Uses Embree's packet/stream path.
  void occluded(std::span<const Segment> segments, std::span<bool> out) const;

  /// Batched closest hit.
  void closestHit(std::span<const Vec3> origins, std::span<const Vec3> dirs, std::span<Hit> out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace penumbra
