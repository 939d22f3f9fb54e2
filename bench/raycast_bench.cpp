// Ray casting throughput: shadow segments between random points on receiver polygons and random points on
// the lights of scenes/books/books.json (or, until that scene loads, a synthetic field of boxes), single
// queries and batches on one thread, batches on all threads, and the BVH build time.
//
// Run: raycast_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true [--synthetic]
// (--synthetic: the box field even when the books scene loads).
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "geometry/polygon.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"

namespace penumbra {
namespace {

constexpr size_t kSegments = 1 << 16;
constexpr size_t kGrain = 1024;

Polygon makeQuad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int material) {
  Polygon p;
  p.vertices = {a, b, c, d};
  p.normal = normalize(newellNormal(p.vertices));
  p.area = polygonArea(p.vertices);
  p.material = material;
  return p;
}

/// A 10 × 10 floor under a 30 × 30 grid of boxes of random size and height, a ceiling at y = 4 and four
/// lights just below it: about 11k triangles, most shadow rays pass between or over boxes.
Scene syntheticBoxes() {
  Scene s;
  s.name = "synthetic-boxes";
  s.materials = {{"grey", Rgb(0.5), Rgb(0)}, {"light", Rgb(0), Rgb(10)}};
  const double size = 10, h = 4;
  s.polygons.push_back(makeQuad({0, 0, 0}, {0, 0, size}, {size, 0, size}, {size, 0, 0}, 0));
  s.polygons.push_back(makeQuad({0, h, 0}, {size, h, 0}, {size, h, size}, {0, h, size}, 0));
  Rng rng(7);
  const int grid = 30;
  const double cell = size / grid;
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      const double w = cell * (0.2 + 0.5 * rng.uniform()), bh = 0.1 + 1.2 * rng.uniform();
      const double x0 = (i + 0.5) * cell - w / 2, z0 = (j + 0.5) * cell - w / 2, x1 = x0 + w, z1 = z0 + w;
      const Vec3 p000{x0, 0, z0}, p100{x1, 0, z0}, p010{x0, bh, z0}, p110{x1, bh, z0};
      const Vec3 p001{x0, 0, z1}, p101{x1, 0, z1}, p011{x0, bh, z1}, p111{x1, bh, z1};
      s.polygons.push_back(makeQuad(p000, p100, p101, p001, 0));  // bottom (-y)
      s.polygons.push_back(makeQuad(p010, p011, p111, p110, 0));  // top (+y)
      s.polygons.push_back(makeQuad(p000, p010, p110, p100, 0));  // -z
      s.polygons.push_back(makeQuad(p001, p101, p111, p011, 0));  // +z
      s.polygons.push_back(makeQuad(p000, p001, p011, p010, 0));  // -x
      s.polygons.push_back(makeQuad(p100, p110, p111, p101, 0));  // +x
    }
  }
  const double lh = h - 0.01;
  for (double cx : {3.0, 7.0}) {
    for (double cz : {3.0, 7.0}) {
      s.lights.push_back(static_cast<int>(s.polygons.size()));
      s.polygons.push_back(
          makeQuad({cx - 0.5, lh, cz - 0.5}, {cx + 0.5, lh, cz - 0.5}, {cx + 0.5, lh, cz + 0.5}, {cx - 0.5, lh, cz + 0.5}, 1));
    }
  }
  return s;
}

bool g_forceSynthetic = false;  // --synthetic on the command line

/// The books scene when it loads, the synthetic boxes otherwise.
Scene benchScene() {
  if (g_forceSynthetic) return syntheticBoxes();
  const std::string path = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/books/books.json";
  if (std::filesystem::exists(path)) {
    try {
      Scene s = loadScene(path);
      if (!s.polygons.empty()) return s;
    } catch (const InputError&) {
    }
  }
  return syntheticBoxes();
}

/// Area-weighted sampler of points on a set of convex polygons (fan triangles).
class PolygonSampler {
 public:
  PolygonSampler(const Scene& scene, const std::vector<int>& polygons) : m_scene(scene) {
    double total = 0;
    for (int p : polygons) {
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      for (size_t i = 1; i + 1 < v.size(); ++i) {
        total += 0.5 * length(cross(v[i] - v[0], v[i + 1] - v[0]));
        m_cdf.push_back(total);
        m_tris.push_back({p, static_cast<int>(i)});
      }
    }
    for (double& c : m_cdf) c /= total;
  }
  std::pair<Vec3, int> sample(Rng& rng) const {
    const size_t k = std::min(m_cdf.size() - 1, static_cast<size_t>(std::lower_bound(m_cdf.begin(), m_cdf.end(),
                                                                                     rng.uniform()) - m_cdf.begin()));
    const auto [p, i] = m_tris[k];
    const std::vector<Vec3>& v = m_scene.polygons[p].vertices;
    double u = rng.uniform(), w = rng.uniform();
    if (u + w > 1) u = 1 - u, w = 1 - w;
    return {v[0] + (v[i] - v[0]) * u + (v[i + 1] - v[0]) * w, p};
  }

 private:
  const Scene& m_scene;
  std::vector<double> m_cdf;
  std::vector<std::pair<int, int>> m_tris;
};

struct BenchData {
  Scene scene;
  std::unique_ptr<RayCaster> caster;
  std::vector<Segment> segments;  ///< receiver point → light point
  std::vector<Ray> rays;          ///< from receiver points towards the upper hemisphere (closest hit)
};

const BenchData& benchData() {
  static const std::unique_ptr<BenchData> data = [] {
    auto d = std::make_unique<BenchData>();
    d->scene = benchScene();
    d->caster = std::make_unique<RayCaster>(d->scene);
    std::vector<int> lights = d->scene.lights, receivers;
    if (lights.empty())
      for (int i = 0; i < static_cast<int>(d->scene.polygons.size()); ++i)
        if (d->scene.isLight(i)) lights.push_back(i);
    for (int i = 0; i < static_cast<int>(d->scene.polygons.size()); ++i)
      if (!d->scene.isLight(i)) receivers.push_back(i);
    PolygonSampler onLights(d->scene, lights), onReceivers(d->scene, receivers);
    Rng rng(42);
    for (size_t k = 0; k < kSegments; ++k) {
      const auto [from, a] = onReceivers.sample(rng);
      const auto [to, b] = onLights.sample(rng);
      d->segments.push_back({from, to, a, b});
      // Uniform direction on the normal's side
      const Vec3& n = d->scene.polygons[a].normal;
      Vec3 dir;
      do dir = {2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
      while (lengthSquared(dir) > 1 || lengthSquared(dir) == 0);
      if (dot(dir, n) < 0) dir = -dir;
      d->rays.push_back({from, normalize(dir), 0, INFINITY, a});
    }
    benchmark::AddCustomContext("threads", std::to_string(tbb::info::default_concurrency()));
    benchmark::AddCustomContext("build_ms", std::to_string(d->caster->buildSeconds() * 1e3));
    benchmark::AddCustomContext("scene", d->scene.name + " (" + std::to_string(d->scene.polygons.size()) +
                                             " polygons, " + std::to_string(d->caster->triangleCount()) + " triangles)");
    return d;
  }();
  return *data;
}

void setRate(benchmark::State& state, size_t perIteration) {
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(perIteration) * static_cast<double>(state.iterations()),
                                                benchmark::Counter::kIsRate);
}

void BM_BuildBvh(benchmark::State& state) {
  const BenchData& d = benchData();
  for (auto _ : state) {
    RayCaster caster(d.scene);
    state.SetIterationTime(caster.buildSeconds());
  }
  state.counters["triangles"] = d.caster->triangleCount();
}
BENCHMARK(BM_BuildBvh)->UseManualTime()->Unit(benchmark::kMillisecond);

// The whole constructor: Embree device, triangulation, build.
void BM_ConstructRayCaster(benchmark::State& state) {
  const BenchData& d = benchData();
  for (auto _ : state) {
    RayCaster caster(d.scene);
    benchmark::DoNotOptimize(caster.triangleCount());
  }
}
BENCHMARK(BM_ConstructRayCaster)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_OcclusionSingle(benchmark::State& state) {
  const BenchData& d = benchData();
  size_t blocked = 0;
  for (auto _ : state)
    for (const Segment& s : d.segments) blocked += d.caster->occluded(s);
  benchmark::DoNotOptimize(blocked);
  state.counters["occluded"] = static_cast<double>(blocked) / static_cast<double>(state.iterations() * kSegments);
  setRate(state, kSegments);
}
BENCHMARK(BM_OcclusionSingle)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_OcclusionBatched(benchmark::State& state) {
  const BenchData& d = benchData();
  std::unique_ptr<bool[]> out(new bool[kSegments]);
  for (auto _ : state) {
    d.caster->occluded(d.segments, std::span<bool>(out.get(), kSegments));
    benchmark::DoNotOptimize(out.get());
  }
  setRate(state, kSegments);
}
BENCHMARK(BM_OcclusionBatched)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_OcclusionBatchedAllThreads(benchmark::State& state) {
  const BenchData& d = benchData();
  std::unique_ptr<bool[]> out(new bool[kSegments]);
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, kSegments, kGrain), [&](const tbb::blocked_range<size_t>& r) {
      d.caster->occluded(std::span<const Segment>(d.segments).subspan(r.begin(), r.size()),
                         std::span<bool>(out.get() + r.begin(), r.size()));
    });
    benchmark::DoNotOptimize(out.get());
  }
  state.counters["threads"] = tbb::info::default_concurrency();
  setRate(state, kSegments);
}
BENCHMARK(BM_OcclusionBatchedAllThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_OcclusionSingleAllThreads(benchmark::State& state) {
  const BenchData& d = benchData();
  std::unique_ptr<bool[]> out(new bool[kSegments]);
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, kSegments, kGrain), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) out[i] = d.caster->occluded(d.segments[i]);
    });
    benchmark::DoNotOptimize(out.get());
  }
  state.counters["threads"] = tbb::info::default_concurrency();
  setRate(state, kSegments);
}
BENCHMARK(BM_OcclusionSingleAllThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_ClosestHitSingle(benchmark::State& state) {
  const BenchData& d = benchData();
  double sum = 0;
  for (auto _ : state)
    for (const Ray& r : d.rays) sum += d.caster->closestHit(r.origin, r.dir, r.tMin, r.tMax, r.ignore).t;
  benchmark::DoNotOptimize(sum);
  setRate(state, kSegments);
}
BENCHMARK(BM_ClosestHitSingle)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_ClosestHitBatched(benchmark::State& state) {
  const BenchData& d = benchData();
  std::vector<Hit> out(kSegments);
  for (auto _ : state) {
    d.caster->closestHit(d.rays, out);
    benchmark::DoNotOptimize(out.data());
  }
  setRate(state, kSegments);
}
BENCHMARK(BM_ClosestHitBatched)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_ClosestHitBatchedAllThreads(benchmark::State& state) {
  const BenchData& d = benchData();
  std::vector<Hit> out(kSegments);
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, kSegments, kGrain), [&](const tbb::blocked_range<size_t>& r) {
      d.caster->closestHit(std::span<const Ray>(d.rays).subspan(r.begin(), r.size()),
                           std::span<Hit>(out).subspan(r.begin(), r.size()));
    });
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["threads"] = tbb::info::default_concurrency();
  setRate(state, kSegments);
}
BENCHMARK(BM_ClosestHitBatchedAllThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace penumbra

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--synthetic") {
      penumbra::g_forceSynthetic = true;
    } else {
      std::fprintf(stderr, "raycast_bench: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  penumbra::benchData();  // load and report the scene before the table header
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
