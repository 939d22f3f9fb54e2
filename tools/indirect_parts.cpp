// indirect_parts: where a study's rows' interreflected error (E_indirect) lies, and each row's error on
// other scales. Reads a study's output folder (the linear images it writes: truth.exr, truth_sigma.exr,
// direct.exr, reference.exr, reference_indirect.exr, reference_display.exr, image_<c>.exr,
// indirect_<c>.exr) and prints, per row (the radiosity reference, then every configuration):
//   E_true    the image against the truth, debiased (the study's);
//   E_direct  the direct part (image − indirect) against the exact direct image, each tone-mapped alone (the study's);
//   E_ind     the indirect part against truth − exact direct, each tone-mapped alone, debiased (the study's
//             E_indirect), with its raw E and the truth's noise term it subtracts;
//   E_ind@img the indirect part as the image shows it: exact direct + the row's indirect part against the
//             truth, debiased (only the indirect error, at the tone curve's slope where it is displayed);
//   E_dir@img the direct part as the image shows it: truth + (direct − exact direct) against the truth;
//   E_ref     the paper's metric: the image against the radiosity reference row (reference.exr), 8-bit RMS,
//             and against the fine solution's own display (reference_display.exr);
// then, for the reference and for each row, the shares of E_ind² and E_ind@img² by region (the study's
// regions, pixelObjects) and by the indirect share of the truth at the pixel (how dark the indirect part is
// where the direct light is bright). Written: ratio_indirect_<c>.png (indirect part ÷ (truth − exact
// direct), summed over a 9 × 9 window within each region: white 1, blue ≤ 0.9, red ≥ 1.1).
// Figures only, no assertions.
//
//   indirect_parts SCENE STUDY_DIR OUTDIR [--top K]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pipeline/solve.h"
#include "reference/reference.h"
#include "raycast/ray_caster.h"
#include "render/compare.h"
#include "render/image.h"
#include "render/tonemap.h"
#include "scene/scene.h"
#include "study/truth.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

struct Row {
  std::string name;
  Image image, indirect;
};

Image sum(const Image& a, const Image& b, double sb = 1) {
  Image out = a;
  for (size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] += b.pixels[i] * sb;
  return out;
}

/// Per pixel, the squared 8-bit difference summed over the channels, minus the truth's noise term (the
/// debiasing of debiasedError per pixel; 0 noise for an exact reference).
std::vector<double> pixelE2(const Image& a, const Image& t, const Image* sigma, double exposure) {
  const std::vector<uint8_t> qa = toneMap(a, exposure), qt = toneMap(t, exposure);
  const double scale = std::exp2(exposure);
  std::vector<double> out(t.pixels.size(), 0);
  for (size_t i = 0; i < t.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(qa[3 * i + c]) - static_cast<double>(qt[3 * i + c]);
      const double s = sigma ? toneCurveSlope(t.pixels[i][c], scale) * sigma->pixels[i][c] : 0;
      out[i] += d * d - s * s;
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: indirect_parts SCENE STUDY_DIR OUTDIR [--top K]\n");
    return 2;
  }
  int top = 8;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--top" && i + 1 < argc) top = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "indirect_parts: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const fs::path dir = argv[2];
  const std::string out = argv[3];
  fs::create_directories(out);
  const Scene input = loadScene(argv[1]);
  const Scene split = solverScene(input, true);
  const RayCaster splitCaster(split);
  const double exposure = split.exposure;

  const Image truth = readImage((dir / "truth.exr").string()).image;
  const Image sigma = readImage((dir / "truth_sigma.exr").string()).image;
  const Image exact = readImage((dir / "direct.exr").string()).image;
  const Image trueIndirect = sum(truth, exact, -1);
  std::vector<Row> rows;
  rows.push_back({"reference", readImage((dir / "reference.exr").string()).image,
                  readImage((dir / "reference_indirect.exr").string()).image});
  const Image display = readImage((dir / "reference_display.exr").string()).image;
  std::vector<std::string> slugs;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("image_", 0) == 0 && e.path().extension() == ".exr") slugs.push_back(f.substr(6, f.size() - 10));
  }
  std::sort(slugs.begin(), slugs.end());
  for (const std::string& s : slugs)
    rows.push_back({s, readImage((dir / ("image_" + s + ".exr")).string()).image,
                    readImage((dir / ("indirect_" + s + ".exr")).string()).image});

  // Regions as the study's (the split scene's objects' sides at pixel centres)
  const std::vector<std::string> objects = pixelObjects(split, splitCaster, split.cameras.front());
  std::map<std::string, int> regionIndex;
  std::vector<std::string> regionName;
  std::vector<int> regionOf(objects.size(), -1);
  for (size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].empty()) {
      auto [it, fresh] = regionIndex.try_emplace(objects[i], static_cast<int>(regionIndex.size()));
      if (fresh) regionName.push_back(objects[i]);
      regionOf[i] = it->second;
    }
  // The indirect share of the truth at each pixel (luminance-free: channel sums), in bins
  const std::vector<double> shareEdges = {0.25, 0.5, 0.75};
  std::vector<int> shareBin(truth.pixels.size(), -1);
  for (size_t i = 0; i < truth.pixels.size(); ++i) {
    const double t = truth.pixels[i].sum();
    if (!(t > 0)) continue;
    const double share = std::clamp(trueIndirect.pixels[i].sum() / t, 0.0, 1.0);
    int b = 0;
    while (b < static_cast<int>(shareEdges.size()) && share >= shareEdges[b]) ++b;
    shareBin[i] = b;
  }
  const double n = 3.0 * static_cast<double>(truth.pixels.size());

  std::printf("row | E_true | E_direct | E_ind (raw, noise) | E_ind@img | E_dir@img | E_ref (row) | E_ref (display)\n");
  for (const Row& r : rows) {
    const DebiasedError all = debiasedError(r.image, truth, sigma, exposure);
    const Image direct = sum(r.image, r.indirect, -1);
    const Image ownExact = r.name == "reference" ? direct : exact;  // the row's own direct is exact
    const double eDirect = compareImages(direct, exact, exposure).l2Srgb8;
    const DebiasedError ind = debiasedError(r.indirect, trueIndirect, sigma, exposure);
    const DebiasedError indImg = debiasedError(sum(ownExact, r.indirect), truth, sigma, exposure);
    const double dirImg = compareImages(sum(truth, sum(direct, exact, -1)), truth, exposure).l2Srgb8;
    const double eRef = compareImages(r.image, rows.front().image, exposure).l2Srgb8;
    const double eDisp = compareImages(r.image, display, exposure).l2Srgb8;
    std::printf("%s | %.3f | %.3f | %.3f (%.3f, %.3f) | %.3f | %.3f | %.3f | %.3f\n", r.name.c_str(), all.eTrue, eDirect,
                ind.eTrue, ind.e, ind.sigmaE, indImg.eTrue, dirImg, eRef, eDisp);
  }
  {
    const DebiasedError d = debiasedError(display, truth, sigma, exposure);
    std::printf("reference display (direct at vertices) | %.3f | | | | | %.3f | 0\n", d.eTrue,
                compareImages(display, rows.front().image, exposure).l2Srgb8);
  }

  for (const Row& r : rows) {
    const Image direct = sum(r.image, r.indirect, -1);
    const Image ownExact = r.name == "reference" ? direct : exact;
    const std::vector<double> own = pixelE2(r.indirect, trueIndirect, &sigma, exposure);
    const std::vector<double> img = pixelE2(sum(ownExact, r.indirect), truth, &sigma, exposure);
    double ownTotal = 0, imgTotal = 0;
    for (size_t i = 0; i < own.size(); ++i) ownTotal += own[i], imgTotal += img[i];
    std::printf("\n%s: E_ind² %.3f, E_ind@img² %.3f; by the indirect share of the truth (own scale, image scale, pixels):\n",
                r.name.c_str(), ownTotal / n, imgTotal / n);
    std::vector<double> bo(shareEdges.size() + 1, 0), bi(shareEdges.size() + 1, 0);
    std::vector<long> bp(shareEdges.size() + 1, 0);
    for (size_t i = 0; i < own.size(); ++i)
      if (shareBin[i] >= 0) bo[shareBin[i]] += own[i], bi[shareBin[i]] += img[i], ++bp[shareBin[i]];
    for (size_t b = 0; b < bo.size(); ++b)
      std::printf("  share %s%.2f: E² %.3f, %.3f (%ld px)\n", b == 0 ? "< " : "≥ ", b == 0 ? shareEdges[0] : shareEdges[b - 1],
                  bo[b] / n, bi[b] / n, bp[b]);
    std::vector<double> ro(regionName.size(), 0), ri(regionName.size(), 0), rt(regionName.size(), 0), rm(regionName.size(), 0);
    std::vector<long> rp(regionName.size(), 0);
    for (size_t i = 0; i < own.size(); ++i)
      if (regionOf[i] >= 0) {
        const int g = regionOf[i];
        ro[g] += own[i], ri[g] += img[i], ++rp[g];
        rm[g] += r.indirect.pixels[i].sum(), rt[g] += trueIndirect.pixels[i].sum();
      }
    std::vector<int> order(regionName.size());
    for (size_t g = 0; g < order.size(); ++g) order[g] = static_cast<int>(g);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return ri[a] > ri[b]; });
    std::printf("  regions by E_ind@img² (share of own-scale E_ind², of E_ind@img², pixels, indirect ÷ true indirect):\n");
    for (int k = 0; k < std::min<int>(top, static_cast<int>(order.size())); ++k) {
      const int g = order[k];
      std::printf("  %-28s %6.1f %% %6.1f %% %7ld px  %.3f\n", regionName[g].c_str(), 100 * ro[g] / ownTotal,
                  100 * ri[g] / imgTotal, rp[g], rt[g] > 0 ? rm[g] / rt[g] : 0.0);
    }
    writePng(out + "/ratio_indirect_" + r.name + ".png", truth.width, truth.height,
             ratioImage(r.indirect, trueIndirect, regionOf, 4));
  }
  return 0;
}
