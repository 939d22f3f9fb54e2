// direct_parts: where a configuration's direct error (the study's E_direct) lies. Solves one
// configuration on a scene as the study's rows do (the DM rows on the input scene, the QT rows on the
// contact-split one; the scene's solver options, --src-refine irradiance), renders its image and its
// indirect part at the study's pixel samples, and compares the direct part (image − indirect) with the
// study's exact direct image (a cache entry's direct.exr). Printed: E_direct, its squared 8-bit error
// split by region (pixelObjects) and by the pixel's distance to the nearest hidden-footprint outline
// (contactFootprints: the contact lines, on both the receiver and the object standing on it). Written:
// direct.exr, indirect.exr, ratio_direct.png (direct part ÷ exact, white 1, blue ≤ 0.9, red ≥ 1.1, by
// region, radius 1), err_direct.png (|8-bit difference| × 8, grey), contact_distance.png (the bins).
// With --gather R the row's interreflected part is instead a final gather into its own solution
// (finalGatherIndirectImage, R² rays per pixel sample, the direct light at the hits, --gather-bounces B),
// the way the study's radiosity reference row is shown, and image.exr / indirect.exr are that display
// (for tools/indirect_parts: what the row's E_true would be with a gathered interreflected part).
// Figures only, no assertions.
//
//   direct_parts SCENE DIRECT.exr OUTDIR --config DM/BP --bf-eps E [--footprints off|none|receivers|both]
//                [--gather R [--gather-bounces B]]
//                [--src-refine power|irradiance] [--samples 2] [--seed 1] [--footprint-cell-factor F]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hierarchy/contact.h"
#include "pipeline/configuration.h"
#include "pipeline/solve.h"
#include "raycast/ray_caster.h"
#include "render/compare.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/solution_view.h"
#include "render/tonemap.h"
#include "scene/scene.h"
#include "study/truth.h"

using namespace penumbra;

namespace {

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  const Vec3 d = p - (a + ab * t);
  return std::sqrt(dot(d, d));
}

/// A crop of an 8-bit RGB image, each pixel repeated `scale` × `scale` times.
void writeCrop(const std::string& path, const std::vector<uint8_t>& rgb, int width, const std::array<int, 4>& box, int scale) {
  const int w = (box[2] - box[0]) * scale, h = (box[3] - box[1]) * scale;
  std::vector<uint8_t> out(3 * static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out[3 * (static_cast<size_t>(y) * w + x) + c] =
            rgb[3 * (static_cast<size_t>(box[1] + y / scale) * width + box[0] + x / scale) + c];
  writePng(path, w, h, out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: direct_parts SCENE DIRECT.exr OUTDIR --config C --bf-eps E [--footprints off|none|receivers|both] "
                         "[--src-refine power|irradiance] [--samples N] [--seed S] [--footprint-cell-factor F] [--gather R [--gather-bounces B]]\n");
    return 2;
  }
  std::string configName = "DM/BP", footprints = "off", srcRefine = "irradiance";
  double bfEps = 0, cellFactor = 64;
  int samples = 2, gather = 0, gatherBounces = 1;
  uint64_t seed = 1;
  std::array<int, 4> zoom = {0, 0, 0, 0};
  std::array<double, 6> dump = {1, 1, 1, 0, 0, 0};  // box x0 y0 z0 x1 y1 z1: the leaf vertices in it  // x0 y0 x1 y1 (pixels): crops ×4 of the images
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--config" && more) configName = argv[++i];
    else if (a == "--bf-eps" && more) bfEps = std::atof(argv[++i]);
    else if (a == "--footprints" && more) footprints = argv[++i];
    else if (a == "--src-refine" && more) srcRefine = argv[++i];
    else if (a == "--samples" && more) samples = std::atoi(argv[++i]);
    else if (a == "--seed" && more) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--footprint-cell-factor" && more) cellFactor = std::atof(argv[++i]);
    else if (a == "--gather" && more) gather = std::atoi(argv[++i]);
    else if (a == "--gather-bounces" && more) gatherBounces = std::atoi(argv[++i]);
    else if (a == "--dump" && i + 6 < argc) {
      for (int k = 0; k < 6; ++k) dump[k] = std::atof(argv[++i]);
    } else if (a == "--zoom" && i + 4 < argc) {
      for (int k = 0; k < 4; ++k) zoom[k] = std::atoi(argv[++i]);
    }
    else {
      std::fprintf(stderr, "direct_parts: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::optional<Configuration> config = parseConfiguration(configName);
  if (!config) return 2;
  const std::string out = argv[3];
  std::filesystem::create_directories(out);

  const Scene input = loadScene(argv[1]);
  const Scene split = solverScene(input, true);
  const bool dmRow = config->mesh == MeshChoice::kDm;
  const Scene& runScene = dmRow ? input : split;
  const RayCaster caster(runScene), splitCaster(split);

  SolverOptions so = sceneSolverOptions(split);
  so.progress = false;
  so.seed = seed;
  if (bfEps > 0) so.bfEps = bfEps;
  so.sourceRefinement = srcRefine == "power" ? SolverOptions::SourceRefinement::kPower
                                             : SolverOptions::SourceRefinement::kIrradiance;
  DmHierarchyOptions h;
  h.footprintCellFactor = cellFactor;
  h.contactFootprints = footprints != "off";
  using Links = DmHierarchyOptions::FootprintLinks;
  h.footprintLinks = footprints == "none" ? Links::kNone : footprints == "receivers" ? Links::kReceivers
                   : footprints == "power"   ? Links::kPower
                                             : Links::kBoth;

  ConfiguredRun run(runScene, caster, *config, so, nullptr, h);
  run.run();
  RenderOptions ro;
  ro.samplesPerAxis = samples;
  ro.seed = seed;
  const CameraDesc& camera = runScene.cameras.front();
  const std::vector<Rgb> vv = run.solver().vertexRadiosity();
  Image image = renderImage(runScene, caster, camera, ro, solutionRadiance(run.solver(), vv));
  Image indirect = solutionIndirectImage(runScene, caster, run.solver(), camera, ro);
  Image direct = image;
  for (size_t i = 0; i < direct.pixels.size(); ++i) direct.pixels[i] -= indirect.pixels[i];
  if (gather > 0) {
    // The row's interreflected light by a final gather into its own solution (the study's reference row's
    // method, finalGatherIndirectImage with the direct light at the hits), its direct part kept: image.exr
    // and indirect.exr are then that display
    GatherStats gs;
    indirect = finalGatherIndirectImage(runScene, caster, run.solver(), camera, ro, gather, gatherBounces, true, 4, &gs);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = direct.pixels[i] + indirect.pixels[i];
    std::printf("final gather: %d rays per sample, %d bounce(s), %.1f s pixel pass (%.1f s CPU), %.1f s vertex passes\n",
                gather * gather, gatherBounces, gs.pixelSeconds, gs.pixelCpuSeconds, gs.vertexSeconds);
  }
  const Image exact = readImage(argv[2]).image;
  if (exact.width != direct.width || exact.height != direct.height) {
    std::fprintf(stderr, "direct_parts: %s is %dx%d, the render %dx%d\n", argv[2], exact.width, exact.height,
                 direct.width, direct.height);
    return 2;
  }
  writeExr(out + "/direct.exr", direct);
  writeExr(out + "/indirect.exr", indirect);
  writeExr(out + "/image.exr", image);
  writePng(out + "/direct.png", direct, runScene.exposure);
  writePng(out + "/exact.png", exact, runScene.exposure);
  const Image meshed = meshImage(runScene, caster, run.mesh(), camera, direct, runScene.exposure);
  writePng(out + "/mesh_direct.png", meshed, runScene.exposure);
  const bool crop = zoom[2] > zoom[0] && zoom[3] > zoom[1] && zoom[2] <= exact.width && zoom[3] <= exact.height;
  if (crop) {
    writeCrop(out + "/zoom_direct.png", toneMap(direct, runScene.exposure), exact.width, zoom, 4);
    writeCrop(out + "/zoom_exact.png", toneMap(exact, runScene.exposure), exact.width, zoom, 4);
    writeCrop(out + "/zoom_mesh.png", toneMap(meshed, runScene.exposure), exact.width, zoom, 4);
  }

  // Regions (the study's, on the split scene) and the per-pixel squared 8-bit error
  const std::vector<std::string> objects = pixelObjects(split, splitCaster, split.cameras.front());
  std::map<std::string, int> regionIndex;
  std::vector<int> regionOf(objects.size(), -1);
  for (size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].empty()) regionOf[i] = regionIndex.try_emplace(objects[i], static_cast<int>(regionIndex.size())).first->second;
  const std::vector<uint8_t> ratio = ratioImage(direct, exact, regionOf, 1);
  writePng(out + "/ratio_direct.png", exact.width, exact.height, ratio);
  if (crop) writeCrop(out + "/zoom_ratio.png", ratio, exact.width, zoom, 4);
  const std::vector<uint8_t> qa = toneMap(direct, runScene.exposure), qb = toneMap(exact, runScene.exposure);
  std::vector<double> d2(exact.pixels.size(), 0);
  std::vector<uint8_t> err(qa.size());
  double total = 0;
  for (size_t i = 0; i < exact.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const int d = static_cast<int>(qa[3 * i + c]) - static_cast<int>(qb[3 * i + c]);
      d2[i] += static_cast<double>(d) * d;
      err[3 * i + c] = static_cast<uint8_t>(std::min(255, 8 * std::abs(d)));
    }
  for (double v : d2) total += v;
  writePng(out + "/err_direct.png", exact.width, exact.height, err);
  if (crop) writeCrop(out + "/zoom_err.png", err, exact.width, zoom, 4);
  const double n = static_cast<double>(qa.size());

  // Distance of each pixel centre's surface point to the nearest footprint outline (3D segments)
  std::vector<std::array<Vec3, 2>> segments;
  for (const auto& perPolygon : contactFootprints(input))
    for (const auto& outline : perPolygon)
      for (size_t k = 0; k < outline.size(); ++k) segments.push_back({outline[k], outline[(k + 1) % outline.size()]});
  const std::vector<double> edges = {0.01, 0.03, 0.1};  // scene units (m): 1 cm, 3 cm, 10 cm
  RenderOptions centre;
  centre.samplesPerAxis = 1;
  const Image bins = renderImage(split, splitCaster, split.cameras.front(), centre, [&](const SurfacePoint& sp) {
    double best = 1e30;
    for (const auto& s : segments) best = std::min(best, segmentDistance(sp.point, s[0], s[1]));
    int b = 0;
    while (b < static_cast<int>(edges.size()) && best >= edges[b]) ++b;
    return Rgb(b + 1, b + 1, b + 1);
  });
  std::vector<double> binErr(edges.size() + 1, 0);
  std::vector<long> binPixels(edges.size() + 1, 0);
  std::vector<uint8_t> binImage(qa.size(), 0);
  for (size_t i = 0; i < exact.pixels.size(); ++i) {
    const int b = static_cast<int>(std::lround(bins.pixels[i][0])) - 1;
    if (b < 0) continue;
    binErr[b] += d2[i];
    ++binPixels[b];
    static const uint8_t colours[4][3] = {{255, 40, 40}, {255, 200, 0}, {80, 160, 255}, {60, 60, 60}};
    for (int c = 0; c < 3; ++c) binImage[3 * i + c] = colours[b][c];
  }
  writePng(out + "/contact_distance.png", exact.width, exact.height, binImage);

  std::printf("%s: %d leaves (N_init %d), %zu links, E_direct %.4f (footprint segments %zu)\n", config->name().c_str(),
              run.mesh().leafCount(), run.initialLeaves(), run.solver().links().size(), std::sqrt(total / n),
              segments.size());
  std::printf("by distance to a contact outline: bin,pixels,share_of_E_direct2,rms8_in_bin\n");
  const char* names[4] = {"<1cm", "1-3cm", "3-10cm", ">=10cm"};
  for (size_t b = 0; b < binErr.size(); ++b)
    std::printf("  %s,%ld,%.4f,%.3f\n", names[b], binPixels[b], total > 0 ? binErr[b] / total : 0,
                binPixels[b] ? std::sqrt(binErr[b] / (3.0 * binPixels[b])) : 0.0);
  // Shadow class of each pixel centre's point (the run's exact sources; DM/BP, QT/BP, QT/exact): lit
  // (every light it faces wholly visible), penumbra, umbra (no light visible), or facing no light
  if (run.sources()) {
    const Image cls = renderImage(runScene, caster, camera, centre, [&](const SurfacePoint& sp) {
      int facing = 0, full = 0, none = 0;
      for (int light : runScene.lights) {
        if (light == sp.polygon) continue;
        const SourceSample ss = run.sources()->evaluate(sp.point, sp.normal, sp.polygon, light, 0);
        if (ss.unoccludedFormFactor <= 0) continue;
        ++facing;
        full += ss.visibleFraction >= 1 ? 1 : 0;
        none += ss.formFactor <= 0 ? 1 : 0;
      }
      const double c = facing == 0 ? 4 : full == facing ? 1 : none == facing ? 3 : 2;
      return Rgb(c, c, c);
    });
    std::array<double, 4> e{};
    std::array<long, 4> px{};
    for (size_t i = 0; i < exact.pixels.size(); ++i) {
      const int b = static_cast<int>(std::lround(cls.pixels[i][0])) - 1;
      if (b < 0 || b > 3) continue;
      e[b] += d2[i];
      ++px[b];
    }
    const char* cn[4] = {"lit", "penumbra", "umbra", "faces-no-light"};
    std::printf("by shadow class (pixel centre): class,pixels,share_of_E_direct2,rms8_in_class\n");
    for (int b = 0; b < 4; ++b)
      std::printf("  %s,%ld,%.4f,%.3f\n", cn[b], px[b], total > 0 ? e[b] / total : 0, px[b] ? std::sqrt(e[b] / (3.0 * px[b])) : 0.0);
  }
  // Source links the irradiance criterion would refine but the receiver cannot be split (A_ε), by origin
  {
    const Mesh& mesh = run.mesh();
    std::map<int, double> power;  // light polygon -> Φ = max_c(Ke) × A
    for (int l : runScene.lights) power[l] = runScene.materialOf(l).emission.maxComponent() * runScene.polygons[l].area;
    std::array<long, 4> want{}, blocked{}, all{};
    std::array<double, 4> blockedErr{};
    for (const Link& l : run.solver().links()) {
      const Element& src = mesh.element(l.source);
      if (!power.count(src.polygon) || l.interpolationError < 0) continue;
      const Element& rec = mesh.element(l.receiver);
      const int o = static_cast<int>(rec.origin);
      ++all[o];
      const double misplaced = runScene.materialOf(src.polygon).emission.maxComponent() * l.interpolationError * rec.area;
      if (misplaced < so.srcEps * power[src.polygon]) continue;
      ++want[o];
      if (!mesh.canSubdivide(l.receiver)) {
        ++blocked[o];
        blockedErr[o] += misplaced;
      }
    }
    const char* on[4] = {"regular", "dm-face", "fill", "cluster"};
    std::printf("source links on the receiver's origin: origin,links,above_eps_src,of_them_unsplittable(A_eps)\n");
    for (int o = 0; o < 4; ++o) std::printf("  %s,%ld,%ld,%ld\n", on[o], all[o], want[o], blocked[o]);
  }
  if (run.sources() && dump[3] >= dump[0]) {
    const Mesh& mesh = run.mesh();
    std::vector<uint8_t> seen(mesh.vertexCount(), 0);
    std::printf("leaf vertices in the box: polygon,x,y,z,E_direct (exact, W/m2)\n");
    for (int e : mesh.leaves()) {
      const Element& el = mesh.element(e);
      for (int k = 0; k < el.cornerCount; ++k) {
        const int v = el.corners[k];
        const Vec3& x = mesh.vertex(v);
        if (seen[v] || x.x < dump[0] || x.x > dump[3] || x.y < dump[1] || x.y > dump[4] || x.z < dump[2] || x.z > dump[5]) continue;
        seen[v] = 1;
        double f = 0;
        for (int light : runScene.lights)
          f += runScene.materialOf(light).emission.maxComponent() *
               run.sources()->evaluate(x, runScene.polygons[el.polygon].normal, el.polygon, light, 0).formFactor;
        std::printf("  %d,%.5f,%.5f,%.5f,%.5f\n", el.polygon, x.x, x.y, x.z, f);
      }
    }
  }
  std::vector<std::pair<double, std::string>> byRegion;
  std::map<std::string, std::array<double, 3>> acc;  // err, pixels, Σ direct / Σ exact numerator
  std::map<std::string, double> accExact;
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].empty()) continue;
    auto& a = acc[objects[i]];
    a[0] += d2[i];
    a[1] += 1;
    a[2] += direct.pixels[i].sum();
    accExact[objects[i]] += exact.pixels[i].sum();
  }
  for (const auto& [name, a] : acc) byRegion.emplace_back(a[0], name);
  std::sort(byRegion.rbegin(), byRegion.rend());
  std::printf("by region (largest share first): region,pixels,share_of_E_direct2,rms8,direct_over_exact\n");
  for (size_t k = 0; k < std::min<size_t>(byRegion.size(), 25); ++k) {
    const auto& a = acc[byRegion[k].second];
    const double ex = accExact[byRegion[k].second];
    std::printf("  %s,%.0f,%.4f,%.3f,%.4f\n", byRegion[k].second.c_str(), a[1], total > 0 ? a[0] / total : 0,
                std::sqrt(a[0] / (3 * a[1])), ex > 0 ? a[2] / ex : 0.0);
  }
  return 0;
}
