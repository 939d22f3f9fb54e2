// penumbra compare A B: the paper's L2 image error between two images (B the reference).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "radiosity/output.h"
#include "render/compare.h"
#include "render/image.h"

namespace penumbra::cli {

Command addCompareCommand(CLI::App& app, const LoadOptions& /*load: no scene*/) {
  struct Options {
    std::string a, b;
    double exposure = 0;
    std::string json;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("compare", "L2 image error between two images (EXR or PNG) of the same size");
  sub->add_option("image", opt->a, "The image to judge")->required();
  sub->add_option("reference", opt->b, "The reference image")->required();
  sub->add_option("--exposure", opt->exposure, "Exposure (stops) for tone-mapping EXR inputs")->capture_default_str();
  sub->add_option("--json", opt->json, "Also write the figures as JSON to this file ('-': stdout only JSON)");
  return {sub, [opt]() {
            const ImageFile a = readImage(opt->a);
            const ImageFile b = readImage(opt->b);
            if (a.image.width != b.image.width || a.image.height != b.image.height)
              throw InputError(opt->a, 0,
                               "size " + std::to_string(a.image.width) + "x" + std::to_string(a.image.height) +
                                   " differs from the reference's " + std::to_string(b.image.width) + "x" +
                                   std::to_string(b.image.height));
            const ImageError e = compareImages(a, b, opt->exposure);
            nlohmann::json j = {{"image", opt->a},          {"reference", opt->b},
                                {"width", e.width},         {"height", e.height},
                                {"l2_srgb8", e.l2Srgb8},    {"relative_l2_linear", e.relativeL2Linear},
                                {"max_srgb8", e.maxSrgb8},  {"exposure", opt->exposure}};
            if (opt->json == "-") {
              std::printf("%s\n", j.dump(2).c_str());
              return 0;
            }
            std::printf("L2 image error (RMS of 8-bit sRGB differences, 0-255): %.4f\n", e.l2Srgb8);
            std::printf("relative L2 error of linear values:                   %.6f\n", e.relativeL2Linear);
            std::printf("largest 8-bit difference:                             %d\n", e.maxSrgb8);
            if (!opt->json.empty()) writeTextFile(opt->json, j.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace penumbra::cli
