// region_ratios: the study's regions (an object's side seen at pixel centres, study/truth.h's
// pixelObjects) down to a smaller size than regions.csv's 200 pixels, for narrow faces such as books'
// slit faces: per region, the pixel count, the truth's mean and its σ, and Σ image / Σ truth of each
// image given. An image is an EXR, or the sum of several ("a.exr+b.exr": the reference row is the exact
// direct image plus its final gather, two cache entries). The scene is the solver's (contact split as
// the study's default). Printed figures, no assertions.
//
// With --by-row, each region's pixels are also split by image row (a band along an edge shows);
// --columns X0 X1 keeps the pixels of those image columns only.
//
// With --budget IMAGE (one image spec), it prints where IMAGE's E_true² against the truth comes from: per
// region (pixels whose 3 × 3 neighbourhood lies in one region; the rest are the class "edges", split by
// the region of the centre as "edges/NAME"), its pixels, its share of the whole image's debiased E²
// (Σ over its pixels and channels of d² − s², d the 8-bit difference, s the truth's σ through the tone
// curve's slope, as study/truth.h's debiasedError, divided by the image's 3 N), its own E_true
// (the same over its own pixels) and its mean ratio; sorted by share. Summed, the shares give E_true².
// With --bin K the three images are first averaged over K × K blocks (a block of several regions is
// "(mixed)"): an error that is noise from pixel to pixel falls about K-fold, a smooth bias does not.
// With --whole the regions keep their edge pixels (no "edges/" classes).
//
// With --e8 A B, it prints only the paper's 8-bit E between the two image sums A and B at the scene's
// exposure (the study's pixel-sampling error of a row: its direct image at two sample counts, the same
// indirect image added to both).
//
//   region_ratios SCENE TRUTH.exr TRUTH_SIGMA.exr [--min-pixels N] [--filter TEXT] [--by-row] IMAGE[+IMAGE...]...
//   region_ratios SCENE --e8 A[+A2...] B[+B2...]
//   region_ratios SCENE TRUTH.exr TRUTH_SIGMA.exr --budget IMAGE[+IMAGE...] [--bin K] [--whole]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/solve.h"
#include "raycast/ray_caster.h"
#include "render/compare.h"
#include "reference/reference.h"
#include "render/image.h"
#include "render/tonemap.h"
#include "scene/scene.h"
#include "study/truth.h"

using namespace penumbra;

namespace {

Image sumOf(const std::string& spec) {
  std::stringstream ss(spec);
  std::string path;
  Image sum;
  bool first = true;
  while (std::getline(ss, path, '+')) {
    const Image img = readImage(path).image;
    if (first) {
      sum = img;
      first = false;
    } else {
      for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += img.pixels[i];
    }
  }
  return sum;
}

/// --budget: each region's share of IMAGE's debiased E² (see the header comment).
int budget(const char* scenePath, const char* truthPath, const char* sigmaPath, const std::string& spec, int bin,
           bool splitEdges) {
  const Scene scene = solverScene(loadScene(scenePath), true);
  const RayCaster caster(scene);
  std::vector<std::string> objects = pixelObjects(scene, caster, scene.cameras.front());
  Image truth = readImage(truthPath).image, sigma = readImage(sigmaPath).image, image = sumOf(spec);
  if (bin > 1) {
    // Means over bin × bin blocks (σ of a mean: √(Σ σ²) / bin²); a block of several regions is an edge
    const int bw = truth.width / bin, bh = truth.height / bin;
    Image t2(bw, bh), s2(bw, bh), a2(bw, bh);
    std::vector<std::string> o2(static_cast<size_t>(bw) * bh);
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x) {
        Rgb t, a, v;
        std::string name = objects[static_cast<size_t>(y * bin) * truth.width + x * bin];
        for (int j = 0; j < bin; ++j)
          for (int i = 0; i < bin; ++i) {
            const size_t k = static_cast<size_t>(y * bin + j) * truth.width + x * bin + i;
            t += truth.pixels[k], a += image.pixels[k];
            for (int c = 0; c < 3; ++c) v[c] += sigma.pixels[k][c] * sigma.pixels[k][c];
            if (objects[k] != name) name = "(mixed)";
          }
        const double m = 1.0 / (bin * bin);
        t2.at(x, y) = t * m, a2.at(x, y) = a * m;
        for (int c = 0; c < 3; ++c) s2.at(x, y)[c] = std::sqrt(v[c]) * m;
        o2[static_cast<size_t>(y) * bw + x] = name;
      }
    truth = std::move(t2), sigma = std::move(s2), image = std::move(a2), objects = std::move(o2);
  }
  const double scale = std::exp2(scene.exposure);
  const std::vector<uint8_t> qa = toneMap(image, scene.exposure), qt = toneMap(truth, scene.exposure);
  const int w = truth.width, h = truth.height;
  struct Share {
    long pixels = 0;
    double d2 = 0, s2 = 0, a = 0, t = 0;
    double tg = 0, diff = 0, diff2 = 0, var = 0;  // green: Σ t, Σ (a − t), Σ (a − t)², Σ σ²
  };
  std::map<std::string, Share> shares;
  double d2All = 0, s2All = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      bool interior = true;
      for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1) && splitEdges; ++v)
        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u)
          if (objects[static_cast<size_t>(v) * w + u] != objects[i]) interior = false;
      const std::string name = objects[i].empty() ? "(background)" : objects[i];
      Share& s = shares[interior ? name : "edges/" + name];
      ++s.pixels;
      for (int c = 0; c < 3; ++c) {
        const double d = static_cast<double>(qa[3 * i + c]) - static_cast<double>(qt[3 * i + c]);
        const double e = toneCurveSlope(truth.pixels[i][c], scale) * sigma.pixels[i][c];
        s.d2 += d * d, s.s2 += e * e;
      }
      s.a += image.pixels[i].sum(), s.t += truth.pixels[i].sum();
      const double dl = image.pixels[i].g - truth.pixels[i].g;
      s.tg += truth.pixels[i].g, s.diff += dl, s.diff2 += dl * dl, s.var += sigma.pixels[i].g * sigma.pixels[i].g;
    }
  std::vector<std::pair<double, std::string>> order;
  double edgeShare = 0;
  const double n = 3.0 * static_cast<double>(truth.pixels.size());
  for (const auto& [name, s] : shares) {
    d2All += s.d2, s2All += s.s2;
    order.emplace_back((s.d2 - s.s2) / n, name);
    if (name.rfind("edges/", 0) == 0) edgeShare += (s.d2 - s.s2) / n;
  }
  std::sort(order.rbegin(), order.rend());
  std::printf("E %.4f, sigma_E %.4f, E_true^2 %.4f (E_true %.4f); edges' share %.4f\n", std::sqrt(d2All / n),
              std::sqrt(s2All / n), (d2All - s2All) / n, std::sqrt(std::max(0.0, (d2All - s2All) / n)), edgeShare);
  // truth_sigma_rel: the σ of the region's mean truth over that mean (green channel: the channels of a
  // path share their noise, so a sum's σ is not the channels' in quadrature); image_sigma_rel: the same of
  // the image, estimated from the scatter of its pixels' differences to the truth about their mean, less the
  // truth's share (Σ (d − d̄)² − Σ σ², treating the image's pixels as independent): a noisy image's own
  // standard error of the region's mean
  std::printf("region,pixels,share_of_E_true2,E_true_own,E_own,sigma_E_own,ratio,truth_sigma_rel,image_sigma_rel\n");
  for (const auto& [share, name] : order) {
    const Share& s = shares[name];
    const double m = 3.0 * static_cast<double>(s.pixels), np = static_cast<double>(s.pixels);
    const double scatter = s.diff2 - s.diff * s.diff / np;
    std::printf("%s,%ld,%.5f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f\n", name.c_str(), s.pixels, share,
                std::sqrt(std::max(0.0, (s.d2 - s.s2) / m)), std::sqrt(s.d2 / m), std::sqrt(s.s2 / m),
                s.t > 0 ? s.a / s.t : 0.0, s.tg > 0 ? std::sqrt(s.var) / s.tg : 0.0,
                s.tg > 0 && np > 1 ? std::sqrt(std::max(0.0, scatter - s.var) * np / (np - 1)) / s.tg : 0.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: region_ratios SCENE TRUTH.exr TRUTH_SIGMA.exr [--min-pixels N] [--filter TEXT] IMAGE[+IMAGE]...\n");
    return 2;
  }
  if (argc == 5 && !std::strcmp(argv[2], "--e8")) {
    const Scene scene = loadScene(argv[1]);
    std::printf("E %.4f\n", compareImages(sumOf(argv[3]), sumOf(argv[4]), scene.exposure).l2Srgb8);
    return 0;
  }
  if (argc >= 6 && !std::strcmp(argv[4], "--budget")) {
    int bin = 1;
    bool splitEdges = true;
    for (int i = 6; i < argc; ++i)
      if (!std::strcmp(argv[i], "--bin") && i + 1 < argc) bin = std::atoi(argv[++i]);
      else if (!std::strcmp(argv[i], "--whole")) splitEdges = false;
    return budget(argv[1], argv[2], argv[3], argv[5], bin, splitEdges);
  }
  long minPixels = 20;
  std::string filter;
  bool byRow = false;
  long x0 = 0, x1 = 1L << 30;
  std::vector<std::string> specs;
  for (int i = 4; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--min-pixels") && i + 1 < argc) {
      minPixels = std::atol(argv[++i]);
    } else if (!std::strcmp(argv[i], "--columns") && i + 2 < argc) {
      x0 = std::atol(argv[++i]);
      x1 = std::atol(argv[++i]);
    } else if (!std::strcmp(argv[i], "--by-row")) {
      byRow = true;
    } else if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) {
      filter = argv[++i];
    } else {
      specs.emplace_back(argv[i]);
    }
  }
  const Scene scene = solverScene(loadScene(argv[1]), true);
  const RayCaster caster(scene);
  const std::vector<std::string> objects = pixelObjects(scene, caster, scene.cameras.front());
  const Image truth = readImage(argv[2]).image, sigma = readImage(argv[3]).image;
  std::vector<Image> images;
  for (const std::string& s : specs) images.push_back(sumOf(s));
  std::map<std::string, std::vector<size_t>> regions;
  for (size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].empty() && static_cast<long>(i % static_cast<size_t>(truth.width)) >= x0 &&
        static_cast<long>(i % static_cast<size_t>(truth.width)) <= x1)
      regions[objects[i]].push_back(i);
  std::printf("region,pixels,truth_mean,truth_sigma_rel");
  for (const std::string& s : specs) std::printf(",%s", s.c_str());
  std::printf("\n");
  if (byRow) {
    // Each region split by image row: "name@y"
    std::map<std::string, std::vector<size_t>> rows;
    const size_t w = static_cast<size_t>(truth.width);
    for (const auto& [name, idx] : regions)
      for (size_t i : idx) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "@%04zu", i / w);
        rows[name + buf].push_back(i);
      }
    regions = std::move(rows);
  }
  for (const auto& [name, idx] : regions) {
    if (static_cast<long>(idx.size()) < minPixels) continue;
    if (!filter.empty() && name.find(filter) == std::string::npos) continue;
    double t = 0, var = 0;
    for (size_t i : idx) {
      t += truth.pixels[i].sum();
      for (int c = 0; c < 3; ++c) var += sigma.pixels[i][c] * sigma.pixels[i][c];
    }
    std::printf("%s,%zu,%.6g,%.4f", name.c_str(), idx.size(), t / static_cast<double>(idx.size()),
                t > 0 ? std::sqrt(var) / t : 0.0);
    for (const Image& img : images) {
      double a = 0;
      for (size_t i : idx) a += img.pixels[i].sum();
      std::printf(",%.4f", t > 0 ? a / t : 0.0);
    }
    std::printf("\n");
  }
  return 0;
}
