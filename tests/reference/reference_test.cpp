// The path-traced reference image: against `render --direct` in a world with no interreflection,
// independent of the thread count, and its noise estimates against the scatter of a second seed.
#include "reference/reference.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "render/compare.h"
#include "render/direct.h"
#include "render/renderer.h"

using namespace penumbra;

namespace {

constexpr double kSigmas = 3;

Scene loadShipped(const std::string& name, int width, int height) {
  Scene s = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
  s.cameras[0].width = width;
  s.cameras[0].height = height;
  return s;
}

/// Mean over a block of pixels (green channel) of an image.
double blockMean(const Image& img, int x0, int y0, int size) {
  double s = 0;
  for (int y = y0; y < y0 + size; ++y)
    for (int x = x0; x < x0 + size; ++x) s += img.at(x, y).g;
  return s / (size * size);
}

/// Standard error of a block mean from per-pixel standard errors (independent pixels).
double blockSigma(const Image& sigma, int x0, int y0, int size) {
  double s = 0;
  for (int y = y0; y < y0 + size; ++y)
    for (int x = x0; x < x0 + size; ++x) s += sigma.at(x, y).g * sigma.at(x, y).g;
  return std::sqrt(s) / (size * size);
}

/// The truth of `s`'s first camera at `batches` × `samplesPerBatch` spp with two seeds.
std::pair<ReferenceImage, ReferenceImage> twoSeeds(const Scene& s, int samplesPerBatch, int batches, uint64_t seedA,
                                                   uint64_t seedB) {
  const RayCaster caster(s);
  const PathTracer tracer(s, caster);
  ReferenceOptions ro;
  ro.samplesPerBatch = samplesPerBatch;
  ro.batches = batches;
  ro.exposure = s.exposure;
  ro.seed = seedA;
  ReferenceImage a = renderReference(tracer, s.cameras[0], ro);
  ro.seed = seedB;
  return {std::move(a), renderReference(tracer, s.cameras[0], ro)};
}

}  // namespace

// The occluder scene has no interreflection for the path tracer to find (the light and the floor face
// each other, the occluder faces up, all light reflected up escapes or meets the black lamp), so the full
// path-traced image must equal the direct renderer's, block by block, within 3 σ of the difference.
// The direct render's own noise is measured from two of its seeds.
TEST(Reference, EqualsTheDirectRendererWithoutInterreflection) {
  const Scene s = loadShipped("occluder", 64, 64);
  const RayCaster caster(s);
  const PathTracer tracer(s, caster);
  ReferenceOptions ro;
  ro.samplesPerBatch = 16;
  ro.batches = 8;
  ro.exposure = s.exposure;
  const ReferenceImage ref = renderReference(tracer, s.cameras[0], ro);
  RenderOptions render;
  render.samplesPerAxis = 4;
  render.seed = 1;
  const Image d1 = renderImage(s, caster, s.cameras[0], render, directRadiance(s, caster, 8, 1));
  render.seed = 2;
  const Image d2 = renderImage(s, caster, s.cameras[0], render, directRadiance(s, caster, 8, 2));
  const int block = 8;
  int checked = 0;
  for (int by = 0; by < 64; by += block)
    for (int bx = 0; bx < 64; bx += block) {
      const double direct = 0.5 * (blockMean(d1, bx, by, block) + blockMean(d2, bx, by, block));
      const double directSigma = 0.5 * std::abs(blockMean(d1, bx, by, block) - blockMean(d2, bx, by, block));
      const double refMean = blockMean(ref.mean, bx, by, block);
      const double sigma = std::hypot(blockSigma(ref.sigma, bx, by, block), directSigma);
      EXPECT_NEAR(refMean, direct, kSigmas * sigma + 1e-12) << "block " << bx << "," << by;
      if (direct > 0) {
        EXPECT_LT(sigma, 0.03 * direct) << "block " << bx << "," << by << " too noisy to mean anything";
        ++checked;
      }
    }
  EXPECT_GT(checked, 30);  // most of the view is lit floor
  // The whole image, where the noise is smallest
  double refAll = 0, directAll = 0, var = 0;
  for (size_t i = 0; i < ref.mean.pixels.size(); ++i) {
    refAll += ref.mean.pixels[i].g;
    directAll += 0.5 * (d1.pixels[i].g + d2.pixels[i].g);
    var += ref.sigma.pixels[i].g * ref.sigma.pixels[i].g;
  }
  EXPECT_NEAR(refAll, directAll, kSigmas * std::sqrt(var) * 1.5) << "(1.5: the direct render's own noise)";
}

// Same seed, same image on 1 and 2 threads (every pixel and batch has its own stream).
TEST(Reference, IndependentOfThreadCount) {
  const Scene s = loadShipped("cornell_box", 24, 24);
  const RayCaster caster(s);
  const PathTracer tracer(s, caster);
  ReferenceOptions ro;
  ro.samplesPerBatch = 4;
  ro.batches = 2;
  ReferenceImage a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = renderReference(tracer, s.cameras[0], ro);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = renderReference(tracer, s.cameras[0], ro);
  }
  for (size_t i = 0; i < a.mean.pixels.size(); ++i) {
    EXPECT_EQ(a.mean.pixels[i], b.mean.pixels[i]);
    EXPECT_EQ(a.sigma.pixels[i], b.sigma.pixels[i]);
  }
}

// The standard errors predict the scatter between two seeds: E(seed 1, seed 2) ≈ √2 σ_E and the
// relative L2 error ≈ √2 σ_rel. Low spp and a small image, so σ_E is a few 8-bit levels (where the
// rounding of the 8-bit values matters little); 15 % covers the scatter of these estimates over
// 48×48×3 values and the delta method's neglect of curvature.
TEST(Reference, NoiseEstimatesPredictASecondSeed) {
  const Scene s = loadShipped("cornell_box", 48, 48);
  const auto [a, b] = twoSeeds(s, 4, 8, 1, 2);
  const ImageError e = compareImages(a.mean, b.mean, s.exposure);
  const double predictedE = std::hypot(a.sigmaE, b.sigmaE);
  EXPECT_GT(a.sigmaE, 1.0);
  EXPECT_NEAR(e.l2Srgb8, predictedE, 0.15 * predictedE);
  EXPECT_NEAR(e.l2Srgb8, std::hypot(a.sigmaESplit, b.sigmaESplit), 0.15 * predictedE);
  // Relative L2 of the difference, against b: Σ(a−b)² / Σ b² ≈ (σ_a² + σ_b²) Σ b² / Σ b²
  const double predictedRel = std::hypot(a.sigmaRelative, b.sigmaRelative);
  EXPECT_NEAR(e.relativeL2Linear, predictedRel, 0.15 * predictedRel);
}

// The issue's check of the truth against itself (issue 12, "within its σ of a second run with another
// seed"): on cornell_box and desk_chair, two seeds differ by their stated per-pixel σ alone. 16 batches of
// 2 samples, so each σ is estimated from 15 degrees of freedom: the mean z² of a difference over two
// estimated variances is then about 1.07, not 1 (measured 1.056 and 1.065 at 32 spp in session 11);
// [0.9, 1.25] holds that and the scatter of a mean over ~10 000 values (±0.02) with room for the paths'
// heavier tails. Values beyond 3 σ: 0.27 % for Gaussian noise, up to ~0.6 % with estimated σ and those
// tails (measured 0.27 % and 0.33 %); asserted below 1 %. The image means per channel within 3.5 of their
// σ (|z| of the means measured ≤ 1.2): no bias between the seeds' streams.
TEST(Reference, TwoSeedsAgreeWithinTheirSigmaOnCornellBoxAndDeskChair) {
  for (const auto& [name, w, h] : {std::tuple{"cornell_box", 64, 64}, std::tuple{"desk_chair", 64, 48}}) {
    const Scene s = loadShipped(name, w, h);
    const auto [a, b] = twoSeeds(s, 2, 16, 1, 5);
    const NoiseAgreement agree = noiseAgreement(a.mean, a.sigma, b.mean, b.sigma);
    std::printf("  %s: mean z² %.4f, beyond 3 σ %.3f %% of %ld values, z of the means %.2f %.2f %.2f\n", name,
                agree.meanZ2, 100 * agree.fractionBeyond3, agree.values, agree.meanZ.r, agree.meanZ.g, agree.meanZ.b);
    EXPECT_GT(agree.values, 5000) << name;
    EXPECT_GT(agree.meanZ2, 0.9) << name;
    EXPECT_LT(agree.meanZ2, 1.25) << name;
    EXPECT_LT(agree.fractionBeyond3, 0.01) << name;
    for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(agree.meanZ[c]), 3.5) << name << " channel " << c;
  }
}
