#include "reference/reference.h"

#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"
#include "core/timer.h"
#include "render/camera.h"
#include "render/compare.h"
#include "render/tonemap.h"

namespace penumbra {

namespace {

/// Per pixel and channel running sums over batch means.
struct Accumulator {
  std::vector<Rgb> sum, sumSquares, sumEven, sumOdd;
  explicit Accumulator(size_t n) : sum(n), sumSquares(n), sumEven(n), sumOdd(n) {}
};

}  // namespace

double toneCurveSlope(double v, double scale) {
  const double x = v * scale;
  if (!(x > 0) || !(x < 1)) return 0;
  const double oetfSlope = x <= kSrgbLinearThreshold ? 12.92 : (1.055 / 2.4) * std::pow(x, 1 / 2.4 - 1);
  return 255 * scale * oetfSlope;
}

double metricSigmaE(const Image& mean, const Image& sigma, double exposure) {
  PENUMBRA_CHECK(mean.pixels.size() == sigma.pixels.size(), "mean and sigma of different sizes");
  const double scale = std::exp2(exposure);
  double s = 0;
  for (size_t i = 0; i < mean.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = toneCurveSlope(mean.pixels[i][c], scale) * sigma.pixels[i][c];
      s += d * d;
    }
  return mean.pixels.empty() ? 0 : std::sqrt(s / (3.0 * static_cast<double>(mean.pixels.size())));
}

NoiseAgreement noiseAgreement(const Image& a, const Image& sigmaA, const Image& b, const Image& sigmaB) {
  PENUMBRA_CHECK(a.pixels.size() == b.pixels.size() && a.pixels.size() == sigmaA.pixels.size() &&
                     a.pixels.size() == sigmaB.pixels.size(),
                 "images of different sizes");
  NoiseAgreement out;
  double z2 = 0;
  long beyond = 0;
  Rgb diff, var;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = a.pixels[i][c] - b.pixels[i][c];
      const double v = sigmaA.pixels[i][c] * sigmaA.pixels[i][c] + sigmaB.pixels[i][c] * sigmaB.pixels[i][c];
      diff[c] += d;
      var[c] += v;
      if (!(v > 0)) continue;
      z2 += d * d / v;
      beyond += d * d > 9 * v;
      ++out.values;
    }
  if (out.values > 0) {
    out.meanZ2 = z2 / static_cast<double>(out.values);
    out.fractionBeyond3 = static_cast<double>(beyond) / static_cast<double>(out.values);
  }
  for (int c = 0; c < 3; ++c) out.meanZ[c] = var[c] > 0 ? diff[c] / std::sqrt(var[c]) : 0;
  return out;
}

ReferenceImage renderReference(const PathTracer& tracer, const CameraDesc& cameraDesc, const ReferenceOptions& options,
                               const std::function<void(int)>& progress) {
  PENUMBRA_CHECK(options.samplesPerBatch >= 1, "samplesPerBatch must be at least 1");
  PENUMBRA_CHECK(options.batches >= 2, "at least 2 batches are needed for a standard error");
  PENUMBRA_CHECK(options.maxBatches >= options.batches, "maxBatches < batches");
  const Timer timer;
  const uint64_t raysBefore = tracer.caster().raysCast();
  const Camera camera(cameraDesc);
  const int width = camera.width(), height = camera.height();
  const size_t pixelCount = static_cast<size_t>(width) * static_cast<size_t>(height);
  const int n = options.samplesPerBatch;
  const int grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  const bool stratified = grid * grid == n;
  Accumulator acc(pixelCount);

  ReferenceImage out;
  out.samplesPerBatch = n;
  out.mean = Image(width, height);
  out.sigma = Image(width, height);
  // Mean, standard error and the metric's standard errors from the sums of `batches` batches
  const auto summarise = [&](int batches) {
    const double inv = 1.0 / batches;
    double sigma2 = 0, mean2 = 0;
    Image even(width, height), odd(width, height);
    const int evenCount = (batches + 1) / 2, oddCount = batches / 2;
    for (size_t i = 0; i < pixelCount; ++i)
      for (int c = 0; c < 3; ++c) {
        const double m = acc.sum[i][c] * inv;
        const double var = std::max(0.0, (acc.sumSquares[i][c] * inv - m * m) * batches / (batches - 1.0));
        out.mean.pixels[i][c] = m;
        out.sigma.pixels[i][c] = std::sqrt(var * inv);
        sigma2 += var * inv;
        mean2 += m * m;
        even.pixels[i][c] = acc.sumEven[i][c] / evenCount;
        odd.pixels[i][c] = acc.sumOdd[i][c] / oddCount;
      }
    out.batches = batches;
    out.sigmaE = metricSigmaE(out.mean, out.sigma, options.exposure);
    // Halves of equal size only: with an odd count the even half holds one batch more (slightly off)
    out.sigmaESplit = 0.5 * compareImages(even, odd, options.exposure).l2Srgb8;
    out.sigmaRelative = mean2 > 0 ? std::sqrt(sigma2 / mean2) : 0;
    out.seconds = timer.seconds();
    out.rays = tracer.caster().raysCast() - raysBefore;
  };

  for (int batch = 0; batch < options.maxBatches; ++batch) {
    // One batch: every pixel's mean of n path samples, from its own stream
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y != rows.end(); ++y)
        for (int x = 0; x < width; ++x) {
          const size_t pixel = static_cast<size_t>(y) * static_cast<size_t>(width) + x;
          Rng rng(mixSeed(options.seed, pixel, static_cast<uint64_t>(batch)));
          Rgb s;
          for (int k = 0; k < n; ++k) {
            // Stratum (k mod grid, k / grid) of the pixel, jittered; or a uniform point
            const double sx = stratified ? ((k % grid) + rng.uniform()) / grid : rng.uniform();
            const double sy = stratified ? ((k / grid) + rng.uniform()) / grid : rng.uniform();
            const Vec3 dir = camera.direction(x + sx, y + sy);
            s += tracer.incidentRadiance(camera.position(), dir, -1, rng);
          }
          const Rgb m = s * (1.0 / n);
          acc.sum[pixel] += m;
          acc.sumSquares[pixel] += m * m;
          (batch % 2 == 0 ? acc.sumEven : acc.sumOdd)[pixel] += m;
        }
    });
    const int done = batch + 1;
    if (progress) progress(done);
    if (done < options.batches) continue;
    // Enough batches: stop at the fixed count, or once the target standard error is reached
    summarise(done);
    if (!options.targetError || out.sigmaE <= *options.targetError) break;
  }
  return out;
}

}  // namespace penumbra
