// penumbra dm SCENE --out DIR [--check K]: the complete discontinuity mesh of every receiver with its
// backprojections: statistics, SVG drawings, the mesh over the camera image, and the completeness check.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "core/atomic_file.h"
#include "core/memory.h"
#include "core/timer.h"
#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "pipeline/dm_outputs.h"
#include "pipeline/outputs.h"
#include "pipeline/solve.h"
#include "radiosity/output.h"
#include "raycast/ray_caster.h"
#include "render/direct.h"
#include "render/dm_svg.h"
#include "render/dm_view.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra::cli {

Command addDmCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    std::string out;
    int check = 0;
    uint64_t seed = 1;
    bool svg = true;
    bool contactSplit = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("dm", "The complete discontinuity mesh with backprojections, and its check");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_option("--out", opt->out, "Write dm_stats.json, an SVG per receiver and dm.png here");
  sub->add_option("--check", opt->check,
                  "Completeness check: K random points per face, the oracle's structure must equal the face's")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--seed", opt->seed, "Random seed of the check")->capture_default_str();
  sub->add_option("--contact-split", opt->contactSplit,
                  "Mesh the scene with its receivers split along hidden contact footprints, as `study` does for its "
                  "exact direct image (default: the input)")
      ->capture_default_str();
  return {sub, [opt, &load]() {
            Scene scene = solverScene(loadInput(opt->scene, load), opt->contactSplit);
            const std::string dir = opt->out.empty() ? "" : prepareOutputDir(opt->out);
            RayCaster caster(scene);
            ExactVisibility oracle(scene, caster);
            Timer t;
            DiscontinuityMesh dm(scene, oracle);
            const double buildSeconds = t.seconds();
            std::fprintf(stderr, "penumbra: %s: discontinuity mesh of %zu lights, %zu faces in %.2f s\n", scene.name.c_str(),
                         dm.lights().size(), dm.faceCount(), buildSeconds);
            if (!dir.empty()) {
              nlohmann::json stats = dmStatsJson(dm);
              stats["scene"] = scene.name;
              stats["peak_memory_mb"] = peakMemoryMiB();
              writeFileAtomically(dir + "/dm_stats.json", stats.dump(2) + "\n");
              // One SVG per receiver (and light), named after the receiver polygon.
              for (size_t l = 0; l < dm.lights().size(); ++l)
                for (size_t r = 0; r < dm.lights()[l].receivers.size(); ++r) {
                  const int poly = dm.lights()[l].receivers[r].polygon;
                  std::string name = "receiver_" + std::to_string(poly);
                  if (dm.lights().size() > 1) name += "_light_" + std::to_string(dm.lights()[l].light);
                  writeDmSvg(dir + "/" + name + ".svg", dm, static_cast<int>(l), static_cast<int>(r));
                }
              // dm.png: the mesh over the directly lit camera image (the paper's Fig. 1(a)).
              RenderOptions ro;
              ro.samplesPerAxis = 2;
              const CameraDesc& cam = scene.cameras.front();
              const Image img = renderImage(scene, caster, cam, ro, directRadiance(scene, caster, 3, 1));
              writeDmOverlay(dir + "/dm.png", scene, caster, cam, img, scene.exposure, dm);
            }
            if (opt->check <= 0) return 0;
            DmCheckOptions co;
            co.samplesPerFace = opt->check;
            co.seed = opt->seed;
            const DmCheckResult r = checkDiscontinuityMesh(dm, co);
            std::printf("completeness check (%d points per face): %llu faces, %llu points\n", opt->check,
                        static_cast<unsigned long long>(r.faces), static_cast<unsigned long long>(r.points));
            std::printf("  mismatching points %llu in %llu faces (%.3g%% of the area)\n",
                        static_cast<unsigned long long>(r.mismatchedPoints), static_cast<unsigned long long>(r.mismatchedFaces),
                        100 * r.mismatchedAreaFraction());
            std::printf("  of which form factor wrong %llu, label only %llu (largest |dF| / F_unoccluded %.3g); "
                        "within the resolution of a DM edge %llu\n",
                        static_cast<unsigned long long>(r.formFactorWrongPoints),
                        static_cast<unsigned long long>(r.labelOnlyPoints), r.maxMismatchFormFactorDiff,
                        static_cast<unsigned long long>(r.withinResolutionPoints));
            std::printf("  excused (within the EEE chord tolerance) %llu, horizon-equivalent %llu, collinear-equivalent %llu, "
                        "edge-on %llu, slivers %llu\n",
                        static_cast<unsigned long long>(r.excusedPoints),
                        static_cast<unsigned long long>(r.horizonEquivalentPoints),
                        static_cast<unsigned long long>(r.collinearEquivalentPoints),
                        static_cast<unsigned long long>(r.edgeOnPoints),
                        static_cast<unsigned long long>(r.sliverFaces));
            std::printf("  largest relative form-factor difference backprojection/oracle %.3g\n",
                        r.maxRelativeFormFactorDiff);
            std::printf("  structural regions %llu (faces sharing an edge and a structure merged): over-splitting %.3g\n",
                        static_cast<unsigned long long>(r.structuralRegions), r.overSplitting());
            std::printf("  edges between faces of the same structure:");
            for (int type = 0; type < kDmEventTypes; ++type)
              std::printf(" %s %llu", toString(static_cast<DmEventType>(type)),
                          static_cast<unsigned long long>(r.superfluousEdges[type]));
            std::printf("\n");
            for (const DmCheckMismatch& m : r.mismatches)
              std::printf("  mismatch (%s): receiver %d face %d at (%.17g, %.17g, %.17g), %.3g diagonals from a DM "
                          "edge: F face %.6g, oracle %.6g (unoccluded %.6g); face %s, oracle %s\n",
                          m.formFactorWrong ? "form factor" : "label only", m.receiver, m.face, m.point.x, m.point.y,
                          m.point.z, m.edgeDistance, m.formFactorFace, m.formFactorOracle, m.unoccluded, m.expected.c_str(),
                          m.found.c_str());
            if (!dir.empty()) writeFileAtomically(dir + "/dm_check.json", dmCheckJson(r).dump(2) + "\n");
            std::printf("%s\n", r.passed() ? "PASSED: every sampled point has its face's structure" : "FAILED");
            return r.passed() ? 0 : 1;
          }};
}

}  // namespace penumbra::cli
