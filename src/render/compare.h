#pragma once
/// Image error metrics of the investigation (the paper's §5: an L2 error on the pixel RGB values).
#include "render/image.h"

namespace penumbra {

struct ImageError {
  /// RMS over pixels and channels of the difference of the tone-mapped 8-bit sRGB values (0–255): the
  /// paper's L2 image error.
  double l2Srgb8 = 0;
  /// sqrt(Σ (a − b)² / Σ b²) over pixels and channels of linear values, b the reference (second) image.
  double relativeL2Linear = 0;
  /// Largest absolute difference of 8-bit values.
  int maxSrgb8 = 0;
  int width = 0, height = 0;
};

/// Compares a with the reference b (same size: contract). 8-bit values: raw bytes for PNGs, toneMap with
/// `exposure` for EXRs; linear values: the EXR's radiance, or the PNG's decoded values (then the linear
/// error is of display-referred values).
ImageError compareImages(const ImageFile& a, const ImageFile& b, double exposure);

/// The same for two radiance images, both tone-mapped with `exposure`.
ImageError compareImages(const Image& a, const Image& b, double exposure);

}  // namespace penumbra
