#include "pipeline/solve.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/atomic_file.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
#include "hierarchy/contact.h"
#include "pipeline/outputs.h"
#include "radiosity/output.h"
#include "raycast/ray_caster.h"
#include "render/glb.h"
#include "render/image.h"
#include "render/photometric.h"
#include "render/ply.h"
#include "render/renderer.h"
#include "render/solution_view.h"

namespace penumbra {

std::string directVerticesName(SolverOptions::DirectVertices d) {
  return d == SolverOptions::DirectVertices::kMarkedAndLinked ? "dm" : "all";
}

std::optional<SolverOptions::DirectVertices> parseDirectVertices(const std::string& name) {
  if (name == "all") return SolverOptions::DirectVertices::kAll;
  if (name == "dm") return SolverOptions::DirectVertices::kMarkedAndLinked;
  return std::nullopt;
}

Scene solverScene(Scene scene, bool split, std::vector<int>* inputPolygon) {
  if (!split) {
    if (inputPolygon) {
      inputPolygon->resize(scene.polygons.size());
      for (size_t p = 0; p < scene.polygons.size(); ++p) (*inputPolygon)[p] = static_cast<int>(p);
    }
    return scene;
  }
  ContactSplitStats st;
  Scene out = splitContactFootprints(scene, {}, &st, inputPolygon);
  if (st.receiversSplit > 0)
    std::fprintf(stderr, "penumbra: contact: %d receivers split along %d hidden footprints (%zu polygons for the solver)\n",
                 st.receiversSplit, st.footprints, out.polygons.size());
  return out;
}

nlohmann::json warningsJson(const Scene& scene) {
  nlohmann::json a = nlohmann::json::array();
  for (const LoadWarning& w : scene.warnings)
    a.push_back({{"kind", w.kind}, {"count", w.count}, {"file", w.file}, {"line", w.line}, {"message", w.message}});
  return a;
}

namespace {

/// The views, for `penumbra view` (the browser viewer starts from the first camera).
nlohmann::json camerasJson(const Scene& scene) {
  nlohmann::json a = nlohmann::json::array();
  for (const CameraDesc& c : scene.cameras)
    a.push_back({{"name", c.name},
                 {"position", {c.position.x, c.position.y, c.position.z}},
                 {"look_at", {c.lookAt.x, c.lookAt.y, c.lookAt.z}},
                 {"up", {c.up.x, c.up.y, c.up.z}},
                 {"fov_y_deg", c.fovYDeg},
                 {"width", c.width},
                 {"height", c.height}});
  return a;
}

/// stats.json: the solver's statistics, the scene's views and warnings, the configuration and what
/// building it cost (t_DM, t_C, N_init, the mixed hierarchy's figures), the times.
nlohmann::json statsJson(const Scene& scene, const SolveRequest& request, const ConfiguredRun& run,
                         const VisibilityCache* cache, double imageSeconds, double outputSeconds, double commandSeconds) {
  const Configuration& config = request.config;
  nlohmann::json stats = solverStatsJson(run.solver());
  stats["scene"] = scene.name;
  stats["exposure"] = scene.exposure;
  stats["cameras"] = camerasJson(scene);
  stats["load_warnings"] = warningsJson(scene);
  stats["config"] = config.name();
  stats["mesh"] = meshName(config.mesh);
  stats["visibility"] = visibilityName(config.visibility);
  stats["direct_vertices"] = directVerticesName(request.solver.directVertices);
  stats["n_init"] = run.initialLeaves();
  stats["t_dm_s"] = run.dmSeconds();
  stats["t_c_s"] = run.hierarchySeconds();
  if (const DiscontinuityMesh* dm = run.discontinuityMesh()) {
    stats["dm_queries"] = {{"fallbacks", dm->fallbacks()},
                           {"boundary", dm->boundaryQueries()},
                           {"inconsistent", dm->inconsistentQueries()}};
    // QT/BP of a contact-split scene: the DM is the input's, and the split pieces' boundaries go to the oracle
    stats["dm_scene"] = cache && cache->mapped() ? "input" : "solved";
    if (cache && cache->mapped()) stats["dm_queries"]["split_boundary"] = cache->splitBoundaryQueries();
  }
  if (config.mesh == MeshChoice::kDm) {
    const DmHierarchyStats& h = run.hierarchyStats();
    stats["dm_hierarchy"] = {{"receivers", h.receivers},         {"max_depth", h.maxDepth},
                             {"region_cells", h.regionCells},    {"lit_leaves", h.litLeaves},
                             {"dm_triangles", h.dmTriangles},    {"fill_triangles", h.fillTriangles},
                             {"clusters", h.clusters},           {"slivers_dropped", h.slivers},
                             {"sliver_area", h.sliverArea},      {"footprints", h.footprints},
                             {"footprint_cells", h.footprintCells}};
  }
  stats["time_s"]["total_T"] = run.totalSeconds();
  stats["time_s"]["dm"] = run.dmSeconds();
  stats["time_s"]["hierarchy"] = run.hierarchySeconds();
  stats["time_s"]["images"] = imageSeconds;
  stats["time_s"]["outputs"] = outputSeconds;  // solution.ply, solution.glb, convergence.csv
  stats["time_s"]["command"] = commandSeconds;
  return stats;
}

/// hierarchy/receiver_<p>.svg: the initial mixed hierarchy of every receiver that has non-regular
/// elements (shadows), before the solver refines it.
void writeInitialHierarchy(const Scene& scene, const Mesh& mesh, const std::string& dir) {
  std::vector<char> mixed(scene.polygons.size(), 0);
  for (const Element& el : mesh.elements()) mixed[el.polygon] |= el.origin != ElementOrigin::Regular;
  prepareOutputDir(dir + "/hierarchy");
  for (size_t p = 0; p < mixed.size(); ++p)
    if (mixed[p]) writeHierarchySvg(dir + "/hierarchy/receiver_" + std::to_string(p) + ".svg", mesh, static_cast<int>(p));
}

}  // namespace

SolveSummary solveToFolder(const Scene& scene, const SolveRequest& request, const std::string& dir) {
  const bool dmMesh = request.config.mesh == MeshChoice::kDm;
  Timer total;

  // Solve: QT/BP of a contact-split scene takes its backprojections from the input's DM (SolveRequest::input)
  RayCaster caster(scene);
  std::unique_ptr<RayCaster> inputCaster;
  std::unique_ptr<VisibilityCache> inputCache, cache;
  if (request.input && request.config.visibility == VisibilityChoice::kBp && !dmMesh) {
    inputCaster = std::make_unique<RayCaster>(*request.input);
    inputCache = std::make_unique<VisibilityCache>(*request.input, *inputCaster);
    cache = std::make_unique<VisibilityCache>(scene, caster, *inputCache, request.inputPolygon);
  }
  ConfiguredRun run(scene, caster, request.config, request.solver, cache.get(), request.hierarchy);
  const int initialElements = run.mesh().elementCount();
  if (dmMesh) writeInitialHierarchy(scene, run.mesh(), dir);
  run.run();
  const Mesh& mesh = run.mesh();
  const Solver& solver = run.solver();

  // Pictures, per camera: the solution, its leaves over it (and the initial hierarchy's with mesh dm)
  Timer phase;
  const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
  RenderOptions ro;
  ro.samplesPerAxis = request.samplesPerAxis;
  ro.seed = request.solver.seed;
  for (int k = 0; k < static_cast<int>(scene.cameras.size()); ++k) {
    const CameraDesc& cam = scene.cameras[k];
    Image img = renderImage(scene, caster, cam, ro, solutionRadiance(solver, vertexValues));
    writeExr(dir + "/" + cameraFile("image", k, cam.name, ".exr"), img);
    writePng(dir + "/" + cameraFile("image", k, cam.name, ".png"), img, scene.exposure);
    if (request.luminance) writeLuminancePng(dir + "/" + cameraFile("luminance", k, cam.name, ".png"), img);
    writePng(dir + "/" + cameraFile("mesh", k, cam.name, ".png"),
             meshImage(scene, caster, mesh, cam, img, scene.exposure), scene.exposure);
    if (dmMesh)
      writePng(dir + "/" + cameraFile("mesh_initial", k, cam.name, ".png"),
               meshImage(scene, caster, mesh, cam, img, scene.exposure, initialElements), scene.exposure);
  }
  const double imageSeconds = phase.seconds();

  // The leaf mesh, the convergence record, the statistics
  phase.reset();
  writeSolutionPly(dir + "/solution.ply", solver, scene.exposure);
  writeSolutionGlb(dir + "/solution.glb", solver, scene.exposure);
  writeConvergenceCsv(dir + "/convergence.csv", solver);
  const double outputSeconds = phase.seconds();
  writeFileAtomically(dir + "/stats.json",
                      statsJson(scene, request, run, cache.get(), imageSeconds, outputSeconds, total.seconds()).dump(2) + "\n");

  const SolverStats& st = solver.stats();
  return {mesh.leafCount(), solver.links().size(), st.rays,         st.iterations.size(),
          st.converged,     st.memoryLimited,       run.totalSeconds()};
}

}  // namespace penumbra
