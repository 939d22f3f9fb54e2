#include "reference/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/error.h"

namespace penumbra {

namespace {

constexpr double kInvPi = 1.0 / std::numbers::pi;

/// The first surface along a ray, if it is a front side. The position is recomputed in double on the
/// polygon's plane (Embree's is float), as the renderer does for primary hits.
std::optional<PathVertex> frontHit(const Scene& scene, const RayCaster& caster, const Vec3& origin,
                                   const Vec3& dir, int ignore) {
  const Hit hit = caster.closestHit(origin, dir, 0, INFINITY, ignore);
  if (hit.polygon < 0) return std::nullopt;
  const Polygon& poly = scene.polygons[hit.polygon];
  const double cosine = dot(dir, poly.normal);
  if (!(cosine < 0)) return std::nullopt;  // back side: black, opaque
  PathVertex v{hit.polygon, hit.point, poly.normal};
  const double t = dot(poly.vertices[0] - origin, poly.normal) / cosine;
  if (std::isfinite(t) && t > 0) v.point = origin + dir * t;
  return v;
}

/// Power heuristic (Veach 1997, β = 2) weight of the light-sampling strategy, from the two solid-angle
/// densities of the same direction: light area sampling and cosine sampling.
double misLightWeight(double lightPdf, double cosinePdf) {
  const double a = lightPdf * lightPdf, b = cosinePdf * cosinePdf;
  return a + b > 0 ? a / (a + b) : 1;
}

}  // namespace

Vec3 sampleCosineHemisphere(const Vec3& n, double u1, double u2) {
  // Uniform point on the unit disc (polar), lifted: z = sqrt(1 − r²) gives the density cos θ / π
  const double r = std::sqrt(u1);
  const double phi = 2 * std::numbers::pi * u2;
  const double dx = r * std::cos(phi), dy = r * std::sin(phi);
  const double dz = std::sqrt(std::max(0.0, 1 - u1));
  const Vec3 t = normalize(anyOrthogonal(n));
  const Vec3 b = cross(n, t);
  return normalize(t * dx + b * dy + n * dz);
}

PathTracer::PathTracer(const Scene& scene, const RayCaster& caster, const PathTracerOptions& options)
    : m_scene(scene), m_caster(caster), m_options(options) {
  PENUMBRA_CHECK(options.rouletteFromBounce >= 0, "rouletteFromBounce must be >= 0");
  for (int id : scene.lights) {
    const Polygon& p = scene.polygons[id];
    if (p.vertices.size() < 3 || scene.materialOf(id).emission.isZero()) continue;
    Light l;
    l.polygon = id;
    for (size_t k = 1; k + 1 < p.vertices.size(); ++k) {
      l.area += 0.5 * length(cross(p.vertices[k] - p.vertices[0], p.vertices[k + 1] - p.vertices[0]));
      l.fanCdf.push_back(l.area);
    }
    if (l.area > 0) m_lights.push_back(std::move(l));
  }
  m_lightOf.assign(scene.polygons.size(), -1);
  for (int k = 0; k < static_cast<int>(m_lights.size()); ++k) m_lightOf[m_lights[k].polygon] = k;
}

Vec3 PathTracer::sampleLight(int k, double u1, double u2, double u3) const {
  const Light& l = m_lights[k];
  const std::vector<Vec3>& v = m_scene.polygons[l.polygon].vertices;
  // Fan triangle (v0, v[t+1], v[t+2]) by area, then the square-root barycentric map (uniform in area)
  const double target = u1 * l.area;
  size_t t = std::upper_bound(l.fanCdf.begin(), l.fanCdf.end(), target) - l.fanCdf.begin();
  t = std::min(t, l.fanCdf.size() - 1);
  const double s = std::sqrt(u2);
  return v[0] * (1 - s) + v[t + 1] * (s * (1 - u3)) + v[t + 2] * (s * u3);
}

Rgb PathTracer::sampleDirectIrradiance(const PathVertex& x, Rng& rng, bool weighted) const {
  Rgb e;
  for (int k = 0; k < static_cast<int>(m_lights.size()); ++k) {
    const Light& l = m_lights[k];
    // Three numbers drawn for every light, used or not, so the streams stay aligned
    const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
    if (l.polygon == x.polygon) continue;  // a plane does not light itself
    const Polygon& lp = m_scene.polygons[l.polygon];
    const Vec3 y = sampleLight(k, u1, u2, u3);
    const Vec3 d = y - x.point;
    const double r2 = lengthSquared(d);
    if (!(r2 > 0)) continue;
    // One-sided both ways: the receiver's front and the light's emitting side must face each other
    const double r = std::sqrt(r2);
    const double cosR = dot(x.normal, d) / r;
    const double cosL = -dot(lp.normal, d) / r;
    if (!(cosR > 0) || !(cosL > 0)) continue;
    if (m_caster.occluded(Segment{x.point, y, x.polygon, l.polygon})) continue;
    // Ke × A cosθ_r cosθ_l / (π r²): the irradiance estimate of a uniform area sample
    double w = 1;
    if (weighted) w = misLightWeight(r2 / (l.area * cosL), cosR * kInvPi);
    e += m_scene.materialOf(l.polygon).emission * (w * l.area * cosR * cosL * kInvPi / r2);
  }
  return e;
}

Rgb PathTracer::reflectedRadiance(const PathVertex& first, int firstBounce, Rng& rng) const {
  const bool nee = m_options.nextEventEstimation;
  Rgb result;
  Rgb throughput(1.0);  // product of Kd over the cosine-sampled bounces so far (pdf cos/π cancels)
  PathVertex x = first;
  for (int bounce = firstBounce;; ++bounce) {
    const Rgb& kd = m_scene.materialOf(x.polygon).reflectance;
    if (kd.isZero()) break;
    // Next event: direct light reflected at x, MIS-weighted against the continuation below
    if (nee) result += throughput * kd * sampleDirectIrradiance(x, rng, true) * kInvPi;
    // Continue: cosine-weighted direction, weight Kd
    throughput = throughput * kd;
    if (bounce >= m_options.rouletteFromBounce) {
      const double q = std::min(kMaxSurvival, throughput.maxComponent());
      if (!(rng.uniform() < q)) break;
      throughput *= 1.0 / q;
    }
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const Vec3 dir = sampleCosineHemisphere(x.normal, u1, u2);
    const std::optional<PathVertex> next = frontHit(m_scene, m_caster, x.point, dir, x.polygon);
    if (!next) break;
    // Emission met by the continuation: all of it without NEE, its MIS share with it
    const int k = m_lightOf[next->polygon];
    if (k >= 0) {
      double w = 1;
      if (nee) {
        const double r2 = lengthSquared(next->point - x.point);
        const double cosL = -dot(dir, next->normal);
        w = 1 - misLightWeight(r2 / (m_lights[k].area * cosL), dot(dir, x.normal) * kInvPi);
      }
      result += throughput * m_scene.materialOf(next->polygon).emission * (w * kInvPi);
    }
    x = *next;
  }
  return result;
}

Rgb PathTracer::outgoingRadiance(const PathVertex& x, Rng& rng) const {
  return m_scene.materialOf(x.polygon).emission * kInvPi + reflectedRadiance(x, 0, rng);
}

Rgb PathTracer::directRadiance(const PathVertex& x, Rng& rng) const {
  const Material& m = m_scene.materialOf(x.polygon);
  return (m.emission + m.reflectance * sampleDirectIrradiance(x, rng, false)) * kInvPi;
}

Rgb PathTracer::incidentRadiance(const Vec3& origin, const Vec3& dir, int ignore, Rng& rng) const {
  const std::optional<PathVertex> x = frontHit(m_scene, m_caster, origin, dir, ignore);
  if (!x) return Rgb();
  return outgoingRadiance(*x, rng);
}

}  // namespace penumbra
