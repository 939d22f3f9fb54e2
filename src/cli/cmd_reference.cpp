// penumbra reference SCENE --out DIR: the path-traced ground truth of one view (mean, per-pixel standard
// error, and the standard errors of the image metrics), independent of the radiosity solver.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "pipeline/outputs.h"
#include "radiosity/output.h"
#include "raycast/ray_caster.h"
#include "reference/reference.h"
#include "render/image.h"
#include "scene/scene.h"

namespace penumbra::cli {

Command addReferenceCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    std::string out = "out/reference";
    long spp = 256;
    double targetError = 0;
    int batches = 16;
    int batchSpp = 16;
    long maxSpp = 16384;
    std::string camera;
    uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reference", "Path-traced ground truth of one view (unbiased Monte Carlo)");
  sub->fallthrough();  // --threads may follow the subcommand
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  CLI::Option* spp = sub->add_option("--spp", opt->spp, "Samples per pixel in all (rounded up to whole batches)")
                         ->check(CLI::Range(2L, 1L << 24))->capture_default_str();
  sub->add_option("--target-error", opt->targetError,
                  "Add batches of --batch-spp until the standard error of E (8-bit RMS) is at most this")
      ->check(positiveNumber())->excludes(spp);
  sub->add_option("--batches", opt->batches, "Independent batches (with --target-error: the minimum)")
      ->check(CLI::Range(2, 4096))->capture_default_str();
  sub->add_option("--batch-spp", opt->batchSpp, "Samples per pixel and batch with --target-error")
      ->check(CLI::Range(1, 1 << 16))->capture_default_str();
  sub->add_option("--max-spp", opt->maxSpp, "Upper limit of samples per pixel with --target-error")
      ->check(CLI::Range(2L, 1L << 24))->capture_default_str();
  sub->add_option("--camera", opt->camera, "Camera name (default: the scene's first)");
  sub->add_option("--seed", opt->seed, "Random seed")->capture_default_str();
  return {sub, [opt, &load]() {
            Scene scene = loadInput(opt->scene, load);
            // The camera
            int cameraIndex = 0;
            if (!opt->camera.empty()) {
              cameraIndex = -1;
              for (int k = 0; k < static_cast<int>(scene.cameras.size()); ++k)
                if (scene.cameras[k].name == opt->camera) cameraIndex = k;
              if (cameraIndex < 0) throw InputError(opt->scene, 0, "no camera named '" + opt->camera + "'");
            }
            const CameraDesc& camera = scene.cameras[cameraIndex];
            // Batches
            ReferenceOptions ro;
            ro.seed = opt->seed;
            ro.exposure = scene.exposure;
            if (opt->targetError > 0) {
              ro.targetError = opt->targetError;
              ro.samplesPerBatch = opt->batchSpp;
              ro.batches = opt->batches;
              ro.maxBatches = std::max<long>(ro.batches, opt->maxSpp / opt->batchSpp);
            } else {
              ro.batches = opt->batches;
              ro.samplesPerBatch = static_cast<int>((opt->spp + opt->batches - 1) / opt->batches);
              ro.maxBatches = ro.batches;
            }
            const std::string dir = prepareOutputDir(opt->out);
            RayCaster caster(scene);
            const PathTracer tracer(scene, caster);
            ReferenceImage ref;
            {
              Progress progress("reference", ro.targetError ? ro.maxBatches : ro.batches);
              ref = renderReference(tracer, camera, ro, [&](int done) { progress.update(done); });
            }
            writeExr(dir + "/image.exr", ref.mean);
            writePng(dir + "/image.png", ref.mean, scene.exposure);
            writeExr(dir + "/sigma.exr", ref.sigma);
            // Figures
            Rgb meanRadiance;
            for (const Rgb& p : ref.mean.pixels) meanRadiance += p;
            meanRadiance = meanRadiance / static_cast<double>(ref.mean.pixels.size());
            nlohmann::json j = {
                {"scene", scene.name},
                {"camera", camera.name},
                {"width", camera.width},
                {"height", camera.height},
                {"exposure", scene.exposure},
                {"seed", opt->seed},
                {"spp", ref.samplesPerPixel()},
                {"batches", ref.batches},
                {"samples_per_batch", ref.samplesPerBatch},
                {"seconds", ref.seconds},
                {"rays", ref.rays},
                {"sigma_E", ref.sigmaE},
                {"sigma_E_split", ref.sigmaESplit},
                {"sigma_relative_l2", ref.sigmaRelative},
                {"mean_radiance", {meanRadiance.r, meanRadiance.g, meanRadiance.b}},
                {"estimator",
                 "path tracing, cosine-weighted bounces, next-event estimation (one area sample per light and "
                 "vertex), Russian roulette from bounce 3, no bounce limit"}};
            if (ro.targetError) {
              j["target_error"] = *ro.targetError;
              j["target_reached"] = ref.sigmaE <= *ro.targetError;
            }
            writeFileAtomically(dir + "/reference.json", j.dump(2) + "\n");
            std::fprintf(stderr,
                         "penumbra: reference of %s (%s): %ld spp in %d batches, %.1f s; sigma_E %.3f (split %.3f), "
                         "sigma_rel %.5f; into %s/\n",
                         scene.name.c_str(), camera.name.c_str(), ref.samplesPerPixel(), ref.batches, ref.seconds,
                         ref.sigmaE, ref.sigmaESplit, ref.sigmaRelative, dir.c_str());
            if (ro.targetError && ref.sigmaE > *ro.targetError)
              std::fprintf(stderr, "penumbra: warning: target error %.3f not reached at --max-spp %ld\n",
                           *ro.targetError, opt->maxSpp);
            return 0;
          }};
}

}  // namespace penumbra::cli
