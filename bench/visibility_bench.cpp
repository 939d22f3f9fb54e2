// Source-visibility throughput on the shipped rooms: the exact oracle (ExactVisibility, all paths, the
// exact path alone, with labels) and the sampled one (RayVisibility, 4×4 rays) at random floor points
// (polygons of material "floor", else the largest upward-facing polygon), one light.
//
// Run: visibility_bench [--benchmark_filter=desk_chair]
// Counters: fast = share of queries on the unoccluded fast path (no CGAL), umbra = share decided by the
// one-occluder umbra test (no CGAL), exact = share on the exact (CGAL) path; pieces = projected occluder
// pieces per exact-path call. items_per_second = evaluations per second.
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "geometry/sampling.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"
#include "visibility/ray_visibility.h"

namespace penumbra {
namespace {

constexpr int kPoints = 2048;

struct Bench {
  Scene scene;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<ExactVisibility> exact;
  std::unique_ptr<RayVisibility> rays;
  int light = -1;
  std::vector<int> receiver;
  std::vector<Vec3> points, normals;
  std::vector<int> exactPoints;  ///< indices of the points that take the exact path
};

/// The receiver polygons: material "floor", else the largest polygon facing +y or +z.
std::vector<int> floorPolygons(const Scene& s) {
  std::vector<int> out;
  for (int p = 0; p < static_cast<int>(s.polygons.size()); ++p)
    if (s.materialOf(p).name == "floor") out.push_back(p);
  if (!out.empty()) return out;
  int best = -1;
  for (int p = 0; p < static_cast<int>(s.polygons.size()); ++p) {
    const Vec3& n = s.polygons[p].normal;
    if ((n.y > 0.9 || n.z > 0.9) && (best < 0 || s.polygons[p].area > s.polygons[best].area)) best = p;
  }
  if (best >= 0) out.push_back(best);
  return out;
}

Bench& bench(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Bench>> cache;
  auto& slot = cache[name];
  if (slot) return *slot;
  slot = std::make_unique<Bench>();
  Bench& b = *slot;
  b.scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
  b.caster = std::make_unique<RayCaster>(b.scene);
  b.exact = std::make_unique<ExactVisibility>(b.scene, *b.caster);
  b.rays = std::make_unique<RayVisibility>(b.scene, *b.caster);
  b.light = b.scene.lights.at(0);
  const std::vector<int> floors = floorPolygons(b.scene);
  Rng rng(2024);
  for (int k = 0; k < kPoints; ++k) {
    const int f = floors[k % floors.size()];
    const PolygonSampler sampler(b.scene.polygons[f].vertices);
    b.points.push_back(sampler.sample(rng.uniform(), rng.uniform()).point);
    b.normals.push_back(b.scene.polygons[f].normal);
    b.receiver.push_back(f);
  }
  for (int k = 0; k < kPoints; ++k) {
    const VisibleSource v = b.exact->visibleSource(b.points[k], b.normals[k], b.receiver[k], b.light,
                                                   VisibleSourceDetail::kNumbers);
    if (v.path == VisibilityPath::kExact) b.exactPoints.push_back(k);
  }
  return b;
}

void reportPaths(benchmark::State& state, const ExactVisibilityStats& before, const ExactVisibilityStats& after) {
  const double calls = static_cast<double>(after.calls - before.calls);
  if (calls <= 0) return;
  state.counters["fast"] = static_cast<double>(after.unoccluded - before.unoccluded) / calls;
  state.counters["umbra"] = static_cast<double>(after.umbra - before.umbra) / calls;
  state.counters["exact"] = static_cast<double>(after.exact - before.exact) / calls;
}

void exactAll(benchmark::State& state, const std::string& name) {
  Bench& b = bench(name);
  const ExactVisibilityStats before = b.exact->stats();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.exact->evaluate(b.points[k], b.normals[k], b.receiver[k], b.light, 0));
    k = (k + 1) % b.points.size();
  }
  state.SetItemsProcessed(state.iterations());
  reportPaths(state, before, b.exact->stats());
}

void exactFullPath(benchmark::State& state, const std::string& name, VisibleSourceDetail detail) {
  Bench& b = bench(name);
  if (b.exactPoints.empty()) {
    state.SkipWithError("no point takes the exact path");
    return;
  }
  size_t k = 0;
  long pieces = 0;
  for (auto _ : state) {
    const int p = b.exactPoints[k];
    const VisibleSource v = b.exact->visibleSource(b.points[p], b.normals[p], b.receiver[p], b.light, detail);
    pieces += v.exactOccluders;
    benchmark::DoNotOptimize(v.formFactor);
    k = (k + 1) % b.exactPoints.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["pieces"] = static_cast<double>(pieces) / static_cast<double>(state.iterations());
}

void exactAllParallel(benchmark::State& state, const std::string& name) {
  Bench& b = bench(name);
  for (auto _ : state) {
    tbb::parallel_for(0, kPoints, [&](int k) {
      benchmark::DoNotOptimize(b.exact->evaluate(b.points[k], b.normals[k], b.receiver[k], b.light, 0));
    });
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void rayAll(benchmark::State& state, const std::string& name) {
  Bench& b = bench(name);
  size_t k = 0;
  uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.rays->evaluate(b.points[k], b.normals[k], b.receiver[k], b.light, ++seed));
    k = (k + 1) % b.points.size();
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace
}  // namespace penumbra

int main(int argc, char** argv) {
  using namespace penumbra;
  for (const std::string name : {"desk_chair", "books"}) {
    benchmark::RegisterBenchmark(("Exact/all/" + name).c_str(), [name](benchmark::State& s) { exactAll(s, name); });
    benchmark::RegisterBenchmark(("Exact/full_path/numbers/" + name).c_str(), [name](benchmark::State& s) {
      exactFullPath(s, name, VisibleSourceDetail::kNumbers);
    });
    benchmark::RegisterBenchmark(("Exact/full_path/labels/" + name).c_str(), [name](benchmark::State& s) {
      exactFullPath(s, name, VisibleSourceDetail::kLabels);
    });
    benchmark::RegisterBenchmark(("Exact/all/parallel/" + name).c_str(),
                                 [name](benchmark::State& s) { exactAllParallel(s, name); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("Rays4x4/all/" + name).c_str(), [name](benchmark::State& s) { rayAll(s, name); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
