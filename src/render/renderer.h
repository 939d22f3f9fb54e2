#pragma once
/// Rendering of a view: primary rays through a pinhole camera, a user-supplied radiance function at the
/// first hit, box-filtered over stratified samples. Parallel (oneTBB) and deterministic: each pixel has
/// its own random stream, so the image does not depend on the number of threads.
#include <cstdint>
#include <functional>

#include "core/rgb.h"
#include "geometry/vec3.h"
#include "raycast/ray_caster.h"
#include "render/image.h"
#include "scene/scene.h"

namespace penumbra {

/// The first surface a primary ray hits.
struct SurfacePoint {
  int polygon = -1;          ///< index into Scene::polygons
  Vec3 point;                ///< world position, on the polygon's plane (scene units)
  Vec3 normal;               ///< the polygon's unit normal (its front side), not flipped towards the eye
  bool frontFacing = false;  ///< the eye sees the polygon's front side (ray direction · normal < 0)
};

/// Outgoing radiance (W/m²/sr) towards the eye at a surface point. Called concurrently from many
/// threads: it must be thread-safe, and should be a deterministic function of its argument for renders
/// to be reproducible.
using RadianceFunction = std::function<Rgb(const SurfacePoint&)>;

struct RenderOptions {
  /// N: each pixel averages N × N stratified jittered samples (box filter over the pixel). N >= 1.
  int samplesPerAxis = 3;
  /// Seed of the per-pixel streams: pixel (x, y) uses Rng(mixSeed(seed, y × width + x)).
  uint64_t seed = 0;
};

/// Renders the view of `camera`: an image of camera.width × camera.height pixels of radiance (W/m²/sr).
/// A sample whose primary ray misses the scene is black; at a hit the radiance function decides
/// (it is told whether the front side is seen, and is called for back-facing hits too).
/// Preconditions: `caster` was built from `scene`; camera valid for Camera (camera.h);
/// options.samplesPerAxis >= 1. Cost: width × height × N² closest-hit rays plus the radiance function.
Image renderImage(const Scene& scene, const RayCaster& caster, const CameraDesc& camera,
                  const RenderOptions& options, const RadianceFunction& radiance);

}  // namespace penumbra
