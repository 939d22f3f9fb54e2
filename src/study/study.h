#pragma once
/// The investigation harness (`penumbra study`): a fine reference solution, every configuration tuned to
/// the same number of leaves, and the paper's measurements (Table 1, the error per iteration of Fig. 3,
/// the images of Figs. 2, 4, 5) written as tables, plots, images and an offline HTML report.
#include <optional>
#include <string>
#include <vector>

#include "pipeline/configuration.h"
#include "render/image.h"
#include "scene/scene.h"
#include "study/truth.h"

namespace penumbra {

struct StudyOptions {
  std::vector<Configuration> configs;  ///< empty: every available configuration
  /// Leaves every configuration is tuned to (±leafTolerance); unset: QT/RT's count at the scene's ε_BF,
  /// raised to (1 + leafTolerance) × the fewest leaves a DM row reaches where those lie beyond the
  /// tolerance above it (a dark variant: the light's discontinuities do not depend on ρ, QT/RT's leaves
  /// do), so that every row can reach it (StudyResult::targetRaisedFrom).
  std::optional<int> targetLeaves;
  double leafTolerance = 0.05;
  int maxTuningRuns = 14;  ///< solver runs per configuration for the ε_BF bisection at most
  /// Reference: a quadtree with A_ε / 4^level and ε_BF / 4^level, τ / 10, run to convergence, once with
  /// `referenceRays` rays per link and once with exact visibility of the sources.
  int referenceLevel = 1;
  int referenceRays = 64;
  int pixelSamples = 2;  ///< per axis, for every image of the study (the same for all; see referenceSamples)
  /// Pixel samples per axis of the radiosity reference row alone (its exact direct image and its final
  /// gather; 0, the default: twice pixelSamples, at most 16). The row is measured against the truth's
  /// pixel integral, and its jittered samples' own error at edges is part of its E_true (docs/results.md,
  /// issue 12 session 12): 4× the samples with a quarter of the gather's rays each (referenceGather 4,
  /// was 8) keep the gather's rays per pixel, and took desk_chair's E_true from 1.40 to 0.99 at the same
  /// cost (the exact direct image at 4 × 4 costs 3–5 s more). Without a final gather: pixelSamples.
  int referenceSamples = 0;
  /// The radiosity reference's interreflected light by a final gather at every pixel sample
  /// (finalGatherIndirectImage), referenceGather² cosine rays per sample into the fine solution; 0: the
  /// fine solution's own indirect light (its links, vertex-interpolated). docs/decisions.md.
  int referenceGather = 4;
  /// Bounces of that final gather (finalGatherIndirectImage): 1 gathers from the fine solution's display,
  /// 2 first re-gathers the display's interreflected light at its vertices, 3 (the default since issue 12
  /// session 14) does that twice, so the links' own error enters two bounces behind the pixel: books'
  /// floor strip under the bottom board +3 … +14 % → −4 … +4 %, every large region of books and
  /// desk_chair 0.05–0.3 % nearer the truth, for one more vertex pass (+19 % of desk_chair's gather CPU).
  int referenceGatherBounces = 3;
  /// Rays per axis of the extra bounces' vertex passes (finalGatherIndirectImage's vertexRaysPerAxis;
  /// 0: referenceGather's): 4, 16 rays per vertex point, a sixth of the gather's time on desk_chair.
  int referenceGatherVertexRays = 4;
  /// The final gather's hits take their direct light from an area sample of each light with a shadow ray
  /// at the hit (finalGatherIndirectImage's directAtHits), not the fine solution's vertex-interpolated
  /// display; false: the display's (the row of session 8).
  bool referenceGatherHitDirect = true;
  /// The pixel pass's rays that hit a surface nearer than this × the hit leaf's side gather again at the
  /// hit (ShortHitGather, referenceGatherVertexRays² rays, or referenceGather²'s when that is 0); 0: off.
  /// Needs referenceGatherHitDirect.
  double referenceGatherShortHits = 0;
  int referenceGatherShortLevels = 2;  ///< ShortHitGather::levels
  /// The truth (`penumbra reference`'s path tracer, cached): batches of truthBatchSpp samples per pixel,
  /// at least truthMinBatches, added until the standard error of E is at most truthTargetError or
  /// truthMaxSpp is reached.
  double truthTargetError = 2.5;
  int truthBatchSpp = 16;
  int truthMinBatches = 8;
  long truthMaxSpp = 1024;
  std::string cacheDir = "out/cache";
  /// ε_src of every configuration's links from the light sources (SolverOptions::srcEps; a fraction of
  /// the emitted power, fixed while ε_BF is tuned); unset: the scene's (sceneSolverOptions). The
  /// radiosity reference keeps judging them by ε_BF (its cache stays valid).
  std::optional<double> srcEps;
  /// What those links are refined on (SolverOptions::SourceRefinement; kIrradiance acts on the exact
  /// configurations, the ray-cast ones fall back to the power). `penumbra study` passes kIrradiance
  /// unless told otherwise.
  SolverOptions::SourceRefinement sourceRefinement = SolverOptions::SourceRefinement::kPower;
  uint64_t seed = 1;
  /// Error–cost curves (`--points K`, `--sweep-step F`, `--seeds S`): per configuration, K thresholds,
  /// the tuned (matched-N) pair (ε_BF, ε_src) times sweepStep^j, j = c − k for k = 0 … K−1 with
  /// c = ⌊K/2⌋ (so K = 1 is the matched run alone, K = 2 adds one coarser run, K = 3 one coarser and one
  /// finer, …); both thresholds scale together. The ray-cast configurations run every threshold with
  /// `seeds` solver seeds (seed, seed + 1, …; the images' pixel samples keep `seed`).
  int points = 1;
  double sweepStep = 2;
  int seeds = 1;
  /// With points ≥ 2: every curve whose runs do not reach the matched T (matchedSeconds: the median of
  /// the table runs' T) on both sides gets up to this many more thresholds, a sweepStep apart beyond its
  /// end (nextCurveExtension: finer for a curve ending below it, coarser for one starting above), so that
  /// the matched-T table has a value for it; 0: off.
  int extendThresholds = 3;
  bool progress = true;
  /// The scene the discontinuity-mesh configurations (DM/RT, DM/BP) mesh, when it is not runStudy's
  /// scene: the input before the contact split, whose footprints the DM bounds with its own contact
  /// events (dm::traceContactEdges) at a fraction of the cost (docs/decisions.md). Null: runStudy's.
  const Scene* dmScene = nullptr;
  /// Per polygon of runStudy's scene, the dmScene polygon it is part of (splitContactFootprints'
  /// inputPolygon; empty: none). With it, QT/BP's backprojections and the exact direct image's come
  /// from dmScene's discontinuity mesh too, built once for every row (VisibilityCache's second
  /// constructor), not from the split scene's, which costs 20× more for the same answers.
  std::vector<int> dmScenePolygon;
  /// The mixed hierarchy of the DM rows (`--dm-cell-factor`, `--dm-snap`, …; the solver's defaults).
  DmHierarchyOptions hierarchy;
};

struct IterationError {
  int iteration = 0;
  double seconds = 0;  ///< solver time at the end of the iteration
  long leaves = 0;
  double error = 0;    ///< L2 image error against the truth after this iteration
};

struct ConfigResult {
  Configuration config;
  int extensionThresholds = 0;  ///< thresholds added to its curve to reach the matched T (StudyOptions)
  double bfEps = 0;
  bool matched = false;   ///< leaves within the tolerance of the target
  int tuningRuns = 0;
  double totalSeconds = 0, dmSeconds = 0, hierarchySeconds = 0;
  long initialLeaves = 0, leaves = 0, links = 0, rays = 0, sourceEvaluations = 0;
  int iterations = 0;
  bool converged = false;
  double error = 0;             ///< E: L2 image error (8-bit sRGB RMS) against the truth
  double relativeError = 0;     ///< relative L2 error of linear radiance
  TruthError truth;             ///< E_true ± σ, E_direct, E_indirect, mean ratio against the truth
  std::vector<IterationError> perIteration;
  Image image;                  ///< the final image (radiance)
  Image meshImage;
  Image indirect;               ///< the indirect part of `image` (truth.h)
};

struct ReferenceResult {
  std::string key;               ///< cache key of the fine solution's images (StudyCacheKeys::solution)
  bool fromCache = false;        ///< the fine solution's images came from the cache
  std::string gatherKey, directKey, referenceDirectKey;  ///< StudyCacheKeys
  bool gatherFromCache = false, directFromCache = false, referenceDirectFromCache = false;
  double secondsDirect = 0;          ///< the exact direct image at the study's samples (when computed)
  double secondsReferenceDirect = 0; ///< the same at the reference row's samples (when computed, and other)
  int samples = 2;               ///< pixel samples per axis of the row (StudyOptions::referenceSamples)
  /// The exact direct image at the row's samples (TruthResult::direct when they are the study's)
  Image direct;
  /// E (8-bit, no noise to debias) between the exact direct images at the study's and at the row's pixel
  /// samples, each plus the same interreflected light (the row's gather), when the samples differ: the
  /// study's jittered pixel sampling's own error at edges (with the row's, in quadrature), which every
  /// configuration's E_true carries (0 when the samples are the same).
  double pixelSamplingError = 0;
  double pixelSamplingErrorDirect = 0;  ///< the same between the exact direct images alone (about twice it)
  double bfEps = 0, minArea = 0;
  long leavesExact = 0, leavesRays = 0;
  double secondsExact = 0, secondsRays = 0;
  double secondsGather = 0;      ///< the final gather (when computed; 0 from older cache entries)
  double uncertainty = 0;        ///< L2 image error between the ray-cast and the exact reference
  /// The radiosity reference image: the exact direct light at every pixel sample (TruthResult::direct)
  /// plus the fine solution's interreflected light (exactIndirect). docs/decisions.md: a reference
  /// answers what radiosity converges to, and the direct light's mesh resolution is what the
  /// configurations measure (E_direct), not what the reference should carry.
  Image exact;
  Image exactIndirect;           ///< the fine solution's indirect part (its links, vertex-interpolated)
  int gatherRaysPerAxis = 0;     ///< StudyOptions::referenceGather
  int gatherBounces = 1;         ///< StudyOptions::referenceGatherBounces
  int gatherVertexRays = 0;      ///< rays per axis of the vertex passes (bounces > 1; 0: gatherRaysPerAxis)
  long gatherVertexPoints = 0;   ///< gather points of one vertex pass (0 from older cache entries)
  double secondsGatherVertex = 0;  ///< the vertex passes' part of secondsGather
  /// CPU time (user + system, every thread) of the final gather and of its vertex passes (0 from older
  /// cache entries): the cost figure that does not depend on the machine's load
  double cpuSecondsGather = 0, cpuSecondsGatherVertex = 0;
  bool gatherHitDirect = false;  ///< StudyOptions::referenceGatherHitDirect
  double gatherShortHits = 0;    ///< StudyOptions::referenceGatherShortHits (0: off)
  int gatherShortHitRays = 0;    ///< rays per axis of those gathers at short hits
  int gatherShortLevels = 0;     ///< StudyOptions::referenceGatherShortLevels
  Image gatherIndirect;          ///< with gatherRaysPerAxis > 0: the final gather's indirect part (the row's)
  Image display;                 ///< the fine solution's own display (vertex-interpolated direct light too)
  Image rays;
  TruthError truth;              ///< the radiosity reference (exact direct + indirect) against the truth
  TruthError displayTruth;       ///< the fine solution's own display against the truth
  TruthError linksTruth;         ///< exact direct + exactIndirect (the row without the final gather)
  Image links;                   ///< exact direct + exactIndirect: the row without the final gather
};

/// Mean radiance of one region (an object's side seen at pixel centres) against the truth.
struct RegionRatio {
  std::string region;           ///< "object:+y" (the object and the axis its faces there point along)
  long pixels = 0;
  double truthMean = 0;         ///< mean truth radiance over the region (sum of channels)
  double truthSigma = 0;        ///< standard error of truthMean (channelSumSigmaOfMean: an upper bound)
  std::vector<double> ratios;   ///< Σ image / Σ truth: the radiosity reference, then every configuration
  double linksRatio = 0;        ///< the radiosity reference without its final gather (ReferenceResult::links)
};

inline constexpr long kMinRegionPixels = 200;

/// One measured run of an error–cost curve (a row of curves.csv): the table's run or a sweep's.
struct CurveRun {
  Configuration config;
  uint64_t seed = 0;
  double srcEps = 0, bfEps = 0;
  double factor = 1;       ///< the thresholds over the matched run's (sweepStep^j)
  long leaves = 0, links = 0;
  double seconds = 0;      ///< T: t_DM + t_C + the solver
  TruthError truth;
};

/// A curve's value at one cost (matched N or matched T), interpolated over the runs of one configuration.
struct CurvePoint {
  bool inRange = false;    ///< the cost lies within the curve's measured range (or 10 % beyond its ends)
  double x = 0;            ///< the cost it is evaluated at
  double eTrue = 0, eTrueSigma = 0, eDirect = 0;
  double seedSpread = 0;   ///< the sample standard deviation over seeds, interpolated (0 with one seed)
  double xMin = 0, xMax = 0;  ///< the curve's measured range of the cost
  /// Out of range: the curve's end nearest to x (its cost, E_true ± σ, seeds averaged), which bounds the
  /// value at x where the curve is monotone.
  double endX = 0, endETrue = 0, endETrueSigma = 0;
};

/// The cost a curve is evaluated on.
enum class CurveCost : uint8_t { kLeaves, kLinks, kSeconds };

/// Log–log linear interpolation of E_true (E_direct, σ and the seed spread likewise) of `config`'s runs at
/// `x`: the runs of a threshold averaged over seeds, sorted by the cost, interpolated linearly in
/// (log cost, log E) between the two neighbouring thresholds; 10 % beyond an end it extrapolates from the
/// two nearest, further it is out of range (inRange false).
CurvePoint interpolateCurve(const std::vector<CurveRun>& runs, const Configuration& config, CurveCost cost, double x);

/// The extension of a curve towards the matched T (StudyOptions::extendThresholds): the factor (of the
/// matched thresholds) of the next threshold `config`'s curve should run, or nullopt when its runs'
/// seed-averaged T already bracket `tStar`, `done` ≥ `budget`, or the curve cannot get there: finer
/// thresholds that no longer add leaves (2 % or less: A_ε reached), coarser ones whose T no longer falls
/// (10 % or less: a floor such as t_DM or the initial mesh). A curve ending below tStar gets the finest
/// factor ÷ sweepStep, one starting above it the coarsest × sweepStep.
std::optional<double> nextCurveExtension(const std::vector<CurveRun>& runs, const Configuration& config, double tStar,
                                         double sweepStep, int done, int budget);

/// The runs no other run beats on both `cost` and E_true (the Pareto front), in increasing cost.
std::vector<CurveRun> paretoFront(const std::vector<CurveRun>& runs, CurveCost cost);

struct StudyResult {
  std::string scene;
  int targetLeaves = 0;
  /// The default target (QT/RT at the scene's ε_BF) when the fewest leaves a DM row reaches (at the
  /// largest ε_BF the tuning tries: its initial mesh and what ε_src refines) lay more than leafTolerance
  /// above it; the target was then raised to (1 + leafTolerance) × those, the least they match. 0: not raised.
  int targetRaisedFrom = 0;
  SolverOptions base;            ///< the scene's parameters
  ReferenceResult reference;     ///< the fine radiosity solution ("radiosity reference" row)
  TruthResult truth;             ///< the path-traced truth every E is measured against
  std::vector<ConfigResult> configs;
  std::vector<CurveRun> curves;      ///< every measured run (the table's and the sweeps'), curves.csv
  int points = 1, seeds = 1;
  double sweepStep = 2;
  int pixelSamples = 2;              ///< StudyOptions::pixelSamples (every row but the reference's)
  std::vector<RegionRatio> regions;  ///< regions of at least kMinRegionPixels pixels, largest first
  std::vector<int> pixelRegion;      ///< per pixel, its region's index (all regions, also small ones), or -1
  double seconds = 0;
};

/// The cache keys of a study's expensive parts, each a folder of StudyOptions::cacheDir. Each says only
/// what its images depend on, so that an experiment on one part keeps the others' entries:
/// - solution: the fine solution's display, its indirect part and the 64-ray reference (scene files, the
///   solver's sources, the reference's solver parameters, the study's pixel samples and seed);
/// - gather: the final gather of that solution (the solution key, every gather option, the reference
///   row's pixel samples); empty when referenceGather is 0;
/// - direct: the exact direct image at the study's pixel samples (the scene's geometry, materials and
///   camera as loaded and split, the direct image's own sources, the pixel samples and seed, nothing of
///   the solver or the gather); referenceDirect: the same at the reference row's samples;
/// - truth: the path-traced truth (scene files, the path tracer's sources, its sampling parameters).
struct StudyCacheKeys {
  std::string solution, gather, direct, referenceDirect, truth;
};
StudyCacheKeys studyCacheKeys(const Scene& scene, const StudyOptions& options);

/// The cost the "matched T" table is read at, T*: the median of the configurations' T at matched N (their
/// table runs; the geometric mean of the middle two for an even count), so that about half the curves
/// reach it from below and half from above. 0 without configurations.
double matchedSeconds(const StudyResult& r);

/// Runs the study. Cost: the reference (cached) plus
/// up to maxTuningRuns solver runs per configuration.
StudyResult runStudy(const Scene& scene, const StudyOptions& options);

/// Writes table.md, table.csv, curves.csv, curves.svg, curves.png, study.json, regions.csv, per configuration image_<c>.png, mesh_<c>.png,
/// diff_<c>.png, ratio_<c>.png, reference.png (radiosity reference), truth.png, truth.exr, truth_sigma.exr,
/// direct.png, convergence.svg and convergence.png, report.html into `dir` (which must exist), each
/// atomically; throws OutputError when one cannot be written.
void writeStudy(const StudyResult& result, const Scene& scene, const std::string& dir);

/// File-name form of a configuration name: "QT/RT" → "qt_rt".
std::string configSlug(const Configuration& c);

/// The ε_BF bisection alone (exposed for tests): the ε whose converged leaf count is within
/// tolerance × target of target, searching in log ε from `start`; `leavesFor(eps)` runs the solver.
struct TuneResult {
  double bfEps = 0;
  long leaves = 0;
  int runs = 0;
  bool matched = false;
};
TuneResult tuneBfEps(const std::function<long(double)>& leavesFor, long target, double start, double tolerance,
                     int maxRuns);

}  // namespace penumbra
