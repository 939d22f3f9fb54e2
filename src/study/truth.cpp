#include "study/truth.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>

#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"
#include "core/timer.h"
#include "geometry/form_factor.h"
#include "geometry/sampling.h"
#include "reference/path_tracer.h"
#include "reference/reference.h"
#include "render/camera.h"
#include "render/compare.h"
#include "render/tonemap.h"

namespace penumbra {

DebiasedError debiasedError(const Image& image, const Image& truthMean, const Image& truthSigma, double exposure,
                            double sigmaE2Systematic) {
  PENUMBRA_CHECK(image.pixels.size() == truthMean.pixels.size() && truthMean.pixels.size() == truthSigma.pixels.size(),
                 "images of different sizes");
  DebiasedError out;
  const double scale = std::exp2(exposure);
  const std::vector<uint8_t> qa = toneMap(image, exposure), qt = toneMap(truthMean, exposure);
  // Σ d², Σ s², and the variance terms of E² (delta method, truth.h)
  double d2 = 0, s2 = 0, var = 0;
  for (size_t i = 0; i < truthMean.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(qa[3 * i + c]) - static_cast<double>(qt[3 * i + c]);
      const double s = toneCurveSlope(truthMean.pixels[i][c], scale) * truthSigma.pixels[i][c];
      d2 += d * d;
      s2 += s * s;
      var += 4 * d * d * s * s + 2 * s * s * s * s;
    }
  const double n = 3.0 * static_cast<double>(truthMean.pixels.size());
  if (n == 0) return out;
  out.e = std::sqrt(d2 / n);
  out.sigmaE = std::sqrt(s2 / n);
  const double e2True = d2 / n - s2 / n;
  out.eTrue = std::sqrt(std::max(0.0, e2True));
  const double sigmaE2 = std::hypot(std::sqrt(var) / n, sigmaE2Systematic);
  // Near zero the square root is not linear: quote the root of E²'s standard error instead
  out.eTrueSigma = out.eTrue > std::sqrt(sigmaE2) ? sigmaE2 / (2 * out.eTrue) : std::sqrt(sigmaE2);
  return out;
}

double channelSumSigmaOfMean(const Image& sigma, std::span<const size_t> pixels) {
  if (pixels.empty()) return 0;
  double var = 0;
  for (size_t i : pixels) {
    const double s = sigma.pixels[i].sum();
    var += s * s;
  }
  return std::sqrt(var) / static_cast<double>(pixels.size());
}

Image solutionIndirectImage(const Scene& scene, const RayCaster& caster, const Solver& solver,
                            const CameraDesc& camera, const RenderOptions& options) {
  const Mesh& mesh = solver.mesh();
  std::vector<Rgb> values;
  if (solver.options().vertexGather) {
    // The reflectors' part of what vertexRadiosity shows (gathered at the vertices)
    values = solver.vertexGather(true);
  } else {
    const std::vector<Rgb> gathered = solver.gatheredFromReflectors();
    // Per leaf: ρ × Σ over the leaf and its ancestors; per vertex: the area-weighted mean of its leaves
    const int nv = mesh.vertexCount();
    std::vector<Rgb> sum(nv);
    std::vector<double> weight(nv, 0);
    const LeafBoundaries& lb = mesh.leafBoundaries();
    for (int e : mesh.leaves()) {
      const Element& el = mesh.element(e);
      Rgb h;
      for (int a = e; a >= 0; a = mesh.element(a).parent) h += gathered[a];
      const Rgb b = scene.materialOf(el.polygon).reflectance * h;
      for (int v : lb.of(e)) {
        sum[v] += b * el.area;
        weight[v] += el.area;
      }
    }
    values.assign(nv, Rgb());
    for (int v = 0; v < nv; ++v)
      if (weight[v] > 0) values[v] = sum[v] / weight[v];
  }
  const RadianceFunction radiance = [&](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    return solver.radiosityAt(sp.polygon, sp.point, values) / std::numbers::pi;
  };
  return renderImage(scene, caster, camera, options, radiance);
}

HitDirectLight::HitDirectLight(const Scene& scene, const RayCaster& caster) : m_scene(scene), m_caster(caster) {
  for (int l : scene.lights) {
    m_lights.push_back(l);
    m_samplers.emplace_back(scene.polygons[l].vertices);
  }
}

Rgb HitDirectLight::irradiance(int polygon, const Vec3& x, const Vec3& n, Rng& rng) const {
  Rgb e;
  for (size_t k = 0; k < m_lights.size(); ++k) {
    const int light = m_lights[k];
    // Two numbers per light, used or not, so that the stream stays aligned
    const double u1 = rng.uniform(), u2 = rng.uniform();
    if (light == polygon) continue;
    const Polygon& lp = m_scene.polygons[light];
    if (!(dot(lp.normal, x - lp.vertices[0]) > 0)) continue;  // one-sided: behind the light's plane
    const double fu = pointPolygonFormFactorClipped(x, n, lp.vertices);
    if (!(fu > 0)) continue;
    // The hidden part, by one area sample of the light
    const PolygonSample s = m_samplers[k].sample(u1, u2);
    const Vec3 d = s.point - x;
    const double r2 = lengthSquared(d);
    double hidden = 0;
    if (r2 > 0) {
      const double r = std::sqrt(r2);
      const double cosX = dot(n, d) / r, cosL = -dot(lp.normal, d) / r;
      if (cosX > 0 && cosL > 0 && m_caster.occluded(Segment{x, s.point, polygon, light}))
        hidden = s.weight * cosX * cosL / (std::numbers::pi * r2);
    }
    e += m_scene.materialOf(light).emission * (fu - hidden);
  }
  return e;
}

Vec2 gatherSubCell(Rng& pixelRng, int sample, int samplesPerAxis) {
  // A random cyclic shift of the n² sub-cells per cell: sample k takes sub-cell (k + shift) mod n², so
  // the pixel's samples take every sub-cell once, and each alone a uniformly random one
  const int n2 = samplesPerAxis * samplesPerAxis;
  const int shift = std::min(n2 - 1, static_cast<int>(pixelRng.uniform() * n2));
  const int k = (sample % n2 + shift) % n2;
  return Vec2{static_cast<double>(k % samplesPerAxis), static_cast<double>(k / samplesPerAxis)};
}

namespace {

/// ρ/π × (1/N) Σ (B − Ke) over N = n² stratified cosine-weighted rays from x (on `polygon`, normal n) into
/// the vertex values `values` (Solver::radiosityAt): the reflected radiance at x, emission left out. With
/// `hitDirect`, `values` hold only the interreflected part of the display and the hit's direct light is
/// estimated at the hit itself (HitDirectLight::irradiance), so B − Ke = values(hit) + ρ_h Ê_direct(hit).
/// With `shortHits` (and `hitDirect`), a ray whose hit lies closer than shortHits->factor × the side of the
/// hit's leaf takes the hit's interreflected light from a gather of shortHits->raysPerAxis² rays at the hit
/// itself, not from `values` interpolated over that leaf (ShortHitGather).
Rgb gatherAt(const Scene& scene, const RayCaster& caster, const Solver& solver, const std::vector<Rgb>& values,
             int polygon, const Vec3& x, const Vec3& n, int raysPerAxis, uint64_t seed,
             const HitDirectLight* hitDirect = nullptr, const ShortHitGather* shortHits = nullptr,
             const PixelStrata* strata = nullptr) {
  const Rgb rho = scene.materialOf(polygon).reflectance;
  if (rho.isZero()) return Rgb();
  // A stream per point: deterministic on any thread count
  Rng rng(mixSeed(mixSeed(seed, 0x6761746865ULL, static_cast<uint64_t>(polygon)),
                  mixSeed(std::bit_cast<uint64_t>(x.x), std::bit_cast<uint64_t>(x.y)), std::bit_cast<uint64_t>(x.z)));
  // With density cos θ / π, E_r ≈ (1/N) Σ (B − Ke) at the hits
  Rgb e;
  const int nn = raysPerAxis * raysPerAxis;
  // With `strata`, the ray of cell s takes the sub-cell of this pixel sample (gatherSubCell); otherwise it
  // is jittered over its whole cell
  std::optional<Rng> pixelRng;
  if (strata) pixelRng.emplace(strata->pixelSeed);
  for (int s = 0; s < nn; ++s) {
    double u1 = 0, u2 = 0;
    if (strata) {
      const Vec2 c = gatherSubCell(*pixelRng, strata->sample, strata->samplesPerAxis);
      const double m = strata->samplesPerAxis;
      u1 = (s % raysPerAxis + (c[0] + rng.uniform()) / m) / raysPerAxis;
      u2 = (s / raysPerAxis + (c[1] + rng.uniform()) / m) / raysPerAxis;
    } else {
      u1 = (s % raysPerAxis + rng.uniform()) / raysPerAxis;
      u2 = (s / raysPerAxis + rng.uniform()) / raysPerAxis;
    }
    const Vec3 dir = sampleCosineHemisphere(n, u1, u2);
    const Hit h = caster.closestHit(x, dir, 0, INFINITY, polygon);
    if (h.polygon < 0 || !(dot(dir, scene.polygons[h.polygon].normal) < 0)) continue;  // miss or back side
    if (hitDirect) {
      // The hit's own direct light, not the display's; its interreflected light from the values, or for a
      // hit nearer than its leaf's size, gathered at the hit
      const Vec3& nh = scene.polygons[h.polygon].normal;
      Rgb reflected;
      const Mesh& mesh = solver.mesh();
      if (shortHits && shortHits->factor > 0 && shortHits->levels > 0 &&
          h.t < shortHits->factor * std::sqrt(mesh.element(mesh.locateLeaf(h.polygon, h.point)).area)) {
        // Each level deeper with half the rays per axis (its estimate is averaged over the rays above)
        const ShortHitGather deeper{shortHits->factor, std::max(1, shortHits->raysPerAxis / 2), shortHits->levels - 1};
        reflected = gatherAt(scene, caster, solver, values, h.polygon, h.point, nh, shortHits->raysPerAxis,
                             mixSeed(seed, 0x73686f7274ULL), hitDirect, &deeper) *
                    std::numbers::pi;
      } else {
        reflected = solver.radiosityAt(h.polygon, h.point, values);
      }
      e += reflected + scene.materialOf(h.polygon).reflectance * hitDirect->irradiance(h.polygon, h.point, nh, rng);
    } else {
      e += solver.radiosityAt(h.polygon, h.point, values) - scene.materialOf(h.polygon).emission;
    }
  }
  return rho * e / (static_cast<double>(nn) * std::numbers::pi);
}

}  // namespace

Image finalGatherIndirectImage(const Scene& scene, const RayCaster& caster, const Solver& solver,
                               const CameraDesc& camera, const RenderOptions& options, int raysPerAxis,
                               int bounces, bool directAtHits, int vertexRaysPerAxis, GatherStats* stats,
                               const ShortHitGather& shortHits) {
  PENUMBRA_CHECK(raysPerAxis >= 1 && bounces >= 1 && vertexRaysPerAxis >= 0, "final gather needs a ray and a bounce");
  PENUMBRA_CHECK(!(shortHits.factor > 0) || (directAtHits && shortHits.raysPerAxis >= 1),
                 "a gather at short hits needs the direct light at the hits and a ray");
  const int vertexRays = vertexRaysPerAxis > 0 ? vertexRaysPerAxis : raysPerAxis;
  Timer vertexTimer;
  const double vertexCpu = processCpuSeconds();
  std::vector<Rgb> values = solver.vertexRadiosity();
  // The display split into its own part (emission and the direct light at the vertices) and its
  // interreflected part (the vertex gather of the reflectors' links): the rays see the second alone when
  // the hits' direct light is estimated at the hits
  std::vector<Rgb> own, reflected;
  if (bounces > 1 || directAtHits) {
    reflected = solver.options().vertexGather ? solver.vertexGather(true) : std::vector<Rgb>();
    PENUMBRA_CHECK(!reflected.empty(), "a multi-bounce final gather or one with the direct light at its hits needs "
                                       "the vertex gather's split");
    own.resize(values.size());
    for (size_t v = 0; v < values.size(); ++v) own[v] = values[v] - reflected[v];
  }
  std::optional<HitDirectLight> lights;
  if (directAtHits) lights.emplace(scene, caster);
  const HitDirectLight* hitDirect = lights ? &*lights : nullptr;
  if (bounces > 1) {
    const Mesh& mesh = solver.mesh();
    const LeafBoundaries& lb = mesh.leafBoundaries();
    const std::vector<int> leaves = mesh.leaves();
    for (int pass = 1; pass < bounces; ++pass) {
      // Each leaf gathers at its ring's vertices, a quarter of the way to its centroid (as
      // Solver::vertexGather, for concave corners), area-weighted per vertex
      const std::vector<Rgb>& seen = directAtHits ? reflected : values;
      std::vector<std::vector<Rgb>> perLeaf(leaves.size());
      tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
        const Element& el = mesh.element(leaves[i]);
        const std::span<const int> ring = lb.of(leaves[i]);
        const Vec3& n = scene.polygons[el.polygon].normal;
        perLeaf[i].resize(ring.size());
        for (size_t j = 0; j < ring.size(); ++j) {
          const Vec3& v = mesh.vertex(ring[j]);
          perLeaf[i][j] = gatherAt(scene, caster, solver, seen, el.polygon, v + (el.centroid - v) * 0.25, n,
                                   vertexRays, mixSeed(options.seed, static_cast<uint64_t>(pass)), hitDirect) *
                          std::numbers::pi;
        }
      });
      std::vector<Rgb> sum(values.size());
      std::vector<double> weight(values.size(), 0);
      for (size_t i = 0; i < leaves.size(); ++i) {
        const Element& el = mesh.element(leaves[i]);
        const std::span<const int> ring = lb.of(leaves[i]);
        for (size_t j = 0; j < ring.size(); ++j) sum[ring[j]] += perLeaf[i][j] * el.area, weight[ring[j]] += el.area;
      }
      for (size_t v = 0; v < values.size(); ++v)
        if (weight[v] > 0) reflected[v] = sum[v] / weight[v], values[v] = own[v] + reflected[v];
    }
    if (stats) {
      stats->vertexPoints = 0;
      for (int e : leaves) stats->vertexPoints += static_cast<long>(lb.of(e).size());
    }
  }
  if (stats) stats->vertexSeconds = vertexTimer.seconds(), stats->vertexCpuSeconds = processCpuSeconds() - vertexCpu;
  Timer pixelTimer;
  const double pixelCpu = processCpuSeconds();
  const std::vector<Rgb>& seen = directAtHits ? reflected : values;
  const Camera cam(camera);
  const int n = options.samplesPerAxis;
  const RadianceFunction radiance = [&](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    // The pixel and the stratum (i, j) of the pixel's n × n jittered samples this point lies in, from its
    // projection (renderImage's jitter: x + (i + u) / n): the pixel's n² samples then share their rays'
    // directions out as one (raysPerAxis n)² stratification (gatherSubCell)
    std::optional<PixelStrata> strata;
    if (n > 1)
      if (const std::optional<Vec2> q = cam.project(sp.point)) {
        const double px = std::floor((*q)[0]), py = std::floor((*q)[1]);
        const int i = std::clamp(static_cast<int>(((*q)[0] - px) * n), 0, n - 1);
        const int j = std::clamp(static_cast<int>(((*q)[1] - py) * n), 0, n - 1);
        const uint64_t pixel = static_cast<uint64_t>(std::max(0.0, py)) * static_cast<uint64_t>(cam.width()) +
                               static_cast<uint64_t>(std::max(0.0, px));
        strata = PixelStrata{mixSeed(options.seed, 0x7374726174ULL, pixel), j * n + i, n};
      }
    return gatherAt(scene, caster, solver, seen, sp.polygon, sp.point, sp.normal, raysPerAxis, options.seed, hitDirect,
                    &shortHits, strata ? &*strata : nullptr);
  };
  Image image = renderImage(scene, caster, camera, options, radiance);
  if (stats) stats->pixelSeconds = pixelTimer.seconds(), stats->pixelCpuSeconds = processCpuSeconds() - pixelCpu;
  return image;
}

TruthError measureAgainstTruth(const Image& image, const Image& indirect, const TruthResult& truth, double exposure) {
  TruthError t;
  const double systematic = std::abs(truth.sigmaE * truth.sigmaE - truth.sigmaESplit * truth.sigmaESplit);
  const DebiasedError d = debiasedError(image, truth.mean, truth.sigma, exposure, systematic);
  t.e = d.e;
  t.eTrue = d.eTrue;
  t.eTrueSigma = d.eTrueSigma;
  t.relative = compareImages(image, truth.mean, exposure).relativeL2Linear;
  // Direct and indirect parts: image = direct + indirect; truth = exact direct + (truth − exact direct)
  Image direct = image, trueIndirect = truth.mean;
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    direct.pixels[i] -= indirect.pixels[i];
    trueIndirect.pixels[i] -= truth.direct.pixels[i];
  }
  t.eDirect = compareImages(direct, truth.direct, exposure).l2Srgb8;
  t.eIndirect = debiasedError(indirect, trueIndirect, truth.sigma, exposure).eTrue;
  double a = 0, b = 0;
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    a += image.pixels[i].sum();
    b += truth.mean.pixels[i].sum();
  }
  t.meanRatio = b > 0 ? a / b : 0;
  return t;
}

std::vector<uint8_t> ratioImage(const Image& image, const Image& truth, const std::vector<int>& regionOf, int radius) {
  PENUMBRA_CHECK(regionOf.size() == truth.pixels.size() && image.pixels.size() == truth.pixels.size(),
                 "images of different sizes");
  const int w = truth.width, h = truth.height;
  std::vector<uint8_t> out(3 * truth.pixels.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const int region = regionOf[i];
      if (region < 0) continue;
      // Ratio of sums over the window's pixels of the same region
      double a = 0, t = 0;
      for (int v = std::max(0, y - radius); v <= std::min(h - 1, y + radius); ++v)
        for (int u = std::max(0, x - radius); u <= std::min(w - 1, x + radius); ++u) {
          const size_t j = static_cast<size_t>(v) * w + u;
          if (regionOf[j] != region) continue;
          a += image.pixels[j].sum();
          t += truth.pixels[j].sum();
        }
      if (!(t > 0)) continue;
      // −10 % … +10 % onto blue … white … red
      const double r = std::clamp((a / t - 1) / 0.1, -1.0, 1.0);
      const double fade = 1 - std::abs(r);
      out[3 * i] = static_cast<uint8_t>(std::lround(255 * (r > 0 ? 1 : fade)));
      out[3 * i + 1] = static_cast<uint8_t>(std::lround(255 * fade));
      out[3 * i + 2] = static_cast<uint8_t>(std::lround(255 * (r < 0 ? 1 : fade)));
    }
  return out;
}

std::vector<std::string> pixelObjects(const Scene& scene, const RayCaster& caster, const CameraDesc& cameraDesc) {
  const Camera camera(cameraDesc);
  std::vector<std::string> out(static_cast<size_t>(camera.width()) * camera.height());
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 d = camera.direction(x + 0.5, y + 0.5);
      const Hit hit = caster.closestHit(camera.position(), d);
      if (hit.polygon < 0) continue;
      const Polygon& p = scene.polygons[hit.polygon];
      if (!(dot(d, p.normal) < 0)) continue;
      // Object and the side it faces (so a box's top and front are separate regions)
      const int axis = dominantAxis(p.normal);
      const std::string side = std::string(p.normal[axis] > 0 ? "+" : "-") + "xyz"[axis];
      std::string name = (p.object.empty() ? "polygon " + std::to_string(hit.polygon) : p.object) + ":" + side;
      if (!scene.isLight(hit.polygon))
        for (int light : scene.lights) {
          Bounds3 b;
          for (const Vec3& v : scene.polygons[light].vertices) b.extend(v);
          const Vec3 q = componentMin(componentMax(hit.point, b.lo), b.hi);  // nearest point of the box
          if (distance(q, hit.point) < 0.5 * length(b.hi - b.lo)) {
            name += " near light";
            break;
          }
        }
      out[static_cast<size_t>(y) * camera.width() + x] = std::move(name);
    }
  return out;
}

}  // namespace penumbra
