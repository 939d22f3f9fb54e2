#include "visibility/ray_visibility.h"

#include <memory>
#include <optional>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/rng.h"
#include "geometry/form_factor.h"

namespace penumbra {

RayVisibility::RayVisibility(const Scene& scene, const RayCaster& caster, const RayVisibilityOptions& options)
    : m_scene(scene), m_caster(caster), m_options(options), m_samplerOf(scene.polygons.size(), -1) {
  PENUMBRA_CHECK(options.samplesPerAxis >= 1, "samplesPerAxis must be at least 1");
  for (int l : scene.lights) {
    if (m_samplerOf[l] >= 0 || scene.polygons[l].vertices.size() < 3) continue;
    m_samplerOf[l] = static_cast<int>(m_samplers.size());
    m_samplers.emplace_back(scene.polygons[l].vertices);
  }
}

SourceSample RayVisibility::evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const {
  PENUMBRA_CHECK(light >= 0 && light < static_cast<int>(m_scene.polygons.size()), "light index out of range");
  const Polygon& lp = m_scene.polygons[light];
  SourceSample out;
  if (lp.vertices.size() < 3 || !(dot(lp.normal, x - lp.vertices[0]) > 0)) return out;  // x behind the light
  out.unoccludedFormFactor = std::max(0.0, pointPolygonFormFactorClipped(x, n, lp.vertices));
  if (!(out.unoccludedFormFactor > 0)) return out;

  // Samplers exist for the scene's lights; any other polygon gets one per call
  std::optional<PolygonSampler> local;
  const PolygonSampler* sampler = nullptr;
  if (m_samplerOf[light] >= 0) {
    sampler = &m_samplers[m_samplerOf[light]];
  } else {
    local.emplace(lp.vertices);
    sampler = &*local;
  }

  // Stratified jittered points on the light; keep those in front of x and of the light
  const int m = m_options.samplesPerAxis;
  const int total = m * m;
  std::vector<Segment> segments;
  std::vector<double> weight, contribution;
  segments.reserve(total);
  weight.reserve(total);
  contribution.reserve(total);
  Rng rng(seed, mixSeed(static_cast<uint64_t>(light)));
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) {
      const double u1 = (i + rng.uniform()) / m, u2 = (j + rng.uniform()) / m;
      const PolygonSample ps = sampler->sample(u1, u2);
      const Vec3 d = ps.point - x;
      const double r2 = lengthSquared(d);
      const double cosX = dot(n, d), cosY = -dot(lp.normal, d);
      if (!(r2 > 0) || !(cosX > 0) || !(cosY > 0)) continue;
      segments.push_back(Segment{x, ps.point, receiver, light});
      weight.push_back(ps.weight);
      contribution.push_back(ps.weight * cosX * cosY / (std::numbers::pi * r2 * r2));  // cosines unnormalised
    }
  }
  if (segments.empty()) return out;

  // Shadow rays, batched
  std::unique_ptr<bool[]> blocked(new bool[segments.size()]);
  m_caster.occluded(segments, std::span<bool>(blocked.get(), segments.size()));
  double sum = 0, visibleWeight = 0, frontWeight = 0;
  for (size_t k = 0; k < segments.size(); ++k) {
    frontWeight += weight[k];
    if (blocked[k]) continue;
    sum += contribution[k];
    visibleWeight += weight[k];
  }
  out.formFactor = sum / total;
  out.visibleFraction = frontWeight > 0 ? visibleWeight / frontWeight : 0.0;
  return out;
}

}  // namespace penumbra
