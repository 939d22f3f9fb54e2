// penumbra render SCENE --direct --out DIR: direct illumination from the light sources by ray casting,
// so the pipeline can be seen without the radiosity solver.
#include <cstdio>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "core/timer.h"
#include "pipeline/outputs.h"
#include "raycast/ray_caster.h"
#include "render/direct.h"
#include "render/image.h"
#include "render/photometric.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace penumbra::cli {

Command addRenderCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    std::string out = "out/render";
    bool direct = false;
    int samples = 3;
    bool luminance = false;
    int shadowSamples = 4;
    uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("render", "Render images of a scene lit directly by its light sources");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_flag("--direct", opt->direct, "Direct illumination from the light sources by shadow rays")->required();
  sub->add_flag("--luminance", opt->luminance,
                "Also write luminance.png: the image as luminance (cd/m², 179 lm/W) in false colour with a legend");
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  sub->add_option("--samples", opt->samples, "Pixel samples per axis (N×N per pixel)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--shadow-samples", opt->shadowSamples, "Shadow rays per axis per light and pixel sample")
      ->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--seed", opt->seed, "Random seed")->capture_default_str();
  return {sub, [opt, &load]() {
            Scene scene = loadInput(opt->scene, load);
            const std::string dir = prepareOutputDir(opt->out);
            Timer t;
            RayCaster caster(scene);
            RenderOptions ro;
            ro.samplesPerAxis = opt->samples;
            ro.seed = opt->seed;
            const RadianceFunction radiance = directRadiance(scene, caster, opt->shadowSamples, opt->seed);
            for (int k = 0; k < static_cast<int>(scene.cameras.size()); ++k) {
              const CameraDesc& cam = scene.cameras[k];
              Image img = renderImage(scene, caster, cam, ro, radiance);
              writeExr(dir + "/" + cameraFile("image", k, cam.name, ".exr"), img);
              writePng(dir + "/" + cameraFile("image", k, cam.name, ".png"), img, scene.exposure);
              if (opt->luminance) writeLuminancePng(dir + "/" + cameraFile("luminance", k, cam.name, ".png"), img);
            }
            std::fprintf(stderr, "penumbra: rendered %zu view(s) of %s in %.2f s into %s/\n", scene.cameras.size(),
                         scene.name.c_str(), t.seconds(), dir.c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
