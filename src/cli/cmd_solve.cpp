// penumbra solve SCENE --mesh quadtree --visibility rays --out DIR: a hierarchical radiosity solution
// with its images, mesh pictures, PLY mesh, statistics and convergence record.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/output_dir.h"
#include "cli/scene_input.h"
#include "cli/solver_setup.h"
#include "core/atomic_file.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
#include "radiosity/output.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "render/image.h"
#include "render/photometric.h"
#include "render/glb.h"
#include "render/ply.h"
#include "render/renderer.h"
#include "render/solution_view.h"
#include "scene/scene.h"
#include "study/configuration.h"

namespace penumbra::cli {
namespace {

struct Options {
  std::string scene;
  bool contactSplit = true;
  std::string out = "out/solve";
  std::string mesh = "quadtree";
  std::string visibility = "rays";
  SolverOverrides solver;
  int quadrature = 4;
  uint64_t seed = 1;
  int samples = 3;
  bool luminance = false;
  DmHierarchyOptions hierarchy;
  std::string directVertices = "all";
};

}  // namespace

Command addSolveCommand(CLI::App& app, const LoadOptions& load) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("solve", "Hierarchical radiosity solution with images, mesh and statistics");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_option("--mesh", opt->mesh,
                  "Element mesh: quadtree (regular), or dm (the mixed hierarchy: quadtrees where the receivers are "
                  "unoccluded, the complete discontinuity mesh's triangles around shadows)")
      ->check(CLI::IsMember(meshNames()))->capture_default_str();
  sub->add_option("--dm-depth", opt->hierarchy.maxDepth,
                  "Mixed hierarchy: maximum quadtree depth around shadows (default: the deepest whose cells are at "
                  "least 16 A_eps)")
      ->check(CLI::Range(0, 12));
  sub->add_option("--dm-snap", opt->hierarchy.snapTolerance,
                  "Mixed hierarchy: discontinuity-mesh vertices closer than this × sqrt(A_eps) are merged for meshing")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--dm-eee-tolerance", opt->hierarchy.eeeTolerance,
                  "Mixed hierarchy: EEE polylines are meshed within this × sqrt(A_eps)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--direct-vertices", opt->directVertices,
                  "With exact or bp visibility, the vertices with the exact direct irradiance: all (every leaf vertex, "
                  "as the paper) or dm (the discontinuity-mesh vertices and the vertices of leaves linked to a "
                  "light; the others interpolate)")
      ->check(CLI::IsMember({"all", "dm"}))->capture_default_str();
  sub->add_option("--visibility", opt->visibility,
                  "Visibility to the light sources: rays (sampled), exact (the oracle: exact form factors at "
                  "quadrature points, exact direct irradiance at vertices) or bp (the same from the "
                  "backprojections of the complete discontinuity mesh)")
      ->check(CLI::IsMember(visibilityNames()))->capture_default_str();
  sub->add_option("--quadrature", opt->quadrature, "Points per receiver element for links to sources (exact)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_option("--bf-eps", opt->solver.bfEps, "BF refinement threshold ε_BF on the power a link carries, max_c(B_q) F_pq A_p (W)")->check(positiveNumber());
  sub->add_option("--src-eps", opt->solver.srcEps,
                  "Refinement threshold of links that leave a light source, as a fraction of the emitted power "
                  "(default: the scene's src_eps, else its bf_eps / its emitted power, else 2e-4; 0: judged by --bf-eps like every link)")
      ->check(CLI::Range(0.0, 0.999999));
  sub->add_option("--src-refine", opt->solver.srcRefine,
                  "What a link from a light source is refined on: power (the power it carries) or irradiance (with "
                  "exact or bp visibility: the power misplaced by interpolating the exact irradiance over the "
                  "receiver; the paper's §4.4)")
      ->check(CLI::IsMember({"power", "irradiance"}))->capture_default_str();
  sub->add_option("--min-area", opt->solver.minArea, "Minimum element area A_ε (scene units²)")->check(positiveNumber());
  sub->add_option("--rays", opt->solver.rays, "Shadow rays per link")->check(CLI::Range(1, 1024));
  sub->add_option("--max-iterations", opt->solver.maxIterations, "Refine/solve iterations at most")->check(CLI::Range(1, 1000));
  sub->add_option("--tolerance", opt->solver.tolerance, "Solve until max |ΔB| <= τ max (B - E), the reflected radiosity")->check(CLI::Range(1e-12, 0.5));
  sub->add_option("--clustering", opt->solver.clustering,
                  "Volume clusters above the input polygons: the initial link is the root cluster's self-link, "
                  "opened where the power a pair can carry reaches eps_BF (docs/algorithms.md, Clustering)")
      ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  sub->add_option("--cluster-refine", opt->solver.clusterRefine,
                  "What opens a cluster pair: bound (its bound Phi Omega/pi reaches eps_BF) or estimate (its estimated "
                  "power does; docs/algorithms.md, Clustering)")
      ->check(CLI::IsMember({"bound", "estimate"}))->capture_default_str();
  sub->add_option("--contact-split", opt->contactSplit,
                  "Split receivers along hidden contact footprints before meshing (docs/algorithms.md)")
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "Random seed (same seed, same images and mesh)")->capture_default_str();
  sub->add_option("--samples", opt->samples, "Pixel samples per axis for the images")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  sub->add_flag("--luminance", opt->luminance,
                "Also write luminance.png: the image as luminance (cd/m², 179 lm/W) in false colour with a legend");
  return {sub, [opt, &load]() {
            // The DM bounds contact footprints with its own contact events (dm::traceContactEdges); the
            // The two choices, from here on as types (CLI11 has checked the names)
            const Configuration config{*parseMeshChoice(opt->mesh), *parseVisibilityChoice(opt->visibility)};
            const bool dmMesh = config.mesh == MeshChoice::kDm;
            // split would cost it 15x on desk_chair for nothing it lacks (docs/decisions.md)
            Scene scene = solverScene(loadInput(opt->scene, load), opt->contactSplit && !dmMesh);
            SolverOptions so = solverOptionsFor(scene, opt->solver);
            so.seed = opt->seed;
            so.sourceQuadrature = opt->quadrature;
            so.directVertices = opt->directVertices == "dm" ? SolverOptions::DirectVertices::kMarkedAndLinked
                                                            : SolverOptions::DirectVertices::kAll;
            const std::string dir = prepareOutputDir(opt->out);
            Timer total;

            // Solve
            RayCaster caster(scene);
            ConfiguredRun run(scene, caster, config, so, nullptr, opt->hierarchy);
            // The initial mixed hierarchy, per receiver with shadows, before the solver refines it.
            const int initialElements = run.mesh().elementCount();
            if (dmMesh) {
              std::vector<char> mixed(scene.polygons.size(), 0);
              for (const Element& el : run.mesh().elements()) mixed[el.polygon] |= el.origin != ElementOrigin::Regular;
              prepareOutputDir(dir + "/hierarchy");
              for (size_t p = 0; p < mixed.size(); ++p)
                if (mixed[p])
                  writeHierarchySvg(dir + "/hierarchy/receiver_" + std::to_string(p) + ".svg", run.mesh(), static_cast<int>(p));
            }
            run.run();
            const Mesh& mesh = run.mesh();
            const Solver& solver = run.solver();

            // Pictures
            Timer phase;
            const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
            RenderOptions ro;
            ro.samplesPerAxis = opt->samples;
            ro.seed = opt->seed;
            for (int k = 0; k < static_cast<int>(scene.cameras.size()); ++k) {
              const CameraDesc& cam = scene.cameras[k];
              Image img = renderImage(scene, caster, cam, ro, solutionRadiance(solver, vertexValues));
              writeExr(dir + "/" + cameraFile("image", k, cam.name, ".exr"), img);
              writePng(dir + "/" + cameraFile("image", k, cam.name, ".png"), img, scene.exposure);
              if (opt->luminance) writeLuminancePng(dir + "/" + cameraFile("luminance", k, cam.name, ".png"), img);
              writePng(dir + "/" + cameraFile("mesh", k, cam.name, ".png"),
                       meshImage(scene, caster, mesh, cam, img, scene.exposure), scene.exposure);
              if (dmMesh)
                writePng(dir + "/" + cameraFile("mesh_initial", k, cam.name, ".png"),
                         meshImage(scene, caster, mesh, cam, img, scene.exposure, initialElements), scene.exposure);
            }
            const double imageSeconds = phase.seconds();
            writeSolutionPly(dir + "/solution.ply", solver, scene.exposure);
            writeSolutionGlb(dir + "/solution.glb", solver, scene.exposure);
            writeConvergenceCsv(dir + "/convergence.csv", solver);

            nlohmann::json stats = solverStatsJson(solver);
            stats["scene"] = scene.name;
            // The views, for `penumbra view` (the browser viewer starts from the first camera)
            stats["exposure"] = scene.exposure;
            stats["cameras"] = nlohmann::json::array();
            for (const CameraDesc& c : scene.cameras)
              stats["cameras"].push_back({{"name", c.name},
                                          {"position", {c.position.x, c.position.y, c.position.z}},
                                          {"look_at", {c.lookAt.x, c.lookAt.y, c.lookAt.z}},
                                          {"up", {c.up.x, c.up.y, c.up.z}},
                                          {"fov_y_deg", c.fovYDeg},
                                          {"width", c.width},
                                          {"height", c.height}});
            stats["load_warnings"] = warningsJson(scene);
            stats["config"] = config.name();
            stats["mesh"] = meshName(config.mesh);
            stats["visibility"] = visibilityName(config.visibility);
            stats["direct_vertices"] = opt->directVertices;
            stats["n_init"] = run.initialLeaves();
            stats["t_dm_s"] = run.dmSeconds();
            stats["t_c_s"] = run.hierarchySeconds();
            if (const DiscontinuityMesh* dm = run.discontinuityMesh())
              stats["dm_queries"] = {{"fallbacks", dm->fallbacks()},
                                     {"boundary", dm->boundaryQueries()},
                                     {"inconsistent", dm->inconsistentQueries()}};
            if (dmMesh) {
              const DmHierarchyStats& h = run.hierarchyStats();
              stats["dm_hierarchy"] = {{"receivers", h.receivers},         {"max_depth", h.maxDepth},
                                       {"region_cells", h.regionCells},    {"lit_leaves", h.litLeaves},
                                       {"dm_triangles", h.dmTriangles},    {"fill_triangles", h.fillTriangles},
                                       {"clusters", h.clusters},           {"slivers_dropped", h.slivers},
                                       {"sliver_area", h.sliverArea}};
            }
            stats["time_s"]["total_T"] = run.totalSeconds();
            stats["time_s"]["dm"] = run.dmSeconds();
            stats["time_s"]["hierarchy"] = run.hierarchySeconds();
            stats["time_s"]["images"] = imageSeconds;
            stats["time_s"]["command"] = total.seconds();
            writeFileAtomically(dir + "/stats.json", stats.dump(2) + "\n");
            const SolverStats& st = solver.stats();
            std::fprintf(stderr,
                         "penumbra: %s %s: %d leaves, %zu links, %ld rays, %zu iterations (%s), T %.2f s; "
                         "outputs in %s/\n",
                         scene.name.c_str(), config.name().c_str(), mesh.leafCount(), solver.links().size(), st.rays, st.iterations.size(),
                         st.converged ? "converged" : st.memoryLimited ? "stopped at the memory limit" : "not converged", run.totalSeconds(), dir.c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
