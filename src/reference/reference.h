#pragma once
/// The path-traced reference image of a view (`penumbra reference`): the mean of independent batches,
/// the per-pixel standard error from their scatter, and the standard errors of the image metrics that a
/// comparison against this image inherits from its noise.
#include <cstdint>
#include <functional>
#include <optional>

#include "reference/path_tracer.h"
#include "render/image.h"
#include "scene/scene.h"

namespace penumbra {

struct ReferenceOptions {
  /// Samples per pixel and batch. Within a batch the pixel is stratified: a √n × √n jittered grid when n
  /// is a square, n uniform points otherwise (the box filter of `render`, whose N × N jittered samples
  /// estimate the same pixel integral).
  int samplesPerBatch = 16;
  /// Batches (independent estimates of every pixel; the standard error comes from their scatter).
  /// With targetError this is the minimum.
  int batches = 16;
  /// Stop once the estimated standard error of the 8-bit metric E (sigmaE below) is at most this, adding
  /// batches one at a time from `batches` on, up to maxBatches.
  std::optional<double> targetError;
  int maxBatches = 1024;
  uint64_t seed = 1;
  PathTracerOptions tracer;
  /// Exposure (stops) of the tone mapping the metric E is computed with (the scene's).
  double exposure = 0;
};

struct ReferenceImage {
  Image mean;    ///< radiance, W/m²/sr: the mean of the batches
  Image sigma;   ///< per pixel and channel, the standard error of `mean` (batch sd / √batches)
  int batches = 0;
  int samplesPerBatch = 0;
  long samplesPerPixel() const { return static_cast<long>(batches) * samplesPerBatch; }
  double seconds = 0;
  uint64_t rays = 0;
  /// Standard error that the reference's noise adds to the paper's metric E (8-bit sRGB RMS) of any
  /// image compared with it: σ_E² = (1/3P) Σ_pixels,channels (dq/dv)² σ², q(v) the tone curve of
  /// toneMapValue without the final rounding (0 where it clamps), σ the pixel's standard error (the delta
  /// method). So E² against this reference ≈ E_true² + σ_E².
  double sigmaE = 0;
  /// The same from the batches themselves: E between the means of the first and second half of the
  /// batches, halved (each half has twice the variance of the whole; with quantisation).
  double sigmaESplit = 0;
  /// Standard error the noise adds to the relative L2 error: sqrt(Σ σ² / Σ mean²).
  double sigmaRelative = 0;
};

/// d/dv of 255 × OETF(min(max(v × scale, 0), 1)) (tonemap.h without the final rounding): the slope of
/// the 8-bit tone curve at radiance v, 0 where it clamps.
double toneCurveSlope(double v, double scale);

/// σ_E of the delta method (see ReferenceImage::sigmaE) for an image and its per-pixel standard errors.
double metricSigmaE(const Image& mean, const Image& sigma, double exposure);

/// How two noisy estimates of the same image agree, given their per-pixel standard errors (either may be
/// all zero): z = (a − b) / sqrt(σ_a² + σ_b²) per pixel and channel where that is > 0.
struct NoiseAgreement {
  double meanZ2 = 0;          ///< mean of z²: 1 when the images differ by their noise alone
  double fractionBeyond3 = 0; ///< fraction with |z| > 3: 0.0027 for Gaussian noise
  long values = 0;            ///< pixel-channel values with a standard error
  Rgb meanZ;                  ///< per channel, z of the difference of the image means
};
NoiseAgreement noiseAgreement(const Image& a, const Image& sigmaA, const Image& b, const Image& sigmaB);

/// Renders the reference image of `camera` with `tracer`. Parallel over rows (oneTBB); every pixel and
/// batch has its own random stream Rng(mixSeed(seed, pixel, batch)), so the result does not depend on
/// the number of threads. `progress(batchesDone)`, if given, is called after every batch.
/// Preconditions: samplesPerBatch >= 1, 2 <= batches <= maxBatches.
/// Cost: width × height × samplesPerBatch × batches paths.
ReferenceImage renderReference(const PathTracer& tracer, const CameraDesc& camera, const ReferenceOptions& options,
                               const std::function<void(int)>& progress = {});

}  // namespace penumbra
