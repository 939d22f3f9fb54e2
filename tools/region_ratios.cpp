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
// With --e8 A B, it prints only the paper's 8-bit E between the two image sums A and B at the scene's
// exposure (the study's pixel-sampling error of a row: its direct image at two sample counts, the same
// indirect image added to both).
//
//   region_ratios SCENE TRUTH.exr TRUTH_SIGMA.exr [--min-pixels N] [--filter TEXT] [--by-row] IMAGE[+IMAGE...]...
//   region_ratios SCENE --e8 A[+A2...] B[+B2...]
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
#include "render/image.h"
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
