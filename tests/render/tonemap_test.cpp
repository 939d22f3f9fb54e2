#include "render/tonemap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace penumbra;

namespace {
/// The two branches of the sRGB curve meet at the threshold to within the standard's 4-digit constants.
constexpr double kSrgbContinuityTolerance = 1e-7;
/// Round trip of the analytic curves, far below one 8-bit step (1/255).
constexpr double kCurveRoundTripTolerance = 1e-12;
}  // namespace

TEST(ToneMap, KnownValues) {
  EXPECT_EQ(toneMapValue(0, 1), 0);
  EXPECT_EQ(toneMapValue(1, 1), 255);
  EXPECT_EQ(toneMapValue(-3, 1), 0);
  EXPECT_EQ(toneMapValue(7, 1), 255);
  EXPECT_EQ(toneMapValue(std::numeric_limits<double>::quiet_NaN(), 1), 0);
  EXPECT_EQ(toneMapValue(std::numeric_limits<double>::infinity(), 1), 255);
  // 0.5 linear → 0.735357 sRGB → 187.52 → 188; 0.18 (mid grey) → 0.461356 → 117.65 → 118
  EXPECT_EQ(toneMapValue(0.5, 1), 188);
  EXPECT_EQ(toneMapValue(0.18, 1), 118);
}

TEST(ToneMap, LinearSegmentBoundary) {
  // At 0.0031308 both branches give 0.0404499...; 255 × that = 10.31 → 10
  const double t = kSrgbLinearThreshold;
  EXPECT_NEAR(12.92 * t, 1.055 * std::pow(t, 1 / 2.4) - 0.055, kSrgbContinuityTolerance);
  EXPECT_DOUBLE_EQ(linearToSrgb(t), 12.92 * t);
  EXPECT_NEAR(linearToSrgb(std::nextafter(t, 1.0)), 12.92 * t, kSrgbContinuityTolerance);
  EXPECT_EQ(toneMapValue(t, 1), 10);
  // Below the threshold the curve is linear: 0.001 → 0.01292 → 3.29 → 3
  EXPECT_DOUBLE_EQ(linearToSrgb(0.001), 0.01292);
  EXPECT_EQ(toneMapValue(0.001, 1), 3);
}

TEST(ToneMap, ExposureDoubles) {
  // One stop doubles the radiance before encoding
  for (double v : {0.001, 0.01, 0.1, 0.3, 0.45}) {
    EXPECT_EQ(toneMapValue(v, std::exp2(1.0)), toneMapValue(2 * v, 1));
    EXPECT_EQ(toneMapValue(v, std::exp2(-2.0)), toneMapValue(v / 4, 1));
  }
  Image image(2, 1);
  image.at(0, 0) = Rgb(0.25, 0.5, 0.125);
  image.at(1, 0) = Rgb(1, 2, 4);
  std::vector<uint8_t> plusOne = toneMap(image, 1);
  image.pixels[0] *= 2;
  image.pixels[1] *= 2;
  EXPECT_EQ(plusOne, toneMap(image, 0));
}

TEST(ToneMap, LayoutIsInterleavedRowMajor) {
  Image image(2, 2);
  image.at(1, 0) = Rgb(1, 0, 0);
  image.at(0, 1) = Rgb(0, 0, 1);
  std::vector<uint8_t> bytes = toneMap(image, 0);
  ASSERT_EQ(bytes.size(), 12u);
  std::vector<uint8_t> expected = {0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 0};
  EXPECT_EQ(bytes, expected);
}

TEST(ToneMap, InverseRoundTripsEveryCode) {
  for (int q = 0; q < 256; ++q) {
    const double v = srgb8ToLinear(static_cast<uint8_t>(q));
    EXPECT_EQ(toneMapValue(v, 1), q) << "code " << q;
    EXPECT_NEAR(linearToSrgb(v), q / 255.0, kCurveRoundTripTolerance);
  }
  // With exposure: the inverse divides by 2^exposure
  std::vector<uint8_t> bytes = {0, 128, 255};
  Image back = inverseToneMap(1, 1, bytes, 2);
  EXPECT_EQ(back.at(0, 0).r, 0);
  EXPECT_DOUBLE_EQ(back.at(0, 0).g, srgb8ToLinear(128) / 4);
  EXPECT_DOUBLE_EQ(back.at(0, 0).b, 0.25);
  EXPECT_EQ(toneMap(back, 2), bytes);
}
