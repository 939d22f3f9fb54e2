// Discontinuity mesh: construction time by phase on desk_chair and books (and the small scenes), and
// backprojection evaluations per second against oracle evaluations per second at random receiver points.
//
// Run: dm_bench --benchmark_counters_tabular=true --benchmark_report_aggregates_only=true
// Counters of BM_BuildDm: seconds per phase (events, arrangements, backprojections; events by family),
// faces, segments.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {

const char* kScenes[] = {"cornell_box", "desk_chair", "books", "eee_test"};

struct Fixture {
  Scene scene;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<ExactVisibility> oracle;
  std::unique_ptr<DiscontinuityMesh> dm;
  /// Query points on the receivers (x, normal, receiver): uniform by area over the meshed receivers
  struct Query {
    Vec3 x, n;
    int receiver;
  };
  std::vector<Query> queries;
  /// The queries the faces answer themselves: not within the weld tolerance of the receiver's boundary
  /// (those go to the oracle, DiscontinuityMesh::boundaryQueries)
  std::vector<Query> interiorQueries;
};

Fixture& fixture(int index) {
  static std::unique_ptr<Fixture> cache[4];
  if (!cache[index]) {
    auto f = std::make_unique<Fixture>();
    const std::string name = kScenes[index];
    f->scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
    f->caster = std::make_unique<RayCaster>(f->scene);
    f->oracle = std::make_unique<ExactVisibility>(f->scene, *f->caster);
    f->dm = std::make_unique<DiscontinuityMesh>(f->scene, *f->oracle);
    // Points in the penumbra and umbra are where the oracle works hardest: take points of faces that are
    // not lit, weighted by area, and as many of lit faces
    Rng rng(17);
    const DmLight& l = f->dm->lights()[0];
    std::vector<std::pair<int, int>> faces;
    for (int r = 0; r < static_cast<int>(l.receivers.size()); ++r)
      for (int k = 0; k < static_cast<int>(l.receivers[r].faces.size()); ++k) faces.push_back({r, k});
    for (int q = 0; q < 4096 && !faces.empty(); ++q) {
      const auto [r, k] = faces[rng.nextU32() % faces.size()];
      const DmReceiver& rec = l.receivers[r];
      const auto& t = rec.faces[k].triangles[rng.nextU32() % rec.faces[k].triangles.size()];
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const std::array<double, 2> p{t[0][0] + u * (t[1][0] - t[0][0]) + v * (t[2][0] - t[0][0]),
                                    t[0][1] + u * (t[1][1] - t[0][1]) + v * (t[2][1] - t[0][1])};
      f->queries.push_back({rec.to3D(p), rec.normal, rec.polygon});
      if (!rec.nearBoundary(p)) f->interiorQueries.push_back(f->queries.back());
    }
    cache[index] = std::move(f);
  }
  return *cache[index];
}

void BM_BuildDm(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  DmTimings t;
  DmEventCounts c;
  size_t faces = 0;
  double segments = 0;
  for (auto _ : state) {
    DiscontinuityMesh dm(f.scene, *f.oracle);
    t = dm.timings();
    c = dm.lights()[0].events.counts;
    faces = dm.faceCount();
    segments = 0;
    for (const DmLight& l : dm.lights())
      for (const DmReceiver& r : l.receivers) segments += r.segments;
  }
  state.SetLabel(kScenes[state.range(0)]);
  state.counters["t_events_s"] = t.events;
  state.counters["t_arrangements_s"] = t.arrangements;
  state.counters["t_backprojections_s"] = t.backprojections;
  state.counters["t_total_s"] = t.total;
  // Events by family: planar pencils (VE, EV, non-source EV), coplanar planes, in-plane and contact, EEE
  state.counters["t_pencils_s"] = c.secondsPencils;
  state.counters["t_coplanar_s"] = c.secondsCoplanar;
  state.counters["t_inplane_s"] = c.secondsInPlane;
  state.counters["t_eee_s"] = c.secondsEee;
  state.counters["eee_triples"] = static_cast<double>(c.eeeTriples);
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["segments"] = segments;
}
// Five one-shot builds per scene; --benchmark_report_aggregates_only=true gives the medians
BENCHMARK(BM_BuildDm)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->UseRealTime();

/// Evaluations of `v` over `queries` of scene `state.range(0)`, round robin, as a rate.
void evaluateQueries(benchmark::State& state, const Fixture& f, const SourceVisibility& v,
                     const std::vector<Fixture::Query>& queries) {
  const int light = f.scene.lights[0];
  size_t k = 0;
  double sum = 0;
  for (auto _ : state) {
    const auto& q = queries[k++ % queries.size()];
    sum += v.evaluate(q.x, q.n, q.receiver, light, 0).formFactor;
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(kScenes[state.range(0)]);
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EvaluateBackprojection(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  evaluateQueries(state, f, *f.dm, f.queries);
  // Queries answered by the oracle instead (off the mesh, or within the weld tolerance of the boundary)
  state.counters["oracle_queries"] = static_cast<double>(f.dm->fallbacks() + f.dm->boundaryQueries());
}
BENCHMARK(BM_EvaluateBackprojection)->DenseRange(0, 3);

void BM_EvaluateBackprojectionInterior(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  evaluateQueries(state, f, *f.dm, f.interiorQueries);
  state.counters["queries"] = static_cast<double>(f.interiorQueries.size());
}
BENCHMARK(BM_EvaluateBackprojectionInterior)->DenseRange(0, 3);

void BM_EvaluateOracle(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  evaluateQueries(state, f, *f.oracle, f.queries);
}
BENCHMARK(BM_EvaluateOracle)->DenseRange(0, 3);

}  // namespace
}  // namespace penumbra

BENCHMARK_MAIN();
