#include "study/study.h"

#include <algorithm>
#include <memory>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "render/compare.h"
#include "render/renderer.h"
#include "dm/discontinuity_mesh.h"
#include "reference/reference.h"
#include "render/solution_view.h"

namespace fs = std::filesystem;

namespace penumbra {
namespace {

/// A hash of every source file that can change a solution (computed by CMake, src/study/CMakeLists.txt):
/// part of the reference's cache key, so that a changed solver never reuses a stale reference.
#ifndef PENUMBRA_SOLUTION_HASH
#define PENUMBRA_SOLUTION_HASH "unknown"
#endif
constexpr const char* kReferenceVersion = "penumbra-reference-" PENUMBRA_SOLUTION_HASH;
/// The same for the path-traced truth: a hash of the path tracer's, the ray caster's, the scene loader's
/// and the camera's sources only, so that a changed solver keeps its (expensive) truth.
#ifndef PENUMBRA_TRUTH_HASH
#define PENUMBRA_TRUTH_HASH "unknown"
#endif
constexpr const char* kTruthVersion = "penumbra-truth-" PENUMBRA_TRUTH_HASH;
/// The same for the exact direct image: the scene's, the discontinuity mesh's, the backprojections' and
/// the renderer's sources (src/study/CMakeLists.txt), not the solver's, the gather's or this file's.
#ifndef PENUMBRA_DIRECT_HASH
#define PENUMBRA_DIRECT_HASH "unknown"
#endif
constexpr const char* kDirectVersion = "penumbra-direct-" PENUMBRA_DIRECT_HASH;

/// FNV-1a, 64 bits: a cache key, not a cryptographic hash.
uint64_t fnv1a(const std::string& bytes, uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string hex(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// A cache entry is a folder (named by its key) of files and one index, written last and atomically, that
// names the key and every file's size and FNV-1a hash. An entry is used only when its index parses,
// names this key and every file matches it: a crash mid-write, a concurrent writer or a damaged file is a
// miss (recomputed and rewritten), never a wrong result.

/// The index `dir/index` if it validates the entry `key` with `files`; nullopt (and `why`) otherwise.
std::optional<nlohmann::json> readCacheIndex(const fs::path& dir, const std::string& index, const std::string& key,
                                             const std::vector<std::string>& files, std::string& why) {
  why.clear();
  std::error_code ec;
  if (!fs::exists(dir / index, ec)) return std::nullopt;  // no entry: not worth a word
  try {
    nlohmann::json j = nlohmann::json::parse(fileBytes(dir / index));
    if (j.value("key", std::string()) != key) {
      why = j.contains("key") ? "its index names another key" : "its index names no key (an older cache)";
      return std::nullopt;
    }
    for (const std::string& f : files) {
      const nlohmann::json& entry = j.at("files").at(f);
      const std::string bytes = fileBytes(dir / f);
      if (bytes.size() != entry.at("size").get<size_t>() || hex(fnv1a(bytes)) != entry.at("fnv1a").get<std::string>()) {
        why = f + " does not match its index";
        return std::nullopt;
      }
    }
    return j;
  } catch (const nlohmann::json::exception& e) {
    why = std::string("its index is unreadable (") + e.what() + ")";
    return std::nullopt;
  }
}

/// Writes the index of entry `key` (the fields of `j`, plus the key and `files`' sizes and hashes).
void writeCacheIndex(const fs::path& dir, const std::string& index, const std::string& key, nlohmann::json j,
                     const std::vector<std::string>& files) {
  j["key"] = key;
  for (const std::string& f : files) {
    const std::string bytes = fileBytes(dir / f);
    j["files"][f] = {{"size", bytes.size()}, {"fnv1a", hex(fnv1a(bytes))}};
  }
  writeFileAtomically((dir / index).string(), j.dump(2) + "\n");
}

/// Hash of the scene's files (the scene file, and for JSON scenes the OBJ and every MTL next to it).
uint64_t sceneHash(const Scene& scene) {
  uint64_t h = fnv1a(fileBytes(scene.path));
  const fs::path dir = fs::path(scene.path).parent_path();
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir))
    if (e.path().extension() == ".obj" || e.path().extension() == ".mtl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) h = fnv1a(f.filename().string() + fileBytes(f), h);
  // A JSON scene's OBJ in another folder (scenes/variants.py: ../desk_chair/desk_chair.obj), and the MTL
  // files that OBJ names outside the scene's folder: hashed too, after the folder's own (so that a scene
  // whose files all lie in its folder keeps its key)
  if (fs::path(scene.path).extension() != ".json") return h;
  std::vector<fs::path> outside;
  try {
    const nlohmann::json j = nlohmann::json::parse(fileBytes(scene.path));
    const fs::path obj = dir / j.at("obj").get<std::string>();
    outside.push_back(obj);
    std::istringstream lines(fileBytes(obj));
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("mtllib ", 0) == 0) {
        std::string name = line.substr(7);
        while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
        outside.push_back(obj.parent_path() / name);
      }
  } catch (const nlohmann::json::exception&) {
    return h;  // the loader has read it already; nothing more to hash
  }
  std::error_code ec;
  for (const fs::path& f : outside)
    if (fs::weakly_canonical(f.parent_path(), ec) != fs::weakly_canonical(dir.empty() ? fs::path(".") : dir, ec))
      h = fnv1a(f.lexically_normal().string() + fileBytes(f), h);
  return h;
}

RenderOptions imageOptions(const StudyOptions& o) {
  RenderOptions ro;
  ro.samplesPerAxis = o.pixelSamples;
  ro.seed = o.seed;
  return ro;
}

Image renderSolution(const Scene& scene, const RayCaster& caster, const Solver& solver, const StudyOptions& o) {
  const std::vector<Rgb> vv = solver.vertexRadiosity();
  return renderImage(scene, caster, scene.cameras.front(), imageOptions(o), solutionRadiance(solver, vv));
}

Image renderIndirect(const Scene& scene, const RayCaster& caster, const Solver& solver, const StudyOptions& o) {
  return solutionIndirectImage(scene, caster, solver, scene.cameras.front(), imageOptions(o));
}

std::string hexKey(const std::string& params, uint64_t seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(params, seed)));
  return buf;
}

SolverOptions quiet(SolverOptions s) {
  s.progress = false;
  return s;
}

/// The truth's sampling parameters (ReferenceOptions) from the study's.
ReferenceOptions truthOptions(const Scene& scene, const StudyOptions& options) {
  ReferenceOptions ro;
  ro.samplesPerBatch = options.truthBatchSpp;
  ro.batches = options.truthMinBatches;
  ro.targetError = options.truthTargetError;
  ro.maxBatches = std::max<long>(ro.batches, options.truthMaxSpp / options.truthBatchSpp);
  ro.seed = options.seed;
  ro.exposure = scene.exposure;
  return ro;
}

/// The radiosity reference's solver parameters: a quadtree with A_ε and ε_BF divided by 4^level, τ by 10.
SolverOptions referenceSolverOptions(const Scene& scene, const StudyOptions& options) {
  SolverOptions refOptions = quiet(sceneSolverOptions(scene));
  refOptions.seed = options.seed;
  refOptions.srcEps = 0;  // every link by ε_BF, as the reference was defined (and cached) before ε_src
  refOptions.sourceRefinement = SolverOptions::SourceRefinement::kPower;
  const double shrink = std::pow(4.0, options.referenceLevel);
  refOptions.minArea /= shrink;
  refOptions.bfEps /= shrink;
  refOptions.tolerance /= 10;
  refOptions.maxIterations = std::max(refOptions.maxIterations, 30);
  return refOptions;
}

/// The reference row's pixel samples per axis (StudyOptions::referenceSamples, 0: twice the study's;
/// without a final gather the row is the fine solution's own indirect light, at the study's samples).
int referenceRowSamples(const StudyOptions& o) {
  if (o.referenceGather <= 0) return o.pixelSamples;
  return o.referenceSamples > 0 ? o.referenceSamples : std::min(16, 2 * o.pixelSamples);
}

/// What the exact direct image sees of the scene, as loaded and split (not its files: the contact split
/// changes the polygons, and a variant's JSON may name the same OBJ): every polygon's vertices, its
/// material's reflectance and emission, the lights and the first camera.
uint64_t directSceneHash(const Scene& scene) {
  std::string bytes;
  const auto put = [&](double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
  const auto putVec = [&](const Vec3& v) { put(v.x), put(v.y), put(v.z); };
  for (const Polygon& p : scene.polygons) {
    put(static_cast<double>(p.vertices.size()));
    for (const Vec3& v : p.vertices) putVec(v);
    const Material& m = scene.materials[p.material];
    for (int c = 0; c < 3; ++c) put(m.reflectance[c]), put(m.emission[c]);
    put(static_cast<double>(p.twin));
  }
  for (int l : scene.lights) put(static_cast<double>(l));
  const CameraDesc& c = scene.cameras.front();
  putVec(c.position), putVec(c.lookAt), putVec(c.up), put(c.fovYDeg), put(c.width), put(c.height);
  return fnv1a(bytes);
}

std::string directKey(const Scene& scene, const StudyOptions& options, int samples) {
  std::ostringstream params;
  params << kDirectVersion << ' ' << samples << ' ' << options.seed;
  // the backprojections of the input's DM mapped to the split polygons (StudyOptions::dmScenePolygon):
  // the same light to rounding, but not the same doubles
  if (options.dmScene && !options.dmScenePolygon.empty()) params << " input-dm";
  return std::string(scene.name) + "-direct-" + hexKey(params.str(), directSceneHash(scene));
}


/// The path-traced truth of the study's view, from the cache or computed (and cached).
void computeTruth(const Scene& scene, const RayCaster& caster, const StudyOptions& options, TruthResult& truth,
                  const std::function<void(const std::string&)>& say) {
  const ReferenceOptions ro = truthOptions(scene, options);
  truth.key = studyCacheKeys(scene, options).truth;
  const fs::path cache = fs::path(options.cacheDir) / truth.key;
  const std::vector<std::string> truthFiles = {"truth.exr", "sigma.exr"};
  std::string why;
  const std::optional<nlohmann::json> index = readCacheIndex(cache, "truth.json", truth.key, truthFiles, why);
  if (!why.empty()) say("truth cache " + cache.string() + " not used: " + why);
  if (index) {
    const nlohmann::json& j = *index;
    truth.spp = j.at("spp");
    truth.batches = j.at("batches");
    truth.seconds = j.at("seconds");
    truth.sigmaE = j.at("sigma_E");
    truth.sigmaESplit = j.at("sigma_E_split");
    truth.sigmaRelative = j.at("sigma_relative_l2");
    truth.mean = readImage((cache / "truth.exr").string()).image;
    truth.sigma = readImage((cache / "sigma.exr").string()).image;
    truth.fromCache = true;
    say("truth from cache " + cache.string());
    return;
  }
  say("truth (cache " + cache.string() + "): path tracing to σ_E " + std::to_string(*ro.targetError) + " (batches of " +
      std::to_string(ro.samplesPerBatch) + " spp, at most " + std::to_string(options.truthMaxSpp) + " spp)");
  const PathTracer tracer(scene, caster);
  const ReferenceImage ref = renderReference(tracer, scene.cameras.front(), ro);
  truth.spp = ref.samplesPerPixel();
  truth.batches = ref.batches;
  truth.seconds = ref.seconds;
  truth.sigmaE = ref.sigmaE;
  truth.sigmaESplit = ref.sigmaESplit;
  truth.sigmaRelative = ref.sigmaRelative;
  truth.mean = ref.mean;
  truth.sigma = ref.sigma;
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (ec) return;
  writeExr((cache / "truth.exr").string(), truth.mean);
  writeExr((cache / "sigma.exr").string(), truth.sigma);
  const nlohmann::json j = {{"spp", truth.spp},           {"batches", truth.batches},
                            {"seconds", truth.seconds},   {"sigma_E", truth.sigmaE},
                            {"sigma_E_split", truth.sigmaESplit}, {"sigma_relative_l2", truth.sigmaRelative}};
  writeCacheIndex(cache, "truth.json", truth.key, j, truthFiles);  // last: it validates the images
}

/// Per region (object side at pixel centres, at least kMinRegionPixels): the truth's mean and each
/// row's ratio of sums to it.
std::vector<RegionRatio> regionRatios(const Scene& scene, const RayCaster& caster, StudyResult& r) {
  const std::vector<std::string> objects = pixelObjects(scene, caster, scene.cameras.front());
  r.pixelRegion.assign(objects.size(), -1);
  std::vector<const Image*> rows = {&r.reference.exact};
  for (const ConfigResult& c : r.configs) rows.push_back(&c.image);
  std::map<std::string, std::vector<size_t>> pixels;
  for (size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].empty()) pixels[objects[i]].push_back(i);
  std::vector<RegionRatio> out;
  int regionIndex = 0;
  for (const auto& [name, idx] : pixels) {
    for (size_t i : idx) r.pixelRegion[i] = regionIndex;
    ++regionIndex;
    if (static_cast<long>(idx.size()) < kMinRegionPixels) continue;
    RegionRatio rr;
    rr.region = name;
    rr.pixels = static_cast<long>(idx.size());
    double t = 0;
    for (size_t i : idx) t += r.truth.mean.pixels[i].sum();
    rr.truthMean = t / static_cast<double>(idx.size());
    rr.truthSigma = channelSumSigmaOfMean(r.truth.sigma, idx);
    for (const Image* img : rows) {
      double a = 0;
      for (size_t i : idx) a += img->pixels[i].sum();
      rr.ratios.push_back(t > 0 ? a / t : 0);
    }
    double l = 0;
    for (size_t i : idx) l += r.reference.links.pixels[i].sum();
    rr.linksRatio = t > 0 ? l / t : 0;
    out.push_back(rr);
  }
  std::sort(out.begin(), out.end(), [](const RegionRatio& a, const RegionRatio& b) { return a.pixels > b.pixels; });
  return out;
}

}  // namespace

StudyCacheKeys studyCacheKeys(const Scene& scene, const StudyOptions& options) {
  PENUMBRA_CHECK(!scene.cameras.empty(), "a scene always has a camera");
  StudyCacheKeys k;
  const uint64_t files = sceneHash(scene);
  // The fine solution: its solver's parameters, the images' samples and seed, the polygons it meshes
  // (the scene files alone do not say whether contact footprints were split off, cli --contact-split)
  const SolverOptions refOptions = referenceSolverOptions(scene, options);
  std::ostringstream params;
  params << kReferenceVersion << ' ' << options.referenceLevel << ' ' << options.referenceRays << ' '
         << options.pixelSamples << ' ' << options.seed << ' ' << refOptions.bfEps << ' ' << refOptions.minArea
         << ' ' << refOptions.tolerance << ' ' << refOptions.maxIterations << ' ' << refOptions.rays;
  params << ' ' << scene.polygons.size();
  for (const Polygon& p : scene.polygons) params << ' ' << p.vertices.size();
  k.solution = std::string(scene.name) + "-" + hexKey(params.str(), files);
  // Its final gather: every option of it and the reference row's samples
  if (options.referenceGather > 0) {
    std::ostringstream g;
    g << k.solution << " gather " << options.referenceGather << " samples " << referenceRowSamples(options)
      << " bounces " << options.referenceGatherBounces;
    if (options.referenceGatherBounces > 1)
      g << " vertex-rays " << (options.referenceGatherVertexRays > 0 ? options.referenceGatherVertexRays : options.referenceGather);
    g << " hit-direct " << options.referenceGatherHitDirect;
    if (options.referenceGatherHitDirect && options.referenceGatherShortHits > 0)
      g << " short-hits " << options.referenceGatherShortHits << ' ' << options.referenceGatherVertexRays << ' '
        << options.referenceGatherShortLevels;
    k.gather = std::string(scene.name) + "-gather-" + hexKey(g.str(), files);
  }
  k.direct = directKey(scene, options, options.pixelSamples);
  k.referenceDirect = directKey(scene, options, referenceRowSamples(options));
  const ReferenceOptions ro = truthOptions(scene, options);
  std::ostringstream t;
  t << kTruthVersion << ' ' << ro.samplesPerBatch << ' ' << ro.batches << ' ' << *ro.targetError << ' ' << ro.maxBatches
    << ' ' << ro.seed;
  k.truth = std::string(scene.name) + "-truth-" + hexKey(t.str(), files);
  return k;
}

std::string configSlug(const Configuration& c) {
  std::string s = c.name();
  for (char& ch : s) ch = ch == '/' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

TuneResult tuneBfEps(const std::function<long(double)>& leavesFor, long target, double start, double tolerance,
                     int maxRuns) {
  // Leaves decrease (weakly) as ε grows: bracket the target in log ε, then bisect geometrically.
  TuneResult best;
  double bestGap = INFINITY;
  int runs = 0;
  auto within = [&](long n) { return std::fabs(static_cast<double>(n - target)) <= tolerance * target; };
  auto eval = [&](double eps) {
    const long n = leavesFor(eps);
    ++runs;
    const double gap = std::fabs(std::log(static_cast<double>(std::max(n, 1L)) / static_cast<double>(target)));
    if (gap < bestGap) bestGap = gap, best.bfEps = eps, best.leaves = n;
    return n;
  };
  double lo = start, hi = start;  // f(lo) >= target >= f(hi)
  long n = eval(start);
  if (!within(n)) {
    if (n > target) {
      for (hi = start * 4; runs < maxRuns; hi *= 4) {
        n = eval(hi);
        if (within(n) || n < target) break;
        lo = hi;
      }
    } else {
      for (lo = start / 4; runs < maxRuns; lo /= 4) {
        n = eval(lo);
        if (within(n) || n > target) break;
        hi = lo;
      }
    }
    while (!within(best.leaves) && runs < maxRuns && hi / lo > 1.0001) {
      const double mid = std::sqrt(lo * hi);
      n = eval(mid);
      (n > target ? lo : hi) = mid;
    }
  }
  best.runs = runs;
  best.matched = within(best.leaves);
  return best;
}

namespace {

double costOf(const CurveRun& r, CurveCost cost) {
  switch (cost) {
    case CurveCost::kLeaves: return static_cast<double>(r.leaves);
    case CurveCost::kLinks: return static_cast<double>(r.links);
    case CurveCost::kSeconds: return r.seconds;
  }
  return 0;
}

/// A threshold's runs averaged over seeds.
struct CurveNode {
  double x = 0, eTrue = 0, eTrueSigma = 0, eDirect = 0, spread = 0;
};

std::vector<CurveNode> curveNodes(const std::vector<CurveRun>& runs, const Configuration& config, CurveCost cost) {
  std::map<double, std::vector<const CurveRun*>> byFactor;
  for (const CurveRun& r : runs)
    if (r.config == config) byFactor[r.factor].push_back(&r);
  std::vector<CurveNode> nodes;
  for (const auto& [factor, group] : byFactor) {
    CurveNode n;
    const double m = static_cast<double>(group.size());
    for (const CurveRun* r : group) {
      n.x += costOf(*r, cost) / m;
      n.eTrue += r->truth.eTrue / m;
      n.eTrueSigma += r->truth.eTrueSigma / m;
      n.eDirect += r->truth.eDirect / m;
    }
    if (group.size() > 1) {
      double v = 0;
      for (const CurveRun* r : group) v += (r->truth.eTrue - n.eTrue) * (r->truth.eTrue - n.eTrue);
      n.spread = std::sqrt(v / (m - 1));
    }
    nodes.push_back(n);
  }
  std::sort(nodes.begin(), nodes.end(), [](const CurveNode& a, const CurveNode& b) { return a.x < b.x; });
  return nodes;
}

}  // namespace

CurvePoint interpolateCurve(const std::vector<CurveRun>& runs, const Configuration& config, CurveCost cost, double x) {
  CurvePoint p;
  p.x = x;
  std::vector<CurveNode> nodes = curveNodes(runs, config, cost);
  std::erase_if(nodes, [](const CurveNode& n) { return !(n.x > 0); });
  if (nodes.empty() || !(x > 0)) return p;
  p.xMin = nodes.front().x;
  p.xMax = nodes.back().x;
  if (x < p.xMin / 1.1 || x > p.xMax * 1.1) {
    const CurveNode& end = x < p.xMin ? nodes.front() : nodes.back();
    p.endX = end.x, p.endETrue = end.eTrue, p.endETrueSigma = end.eTrueSigma;
    return p;
  }
  p.inRange = true;
  if (nodes.size() == 1) {
    const CurveNode& n = nodes.front();
    p.eTrue = n.eTrue, p.eTrueSigma = n.eTrueSigma, p.eDirect = n.eDirect, p.seedSpread = n.spread;
    return p;
  }
  // The segment containing x (or the end segment, for the 10 % beyond an end)
  size_t i = 1;
  while (i + 1 < nodes.size() && nodes[i].x < x) ++i;
  const CurveNode& a = nodes[i - 1];
  const CurveNode& b = nodes[i];
  const double t = b.x > a.x ? std::log(x / a.x) / std::log(b.x / a.x) : 0.5;
  // log-log for the errors (a power law between thresholds), linear for σ and the spread
  const auto logLerp = [&](double u, double v) {
    return u > 0 && v > 0 ? std::exp(std::log(u) + t * (std::log(v) - std::log(u))) : u + t * (v - u);
  };
  p.eTrue = logLerp(a.eTrue, b.eTrue);
  p.eDirect = logLerp(a.eDirect, b.eDirect);
  p.eTrueSigma = std::max(0.0, a.eTrueSigma + t * (b.eTrueSigma - a.eTrueSigma));
  p.seedSpread = std::max(0.0, a.spread + t * (b.spread - a.spread));
  return p;
}

double matchedSeconds(const StudyResult& r) {
  std::vector<double> t;
  for (const ConfigResult& c : r.configs) t.push_back(c.totalSeconds);
  if (t.empty()) return 0;
  std::sort(t.begin(), t.end());
  return t.size() % 2 ? t[t.size() / 2] : std::sqrt(t[t.size() / 2 - 1] * t[t.size() / 2]);
}

std::optional<double> nextCurveExtension(const std::vector<CurveRun>& runs, const Configuration& config, double tStar,
                                         double sweepStep, int done, int budget) {
  if (done >= budget || !(tStar > 0)) return std::nullopt;
  // The curve's thresholds, seeds averaged: factor → (T, leaves), coarse (large factor) to fine
  std::map<double, std::pair<double, double>, std::greater<>> byFactor;
  std::map<double, int, std::greater<>> count;
  for (const CurveRun& r : runs) {
    if (r.config != config) continue;
    byFactor[r.factor].first += r.seconds;
    byFactor[r.factor].second += static_cast<double>(r.leaves);
    ++count[r.factor];
  }
  if (byFactor.empty()) return std::nullopt;
  std::vector<double> factor, seconds, leaves;
  for (const auto& [f, sum] : byFactor) {
    factor.push_back(f);
    seconds.push_back(sum.first / count[f]);
    leaves.push_back(sum.second / count[f]);
  }
  const double tMin = *std::min_element(seconds.begin(), seconds.end());
  const double tMax = *std::max_element(seconds.begin(), seconds.end());
  if (tMin <= tStar && tMax >= tStar) return std::nullopt;  // bracketed: interpolated
  const size_t n = factor.size();
  if (tMax < tStar) {
    // Ends below T*: a finer threshold, unless the finest no longer adds leaves
    if (n >= 2 && leaves[n - 1] <= 1.02 * leaves[n - 2]) return std::nullopt;
    return factor[n - 1] / sweepStep;
  }
  // Starts above T*: a coarser threshold, unless the coarsest no longer gets faster
  if (n >= 2 && seconds[0] >= 0.9 * seconds[1]) return std::nullopt;
  return factor[0] * sweepStep;
}

std::vector<CurveRun> paretoFront(const std::vector<CurveRun>& runs, CurveCost cost) {
  std::vector<CurveRun> sorted = runs;
  std::sort(sorted.begin(), sorted.end(), [&](const CurveRun& a, const CurveRun& b) {
    const double ca = costOf(a, cost), cb = costOf(b, cost);
    return ca != cb ? ca < cb : a.truth.eTrue < b.truth.eTrue;
  });
  // In increasing cost, a run is on the front when it is better than every cheaper run
  std::vector<CurveRun> front;
  double best = INFINITY;
  for (const CurveRun& r : sorted)
    if (r.truth.eTrue < best) {
      best = r.truth.eTrue;
      front.push_back(r);
    }
  return front;
}

namespace {

using Say = std::function<void(const std::string&)>;

/// The index of a cached image entry (one EXR and its index), or nullopt with a word on why not.
std::optional<nlohmann::json> readImageEntry(const fs::path& cache, const std::string& index, const std::string& key,
                                             const std::string& file, Image& image, const Say& say) {
  std::string why;
  std::optional<nlohmann::json> j = readCacheIndex(cache, index, key, {file}, why);
  if (!why.empty()) say("cache " + cache.string() + " not used: " + why);
  if (j) image = readImage((cache / file).string()).image;
  return j;
}

void writeImageEntry(const fs::path& cache, const std::string& index, const std::string& key, const std::string& file,
                     const Image& image, const nlohmann::json& fields) {
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (ec) return;
  writeExr((cache / file).string(), image);
  writeCacheIndex(cache, index, key, fields, {file});  // last: it validates the image
}

/// The exact direct image at `samples` per axis, from its cache entry or computed (the discontinuity
/// mesh's backprojections at every pixel sample) and cached.
Image cachedDirectImage(const Scene& scene, const RayCaster& caster, VisibilityCache& shared,
                        const StudyOptions& options, int samples, const std::string& key, bool& fromCache,
                        double& seconds, const Say& say) {
  const fs::path cache = fs::path(options.cacheDir) / key;
  Image image;
  if (const std::optional<nlohmann::json> j = readImageEntry(cache, "direct.json", key, "direct.exr", image, say)) {
    fromCache = true;
    seconds = j->value("seconds", 0.0);
    say("exact direct image (" + std::to_string(samples) + "×" + std::to_string(samples) + " samples) from cache " +
        cache.string());
    return image;
  }
  say("exact direct image (" + std::to_string(samples) + "×" + std::to_string(samples) +
      " samples, backprojections at every pixel sample; cache " + cache.string() + ")");
  Timer t;
  RenderOptions ro = imageOptions(options);
  ro.samplesPerAxis = samples;
  image = exactDirectImage(scene, caster, *shared.exactSources(VisibilityChoice::kBp), scene.cameras.front(), ro);
  seconds = t.seconds();
  fromCache = false;
  say("exact direct image: " + std::to_string(seconds) + " s (the discontinuity mesh's part " +
      std::to_string(shared.dmSeconds()) + " s)");
  writeImageEntry(cache, "direct.json", key, "direct.exr", image, {{"seconds", seconds}, {"samples", samples}});
  return image;
}

/// The radiosity reference (StudyResult::reference): a finer quadtree to convergence, with exact and with
/// many-ray visibility, its final gather and the exact direct images (the truth's `direct`, the
/// backprojections at every pixel sample); each from its own cache entry (StudyCacheKeys, the index
/// validated) or computed and cached.
void solveReference(const Scene& scene, const RayCaster& caster, VisibilityCache& shared, const StudyOptions& options,
                    StudyResult& result, const Say& say) {
  ReferenceResult& ref = result.reference;
  const SolverOptions refOptions = referenceSolverOptions(scene, options);
  ref.bfEps = refOptions.bfEps;
  ref.minArea = refOptions.minArea;
  const StudyCacheKeys keys = studyCacheKeys(scene, options);
  ref.key = keys.solution;
  ref.gatherKey = keys.gather;
  ref.directKey = keys.direct;
  ref.referenceDirectKey = keys.referenceDirect;
  say("cache entries (" + options.cacheDir + "): fine solution " + keys.solution + ", final gather " +
      (keys.gather.empty() ? "none" : keys.gather) + ", exact direct " + keys.direct +
      (keys.referenceDirect != keys.direct ? ", the reference row's exact direct " + keys.referenceDirect : "") +
      ", truth " + keys.truth);
  ref.samples = referenceRowSamples(options);
  ref.gatherRaysPerAxis = options.referenceGather;
  ref.gatherBounces = options.referenceGatherBounces;
  ref.gatherVertexRays = options.referenceGatherBounces > 1
                             ? (options.referenceGatherVertexRays > 0 ? options.referenceGatherVertexRays
                                                                      : options.referenceGather)
                             : 0;
  ref.gatherHitDirect = options.referenceGather > 0 && options.referenceGatherHitDirect;
  ref.gatherShortHits = ref.gatherHitDirect ? options.referenceGatherShortHits : 0;
  ref.gatherShortHitRays = options.referenceGatherVertexRays > 0 ? options.referenceGatherVertexRays : options.referenceGather;
  ref.gatherShortLevels = options.referenceGatherShortLevels;

  // The fine solution's images, and its final gather: two entries
  const fs::path cache = fs::path(options.cacheDir) / ref.key;
  const std::vector<std::string> referenceFiles = {"exact.exr", "rays.exr", "exact_indirect.exr"};
  std::string why;
  const std::optional<nlohmann::json> index = readCacheIndex(cache, "reference.json", ref.key, referenceFiles, why);
  if (!why.empty()) say("reference cache " + cache.string() + " not used: " + why);
  if (index) {
    const nlohmann::json& j = *index;
    ref.leavesExact = j.at("leaves_exact");
    ref.leavesRays = j.at("leaves_rays");
    ref.secondsExact = j.at("seconds_exact");
    ref.secondsRays = j.at("seconds_rays");
    ref.uncertainty = j.at("uncertainty");
    ref.exact = readImage((cache / "exact.exr").string()).image;
    ref.rays = readImage((cache / "rays.exr").string()).image;
    ref.exactIndirect = readImage((cache / "exact_indirect.exr").string()).image;
    ref.fromCache = true;
    say("reference from cache " + cache.string());
  }
  const fs::path gatherCache = fs::path(options.cacheDir) / ref.gatherKey;
  if (ref.gatherRaysPerAxis > 0) {
    if (const std::optional<nlohmann::json> j =
            readImageEntry(gatherCache, "gather.json", ref.gatherKey, "gather_indirect.exr", ref.gatherIndirect, say)) {
      ref.secondsGather = j->value("seconds_gather", 0.0);
      ref.secondsGatherVertex = j->value("seconds_gather_vertex", 0.0);
      ref.cpuSecondsGather = j->value("cpu_seconds_gather", 0.0);
      ref.cpuSecondsGatherVertex = j->value("cpu_seconds_gather_vertex", 0.0);
      ref.gatherVertexPoints = j->value("gather_vertex_points", 0L);
      ref.gatherFromCache = true;
      say("final gather from cache " + gatherCache.string());
    }
  }
  const bool needGather = ref.gatherRaysPerAxis > 0 && !ref.gatherFromCache;
  if (!ref.fromCache || needGather) {
    say("reference (cache " + cache.string() + ", exact visibility), ε_BF " + std::to_string(refOptions.bfEps) + ", A_ε " +
        std::to_string(refOptions.minArea));
    ConfiguredRun run(scene, caster, *parseConfiguration("QT/exact"), refOptions, &shared);
    run.run();
    if (!ref.fromCache) {
      ref.leavesExact = run.mesh().leafCount();
      ref.secondsExact = run.totalSeconds();
      ref.exact = renderSolution(scene, caster, run.solver(), options);
      ref.exactIndirect = renderIndirect(scene, caster, run.solver(), options);
    }
    if (needGather) {
      say("final gather of the reference's interreflected light (" +
          std::to_string(ref.gatherRaysPerAxis * ref.gatherRaysPerAxis) + " rays per pixel sample, " +
          std::to_string(ref.samples) + "×" + std::to_string(ref.samples) + " samples, " +
          std::to_string(ref.gatherBounces) + " bounce(s)" +
          (ref.gatherBounces > 1 ? ", " + std::to_string(ref.gatherVertexRays * ref.gatherVertexRays) +
                                       " rays per vertex point"
                                 : std::string()) +
          (ref.gatherHitDirect ? ", the hits' direct light by shadow rays" : "") +
          (ref.gatherShortHits > 0 ? ", a gather of " + std::to_string(ref.gatherShortHitRays * ref.gatherShortHitRays) +
                                         " rays at hits nearer than " + std::to_string(ref.gatherShortHits) +
                                         " leaf sides, " + std::to_string(ref.gatherShortLevels) + " level(s)"
                                   : std::string()) +
          ")");
      Timer gather;
      GatherStats stats;
      RenderOptions ro = imageOptions(options);
      ro.samplesPerAxis = ref.samples;
      ref.gatherIndirect = finalGatherIndirectImage(scene, caster, run.solver(), scene.cameras.front(), ro,
                                                    ref.gatherRaysPerAxis, ref.gatherBounces, ref.gatherHitDirect,
                                                    ref.gatherVertexRays, &stats,
                                                    ShortHitGather{ref.gatherShortHits, ref.gatherShortHitRays,
                                                                   ref.gatherShortLevels});
      ref.secondsGather = gather.seconds();
      ref.secondsGatherVertex = stats.vertexSeconds;
      ref.cpuSecondsGather = stats.vertexCpuSeconds + stats.pixelCpuSeconds;
      ref.cpuSecondsGatherVertex = stats.vertexCpuSeconds;
      ref.gatherVertexPoints = stats.vertexPoints;
      say("final gather: " + std::to_string(ref.secondsGather) + " s (vertex passes " +
          std::to_string(stats.vertexSeconds) + " s over " + std::to_string(stats.vertexPoints) +
          " points, pixel pass " + std::to_string(stats.pixelSeconds) + " s); CPU " +
          std::to_string(ref.cpuSecondsGather) + " s (vertex passes " + std::to_string(stats.vertexCpuSeconds) +
          " s, pixel pass " + std::to_string(stats.pixelCpuSeconds) + " s)");
      writeImageEntry(gatherCache, "gather.json", ref.gatherKey, "gather_indirect.exr", ref.gatherIndirect,
                      {{"solution_key", ref.key}, {"samples", ref.samples},
                       {"gather_rays_per_axis", ref.gatherRaysPerAxis}, {"gather_bounces", ref.gatherBounces},
                       {"gather_hit_direct", ref.gatherHitDirect}, {"gather_short_hits", ref.gatherShortHits},
                       {"gather_short_levels", ref.gatherShortLevels}, {"seconds_gather", ref.secondsGather},
                       {"gather_vertex_rays_per_axis", ref.gatherVertexRays},
                       {"gather_vertex_points", ref.gatherVertexPoints},
                       {"seconds_gather_vertex", ref.secondsGatherVertex},
                       {"cpu_seconds_gather", ref.cpuSecondsGather},
                       {"cpu_seconds_gather_vertex", ref.cpuSecondsGatherVertex}});
    }
  }
  if (!ref.fromCache) {
    say("reference (" + std::to_string(options.referenceRays) + " rays per link)");
    {
      SolverOptions o = refOptions;
      o.rays = options.referenceRays;
      ConfiguredRun run(scene, caster, *parseConfiguration("QT/RT"), o);
      run.run();
      ref.leavesRays = run.mesh().leafCount();
      ref.secondsRays = run.totalSeconds();
      ref.rays = renderSolution(scene, caster, run.solver(), options);
    }
    ref.uncertainty = compareImages(ref.rays, ref.exact, scene.exposure).l2Srgb8;
    std::error_code ec;
    fs::create_directories(cache, ec);
    if (!ec) {
      writeExr((cache / "exact.exr").string(), ref.exact);
      writeExr((cache / "rays.exr").string(), ref.rays);
      writeExr((cache / "exact_indirect.exr").string(), ref.exactIndirect);
      const nlohmann::json j = {{"leaves_exact", ref.leavesExact}, {"leaves_rays", ref.leavesRays},
                                {"seconds_exact", ref.secondsExact}, {"seconds_rays", ref.secondsRays},
                                {"uncertainty", ref.uncertainty}, {"bf_eps", ref.bfEps}, {"min_area", ref.minArea}};
      writeCacheIndex(cache, "reference.json", ref.key, j, referenceFiles);  // last: it validates the images
    }
  }
  say("reference: " + std::to_string(ref.leavesExact) + " leaves (exact), " + std::to_string(ref.leavesRays) +
      " (rays); their L2 difference " + std::to_string(ref.uncertainty));

  // The exact direct images: the study's samples (E_direct of every row), and the reference row's
  result.truth.direct = cachedDirectImage(scene, caster, shared, options, options.pixelSamples, ref.directKey,
                                          ref.directFromCache, ref.secondsDirect, say);
  if (ref.samples == options.pixelSamples) {
    ref.direct = result.truth.direct;
  } else {
    ref.direct = cachedDirectImage(scene, caster, shared, options, ref.samples, ref.referenceDirectKey,
                                   ref.referenceDirectFromCache, ref.secondsReferenceDirect, say);
    // The two sample counts' E in the whole image's radiance: the same interreflected light (the row's
    // gather) added to both exact direct images, since the 8-bit curve is steepest in the dark and the
    // direct images alone (black shadows) exaggerate it about twofold
    ref.pixelSamplingErrorDirect = compareImages(result.truth.direct, ref.direct, scene.exposure).l2Srgb8;
    Image atStudySamples = result.truth.direct, atRowSamples = ref.direct;
    for (size_t i = 0; i < atStudySamples.pixels.size(); ++i) {
      atStudySamples.pixels[i] += ref.gatherIndirect.pixels[i];
      atRowSamples.pixels[i] += ref.gatherIndirect.pixels[i];
    }
    ref.pixelSamplingError = compareImages(atStudySamples, atRowSamples, scene.exposure).l2Srgb8;
    say("the study's " + std::to_string(options.pixelSamples) + "×" + std::to_string(options.pixelSamples) +
        " pixel samples against the reference row's " + std::to_string(ref.samples) + "×" + std::to_string(ref.samples) +
        ": E " + std::to_string(ref.pixelSamplingError) + " (exact direct images plus the same gather; the direct "
        "images alone: " + std::to_string(ref.pixelSamplingErrorDirect) + ")");
  }
}

/// The reference row against the truth: the exact direct light at every pixel sample plus the fine
/// solution's interreflected light (the final gather's when there is one), and its own display.
void referenceRow(const TruthResult& truth, double exposure, ReferenceResult& ref, const Say& say) {
  // The radiosity reference row: the exact direct light at every pixel sample plus the fine solution's
  // interreflected light; its own display (vertex-interpolated direct light) is kept beside it.
  ref.display = ref.exact;
  ref.displayTruth = measureAgainstTruth(ref.display, ref.exactIndirect, truth, exposure);
  PENUMBRA_CHECK(truth.direct.pixels.size() == ref.exactIndirect.pixels.size(), "reference and direct images differ in size");
  for (size_t i = 0; i < ref.exact.pixels.size(); ++i) ref.exact.pixels[i] = truth.direct.pixels[i] + ref.exactIndirect.pixels[i];
  say("radiosity reference's own display against the truth: E_true " + std::to_string(ref.displayTruth.eTrue) +
      ", E_direct " + std::to_string(ref.displayTruth.eDirect) + ", mean ratio " + std::to_string(ref.displayTruth.meanRatio));
  ref.linksTruth = measureAgainstTruth(ref.exact, ref.exactIndirect, truth, exposure);
  ref.links = ref.exact;
  ref.truth = ref.linksTruth;
  if (ref.gatherRaysPerAxis > 0) {
    // The row: exact direct + the final gather's interreflected light (docs/decisions.md)
    say("radiosity reference without the final gather (exact direct + its links' indirect, interpolated): E_true " +
        std::to_string(ref.linksTruth.eTrue) + ", mean ratio " + std::to_string(ref.linksTruth.meanRatio));
    // at the row's own pixel samples (StudyOptions::referenceSamples): its direct part is the exact
    // direct image at those samples, and its E_direct is measured against that
    PENUMBRA_CHECK(ref.gatherIndirect.pixels.size() == ref.direct.pixels.size(), "final gather image of another size");
    for (size_t i = 0; i < ref.exact.pixels.size(); ++i)
      ref.exact.pixels[i] = ref.direct.pixels[i] + ref.gatherIndirect.pixels[i];
    TruthResult rowTruth = truth;
    rowTruth.direct = ref.direct;
    ref.truth = measureAgainstTruth(ref.exact, ref.gatherIndirect, rowTruth, exposure);
  }
  say("radiosity reference against the truth: E " + std::to_string(ref.truth.e) + ", E_true " +
      std::to_string(ref.truth.eTrue) + " ± " + std::to_string(ref.truth.eTrueSigma) + ", mean ratio " +
      std::to_string(ref.truth.meanRatio));
}

/// One run of a curve: `c` at the matched thresholds `o` times `factor`, with solver seed `seed`, measured
/// against the truth.
CurveRun curveRun(const Scene& runScene, const RayCaster& runCaster, VisibilityCache& runShared, const Configuration& c,
                  const SolverOptions& o, double factor, uint64_t seed, const TruthResult& truth,
                  const StudyOptions& options, const Say& say) {
  CurveRun cr;
  cr.config = c;
  cr.factor = factor;
  cr.seed = seed;
  SolverOptions so = o;
  so.bfEps = o.bfEps * factor;
  so.srcEps = o.srcEps * factor;
  so.seed = cr.seed;
  cr.bfEps = so.bfEps;
  cr.srcEps = so.srcEps;
  ConfiguredRun sweep(runScene, runCaster, c, so, &runShared, options.hierarchy);
  sweep.run();
  cr.leaves = sweep.mesh().leafCount();
  cr.links = static_cast<long>(sweep.solver().links().size());
  cr.seconds = sweep.totalSeconds();
  cr.truth = measureAgainstTruth(renderSolution(runScene, runCaster, sweep.solver(), options),
                                 renderIndirect(runScene, runCaster, sweep.solver(), options), truth,
                                 runScene.exposure);
  say(c.name() + " curve: ε_BF " + std::to_string(cr.bfEps) + ", seed " + std::to_string(cr.seed) + ", " +
      std::to_string(cr.leaves) + " leaves, " + std::to_string(cr.links) + " links, E_true " +
      std::to_string(cr.truth.eTrue) + ", E_direct " + std::to_string(cr.truth.eDirect) + ", T " +
      std::to_string(cr.seconds) + " s");
  return cr;
}

/// The seeds a threshold of `c` runs with (StudyOptions::seeds; one for the exact configurations).
int seedsOf(const Configuration& c, const StudyOptions& options) {
  return c.visibility == VisibilityChoice::kRays ? std::max(options.seeds, 1) : 1;
}

/// One configuration's error–cost curve: the matched run `r` (at `o`), then the other thresholds and
/// seeds (StudyOptions::points, seeds), appended to `curves`.
void appendCurve(const Scene& runScene, const RayCaster& runCaster, VisibilityCache& runShared, const Configuration& c,
                 const SolverOptions& o, const ConfigResult& r, const TruthResult& truth, const StudyOptions& options,
                 std::vector<CurveRun>& curves, const Say& say) {
  // The error–cost curve: the matched run, then the other thresholds and seeds (StudyOptions::points)
  CurveRun matched;
  matched.config = c;
  matched.seed = o.seed;
  matched.srcEps = o.srcEps;
  matched.bfEps = o.bfEps;
  matched.leaves = r.leaves;
  matched.links = r.links;
  matched.seconds = r.totalSeconds;
  matched.truth = r.truth;
  curves.push_back(matched);
  const int seeds = seedsOf(c, options);
  const int centre = std::max(options.points, 1) / 2;
  for (int k = 0; k < std::max(options.points, 1); ++k) {
    const double factor = std::pow(options.sweepStep, centre - k);
    for (int s = 0; s < seeds; ++s) {
      if (k == centre && s == 0) continue;  // the table's run
      curves.push_back(curveRun(runScene, runCaster, runShared, c, o, factor, options.seed + static_cast<uint64_t>(s),
                                truth, options, say));
    }
  }
}

/// One configuration of the table: ε_BF tuned to the target leaf count, the measured run with the error
/// after every iteration, then its error–cost curve (appendCurve).
ConfigResult measureConfiguration(const Scene& runScene, const RayCaster& runCaster, VisibilityCache& runShared,
                                  const Configuration& c, const SolverOptions& base, int targetLeaves,
                                  const TruthResult& truth, const StudyOptions& options, std::vector<CurveRun>& curves,
                                  const Say& say) {
  ConfigResult r;
  r.config = c;
  const TuneResult tune = tuneBfEps(
      [&](double eps) {
        SolverOptions o = base;
        o.bfEps = eps;
        ConfiguredRun run(runScene, runCaster, c, o, &runShared, options.hierarchy);
        run.run();
        return static_cast<long>(run.mesh().leafCount());
      },
      targetLeaves, base.bfEps, options.leafTolerance, options.maxTuningRuns);
  r.bfEps = tune.bfEps;
  r.matched = tune.matched;
  r.tuningRuns = tune.runs;

  SolverOptions o = base;
  o.bfEps = tune.bfEps;
  ConfiguredRun run(runScene, runCaster, c, o, &runShared, options.hierarchy);
  run.run([&](const IterationRecord& rec) {
    IterationError ie;
    ie.iteration = rec.iteration;
    ie.seconds = rec.seconds;
    ie.leaves = rec.leaves;
    ie.error = compareImages(renderSolution(runScene, runCaster, run.solver(), options), truth.mean, runScene.exposure).l2Srgb8;
    r.perIteration.push_back(ie);
  });
  const SolverStats& st = run.solver().stats();
  r.totalSeconds = run.totalSeconds();
  r.dmSeconds = run.dmSeconds();
  r.hierarchySeconds = run.hierarchySeconds();
  r.initialLeaves = run.initialLeaves();
  r.leaves = run.mesh().leafCount();
  r.links = static_cast<long>(run.solver().links().size());
  r.rays = st.rays;
  r.sourceEvaluations = st.sourceEvaluations;
  r.iterations = static_cast<int>(st.iterations.size());
  r.converged = st.converged;
  r.image = renderSolution(runScene, runCaster, run.solver(), options);
  r.meshImage = meshImage(runScene, runCaster, run.mesh(), runScene.cameras.front(), r.image, runScene.exposure);
  r.indirect = renderIndirect(runScene, runCaster, run.solver(), options);
  r.truth = measureAgainstTruth(r.image, r.indirect, truth, runScene.exposure);
  r.error = r.truth.e;
  r.relativeError = r.truth.relative;
  say(c.name() + ": ε_BF " + std::to_string(r.bfEps) + ", ε_src " + std::to_string(o.srcEps) + " (" +
      sourceRefinementName(o.sourceRefinement) + "), " + std::to_string(r.leaves) + " leaves, E " +
      std::to_string(r.error) + ", E_true " + std::to_string(r.truth.eTrue) + ", E_direct " +
      std::to_string(r.truth.eDirect) + ", E_indirect " + std::to_string(r.truth.eIndirect) + ", T " + std::to_string(r.totalSeconds) + " s (" + std::to_string(r.tuningRuns) +
      " tuning runs)");
  appendCurve(runScene, runCaster, runShared, c, o, r, truth, options, curves, say);
  return r;
}

}  // namespace

StudyResult runStudy(const Scene& scene, const StudyOptions& options) {
  PENUMBRA_CHECK(!scene.cameras.empty(), "a scene always has a camera");
  Timer total;
  StudyResult result;
  result.scene = scene.name;
  result.base = quiet(sceneSolverOptions(scene));
  result.base.seed = options.seed;
  if (options.srcEps) result.base.srcEps = *options.srcEps;
  result.base.sourceRefinement = options.sourceRefinement;
  std::vector<Configuration> configs = options.configs.empty() ? tableConfigurations() : options.configs;
  RayCaster caster(scene);
  // The DM configurations' own world (StudyOptions::dmScene): the same surfaces, so the images compare
  std::unique_ptr<RayCaster> dmCaster;
  std::unique_ptr<VisibilityCache> dmShared;
  if (options.dmScene) {
    dmCaster = std::make_unique<RayCaster>(*options.dmScene);
    dmShared = std::make_unique<VisibilityCache>(*options.dmScene, *dmCaster);
  }
  // The oracle and the DM, built once for every run; the backprojections from dmScene's DM when the map
  // to it is given (StudyOptions::dmScenePolygon)
  const std::unique_ptr<VisibilityCache> sharedCache =
      dmShared && !options.dmScenePolygon.empty()
          ? std::make_unique<VisibilityCache>(scene, caster, *dmShared, options.dmScenePolygon)
          : std::make_unique<VisibilityCache>(scene, caster);
  VisibilityCache& shared = *sharedCache;
  auto say = [&](const std::string& s) {
    if (options.progress) logInfo("study: " + s);
  };

  // Reference: a finer quadtree to convergence, with exact and with many-ray visibility; cached.
  solveReference(scene, caster, shared, options, result, say);
  computeTruth(scene, caster, options, result.truth, say);
  const TruthResult& truth = result.truth;
  say("truth: " + std::to_string(truth.spp) + " spp, σ_E " + std::to_string(truth.sigmaE) + " (split " +
      std::to_string(truth.sigmaESplit) + ")");
  referenceRow(truth, scene.exposure, result.reference, say);

  // Every configuration: tune ε_BF to the target, then the measured run with the error per iteration.
  if (options.dmScene && !options.dmScenePolygon.empty())
    say(std::string("QT/BP and the exact direct image: backprojections ") +
        (shared.mapped() ? "of the input scene's discontinuity mesh, mapped to the split polygons"
                         : "of the split scene's own discontinuity mesh (the map does not fit: a light was split)"));
  struct World {
    const Scene& scene;
    const RayCaster& caster;
    VisibilityCache& shared;
  };
  const auto worldOf = [&](const Configuration& c) {
    const bool own = c.mesh == MeshChoice::kDm && options.dmScene != nullptr;
    return World{own ? *options.dmScene : scene, own ? *dmCaster : caster, own ? *dmShared : shared};
  };
  // Target leaf count: QT/RT at the scene's ε_BF, unless given; raised to what every DM row can reach
  // (its initial mesh) when it lies below that
  if (options.targetLeaves) {
    result.targetLeaves = *options.targetLeaves;
  } else {
    ConfiguredRun run(scene, caster, *parseConfiguration("QT/RT"), result.base);
    run.run();
    result.targetLeaves = run.mesh().leafCount();
    // The fewest leaves a DM row can have: at the largest ε_BF the tuning tries (its initial mesh and what
    // ε_src, fixed while ε_BF is tuned, refines)
    long fewest = 0;
    for (const Configuration& c : configs) {
      if (c.mesh != MeshChoice::kDm) continue;
      const World w = worldOf(c);
      SolverOptions coarsest = result.base;
      coarsest.bfEps *= std::pow(4.0, options.maxTuningRuns);
      ConfiguredRun dm(w.scene, w.caster, c, coarsest, &w.shared, options.hierarchy);
      dm.run();
      fewest = std::max(fewest, static_cast<long>(dm.mesh().leafCount()));
    }
    // Unreachable: even the fewest lie beyond the tolerance above the target; then the least target
    // that they match
    const int reachable = static_cast<int>(std::ceil((1 + options.leafTolerance) * static_cast<double>(fewest)));
    if (static_cast<double>(fewest) > (1 + options.leafTolerance) * result.targetLeaves) {
      say("target: QT/RT's " + std::to_string(result.targetLeaves) + " leaves at the scene's ε_BF lie below the " +
          "fewest a DM row reaches (" + std::to_string(fewest) + " leaves, at the largest ε_BF the tuning tries); " +
          "raised to " + std::to_string(reachable));
      result.targetRaisedFrom = result.targetLeaves;
      result.targetLeaves = reachable;
    }
  }
  say("target: " + std::to_string(result.targetLeaves) + " leaves (±" +
      std::to_string(static_cast<int>(100 * options.leafTolerance)) + "%)");

  for (const Configuration& c : configs) {
    const World w = worldOf(c);
    result.configs.push_back(measureConfiguration(w.scene, w.caster, w.shared, c, result.base, result.targetLeaves,
                                                  truth, options, result.curves, say));
  }
  // The curves that do not reach the matched T on both sides: more thresholds beyond their end
  // (StudyOptions::extendThresholds, nextCurveExtension)
  if (options.points >= 2 && options.extendThresholds > 0) {
    const double tStar = matchedSeconds(result);
    for (ConfigResult& r : result.configs) {
      const World w = worldOf(r.config);
      SolverOptions o = result.base;
      o.bfEps = r.bfEps;
      while (const std::optional<double> factor = nextCurveExtension(result.curves, r.config, tStar, options.sweepStep,
                                                                     r.extensionThresholds, options.extendThresholds)) {
        say(r.config.name() + " curve: extended towards the matched T " + std::to_string(tStar) +
            " s, thresholds × " + std::to_string(*factor));
        for (int s = 0; s < seedsOf(r.config, options); ++s)
          result.curves.push_back(curveRun(w.scene, w.caster, w.shared, r.config, o, *factor,
                                           options.seed + static_cast<uint64_t>(s), truth, options, say));
        ++r.extensionThresholds;
      }
    }
  }
  result.points = std::max(options.points, 1);
  result.seeds = std::max(options.seeds, 1);
  result.sweepStep = options.sweepStep;
  result.pixelSamples = options.pixelSamples;
  // curves.csv in a stable order: configuration (table order), coarse to fine, seed
  std::stable_sort(result.curves.begin(), result.curves.end(), [&](const CurveRun& a, const CurveRun& b) {
    const auto rank = [&](const Configuration& x) { return std::find(configs.begin(), configs.end(), x) - configs.begin(); };
    if (rank(a.config) != rank(b.config)) return rank(a.config) < rank(b.config);
    if (a.factor != b.factor) return a.factor > b.factor;
    return a.seed < b.seed;
  });
  result.regions = regionRatios(scene, caster, result);
  result.seconds = total.seconds();
  return result;
}

}  // namespace penumbra
