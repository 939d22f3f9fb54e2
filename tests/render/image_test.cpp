#include "render/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "render/tonemap.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

/// A fresh empty directory under the build tree for one test.
fs::path scratchDir(const std::string& name) {
  fs::path dir = fs::path(PENUMBRA_BINARY_DIR) / "test_scratch" / "render" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Number of entries in a directory (temporaries included).
int entryCount(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

/// A 7 × 5 image of values exactly representable as float, of widely different magnitudes.
Image floatImage() {
  Image image(7, 5);
  Rng rng(42);
  for (Rgb& p : image.pixels)
    for (int c = 0; c < 3; ++c)
      p[c] = static_cast<float>(std::ldexp(rng.uniform(), static_cast<int>(rng.nextU32() % 40) - 20));
  image.at(0, 0) = Rgb(0, 1, 1e6);
  return image;
}

}  // namespace

TEST(ImageFile, ExrRoundTripIsExactInFloat) {
  fs::path dir = scratchDir("exr_round_trip");
  Image image = floatImage();
  writeExr((dir / "a.exr").string(), image);
  ImageFile back = readImage((dir / "a.exr").string());
  EXPECT_TRUE(back.isExr);
  EXPECT_TRUE(back.rgb8.empty());
  ASSERT_EQ(back.image.width, 7);
  ASSERT_EQ(back.image.height, 5);
  EXPECT_EQ(back.image.pixels, image.pixels);
  EXPECT_EQ(entryCount(dir), 1);  // no temporary left behind
}

TEST(ImageFile, ExrRoundsDoublesToFloat) {
  fs::path dir = scratchDir("exr_rounding");
  Image image(1, 1);
  image.at(0, 0) = Rgb(0.1, 1.0 / 3.0, 2e-30);
  writeExr((dir / "a.exr").string(), image);
  Rgb back = readImage((dir / "a.exr").string()).image.at(0, 0);
  EXPECT_EQ(back.r, static_cast<double>(0.1f));
  EXPECT_EQ(back.g, static_cast<double>(1.0f / 3.0f));
  EXPECT_EQ(back.b, static_cast<double>(2e-30f));
}

TEST(ImageFile, PngRoundTripIsExactIn8Bits) {
  fs::path dir = scratchDir("png_round_trip");
  const int w = 16, h = 16;
  std::vector<uint8_t> bytes(3 * w * h);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>((i * 37 + i / 3) % 256);
  writePng((dir / "a.png").string(), w, h, bytes);
  ImageFile back = readImage((dir / "a.png").string());
  EXPECT_FALSE(back.isExr);
  EXPECT_EQ(back.image.width, w);
  EXPECT_EQ(back.image.height, h);
  EXPECT_EQ(back.rgb8, bytes);
  // The linear image decodes the codes, and tone-maps back to them
  EXPECT_DOUBLE_EQ(back.image.at(1, 0).g, srgb8ToLinear(bytes[4]));
  EXPECT_EQ(toneMap(back.image, 0), bytes);
  EXPECT_EQ(entryCount(dir), 1);
}

TEST(ImageFile, PngOfRadianceIsToneMapped) {
  fs::path dir = scratchDir("png_radiance");
  Image image = floatImage();
  writePng((dir / "a.png").string(), image, -1.5);
  EXPECT_EQ(readImage((dir / "a.png").string()).rgb8, toneMap(image, -1.5));
}

TEST(ImageFile, OverwriteReplacesTheFile) {
  fs::path dir = scratchDir("overwrite");
  Image image = floatImage();
  writeExr((dir / "a.exr").string(), image);
  image.at(3, 3) = Rgb(5, 6, 7);
  writeExr((dir / "a.exr").string(), image);
  EXPECT_EQ(readImage((dir / "a.exr").string()).image.at(3, 3), Rgb(5, 6, 7));
  EXPECT_EQ(entryCount(dir), 1);
}

TEST(ImageFile, UnwritablePathThrowsAndLeavesNoFile) {
  fs::path dir = scratchDir("unwritable");
  Image image = floatImage();
  const fs::path missing = dir / "no_such_dir" / "a.exr";
  EXPECT_THROW(writeExr(missing.string(), image), OutputError);  // not bad input (exit code 3)
  EXPECT_THROW(writePng((dir / "no_such_dir" / "a.png").string(), image, 0), OutputError);
  EXPECT_FALSE(fs::exists(missing));
  // A target that is a directory: the temporary is written, the rename fails, nothing is left behind
  fs::create_directory(dir / "taken.exr");
  fs::create_directory(dir / "taken.png");
  try {
    writeExr((dir / "taken.exr").string(), image);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), (dir / "taken.exr").string());
  }
  EXPECT_THROW(writePng((dir / "taken.png").string(), image, 0), OutputError);
  EXPECT_EQ(entryCount(dir), 2);
  EXPECT_TRUE(fs::is_empty(dir / "taken.exr"));
}

TEST(ImageFile, UnreadableInputThrowsInputError) {
  fs::path dir = scratchDir("unreadable");
  EXPECT_THROW(readImage((dir / "missing.png").string()), InputError);
  {
    std::ofstream((dir / "text.png").string()) << "not an image\n";
  }
  EXPECT_THROW(readImage((dir / "text.png").string()), InputError);
  // Correct magic numbers, truncated bodies
  {
    std::ofstream((dir / "cut.png").string(), std::ios::binary) << "\x89PNG\r\n\x1a\n\x00\x00";
  }
  EXPECT_THROW(readImage((dir / "cut.png").string()), InputError);
  writeExr((dir / "good.exr").string(), floatImage());
  {
    std::ifstream in((dir / "good.exr").string(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream((dir / "cut.exr").string(), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  try {
    readImage((dir / "cut.exr").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "cut.exr").string());
  }
}
