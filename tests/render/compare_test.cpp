// The paper's L2 image error on images with a known difference.
#include <gtest/gtest.h>

#include <cmath>

#include "render/compare.h"
#include "render/tonemap.h"

using namespace penumbra;

namespace {

ImageFile pngLike(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  ImageFile f;
  f.isExr = false;
  f.image = Image(w, h);
  for (int i = 0; i < w * h; ++i) {
    f.rgb8.insert(f.rgb8.end(), {r, g, b});
    f.image.pixels[i] = Rgb(srgb8ToLinear(r), srgb8ToLinear(g), srgb8ToLinear(b));
  }
  return f;
}

TEST(Compare, KnownDifferenceOfEightBitValues) {
  // A difference of 12 in one channel of every pixel: RMS over pixels and channels = 12 / sqrt(3).
  const ImageFile a = pngLike(8, 4, 100, 50, 20), b = pngLike(8, 4, 112, 50, 20);
  const ImageError e = compareImages(a, b, 0.0);
  EXPECT_NEAR(e.l2Srgb8, 12 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(e.maxSrgb8, 12);
  EXPECT_EQ(compareImages(a, a, 0.0).l2Srgb8, 0.0);
}

TEST(Compare, HalfThePixelsDiffer) {
  ImageFile a = pngLike(10, 10, 80, 80, 80), b = pngLike(10, 10, 80, 80, 80);
  for (int i = 0; i < 50; ++i)
    for (int c = 0; c < 3; ++c) b.rgb8[3 * i + c] = 90;  // 10 in every channel of half the pixels
  EXPECT_NEAR(compareImages(a, b, 0.0).l2Srgb8, std::sqrt(100.0 / 2), 1e-12);
}

TEST(Compare, RadianceImagesAreToneMappedWithTheExposure) {
  // Radiance 0.25 vs 0.5 at exposure +1 becomes 0.5 vs 1.0 before sRGB: 188 vs 255.
  Image a(4, 4), b(4, 4);
  for (auto& p : a.pixels) p = Rgb(0.25);
  for (auto& p : b.pixels) p = Rgb(0.5);
  const ImageError e = compareImages(a, b, 1.0);
  EXPECT_NEAR(e.l2Srgb8, 255 - 188, 1e-12);
  EXPECT_NEAR(e.relativeL2Linear, 0.5, 1e-12);  // |0.25 - 0.5| / 0.5
}

}  // namespace
