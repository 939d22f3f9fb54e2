#include "render/compare.h"

#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "render/tonemap.h"

namespace penumbra {
namespace {

ImageError compute(const Image& la, const Image& lb, const std::vector<uint8_t>& qa, const std::vector<uint8_t>& qb) {
  PENUMBRA_CHECK(la.width == lb.width && la.height == lb.height, "images of different sizes");
  ImageError e;
  e.width = la.width;
  e.height = la.height;
  double sq8 = 0;
  for (size_t i = 0; i < qa.size(); ++i) {
    const int d = static_cast<int>(qa[i]) - static_cast<int>(qb[i]);
    sq8 += static_cast<double>(d) * d;
    e.maxSrgb8 = std::max(e.maxSrgb8, std::abs(d));
  }
  e.l2Srgb8 = qa.empty() ? 0 : std::sqrt(sq8 / static_cast<double>(qa.size()));
  double num = 0, den = 0;
  for (size_t i = 0; i < la.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = la.pixels[i][c] - lb.pixels[i][c];
      num += d * d;
      den += lb.pixels[i][c] * lb.pixels[i][c];
    }
  e.relativeL2Linear = den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0);
  return e;
}

}  // namespace

ImageError compareImages(const ImageFile& a, const ImageFile& b, double exposure) {
  const std::vector<uint8_t> qa = a.isExr ? toneMap(a.image, exposure) : a.rgb8;
  const std::vector<uint8_t> qb = b.isExr ? toneMap(b.image, exposure) : b.rgb8;
  return compute(a.image, b.image, qa, qb);
}

ImageError compareImages(const Image& a, const Image& b, double exposure) {
  return compute(a, b, toneMap(a, exposure), toneMap(b, exposure));
}

}  // namespace penumbra
