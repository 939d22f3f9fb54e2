#pragma once
/// The study's ground truth and what is measured against it: the path-traced image (src/reference), the
/// exact direct image, the split of a radiosity image into its direct and indirect parts, the 8-bit
/// metric debiased for the truth's noise, ratio images and per-object ratios.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "geometry/sampling.h"
#include "geometry/vec2.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "render/image.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "visibility/source_visibility.h"

namespace penumbra {

struct TruthResult {
  std::string key;        ///< cache key (scene files, path-tracer sources, sampling parameters)
  bool fromCache = false;
  long spp = 0;
  int batches = 0;
  double seconds = 0;     ///< path tracing time when it was computed
  double sigmaE = 0;      ///< standard error the truth's noise adds to E (delta method, reference.h)
  double sigmaESplit = 0; ///< the same from the two halves of the batches
  double sigmaRelative = 0;
  Image mean;             ///< radiance, W/m²/sr
  Image sigma;            ///< per-pixel standard error of `mean`
  /// The exact direct image: at every pixel sample (the study's own RenderOptions) (Ke + Kd E_d)/π with
  /// E_d = Σ_lights Ke F(x → visible part of the light) from an exact SourceVisibility.
  Image direct;
};

/// A solution image measured against the truth.
struct TruthError {
  double e = 0;             ///< E: 8-bit sRGB RMS difference against the truth's mean
  double eTrue = 0;         ///< sqrt(max(0, E² − σ_E²)): E against the noise-free truth
  double eTrueSigma = 0;    ///< its standard error (from the truth's noise; see truth.cpp)
  double relative = 0;      ///< relative L2 error of linear radiance against the truth's mean
  double eDirect = 0;       ///< E of the image's direct part against the exact direct image
  double eIndirect = 0;     ///< E of its indirect part against truth − exact direct, debiased like eTrue
  double meanRatio = 0;     ///< Σ image / Σ truth over all pixels and channels
};

/// E_true and its standard error for `image` against a truth with per-pixel standard errors `sigma`.
/// Delta method: with s_i = q'(t_i) σ_i (q the unrounded 8-bit tone curve) and d_i = q(a_i) − q(t_i),
/// E² = (1/N) Σ d_i² has expectation E_true² + σ_E², σ_E² = (1/N) Σ s_i², and variance
/// (1/N²) Σ (4 d_i² s_i² + 2 s_i⁴); the standard error of E_true is that of E² over 2 E_true.
/// `sigmaE2Systematic` is an uncertainty of σ_E² itself, added in quadrature to E²'s (the study passes
/// the disagreement of its two estimates of σ_E², delta method and split halves).
struct DebiasedError {
  double e = 0, sigmaE = 0, eTrue = 0, eTrueSigma = 0;
};
DebiasedError debiasedError(const Image& image, const Image& truthMean, const Image& truthSigma, double exposure,
                            double sigmaE2Systematic = 0);

/// The standard error of the mean channel sum (r + g + b) over `pixels` of a truth whose per-pixel,
/// per-channel standard errors are `sigma` (the study's regions.csv `truth_sigma`). A path carries all
/// three channels (one path, its throughput per channel), so a pixel's channel errors are correlated and
/// the σ of their sum is not the channels' σ in quadrature (up to √3 too small for a grey surface) but at
/// most their sum (triangle inequality; equal when the errors are fully correlated, as on a grey surface):
/// σ_r + σ_g + σ_b is taken, an upper bound. Different pixels' errors are independent (their own streams).
double channelSumSigmaOfMean(const Image& sigma, std::span<const size_t> pixels);

/// The exact direct image (see TruthResult::direct) through renderImage with `options`.
Image exactDirectImage(const Scene& scene, const RayCaster& caster, const SourceVisibility& exact,
                       const CameraDesc& camera, const RenderOptions& options);

/// The indirect part of a solution's displayed image: ρ × (irradiance gathered from reflectors, summed
/// over each leaf and its ancestors), averaged at the vertices like Solver::vertexRadiosity, interpolated
/// by Solver::radiosityAt at the same pixel samples. The displayed image minus this is its direct part.
Image solutionIndirectImage(const Scene& scene, const RayCaster& caster, const Solver& solver,
                            const CameraDesc& camera, const RenderOptions& options);

/// The direct irradiance at a surface point by a Monte Carlo estimate cheap enough for every hit of a
/// final gather: E_direct(x) = Σ_l Ke_l [F_u(x → l) − ∫_l (1 − V) cos θ_x cos θ_l / (π r²) dA], the exact
/// unoccluded form factor (Lambert's formula, clipped to the tangent half-space) minus a one-sample area
/// estimate of the part occluders hide, one shadow ray per light. Unbiased; exact where a light is
/// unoccluded; without plain area sampling's unbounded 1/r² tail next to a light (a surface meeting a
/// light, the walls of a closed box that all emit), which remains only for hidden light points close to
/// x. One-sided lights as in the solver (nothing behind a light's plane). Thread-safe; `scene` and
/// `caster` must outlive it.
class HitDirectLight {
 public:
  HitDirectLight(const Scene& scene, const RayCaster& caster);
  /// E_direct (W/m²) at x on `polygon` (unit normal n); draws two numbers per light from `rng`.
  Rgb irradiance(int polygon, const Vec3& x, const Vec3& n, Rng& rng) const;

 private:
  const Scene& m_scene;
  const RayCaster& m_caster;
  std::vector<int> m_lights;
  std::vector<PolygonSampler> m_samplers;
};

/// The indirect part of a solution by a final gather at every pixel sample (the final gather of
/// Lischinski, Tampieri & Greenberg 1993): ρ/π × E_r(x) with E_r(x) = ∫ (B(y) − Ke(y)) cos θ dω / π
/// estimated by raysPerAxis² stratified cosine-weighted rays from the sample point x into the solution's
/// displayed radiosity B (Solver::vertexRadiosity, interpolated; the emitters' own Ke left out, since the
/// direct light is computed apart). It does not use the receiver's links: the light a receiver element's
/// constant misses (a dim receiver that sees the room through a slit) is found at the pixel itself, and
/// the mesh's interpolation of the indirect light (quadtree banding) is not seen. Monte Carlo noise: the
/// rays of each sample point come from a stream seeded by `options.seed` and the point, so the image is
/// deterministic. With more than one sample per pixel the pixel's samples share their rays' cells out
/// (PixelStrata, below). With bounces > 1 the values the rays hit are themselves re-gathered first, bounces − 1
/// times: every leaf vertex (a quarter of the way to its leaf's centroid, as Solver::vertexGather) gathers
/// its reflected light the same way, and keeps the display's direct light and emission (needs
/// SolverOptions::vertexGather); so the error of the links' indirect light enters one bounce later.
/// With `directAtHits` the rays see only the display's interreflected part (Solver::vertexGather of the
/// reflectors, needs SolverOptions::vertexGather) and the direct light at each hit is estimated there
/// (HitDirectLight, one shadow ray per light and hit): the display's
/// direct light is the exact irradiance at the vertices interpolated over the leaf, which next to a
/// contact line or in a shadow narrower than a leaf is off by tens of per cent, and a receiver facing
/// such a strip (the front of a book lying on a desk, the sides of books in a row) gathers it at full
/// weight. Cost: pixels × samplesPerAxis² × raysPerAxis² closest-hit rays plus a leaf lookup each (and with
/// directAtHits one shadow ray per light each), and per extra bounce Σ_leaves |ring| × vertexRaysPerAxis²
/// more (`vertexRaysPerAxis` 0: raysPerAxis). The vertex passes' estimates are unbiased at any ray count,
/// and each pixel sample's rays average them over the many vertices they hit, so the extra bounces can
/// use far fewer rays than the pixel pass (docs/decisions.md). `stats`, when given, receives the points
/// and seconds of each part.
/// The pixel pass's gather at short hits: a ray from a pixel sample that hits a surface closer than
/// `factor` × the side (√area) of the hit's leaf takes the hit's interreflected light from raysPerAxis²
/// cosine rays gathered at the hit point (their hits taking the values and their direct light as the
/// pixel's rays do), not from the vertex values interpolated over that leaf. Between close surfaces (the
/// sides of books in a slit, a concave corner, a contact line) the interreflected light varies over a
/// distance of the order of the gap, far less than a leaf, and the vertex values, gathered a quarter of
/// the way into the leaf and interpolated, miss it (docs/results.md, session 11). factor 0: off. Needs
/// directAtHits. Cost: raysPerAxis² more rays and shadow rays for each short hit.
struct ShortHitGather {
  double factor = 0;
  int raysPerAxis = 4;
  int levels = 2;  ///< a short hit of such a gather gathers again (half the rays per axis), down to this many levels
};
/// The pixel pass's rays shared out between the samples of one pixel: with n × n samples per pixel and
/// raysPerAxis² rays per sample, each ray's cell of the raysPerAxis × raysPerAxis grid of directions (the
/// unit square of sampleCosineHemisphere) is split into n × n sub-cells, and each sample of the pixel
/// takes a different one in every cell, so the pixel's n² raysPerAxis² rays are one stratification of
/// (n raysPerAxis)² cells instead of n² independent ones of raysPerAxis² (the variance of a pixel's
/// gather falls by about that much more stratification, docs/results.md, session 13). Every ray stays
/// uniform over its cell, so each sample's estimate is unbiased on its own.
struct PixelStrata {
  uint64_t pixelSeed = 0;  ///< the same for every sample of the pixel
  int sample = 0;          ///< which of the pixel's samples, 0 … n² − 1
  int samplesPerAxis = 1;  ///< n
};
/// The sub-cell (sx, sy), each in 0 … n − 1, that pixel sample `sample` takes in the next cell: one draw
/// from `pixelRng` (seeded by PixelStrata::pixelSeed, drawn cell by cell in the same order by every sample
/// of the pixel), a random cyclic shift of the n² sub-cells, so that the pixel's samples take each sub-cell
/// of a cell exactly once and each sample alone a uniformly random one.
Vec2 gatherSubCell(Rng& pixelRng, int sample, int samplesPerAxis);

struct GatherStats {
  long vertexPoints = 0;       ///< gather points of one vertex pass (Σ_leaves |ring|)
  double vertexSeconds = 0;    ///< wall time of all vertex passes
  double pixelSeconds = 0;     ///< wall time of the pixel pass
  double vertexCpuSeconds = 0; ///< CPU time (user + system, every thread) of all vertex passes
  double pixelCpuSeconds = 0;  ///< CPU time of the pixel pass
};
Image finalGatherIndirectImage(const Scene& scene, const RayCaster& caster, const Solver& solver,
                               const CameraDesc& camera, const RenderOptions& options, int raysPerAxis,
                               int bounces = 1, bool directAtHits = false, int vertexRaysPerAxis = 0,
                               GatherStats* stats = nullptr, const ShortHitGather& shortHits = {});

/// All the figures of one solution image (and its indirect part) against the truth.
TruthError measureAgainstTruth(const Image& image, const Image& indirect, const TruthResult& truth, double exposure);

/// Ratio image image/truth (sum of channels), false colour: white at 1, saturated blue at ≤ 0.9, red at
/// ≥ 1.1; black where the truth is black. Each pixel shows the ratio of the sums over the pixels of its
/// own region (`regionOf`, -1 for none) within `radius` pixels, so the truth's per-pixel noise (several
/// per cent) averages down by about 2 × radius + 1 without blurring across region boundaries.
/// 8-bit RGB for writePng.
std::vector<uint8_t> ratioImage(const Image& image, const Image& truth, const std::vector<int>& regionOf,
                                int radius = 4);

/// Regions of a view: the scene object (Polygon::object, or "polygon N") and the axis its face points
/// along ("desk_top:+y") whose front side each pixel centre sees, with " near light" appended for
/// non-emitting points within half a light's diagonal of that light's bounding box (the ring round a
/// ceiling light). Row-major, width × height; "" for background and back sides.
std::vector<std::string> pixelObjects(const Scene& scene, const RayCaster& caster, const CameraDesc& camera);

}  // namespace penumbra
