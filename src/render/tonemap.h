#pragma once
/// Tone mapping from linear radiance to 8-bit sRGB, and its inverse for reading PNGs back.
///
/// Forward, per channel c (W/m²/sr):
///   1. exposure: v = c × 2^exposure            (exposure in photographic stops)
///   2. clamp:    v = min(max(v, 0), 1)          (NaN maps to 0)
///   3. sRGB OETF (IEC 61966-2-1:1999, §5.2):   s = 12.92 v                      if v <= 0.0031308
///                                               s = 1.055 v^(1/2.4) − 0.055      otherwise
///   4. quantise: q = floor(255 s + 0.5)         (round half up, q in 0..255)
/// So 0 → 0, 1 → 255, and the value 2^−exposure maps to 255 (white).
///
/// Inverse (srgb8ToLinear): s = q / 255, then the sRGB EOTF
///   v = s / 12.92 if s <= 0.04045, else ((s + 0.055) / 1.055)^2.4,
/// which round-trips: quantise(oetf(srgb8ToLinear(q))) == q for every q in 0..255.
#include <cstdint>
#include <span>
#include <vector>

#include "render/image.h"

namespace penumbra {

/// Linear value where the sRGB OETF switches from the linear segment to the power curve.
inline constexpr double kSrgbLinearThreshold = 0.0031308;
/// Encoded value where the sRGB EOTF switches (12.92 × kSrgbLinearThreshold, rounded as in the standard).
inline constexpr double kSrgbEncodedThreshold = 0.04045;

/// sRGB OETF of a linear value in [0, 1] (step 3 above); returns the encoded value in [0, 1].
double linearToSrgb(double v);

/// sRGB EOTF of an encoded value in [0, 1]; returns the linear value in [0, 1].
double srgbToLinear(double s);

/// Steps 1–4 for one channel value: radiance × scale, clamped, encoded, quantised. `scale` = 2^exposure.
uint8_t toneMapValue(double radiance, double scale);

/// Linear value of an 8-bit sRGB code (q / 255 through srgbToLinear).
double srgb8ToLinear(uint8_t q);

/// Tone maps a radiance image to 8-bit sRGB: returns 3 × width × height bytes (r, g, b interleaved,
/// row-major, top row first), ready for writePng. Exposure in stops.
std::vector<uint8_t> toneMap(const Image& radiance, double exposure);

/// Inverse of toneMap up to quantisation and clamping: decodes 8-bit sRGB (3 × width × height bytes) to
/// linear and divides by 2^exposure, giving radiance for codes strictly between 0 and 255.
Image inverseToneMap(int width, int height, std::span<const uint8_t> rgb8, double exposure = 0);

}  // namespace penumbra
