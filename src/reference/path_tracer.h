#pragma once
/// An unbiased Monte Carlo path tracer for the scene's diffuse world: the ground truth the radiosity
/// solutions are measured against. It shares only the scene description and the ray caster with the
/// radiosity code (no solver, no element mesh, no visibility oracle).
///
/// The world it solves is the one the solver solves: every polygon is a one-sided Lambertian surface
/// that emits (Ke, W/m²) and reflects (Kd) on the side its normal points to only; its back side is
/// black and opaque. So the outgoing radiance of a front side at x is
///   L(x) = Ke/π + (Kd/π) ∫_{H+(x)} L_i(x, ω) cos θ dω,
/// and L_i is the outgoing radiance of the first surface hit along ω if it is hit on its front, else 0.
#include <cstdint>

#include "core/rgb.h"
#include "core/rng.h"
#include "geometry/vec3.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"

namespace penumbra {

struct PathTracerOptions {
  /// Next-event estimation: at every surface vertex one shadow ray to a uniformly chosen point of each
  /// light (area sampling), combined with the emission the cosine-sampled continuation meets by multiple
  /// importance sampling (power heuristic, Veach 1997: weights of the two strategies sum to 1 for every
  /// direction, so nothing is counted twice, and the variance stays finite next to an emitter, where area
  /// sampling alone has an unbounded 1/r² tail). false: pure cosine-sampled paths that count all the
  /// emission they hit (slower to converge; kept as an independent estimator for the tests).
  bool nextEventEstimation = true;
  /// Russian roulette from this bounce on (0 = the camera's first hit): the path survives with
  /// probability q = min(kMaxSurvival, max channel of its throughput) and is reweighted by 1/q.
  /// There is no other bounce limit, so the estimator stays unbiased.
  int rouletteFromBounce = 3;
};

/// Largest survival probability of Russian roulette (so that even white paths end, in ~20 bounces).
inline constexpr double kMaxSurvival = 0.95;

/// A front-side surface point of the scene.
struct PathVertex {
  int polygon = -1;
  Vec3 point;   ///< on the polygon's plane
  Vec3 normal;  ///< the polygon's unit normal
};

/// Thread-safe (read-only after construction). `scene` and `caster` must outlive it; `caster` must be
/// built from `scene`.
class PathTracer {
 public:
  PathTracer(const Scene& scene, const RayCaster& caster, const PathTracerOptions& options = {});

  /// One-sample estimate of the radiance (W/m²/sr) arriving at `origin` from direction `dir` (unit):
  /// the outgoing radiance of the first polygon hit, 0 on a miss or a back-side hit. `ignore` is a
  /// polygon the ray must not hit (the one `origin` lies on, or -1). Unbiased; its variance is the
  /// path tracer's. Cost: about 2 rays per bounce with NEE (one per light), mean bounce count 1/(1−ρ).
  Rgb incidentRadiance(const Vec3& origin, const Vec3& dir, int ignore, Rng& rng) const;

  /// One-sample estimate of the outgoing radiance L(x) of a front-side surface point (its emission
  /// Ke/π included).
  Rgb outgoingRadiance(const PathVertex& x, Rng& rng) const;

  /// One-sample estimate of the direct part alone: Ke/π + (Kd/π) E_direct(x), E_direct by one area
  /// sample per light (what `render --direct` computes with its stratified points).
  Rgb directRadiance(const PathVertex& x, Rng& rng) const;

  const Scene& scene() const { return m_scene; }
  const RayCaster& caster() const { return m_caster; }

 private:
  /// Σ_lights Ke × (one-sample estimate of the form factor from x to the light, with visibility); with
  /// `weighted`, each term carries its MIS weight against cosine sampling.
  Rgb sampleDirectIrradiance(const PathVertex& x, Rng& rng, bool weighted) const;
  /// The path from a surface vertex on: Kd/π-weighted radiance reflected at x, emission of x excluded.
  Rgb reflectedRadiance(const PathVertex& x, int bounce, Rng& rng) const;
  /// A uniform-in-area point of light k (fan triangles chosen by area).
  Vec3 sampleLight(int k, double u1, double u2, double u3) const;

  struct Light {
    int polygon = -1;
    double area = 0;
    std::vector<double> fanCdf;  ///< cumulative fan-triangle areas, last = area
  };

  const Scene& m_scene;
  const RayCaster& m_caster;
  PathTracerOptions m_options;
  std::vector<Light> m_lights;
  std::vector<int> m_lightOf;  ///< per polygon, its index in m_lights or -1
};

/// Cosine-weighted direction about the unit normal n (Malley's method: a uniform disc point lifted to the
/// hemisphere); pdf cos θ / π.
Vec3 sampleCosineHemisphere(const Vec3& n, double u1, double u2);

}  // namespace penumbra
