// penumbra compare A B: the paper's L2 image error between two images (B the reference).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "radiosity/output.h"
#include "reference/reference.h"
#include "render/compare.h"
#include "render/image.h"

namespace penumbra::cli {

Command addCompareCommand(CLI::App& app, const LoadOptions& /*load: no scene*/) {
  struct Options {
    std::string a, b;
    double exposure = 0;
    std::string json;
    std::string sigma, referenceSigma;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("compare", "L2 image error between two images (EXR or PNG) of the same size");
  sub->add_option("image", opt->a, "The image to judge")->required();
  sub->add_option("reference", opt->b, "The reference image")->required();
  sub->add_option("--exposure", opt->exposure, "Exposure (stops) for tone-mapping EXR inputs")->capture_default_str();
  sub->add_option("--sigma", opt->sigma, "Per-pixel standard error of the image (EXR, e.g. a reference's sigma.exr)");
  sub->add_option("--reference-sigma", opt->referenceSigma, "Per-pixel standard error of the reference (EXR)");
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
            // With standard errors: do the two differ by their noise alone?
            std::optional<NoiseAgreement> agree;
            if (!opt->sigma.empty() || !opt->referenceSigma.empty()) {
              const auto sigmaOf = [&](const std::string& path) {
                if (path.empty()) return Image(a.image.width, a.image.height);
                const ImageFile f = readImage(path);
                if (!f.isExr || f.image.width != a.image.width || f.image.height != a.image.height)
                  throw InputError(path, 0, "not an EXR of the images' size");
                return f.image;
              };
              agree = noiseAgreement(a.image, sigmaOf(opt->sigma), b.image, sigmaOf(opt->referenceSigma));
              j["noise"] = {{"mean_z2", agree->meanZ2}, {"fraction_beyond_3_sigma", agree->fractionBeyond3},
                            {"values", agree->values},
                            {"mean_z", {agree->meanZ.r, agree->meanZ.g, agree->meanZ.b}}};
            }
            if (opt->json == "-") {
              std::printf("%s\n", j.dump(2).c_str());
              return 0;
            }
            std::printf("L2 image error (RMS of 8-bit sRGB differences, 0-255): %.4f\n", e.l2Srgb8);
            std::printf("relative L2 error of linear values:                   %.6f\n", e.relativeL2Linear);
            std::printf("largest 8-bit difference:                             %d\n", e.maxSrgb8);
            if (agree) {
              std::printf("mean z² of the difference (1: noise alone):           %.4f\n", agree->meanZ2);
              std::printf("fraction beyond 3 sigma (0.0027 for Gaussian noise):  %.5f\n", agree->fractionBeyond3);
              std::printf("z of the difference of the means (r, g, b):           %+.2f %+.2f %+.2f\n", agree->meanZ.r,
                          agree->meanZ.g, agree->meanZ.b);
            }
            if (!opt->json.empty()) writeFileAtomically(opt->json, j.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace penumbra::cli
