#pragma once
/// Sampled visibility of a light from a point: stratified jittered shadow rays over the RayCaster.
#include <cstdint>
#include <vector>

#include "geometry/sampling.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/source_visibility.h"

namespace penumbra {

struct RayVisibilityOptions {
  /// N = samplesPerAxis² stratified jittered points on the light per query. Default 4 (16 rays).
  int samplesPerAxis = 4;
};

/// SourceVisibility by shadow rays (ARCHITECTURE §3, `--visibility rays`). Per query, N points y_k on the
/// light (PolygonSampler over the unit square's N strata, jittered by an Rng seeded with `seed` and the
/// light: deterministic for equal arguments) and one RayCaster::occluded(Segment{x, y_k, receiver, light})
/// each, batched:
///   formFactor          = (1/N) Σ_k w_k V_k cosθ_x cosθ_y / (π r²)   (unbiased; w_k the sampler's area
///                         density, = A_light for area-uniform maps; samples behind x or behind the light
///                         count 0)
///   visibleFraction     = Σ w_k V_k / Σ w_k over the samples in front of x's tangent plane (the area
///                         fraction of S' that is unoccluded; 0 when no sample is in front)
///   unoccludedFormFactor = Lambert's formula on the light clipped to x's tangent half-space (exact in
///                         double, no sampling)
/// Thread-safe; cost N shadow rays (~1 µs for N = 16 on the shipped scenes) plus O(light vertices).
class RayVisibility : public SourceVisibility {
 public:
  /// `scene` and `caster` (built from `scene`) must outlive this object. Precondition: samplesPerAxis ≥ 1.
  RayVisibility(const Scene& scene, const RayCaster& caster, const RayVisibilityOptions& options = {});

  SourceSample evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const override;
  bool exact() const override { return false; }

  int samplesPerLight() const { return m_options.samplesPerAxis * m_options.samplesPerAxis; }

 private:
  const Scene& m_scene;
  const RayCaster& m_caster;
  RayVisibilityOptions m_options;
  std::vector<int> m_samplerOf;            ///< per polygon: index into m_samplers, or -1
  std::vector<PolygonSampler> m_samplers;  ///< one per light
};

}  // namespace penumbra
