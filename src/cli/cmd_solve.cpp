// penumbra solve SCENE --mesh quadtree --visibility rays --out DIR: a hierarchical radiosity solution
// with its images, mesh pictures, PLY mesh, statistics and convergence record.
#include <cstdio>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "cli/solver_setup.h"
#include "pipeline/configuration.h"
#include "pipeline/outputs.h"
#include "pipeline/solve.h"
#include "scene/scene.h"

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
  std::string footprintLinks = "both";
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
  sub->add_option("--dm-cell-factor", opt->hierarchy.cellAreaFactor,
                  "Mixed hierarchy: its finest cells around shadows are at least this × A_eps")
      ->check(CLI::Range(1.0, 1e6))->capture_default_str();
  sub->add_option("--dm-snap", opt->hierarchy.snapTolerance,
                  "Mixed hierarchy: discontinuity-mesh vertices closer than this × sqrt(A_eps) are merged for meshing")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--dm-eee-tolerance", opt->hierarchy.eeeTolerance,
                  "Mixed hierarchy: EEE polylines are meshed within this × sqrt(A_eps)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--dm-footprints", opt->hierarchy.contactFootprints,
                  "Mixed hierarchy: the hidden contact footprints' outlines as constraints, so that no element "
                  "straddles one (with --contact-split; the DM stays the input's)")
      ->capture_default_str();
  sub->add_option("--dm-footprint-links", opt->footprintLinks,
                  "Mixed hierarchy with --dm-footprints: no link stays on an element straddling a footprint, as "
                  "receiver or source (both), as receiver (receivers), as receiver and as a source where its hidden share "
                  "misplaces at least eps_BF of power (power), or the rule is off (none)")
      ->check(CLI::IsMember({"none", "receivers", "both", "power"}))->capture_default_str();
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
  sub->add_option("--cluster-bound", opt->solver.clusterBound,
                  "The bound a cluster pair is judged on: sphere (Phi Omega/pi) or oriented (with the nodes' normal "
                  "cones and the receiver's area; docs/algorithms.md, Clustering)")
      ->check(CLI::IsMember({"sphere", "oriented"}))->capture_default_str();
  sub->add_option("--contact-split", opt->contactSplit,
                  "Split receivers along hidden contact footprints before meshing (docs/algorithms.md)")
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "Random seed (same seed, same images and mesh)")->capture_default_str();
  sub->add_option("--samples", opt->samples, "Pixel samples per axis for the images")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  sub->add_flag("--luminance", opt->luminance,
                "Also write luminance.png: the image as luminance (cd/m², 179 lm/W) in false colour with a legend");
  return {sub, [opt, &load]() {
            // Parse: the two choices, from here on as types (CLI11 has checked the names)
            SolveRequest request;
            request.config = {*parseMeshChoice(opt->mesh), *parseVisibilityChoice(opt->visibility)};
            request.hierarchy = opt->hierarchy;
            request.hierarchy.contactFootprints = opt->hierarchy.contactFootprints && opt->contactSplit;
            using Links = DmHierarchyOptions::FootprintLinks;
            request.hierarchy.footprintLinks = opt->footprintLinks == "none"        ? Links::kNone
                                               : opt->footprintLinks == "receivers" ? Links::kReceivers
                                               : opt->footprintLinks == "power" ? Links::kPower
                                                                                    : Links::kBoth;
            request.samplesPerAxis = opt->samples;
            request.luminance = opt->luminance;
            // Validate: the scene. The DM bounds contact footprints with its own contact events
            // (dm::traceContactEdges); the split would cost it 15x on desk_chair for nothing it lacks
            // (docs/decisions.md)
            const Scene input = loadInput(opt->scene, load);
            const Scene scene = solverScene(input, opt->contactSplit && request.config.mesh != MeshChoice::kDm,
                                            &request.inputPolygon);
            // QT/BP's backprojections from the input's DM, mapped to the split polygons (docs/decisions.md)
            if (opt->contactSplit) request.input = &input;
            request.solver = solverOptionsFor(scene, opt->solver);
            request.solver.seed = opt->seed;
            request.solver.sourceQuadrature = opt->quadrature;
            request.solver.directVertices = *parseDirectVertices(opt->directVertices);
            const std::string dir = prepareOutputDir(opt->out);

            // Call
            const SolveSummary s = solveToFolder(scene, request, dir);

            // Report
            std::fprintf(stderr,
                         "penumbra: %s %s: %d leaves, %zu links, %ld rays, %zu iterations (%s), T %.2f s; "
                         "outputs in %s/\n",
                         scene.name.c_str(), request.config.name().c_str(), s.leaves, s.links, s.rays, s.iterations,
                         s.converged ? "converged" : s.memoryLimited ? "stopped at the memory limit" : "not converged",
                         s.totalSeconds, dir.c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
