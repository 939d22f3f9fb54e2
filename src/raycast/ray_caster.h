#pragma once
/// Ray casting over Embree 3: closest-hit and occlusion queries against the polygons of a Scene, single
/// and batched, safe to call from many threads at once (the Embree scene is read-only after build).
/// Float precision only: use it for sampled visibility and for finding candidates, never for exact
/// decisions.
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>

#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

struct Hit {
  int polygon = -1;  ///< index into Scene::polygons, -1 when nothing was hit
  double t = 0;      ///< ray parameter of the hit, in units of |dir| (the distance when dir is unit)
  Vec3 point;        ///< origin + t·dir, evaluated in double
};

/// One closest-hit query of a batch: origin + t·dir with t in (tMin, tMax], skipping polygon `ignore`.
struct Ray {
  Vec3 origin;
  Vec3 dir;
  double tMin = 0;
  double tMax = INFINITY;
  int ignore = -1;
};

/// A shadow segment from `from` to `to`. The polygons `ignoreA` / `ignoreB` (or -1) are not counted as
/// occluders: they are the surfaces the end points lie on, so a ray leaving a surface never hits it.
struct Segment {
  Vec3 from;
  Vec3 to;
  int ignoreA = -1;
  int ignoreB = -1;
};


/// Construction options.
struct RayCasterOptions {
  /// Shadow segments stop this far (absolute, scene units) from either end, on top of ignoring the end
  /// polygons; < 0 means the default max(tol::kRayEpsilon × scene diagonal, tol::kRayFloatMargin × largest
  /// |coordinate|).
  double segmentEpsilon = -1;
};

/// Owns one Embree device and one scene (per RayCaster, no shared global device). Every query is const
/// and thread-safe; the per-query data (ignored polygons) travels in the query's own context.
class RayCaster {
 public:
  /// Builds one Embree BVH (high quality, robust/watertight traversal) over all Scene::polygons, each
  /// fan-triangulated. O(n log n) in the number of triangles; a few ms for 10^4 triangles. The two sides of
  /// a two-sided surface (Polygon::twin) are one surface: closest hits report the side facing the ray's
  /// origin, and ignoring either side ignores both.
  explicit RayCaster(const Scene& scene, const RayCasterOptions& options = {});
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Closest hit along origin + t·dir (dir need not be unit), t in (tMin, tMax] measured in units of
  /// |dir|, skipping polygon `ignore`. Returns Hit{polygon = -1} on a miss. Precondition: tMin >= 0.
  /// A ray lying in the plane of a polygon does not hit it (Embree rejects a zero determinant); a ray
  /// through an edge or vertex shared by two triangles or polygons hits one of them (watertight).
  Hit closestHit(const Vec3& origin, const Vec3& dir, double tMin = 0, double tMax = INFINITY,
                 int ignore = -1) const;

  /// True when something other than the ignored polygons blocks the open segment, minus
  /// segmentEpsilon() = e at each end: the ray from + t·(to − from) with t in [e/L, 1 − e/L], L = |to − from|
  /// (the absolute, scene-relative margin converted to this segment's parameter). Ignoring the end polygons
  /// prevents self-hits; the margin only keeps polygons touching an end point (sharing its edge or corner)
  /// from counting. Segments shorter than 2e are never occluded.
  bool occluded(const Segment& s) const;

  /// Batched occlusion: out[i] = occluded(segments[i]), traced as Embree ray streams (rtcOccluded1M,
  /// 15–20% faster than single rays or 16-wide packets on one thread).
  /// Precondition: out.size() == segments.size().
  void occluded(std::span<const Segment> segments, std::span<bool> out) const;

  /// Batched closest hit: out[i] = closestHit(origins[i], dirs[i]) (a loop over single rays, measured as
  /// fast as streams and faster than packets).
  /// Precondition: equal sizes.
  void closestHit(std::span<const Vec3> origins, std::span<const Vec3> dirs, std::span<Hit> out) const;

  /// Batched closest hit with per-ray ranges and ignored polygon: out[i] = closestHit(rays[i]...).
  void closestHit(std::span<const Ray> rays, std::span<Hit> out) const;

  /// Number of rays given to Embree since construction (all queries, all threads). Relaxed: exact once
  /// the queries have returned, approximate while they run. O(number of counter shards).
  uint64_t raysCast() const;

  /// The absolute end margin of shadow segments, in scene units (see RayCasterOptions).
  double segmentEpsilon() const;

  /// Number of triangles in the BVH (after fan triangulation).
  int triangleCount() const;

  /// Wall-clock seconds the BVH build (rtcCommitScene) took.
  double buildSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace penumbra
