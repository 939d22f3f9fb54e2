#include "render/direct.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace penumbra {

namespace {

/// A point on a light polygon and its weight: the area density of the map from the unit square at that
/// point (|Jacobian|), so that mean(f(point) × weight) over uniform (u1, u2) estimates ∫ f dA.
struct LightSample {
  Vec3 point;
  double weight = 0;
};

/// Quads: the bilinear patch through the four corners, which for a convex quad maps the unit square
/// one-to-one onto it; square strata stay compact on the light (a third of the variance of fan strata
/// for a square at 8² samples). The weight is the exact Jacobian, so the estimate is unbiased for any
/// convex quad.
LightSample sampleQuad(const std::vector<Vec3>& v, double u1, double u2) {
  const Vec3 p =
      v[0] * ((1 - u1) * (1 - u2)) + v[1] * (u1 * (1 - u2)) + v[2] * (u1 * u2) + v[3] * ((1 - u1) * u2);
  const Vec3 dpdu1 = (v[1] - v[0]) * (1 - u2) + (v[2] - v[3]) * u2;
  const Vec3 dpdu2 = (v[3] - v[0]) * (1 - u1) + (v[2] - v[1]) * u1;
  return {p, length(cross(dpdu1, dpdu2))};
}

/// Other convex polygons, uniformly in area: u1 picks a fan triangle (v0, v[k], v[k+1]) by the area CDF
/// and is rescaled to [0, 1] within it, then (u1', u2) → the square-root barycentric map (Shirley 1992).
/// `totalArea` is Σ of the fan triangle areas; the weight is totalArea everywhere.
LightSample sampleFan(const std::vector<Vec3>& v, double totalArea, double u1, double u2) {
  const size_t last = v.size() - 2;  // fan triangles are (v0, v[k], v[k+1]) for k = 1 .. last
  double target = u1 * totalArea;
  double area = 0;
  size_t k = 1;
  // Walk the area CDF; the last triangle takes any rounding remainder
  for (;; ++k) {
    area = 0.5 * length(cross(v[k] - v[0], v[k + 1] - v[0]));
    if (target < area || k == last) break;
    target -= area;
  }
  const double w = area > 0 ? std::clamp(target / area, 0.0, 1.0) : 0.0;
  const double s = std::sqrt(w);
  return {v[0] * (1 - s) + v[k] * (s * (1 - u2)) + v[k + 1] * (s * u2), totalArea};
}

double fanArea(const std::vector<Vec3>& v) {
  double a = 0;
  for (size_t k = 1; k + 1 < v.size(); ++k) a += 0.5 * length(cross(v[k] - v[0], v[k + 1] - v[0]));
  return a;
}

}  // namespace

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
    const double area = fanArea(lp.vertices);
    if (lp.vertices.size() < 3 || !(area > 0) || ke.isZero()) continue;
    // Stratified estimate of ∫ cosθ_r cosθ_l / (π r²) V dA over the unit square mapped onto the light
    const bool quad = lp.vertices.size() == 4;
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double u1 = (i + rng.uniform()) * invN;
        const double u2 = (j + rng.uniform()) * invN;
        const LightSample ls = quad ? sampleQuad(lp.vertices, u1, u2) : sampleFan(lp.vertices, area, u1, u2);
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
