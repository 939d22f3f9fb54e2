#pragma once
/// Direct illumination from the scene's emitters by Monte Carlo integration with shadow rays: enough to
/// see a scene before (or without) the radiosity solution.
#include <cstdint>

#include "core/rgb.h"
#include "core/rng.h"
#include "raycast/ray_caster.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace penumbra {

/// Irradiance (W/m²) at a surface point, on the side its normal points to, from all light polygons:
///   E = Σ_lights Ke × ∫_light cosθ_r cosθ_l / (π r²) V dA
/// (Ke times the differential-area-to-area form factor of a Lambertian emitter; Cohen & Wallace 1993, ch. 4).
/// Only light points in front of the receiver (cosθ_r > 0) and in front of the light (cosθ_l > 0: a light
/// emits to the side of its normal) contribute. V is a shadow ray RayCaster::occluded(Segment{point,
/// lightPoint, sp.polygon, light}).
///
/// Estimator: per light, samplesPerAxis² stratified jittered points of the unit square mapped onto the
/// light, each weighted by the map's area density so the estimate is unbiased. Quads use the bilinear
/// patch through their corners (weight |Jacobian|); other convex polygons are fan-triangulated, the
/// first coordinate selecting a triangle by its area CDF and, rescaled, going with the second through
/// the square-root barycentric map (Shirley 1992; uniform in area).
/// The receiver polygon is never its own light. Preconditions: samplesPerAxis >= 1; `caster` built from
/// `scene`. Cost: (number of lights) × samplesPerAxis² shadow rays.
Rgb directIrradiance(const Scene& scene, const RayCaster& caster, const SurfacePoint& sp, int samplesPerAxis,
                     Rng& rng);

/// A radiance function for renderImage showing direct illumination only:
///   front side:  L = Ke / π + Kd × E / π   (E from directIrradiance with shadowSamplesPerAxis²
///                                            samples per light)
///   back side:   L = 0 (polygons are one-sided: they neither emit nor reflect on the back).
/// The random stream of each evaluation is seeded from `seed`, the polygon and the exact bits of the
/// point, so the result is a deterministic function of the surface point. `scene` and `caster` are
/// captured by reference and must outlive the function. Thread-safe.
RadianceFunction directRadiance(const Scene& scene, const RayCaster& caster, int shadowSamplesPerAxis,
                                uint64_t seed = 0);

}  // namespace penumbra
