// Scene-level benchmark of the QT/RT solver: hierarchical radiosity with ray-cast visibility on the
// paper-like scenes at the scenes' own parameters (scenes/*/<name>.json "solver"). Reports leaves, links,
// rays, shadow rays per second and the time per phase as counters; quote medians (--benchmark_repetitions).
#include <benchmark/benchmark.h>

#include <string>

#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"

namespace {

using namespace penumbra;

void solveScene(benchmark::State& state, const std::string& name) {
  const Scene scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
  const RayCaster caster(scene);
  SolverOptions o = sceneSolverOptions(scene);
  o.progress = false;
  SolverStats stats;
  long leaves = 0, links = 0;
  for (auto _ : state) {
    Mesh mesh = Mesh::fromScene(scene, o.minArea);
    Solver solver(mesh, caster, o);
    solver.run();
    stats = solver.stats();
    leaves = mesh.leafCount();
    links = static_cast<long>(solver.links().size());
  }
  state.counters["leaves"] = static_cast<double>(leaves);
  state.counters["links"] = static_cast<double>(links);
  state.counters["rays"] = static_cast<double>(stats.rays);
  state.counters["iterations"] = static_cast<double>(stats.iterations.size());
  state.counters["rays_per_s"] = static_cast<double>(stats.rays) / stats.totalSeconds;
  state.counters["t_link_s"] = stats.linkSeconds;
  state.counters["t_refine_s"] = stats.refineSeconds;
  state.counters["t_solve_s"] = stats.solveSeconds;
  state.counters["bf_eps"] = o.bfEps;
}

BENCHMARK_CAPTURE(solveScene, desk_chair, std::string("desk_chair"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(solveScene, books, std::string("books"))->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
