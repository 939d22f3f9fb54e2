#include "render/direct.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "geometry/sampling.h"

namespace penumbra {

Rgb directIrradiance(const Scene& scene, const RayCaster& caster, const SurfacePoint& sp, int samplesPerAxis,
                     Rng& rng) {
  PENUMBRA_CHECK(samplesPerAxis >= 1, "samplesPerAxis must be at least 1");
  const int n = samplesPerAxis;
  const double invN = 1.0 / n;
  Rgb irradiance;
  for (int light : scene.lights) {
    if (light == sp.polygon) continue;
    const Polygon& lp = scene.polygons[light];
    const Rgb& ke = scene.materialOf(light).emission;
    if (lp.vertices.size() < 3 || ke.isZero()) continue;
    // Stratified estimate of ∫ cosθ_r cosθ_l / (π r²) V dA over the unit square mapped onto the light
    // (geometry/sampling.h: bilinear patches for quads, a third of the variance of fan strata for a
    // square at 8² samples; area-CDF fans otherwise)
    const PolygonSampler sampler(lp.vertices);
    if (!(sampler.area() > 0)) continue;
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double u1 = (i + rng.uniform()) * invN;
        const double u2 = (j + rng.uniform()) * invN;
        const PolygonSample ls = sampler.sample(u1, u2);
        const Vec3& y = ls.point;
        const Vec3 d = y - sp.point;
        const double r2 = lengthSquared(d);
        if (!(r2 > 0)) continue;
        // Both surfaces must face each other: receiver front side, emitting side of the light
        const double cosR = dot(sp.normal, d);
        const double cosL = -dot(lp.normal, d);
        if (!(cosR > 0) || !(cosL > 0)) continue;
        if (caster.occluded(Segment{sp.point, y, sp.polygon, light})) continue;
        sum += ls.weight * cosR * cosL / (r2 * r2);  // cosθ_r cosθ_l / r², the cosines unnormalised by r
      }
    }
    const double formFactor = sum / (std::numbers::pi * n * n);
    irradiance += ke * formFactor;
  }
  return irradiance;
}

RadianceFunction directRadiance(const Scene& scene, const RayCaster& caster, int shadowSamplesPerAxis,
                                uint64_t seed) {
  PENUMBRA_CHECK(shadowSamplesPerAxis >= 1, "shadowSamplesPerAxis must be at least 1");
  return [&scene, &caster, shadowSamplesPerAxis, seed](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    // A stream determined by the surface point alone, hence by the pixel sample, not by the thread
    Rng rng(mixSeed(seed, std::bit_cast<uint64_t>(sp.point.x), std::bit_cast<uint64_t>(sp.point.y)),
            mixSeed(std::bit_cast<uint64_t>(sp.point.z), static_cast<uint64_t>(sp.polygon)));
    const Material& m = scene.materialOf(sp.polygon);
    const Rgb e = directIrradiance(scene, caster, sp, shadowSamplesPerAxis, rng);
    return (m.emission + m.reflectance * e) / std::numbers::pi;
  };
}

}  // namespace penumbra
