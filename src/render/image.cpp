#include "render/image.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/tonemap.h"

namespace penumbra {

namespace {

std::string errnoText() { return std::strerror(errno); }

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

ImageFile readExr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const long w = static_cast<long>(dw.max.x) - dw.min.x + 1;
    const long h = static_cast<long>(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20) || w * h > (1L << 28))
      throw InputError(path, 0, "EXR image has an unsupported size");
    // Read R, G, B as float into one interleaved buffer; absent channels are filled with 0
    std::vector<float> rgb(static_cast<size_t>(w * h) * 3);
    Imf::FrameBuffer fb;
    const size_t xStride = 3 * sizeof(float);
    const size_t yStride = xStride * static_cast<size_t>(w);
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, dw, xStride, yStride, 1, 1, 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    ImageFile out;
    out.isExr = true;
    out.image = Image(static_cast<int>(w), static_cast<int>(h));
    for (size_t i = 0; i < out.image.pixels.size(); ++i)
      out.image.pixels[i] = Rgb(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    return out;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, 0, std::string("cannot read EXR image: ") + e.what());
  }
}

ImageFile readPng(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data) throw InputError(path, 0, std::string("cannot read PNG image: ") + stbi_failure_reason());
  ImageFile out;
  out.rgb8.assign(data, data + static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  stbi_image_free(data);
  out.image = inverseToneMap(w, h, out.rgb8, 0);
  return out;
}

}  // namespace

void writePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb8) {
  PENUMBRA_CHECK(width > 0 && height > 0, "PNG of zero size");
  PENUMBRA_CHECK(rgb8.size() == static_cast<size_t>(width) * static_cast<size_t>(height) * 3,
                 "byte count is not 3 × width × height");
  // Encode in memory first: stb reports no reason on failure, and a file error must be ours to report
  std::vector<unsigned char> bytes;
  const int ok = stbi_write_png_to_func(appendBytes, &bytes, width, height, 3, rgb8.data(), 3 * width);
  PENUMBRA_CHECK(ok != 0, "stb_image_write failed to encode a PNG in memory");
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void writePng(const std::string& path, const Image& radiance, double exposure) {
  const std::vector<uint8_t> rgb8 = toneMap(radiance, exposure);
  writePng(path, radiance.width, radiance.height, rgb8);
}

void writeExr(const std::string& path, const Image& image) {
  PENUMBRA_CHECK(image.width > 0 && image.height > 0, "EXR of zero size");
  PENUMBRA_CHECK(image.pixels.size() == static_cast<size_t>(image.width) * static_cast<size_t>(image.height),
                 "image size does not match its pixel count");
  // Round to float once, interleaved, then hand OpenEXR three strided slices
  std::vector<float> rgb(image.pixels.size() * 3);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = static_cast<float>(image.pixels[i][c]);
  writeFileAtomically(path, [&](const std::string& tmp) {
    Imf::Header header(image.width, image.height);
    const char* names[3] = {"R", "G", "B"};
    const size_t xStride = 3 * sizeof(float);
    const size_t yStride = xStride * static_cast<size_t>(image.width);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb.data() + c), xStride, yStride));
    }
    Imf::OutputFile file(tmp.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  });
}

ImageFile readImage(const std::string& path) {
  // Recognise the format by its magic number
  unsigned char magic[8] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, "cannot open image: " + errnoText());
  const size_t n = std::fread(magic, 1, sizeof magic, f);
  std::fclose(f);
  static const unsigned char kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  static const unsigned char kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (n >= 4 && std::memcmp(magic, kExrMagic, 4) == 0) return readExr(path);
  if (n >= 8 && std::memcmp(magic, kPngMagic, 8) == 0) return readPng(path);
  throw InputError(path, 0, "not a PNG or OpenEXR image");
}

}  // namespace penumbra
