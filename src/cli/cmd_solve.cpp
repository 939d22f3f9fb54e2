// penumbra solve SCENE --mesh quadtree --visibility rays --out DIR: a hierarchical radiosity solution
// with its images, mesh pictures, PLY mesh, statistics and convergence record.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/output_dir.h"
#include "core/timer.h"
#include "radiosity/output.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "render/image.h"
#include "render/ply.h"
#include "render/renderer.h"
#include "render/solution_view.h"
#include "scene/scene.h"

namespace penumbra::cli {
namespace {

struct Options {
  std::string scene;
  std::string out = "out/solve";
  std::string mesh = "quadtree";
  std::string visibility = "rays";
  std::optional<double> bfEps, minArea, tolerance;
  std::optional<int> rays, maxIterations;
  uint64_t seed = 1;
  int samples = 3;
};

/// Command line over scene file over built-in defaults. Built-in: ε_BF = 1e-3 × the largest emitted
/// radiosity (the threshold is on B·F, so relative to the sources it is scale-free), A_ε = the largest
/// polygon's area / 4096 (six quadtree levels on it), 16 rays, 12 iterations, τ = 1e-3.
SolverOptions resolve(const Options& o, const Scene& scene) {
  SolverOptions s;
  double maxKe = 0, maxArea = 0;
  for (const Polygon& p : scene.polygons) {
    maxKe = std::max(maxKe, scene.materials[p.material].emission.maxComponent());
    maxArea = std::max(maxArea, p.area);
  }
  s.bfEps = o.bfEps.value_or(scene.solver.bfEps.value_or(1e-3 * (maxKe > 0 ? maxKe : 1)));
  s.minArea = o.minArea.value_or(scene.solver.minArea.value_or(maxArea / 4096));
  s.rays = o.rays.value_or(scene.solver.rays.value_or(16));
  s.maxIterations = o.maxIterations.value_or(scene.solver.maxIterations.value_or(12));
  s.tolerance = o.tolerance.value_or(scene.solver.tolerance.value_or(1e-3));
  s.seed = o.seed;
  return s;
}

}  // namespace

Command addSolveCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("solve", "Hierarchical radiosity solution with images, mesh and statistics");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_option("--mesh", opt->mesh, "Element mesh: quadtree")->check(CLI::IsMember({"quadtree"}))->capture_default_str();
  sub->add_option("--visibility", opt->visibility, "Visibility to the light sources: rays")
      ->check(CLI::IsMember({"rays"}))->capture_default_str();
  sub->add_option("--bf-eps", opt->bfEps, "BF refinement threshold ε_BF on B·F (W/m²)")->check(CLI::PositiveNumber);
  sub->add_option("--min-area", opt->minArea, "Minimum element area A_ε (scene units²)")->check(CLI::PositiveNumber);
  sub->add_option("--rays", opt->rays, "Shadow rays per link")->check(CLI::Range(1, 1024));
  sub->add_option("--max-iterations", opt->maxIterations, "Refine/solve iterations at most")->check(CLI::Range(1, 1000));
  sub->add_option("--tolerance", opt->tolerance, "Solve until max |ΔB| < τ max B")->check(CLI::Range(1e-12, 0.5));
  sub->add_option("--seed", opt->seed, "Random seed (same seed, same images and mesh)")->capture_default_str();
  sub->add_option("--samples", opt->samples, "Pixel samples per axis for the images")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  return {sub, [opt]() {
            Scene scene = loadScene(opt->scene);
            const SolverOptions so = resolve(*opt, scene);
            const std::string dir = prepareOutputDir(opt->out);
            Timer total;

            // Solve
            RayCaster caster(scene);
            Timer phase;
            Mesh mesh = Mesh::fromScene(scene, so.minArea);
            const double buildSeconds = phase.seconds();
            const int initialLeaves = mesh.leafCount();
            Solver solver(mesh, caster, so);
            solver.run();

            // Pictures
            phase.reset();
            const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
            RenderOptions ro;
            ro.samplesPerAxis = opt->samples;
            ro.seed = opt->seed;
            for (int k = 0; k < static_cast<int>(scene.cameras.size()); ++k) {
              const CameraDesc& cam = scene.cameras[k];
              Image img = renderImage(scene, caster, cam, ro, solutionRadiance(solver, vertexValues));
              writeExr(dir + "/" + cameraFile("image", k, cam.name, ".exr"), img);
              writePng(dir + "/" + cameraFile("image", k, cam.name, ".png"), img, scene.exposure);
              writePng(dir + "/" + cameraFile("mesh", k, cam.name, ".png"),
                       meshImage(scene, caster, mesh, cam, img, scene.exposure), scene.exposure);
            }
            const double imageSeconds = phase.seconds();
            writeSolutionPly(dir + "/solution.ply", solver, scene.exposure);
            writeConvergenceCsv(dir + "/convergence.csv", solver);

            nlohmann::json stats = solverStatsJson(solver);
            stats["scene"] = scene.name;
            stats["config"] = "QT/RT";
            stats["mesh"] = opt->mesh;
            stats["visibility"] = opt->visibility;
            stats["n_init"] = initialLeaves;
            stats["t_dm_s"] = 0.0;
            stats["t_c_s"] = buildSeconds;
            stats["time_s"]["hierarchy"] = buildSeconds;
            stats["time_s"]["images"] = imageSeconds;
            stats["time_s"]["command"] = total.seconds();
            writeTextFile(dir + "/stats.json", stats.dump(2) + "\n");
            const SolverStats& st = solver.stats();
            std::fprintf(stderr,
                         "penumbra: %s QT/RT: %d leaves, %zu links, %ld rays, %zu iterations (%s), solve %.2f s; "
                         "outputs in %s/\n",
                         scene.name.c_str(), mesh.leafCount(), solver.links().size(), st.rays, st.iterations.size(),
                         st.converged ? "converged" : "not converged", st.totalSeconds, dir.c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
