// Photometric units and the false-colour pictures (issue 16 item 6).
#include "render/photometric.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "scene/scene.h"

namespace penumbra {
namespace {

TEST(Photometric, WhiteAt179LumensPerWatt) {
  // The convention stated once: grey radiometric values × 179 lm/W (the scene file's flux efficacy).
  EXPECT_DOUBLE_EQ(illuminanceLux(Rgb(1)), kDefaultLuminousEfficacy);
  EXPECT_NEAR(luminanceCdM2(Rgb(2)), 2 * 179.0, 1e-12);
  // Rec. 709 weights: pure green carries 71.52 % of the luminance.
  EXPECT_NEAR(illuminanceLux(Rgb(0, 1, 0)), 0.7152 * 179, 1e-12);
}

TEST(Photometric, LogScaleSpansThreeDecadesBelowThe90thPercentile) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  for (int i = 0; i < 50; ++i) v.push_back(1e9);  // 5 % light-source pixels do not set the scale
  const LogScale s = logScaleFor(v);
  EXPECT_DOUBLE_EQ(s.hi, 1000);
  EXPECT_DOUBLE_EQ(s.lo, 1);
  EXPECT_NEAR(s.position(10), 1.0 / 3, 1e-12);
  EXPECT_EQ(s.position(0), 0);
  EXPECT_EQ(s.position(1e9), 1);
}

TEST(Photometric, FalseColourPngHasThePictureAndALegend) {
  const std::string path = (std::filesystem::temp_directory_path() / "penumbra_false_colour_test.png").string();
  const int w = 40, h = 30;
  std::vector<double> values(w * h, 10.0);
  values[0] = 0;
  const LogScale s{1, 1000};
  writeFalseColourPng(path, w, h, values, s, "cd/m²");
  const ImageFile f = readImage(path);
  ASSERT_GT(f.image.width, w);  // the legend to the right
  ASSERT_GE(f.image.height, h);
  const Rgb c = falseColourRamp(s.position(10));
  const size_t at = 3 * (static_cast<size_t>(5) * f.image.width + 5);
  EXPECT_NEAR(f.rgb8[at], std::lround(255 * c.r), 1);
  EXPECT_NEAR(f.rgb8[at + 1], std::lround(255 * c.g), 1);
  EXPECT_NEAR(f.rgb8[at + 2], std::lround(255 * c.b), 1);
  const Rgb zero = falseColourRamp(0);
  EXPECT_NEAR(f.rgb8[0], std::lround(255 * zero.r), 1);
  EXPECT_NEAR(f.rgb8[2], std::lround(255 * zero.b), 1);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace penumbra
