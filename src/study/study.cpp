#include "study/study.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "render/compare.h"
#include "render/renderer.h"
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

/// Hash of the scene's files (the scene file, and for JSON scenes the OBJ and every MTL next to it).
uint64_t sceneHash(const Scene& scene) {
  uint64_t h = fnv1a(fileBytes(scene.path));
  const fs::path dir = fs::path(scene.path).parent_path();
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir))
    if (e.path().extension() == ".obj" || e.path().extension() == ".mtl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) h = fnv1a(f.filename().string() + fileBytes(f), h);
  return h;
}

Image renderSolution(const Scene& scene, const RayCaster& caster, const Solver& solver, const StudyOptions& o) {
  const std::vector<Rgb> vv = solver.vertexRadiosity();
  RenderOptions ro;
  ro.samplesPerAxis = o.pixelSamples;
  ro.seed = o.seed;
  return renderImage(scene, caster, scene.cameras.front(), ro, solutionRadiance(solver, vv));
}

SolverOptions quiet(SolverOptions s) {
  s.progress = false;
  return s;
}

}  // namespace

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

StudyResult runStudy(const Scene& scene, const StudyOptions& options) {
  PENUMBRA_CHECK(!scene.cameras.empty(), "a scene always has a camera");
  Timer total;
  StudyResult result;
  result.scene = scene.name;
  result.base = quiet(sceneSolverOptions(scene));
  result.base.seed = options.seed;
  std::vector<Configuration> configs = options.configs.empty() ? availableConfigurations() : options.configs;
  for (const Configuration& c : configs)
    if (!isAvailable(c)) throw InputError(scene.path, 0, "configuration " + c.name() + " is not available yet");
  RayCaster caster(scene);
  VisibilityCache shared(scene, caster);  // the oracle and the DM, built once for every run
  auto say = [&](const std::string& s) {
    if (options.progress) logInfo("study: " + s);
  };

  // Reference: a finer quadtree to convergence, with exact and with many-ray visibility; cached.
  ReferenceResult& ref = result.reference;
  SolverOptions refOptions = result.base;
  const double shrink = std::pow(4.0, options.referenceLevel);
  refOptions.minArea /= shrink;
  refOptions.bfEps /= shrink;
  refOptions.tolerance /= 10;
  refOptions.maxIterations = std::max(refOptions.maxIterations, 30);
  ref.bfEps = refOptions.bfEps;
  ref.minArea = refOptions.minArea;
  {
    std::ostringstream params;
    params << kReferenceVersion << ' ' << options.referenceLevel << ' ' << options.referenceRays << ' '
           << options.pixelSamples << ' ' << options.seed << ' ' << refOptions.bfEps << ' ' << refOptions.minArea
           << ' ' << refOptions.tolerance << ' ' << refOptions.maxIterations << ' ' << refOptions.rays;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx",
                  static_cast<unsigned long long>(fnv1a(params.str(), sceneHash(scene))));
    ref.key = std::string(scene.name) + "-" + buf;
  }
  const fs::path cache = fs::path(options.cacheDir) / ref.key;
  if (fs::exists(cache / "reference.json") && fs::exists(cache / "exact.exr") && fs::exists(cache / "rays.exr")) {
    const nlohmann::json j = nlohmann::json::parse(fileBytes(cache / "reference.json"));
    ref.leavesExact = j.at("leaves_exact");
    ref.leavesRays = j.at("leaves_rays");
    ref.secondsExact = j.at("seconds_exact");
    ref.secondsRays = j.at("seconds_rays");
    ref.uncertainty = j.at("uncertainty");
    ref.exact = readImage((cache / "exact.exr").string()).image;
    ref.rays = readImage((cache / "rays.exr").string()).image;
    ref.fromCache = true;
    say("reference from cache " + cache.string());
  } else {
    say("reference (exact visibility), ε_BF " + std::to_string(refOptions.bfEps) + ", A_ε " +
        std::to_string(refOptions.minArea));
    {
      ConfiguredRun run(scene, caster, *parseConfiguration("QT/exact"), refOptions, &shared);
      run.run();
      ref.leavesExact = run.mesh().leafCount();
      ref.secondsExact = run.totalSeconds();
      ref.exact = renderSolution(scene, caster, run.solver(), options);
    }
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
      nlohmann::json j = {{"leaves_exact", ref.leavesExact}, {"leaves_rays", ref.leavesRays},
                          {"seconds_exact", ref.secondsExact}, {"seconds_rays", ref.secondsRays},
                          {"uncertainty", ref.uncertainty}, {"bf_eps", ref.bfEps}, {"min_area", ref.minArea}};
      std::ofstream(cache / "reference.json") << j.dump(2) << '\n';
    }
  }
  say("reference: " + std::to_string(ref.leavesExact) + " leaves (exact), " + std::to_string(ref.leavesRays) +
      " (rays); their L2 difference " + std::to_string(ref.uncertainty));

  // Target leaf count: QT/RT at the scene's ε_BF, unless given.
  if (options.targetLeaves) {
    result.targetLeaves = *options.targetLeaves;
  } else {
    ConfiguredRun run(scene, caster, *parseConfiguration("QT/RT"), result.base);
    run.run();
    result.targetLeaves = run.mesh().leafCount();
  }
  say("target: " + std::to_string(result.targetLeaves) + " leaves (±" +
      std::to_string(static_cast<int>(100 * options.leafTolerance)) + "%)");

  // Every configuration: tune ε_BF to the target, then the measured run with the error per iteration.
  for (const Configuration& c : configs) {
    ConfigResult r;
    r.config = c;
    const TuneResult tune = tuneBfEps(
        [&](double eps) {
          SolverOptions o = result.base;
          o.bfEps = eps;
          ConfiguredRun run(scene, caster, c, o, &shared);
          run.run();
          return static_cast<long>(run.mesh().leafCount());
        },
        result.targetLeaves, result.base.bfEps, options.leafTolerance, options.maxTuningRuns);
    r.bfEps = tune.bfEps;
    r.matched = tune.matched;
    r.tuningRuns = tune.runs;

    SolverOptions o = result.base;
    o.bfEps = tune.bfEps;
    ConfiguredRun run(scene, caster, c, o, &shared);
    run.run([&](const IterationRecord& rec) {
      IterationError ie;
      ie.iteration = rec.iteration;
      ie.seconds = rec.seconds;
      ie.leaves = rec.leaves;
      ie.error = compareImages(renderSolution(scene, caster, run.solver(), options), ref.exact, scene.exposure).l2Srgb8;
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
    r.image = renderSolution(scene, caster, run.solver(), options);
    r.meshImage = meshImage(scene, caster, run.mesh(), scene.cameras.front(), r.image, scene.exposure);
    const ImageError e = compareImages(r.image, ref.exact, scene.exposure);
    r.error = e.l2Srgb8;
    r.relativeError = e.relativeL2Linear;
    say(c.name() + ": ε_BF " + std::to_string(r.bfEps) + ", " + std::to_string(r.leaves) + " leaves, E " +
        std::to_string(r.error) + ", T " + std::to_string(r.totalSeconds) + " s (" + std::to_string(r.tuningRuns) +
        " tuning runs)");
    result.configs.push_back(std::move(r));
  }
  result.seconds = total.seconds();
  return result;
}

}  // namespace penumbra
