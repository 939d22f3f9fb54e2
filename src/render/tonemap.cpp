#include "render/tonemap.h"

#include <cmath>

#include "core/error.h"

namespace penumbra {

double linearToSrgb(double v) {
  if (v <= kSrgbLinearThreshold) return 12.92 * v;
  return 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double srgbToLinear(double s) {
  if (s <= kSrgbEncodedThreshold) return s / 12.92;
  return std::pow((s + 0.055) / 1.055, 2.4);
}

uint8_t toneMapValue(double radiance, double scale) {
  // Expose and clamp; NaN fails both comparisons and becomes black
  double v = radiance * scale;
  if (!(v > 0)) v = 0;
  if (v > 1) v = 1;
  // Encode and round half up to 8 bits
  double q = std::floor(255.0 * linearToSrgb(v) + 0.5);
  return static_cast<uint8_t>(std::fmin(std::fmax(q, 0.0), 255.0));
}

double srgb8ToLinear(uint8_t q) { return srgbToLinear(static_cast<double>(q) / 255.0); }

std::vector<uint8_t> toneMap(const Image& radiance, double exposure) {
  PENUMBRA_CHECK(radiance.pixels.size() ==
                     static_cast<size_t>(radiance.width) * static_cast<size_t>(radiance.height),
                 "image size does not match its pixel count");
  const double scale = std::exp2(exposure);
  std::vector<uint8_t> out(radiance.pixels.size() * 3);
  for (size_t i = 0; i < radiance.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = toneMapValue(radiance.pixels[i][c], scale);
  return out;
}

Image inverseToneMap(int width, int height, std::span<const uint8_t> rgb8, double exposure) {
  Image image(width, height);
  PENUMBRA_CHECK(rgb8.size() == 3 * image.pixels.size(), "byte count is not 3 × width × height");
  // One table for the 256 codes, scaled back by the exposure
  const double unscale = std::exp2(-exposure);
  double table[256];
  for (int q = 0; q < 256; ++q) table[q] = srgb8ToLinear(static_cast<uint8_t>(q)) * unscale;
  for (size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = Rgb(table[rgb8[3 * i]], table[rgb8[3 * i + 1]], table[rgb8[3 * i + 2]]);
  return image;
}

}  // namespace penumbra
