#pragma once
/// Images of linear radiance and their files: PNG (8-bit sRGB, for viewing) and OpenEXR (32-bit float
/// linear RGB, for measurement). Every write goes to a temporary file in the target's directory and is
/// renamed into place, so a failed write never leaves a partial file under the requested name.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rgb.h"

namespace penumbra {

/// A width × height raster of linear RGB values, row-major, row 0 at the top of the picture, column 0 at
/// the left. Rendered images hold radiance in W/m²/sr; an image read from a PNG holds display-referred
/// linear values in [0, 1] (see readImage).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;  ///< width × height values; pixel (x, y) at index y × width + x

  Image() = default;
  /// A black image. Precondition: width, height >= 0. (Inline: a value type, so that the tone map
  /// that makes images and the files that tone-map them do not call each other.)
  Image(int width_, int height_) : width(width_), height(height_) {
    PENUMBRA_CHECK(width_ >= 0 && height_ >= 0, "negative image size");
    pixels.assign(static_cast<size_t>(width_) * static_cast<size_t>(height_), Rgb());
  }

  Rgb& at(int x, int y) { return pixels[static_cast<size_t>(y) * static_cast<size_t>(width) + x]; }
  const Rgb& at(int x, int y) const {
    return pixels[static_cast<size_t>(y) * static_cast<size_t>(width) + x];
  }
};

/// Writes 8-bit RGB values (interleaved r, g, b; row-major, top row first; rgb8.size() == 3 × width ×
/// height, a contract) as a PNG file. The values are stored as given: they are sRGB-encoded when they
/// come from toneMap(). Written atomically (core/atomic_file.h): throws OutputError(path) when the file
/// cannot be written; the file is then absent (or, if it existed before, unchanged).
void writePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb8);

/// Tone maps a radiance image with toneMap(image, exposure) (tonemap.h) and writes it as a PNG.
void writePng(const std::string& path, const Image& radiance, double exposure);

/// Writes the image as an OpenEXR file with 32-bit float channels R, G, B (ZIP compression, lossless):
/// reading it back gives each value rounded to float, exactly. Precondition: width, height > 0 and
/// pixels.size() == width × height. Written atomically: throws OutputError(path) when the file cannot be
/// written; the file is then absent (or, if it existed before, unchanged).
void writeExr(const std::string& path, const Image& image);

/// An image read from a file.
struct ImageFile {
  /// EXR: the stored linear values (R, G, B channels; a missing channel reads as 0).
  /// PNG: the 8-bit sRGB values decoded to linear [0, 1] by srgb8ToLinear() (tonemap.h); the tone
  /// mapping's exposure and clamping cannot be undone, so this is radiance × 2^exposure, clamped.
  Image image;
  /// PNG only: the raw 8-bit values as stored (interleaved r, g, b, top row first; grey and alpha
  /// channels converted to RGB by stb_image). Empty for EXR.
  std::vector<uint8_t> rgb8;
  bool isExr = false;
};

/// Reads an EXR or PNG file, recognised by its first bytes (not its name). Throws InputError(path) when
/// the file cannot be opened, is neither format, or does not decode.
ImageFile readImage(const std::string& path);

}  // namespace penumbra
