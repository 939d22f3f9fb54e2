// The study's measurements against a noisy truth: E_true recovers the error against the noise-free image,
// and the split of a solution image into direct and indirect parts.
#include "study/truth.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "geometry/form_factor.h"
#include "reference/path_tracer.h"
#include "reference/reference.h"
#include "render/camera.h"
#include "render/compare.h"
#include "scene/scene.h"
#include "support/build_scene.h"

using namespace penumbra;

namespace {

/// Box–Muller standard normal.
double normal(Rng& rng) {
  const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

}  // namespace

// A smooth "true" image T, a solution A = T × (1 + 3 % ripple), and a truth estimate R = T + N(0, σ²)
// whose σ is known per pixel: E(A, R)² ≈ E(A, T)² + σ_E², so E_true of A against R must equal E(A, T)
// within a few of its stated standard errors (3: a false failure ~0.3 %, seed fixed), while the raw E
// is visibly biased upwards.
TEST(Truth, DebiasedErrorRecoversTheNoiseFreeError) {
  const int w = 160, h = 120;
  Image t(w, h), a(w, h), r(w, h), sigma(w, h);
  Rng rng(42);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = 0.02 + 0.1 * (x + 2.0 * y) / (w + 2.0 * h);  // mid-grey at exposure 2.8
      const Rgb tv(v, 0.9 * v, 0.8 * v);
      t.at(x, y) = tv;
      a.at(x, y) = tv * (1 + 0.03 * std::sin(0.2 * x) * std::cos(0.15 * y));
      const Rgb s = tv * 0.03;
      sigma.at(x, y) = s;
      r.at(x, y) = Rgb(tv.r + s.r * normal(rng), tv.g + s.g * normal(rng), tv.b + s.b * normal(rng));
    }
  const double exposure = 2.8;
  const double exact = compareImages(a, t, exposure).l2Srgb8;
  const DebiasedError d = debiasedError(a, r, sigma, exposure);
  std::printf("  E(A,T) %.4f; against the noisy truth E %.4f, σ_E %.4f, E_true %.4f ± %.4f\n", exact, d.e, d.sigmaE,
              d.eTrue, d.eTrueSigma);
  EXPECT_GT(d.e - exact, 5 * d.eTrueSigma) << "the test needs a noise bias to remove";
  // 8-bit rounding of both images is not in the delta method: allow 0.05 of a level besides the 3 σ
  EXPECT_NEAR(d.eTrue, exact, 3 * d.eTrueSigma + 0.05);
}

// A solution equal to the truth in the mean has E_true near 0 however noisy the truth.
TEST(Truth, DebiasedErrorOfTheTruthItselfIsNearZero) {
  const int w = 100, h = 100;
  Image t(w, h), r(w, h), sigma(w, h);
  Rng rng(7);
  for (size_t i = 0; i < t.pixels.size(); ++i) {
    t.pixels[i] = Rgb(0.05);
    sigma.pixels[i] = Rgb(0.004);
    r.pixels[i] = Rgb(0.05 + 0.004 * normal(rng), 0.05 + 0.004 * normal(rng), 0.05 + 0.004 * normal(rng));
  }
  const DebiasedError d = debiasedError(t, r, sigma, 2.8);
  EXPECT_GT(d.sigmaE, 2.0);  // several 8-bit levels of noise
  EXPECT_LT(d.eTrue, 0.3 * d.sigmaE);
}

// The ratio image is white where the image equals the truth, saturated red at +10 %, blue at −10 %,
// and black outside every region.
TEST(Truth, RatioImageColours) {
  Image t(3, 1), a(3, 1);
  t.pixels = {Rgb(1), Rgb(1), Rgb(1)};
  a.pixels = {Rgb(1), Rgb(1.2), Rgb(0.5)};
  const std::vector<int> regions = {0, 1, 2};
  const std::vector<uint8_t> q = ratioImage(a, t, regions, 0);
  EXPECT_EQ((std::vector<uint8_t>{255, 255, 255, 255, 0, 0, 0, 0, 255}), q);
  const std::vector<uint8_t> none = ratioImage(a, t, {-1, -1, -1}, 0);
  EXPECT_EQ(std::vector<uint8_t>(9, 0), none);
}

namespace {

/// A camera inside the unit box looking at the corner (1, 1, 0): floor, two walls and their corners.
CameraDesc boxCamera() {
  return {.position = {0.2, 0.25, 0.8}, .lookAt = {0.9, 0.85, 0.15},
          .up = {0, 0, 1}, .fovYDeg = 70, .width = 48, .height = 36};
}

/// The mean of an image's green channel (the closed boxes are grey).
double meanGreen(const Image& img) {
  double sum = 0;
  for (const Rgb& p : img.pixels) sum += p.g;
  return sum / static_cast<double>(img.pixels.size());
}

SolverOptions boxOptions() {
  SolverOptions o;
  o.bfEps = 1e-3;
  o.minArea = 1e-3;
  o.tolerance = 1e-6;
  o.maxIterations = 30;
  o.progress = false;
  return o;
}

}  // namespace

// The furnace: every face of a closed box emits Ke = 1 with ρ = 0.5, so B = Ke / (1 − ρ) = 2 everywhere
// and the light reflected at any point is ρ (B − Ke) / π = 0.5 / π, whatever the directions sampled: the
// final gather's normalisation (cosine density, emission left out, no ray escapes a closed box). The
// solver's leaf B is uniform to its energy balance (0.1 %, Solver.ClosedBoxEnergyBalanceAtEveryBfEps),
// so the image mean is within 0.2 %; single pixels within 5 %: the displayed B the rays hit (the vertex
// gather's values, interpolated) is 0.5 % off 2 over most of the box and up to 4 % near its edges
// (measured: 3.9 % at worst, 16 rays per pixel).
TEST(FinalGather, FurnaceReflectsRhoTimesTheOthersRadiosity) {
  Scene s = penumbra::testing::closedBox(0.5, 1.0);
  for (Material& m : s.materials) m.emission = Rgb(1.0);
  s.lights.clear();
  for (size_t i = 0; i < s.polygons.size(); ++i) s.lights.push_back(static_cast<int>(i));
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  Solver solver(mesh, caster, boxOptions());
  solver.run();
  RenderOptions ro;
  ro.samplesPerAxis = 1;
  const Image img = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 4);
  const double expected = 0.5 / M_PI;
  double worst = 0;
  for (const Rgb& p : img.pixels) worst = std::max(worst, std::abs(p.g / expected - 1));
  EXPECT_NEAR(meanGreen(img), expected, 2e-3 * expected);
  EXPECT_LT(worst, 0.05);
  // Two bounces: the vertices re-gather what the rays hit, and keep their own emission and the light
  // gathered from emitters: still B = 2 everywhere, the same mean
  const Image two = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 4, 2);
  EXPECT_NEAR(meanGreen(two), expected, 2e-3 * expected);
  // The vertex pass with fewer rays (2×2 per vertex point, the pixel pass 4×4): unbiased at any count, and
  // in the furnace every hit returns the same B, so the mean is still exact to the solution's balance; the
  // pass's own points and time are reported
  GatherStats stats;
  const Image fewer = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 4, 2, false, 2, &stats);
  EXPECT_NEAR(meanGreen(fewer), expected, 2e-3 * expected);
  long ring = 0;
  for (int e : mesh.leaves()) ring += static_cast<long>(mesh.leafBoundaries().of(e).size());
  EXPECT_EQ(stats.vertexPoints, ring);
  EXPECT_GT(stats.pixelSeconds, 0);
  // The hits' direct light by a shadow ray to each of the six emitters instead of the display's: the same
  // B − Ke = ρ (Σ F B_reflected) + ρ E_direct = 1 at every hit. Tolerance 1 %: one area sample per light
  // and hit, 48×36 points × 16 rays.
  const Image hits = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 4, 1, true);
  EXPECT_NEAR(meanGreen(hits), expected, 1e-2 * expected);
}

// A closed box lit by its ceiling tile: the final gather and the solution's own links are two estimates
// of the same interreflected light, and in a closed box of large unoccluded elements the links are
// accurate (its energy balance), so the two image means agree. Tolerance 2 %: the gather's own noise
// averages out over 48×36×4 sample points × 64 rays (≪ 0.5 %); what differs is the links' quadrature and
// the mesh's interpolation at the corners against the gather at each point (measured below 1 %). The
// image is deterministic: a second render gives the same pixels.
TEST(FinalGather, AgreesWithTheLinksInAClosedBox) {
  const Scene s = penumbra::testing::closedBox(0.5, 9.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  Solver solver(mesh, caster, boxOptions());
  solver.run();
  RenderOptions ro;
  ro.samplesPerAxis = 2;
  const Image gather = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 8);
  const Image links = solutionIndirectImage(s, caster, solver, boxCamera(), ro);
  double g = 0, l = 0;
  for (size_t i = 0; i < gather.pixels.size(); ++i) g += gather.pixels[i].g, l += links.pixels[i].g;
  std::printf("  final gather / links: %.5f\n", g / l);
  EXPECT_GT(l, 0);
  EXPECT_NEAR(g / l, 1.0, 0.02);
  const Image again = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 8);
  EXPECT_EQ(0, std::memcmp(gather.pixels.data(), again.pixels.data(), gather.pixels.size() * sizeof(Rgb)));
  // With the hits' direct light from shadow rays (the study's default): the same light, estimated at
  // the hits (one area sample of the tile per ray), and still deterministic
  const Image hits = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 8, 1, true);
  double h = 0;
  for (const Rgb& p : hits.pixels) h += p.g;
  std::printf("  final gather with the direct light at its hits / links: %.5f\n", h / l);
  EXPECT_NEAR(h / l, 1.0, 0.02);
  const Image hitsAgain = finalGatherIndirectImage(s, caster, solver, boxCamera(), ro, 8, 1, true);
  EXPECT_EQ(0, std::memcmp(hits.pixels.data(), hitsAgain.pixels.data(), hits.pixels.size() * sizeof(Rgb)));
}

// HitDirectLight against ARCHITECTURE §7's occluder configuration (source [−1,1]² at z = 2 facing down,
// occluder [−¼,¼]² at z = 1): at the origin F = 0.165979, at (0.6, 0.3, 0) 0.175585. The estimate is
// unbiased, so the mean of 200 000 is within 3 of its standard error (seed fixed); and where the light is
// unoccluded (a point beside the occluder's shadow) every single estimate is the exact form factor.
TEST(HitDirectLight, OccluderConfigurationWithinThreeSigma) {
  Scene s;
  const int grey = penumbra::testing::addMaterial(s, Rgb(0.5));
  const int lamp = penumbra::testing::addMaterial(s, Rgb(0), Rgb(1));
  penumbra::testing::addRectZ(s, -1, 1, -1, 1, 2, false, lamp);
  penumbra::testing::addRectZ(s, -0.25, 0.25, -0.25, 0.25, 1, true, grey);
  penumbra::testing::addRectZ(s, -3, 3, -3, 3, 0, true, grey);
  s.lights = {0};
  const RayCaster caster(s);
  const HitDirectLight light(s, caster);
  Rng rng(12);
  for (const auto& [x, expected] : {std::pair{Vec3{0, 0, 0}, 0.165979}, std::pair{Vec3{0.6, 0.3, 0}, 0.175585}}) {
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const double e = light.irradiance(2, x, {0, 0, 1}, rng).g;
      sum += e, sum2 += e * e;
    }
    const double mean = sum / n, sigma = std::sqrt((sum2 / n - mean * mean) / n);
    std::printf("  E_direct at (%g %g): %.6f ± %.6f (expected %.6f)\n", x.x, x.y, mean, sigma, expected);
    EXPECT_GT(sigma, 0);
    EXPECT_LT(sigma, 0.01 * expected);
    EXPECT_NEAR(mean, expected, 3 * sigma);
  }
  // Beside the shadow (far from the axis, the occluder out of every line to the light): exact
  const double fu = pointPolygonFormFactorClipped({2.5, 0, 0}, {0, 0, 1}, s.polygons[0].vertices);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(light.irradiance(2, {2.5, 0, 0}, {0, 0, 1}, rng).g, fu);
}

namespace {

/// closedBox(0.7, 9) with a slit standing on its floor: plate A's face at x = 0.45 facing +x and plate B's
/// at x = 0.47 facing −x (a 2 cm gap), both 0.3 deep (y 0.5 … 0.8) and 0.4 high, open at the front
/// (y = 0.5), the back and the top, under the ceiling's lamp. Returns A's polygon.
int addSlit(Scene& s) {
  const int grey = penumbra::testing::addMaterial(s, Rgb(0.7));
  const int a = penumbra::testing::addPolygon(s, {{0.45, 0.5, 0}, {0.45, 0.8, 0}, {0.45, 0.8, 0.4}, {0.45, 0.5, 0.4}}, grey);
  penumbra::testing::addPolygon(s, {{0.47, 0.5, 0}, {0.47, 0.5, 0.4}, {0.47, 0.8, 0.4}, {0.47, 0.8, 0}}, grey);
  return a;
}

/// From the front right, into the slit: plate A's face shows its first ~3 cm behind the opening.
CameraDesc slitCamera() {
  return {.position = {0.75, 0.1, 0.3}, .lookAt = {0.45, 0.51, 0.2},
          .up = {0, 0, 1}, .fovYDeg = 12, .width = 64, .height = 48};
}

}  // namespace

// Between close parallel faces the interreflected light varies over the gap's width, far less than a leaf
// (here 2 cm against leaves of a few cm), and what the fine solution's links and vertex values give there
// is dark: a pixel's gather rays that hit the opposite face take vertex values gathered a quarter of the way
// into its leaves (their own hits taking the links' light) and interpolated. The pixels of A near the
// opening come out 5 % dark of the path-traced truth that way (measured 0.950; the books' slits,
// docs/results.md session 11). Gathering again at short hits (ShortHitGather) moves the links' light one
// level further per level: measured 0.980 with one level, 1.006 with two. Tolerances: the truth's σ on the
// region's mean is 0.5 % (printed) and the gathers' noise below that, so two levels are within 2 %
// (4 σ of the truth), one level at least half-way from the plain gather to 1, the plain gather beyond 3 %.
TEST(FinalGather, ShortHitsInASlitAgreeWithThePathTracer) {
  Scene s = penumbra::testing::closedBox(0.7, 9.0);
  const int a = addSlit(s);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  Solver solver(mesh, caster, boxOptions());
  solver.run();
  const CameraDesc cam = slitCamera();
  // The truth
  const PathTracer tracer(s, caster);
  ReferenceOptions ro;
  ro.samplesPerBatch = 16;
  ro.batches = 16;
  const ReferenceImage truth = renderReference(tracer, cam, ro);
  // A's pixels (their centres)
  const Camera camera(cam);
  std::vector<size_t> region;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Hit h = caster.closestHit(camera.position(), camera.direction(x + 0.5, y + 0.5));
      if (h.polygon == a) region.push_back(static_cast<size_t>(y) * cam.width + x);
    }
  ASSERT_GT(region.size(), 200u);
  double t = 0, t2 = 0;
  for (size_t i : region) {
    t += truth.mean.pixels[i].g;
    t2 += truth.sigma.pixels[i].g * truth.sigma.pixels[i].g;
  }
  std::printf("  slit face: %zu px, the truth's σ of their mean %.4f\n", region.size(), std::sqrt(t2) / t);
  EXPECT_LT(std::sqrt(t2) / t, 0.006);
  // The exact direct light by 64 shadow rays per pixel sample (HitDirectLight: unbiased)
  RenderOptions render;
  render.samplesPerAxis = 2;
  const HitDirectLight lights(s, caster);
  const Image direct = renderImage(s, caster, cam, render, [&](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    Rng rng(mixSeed(std::bit_cast<uint64_t>(sp.point.x), std::bit_cast<uint64_t>(sp.point.y),
                    std::bit_cast<uint64_t>(sp.point.z)));
    Rgb e;
    for (int k = 0; k < 64; ++k) e += lights.irradiance(sp.polygon, sp.point, sp.normal, rng);
    return s.materialOf(sp.polygon).reflectance * e / (64 * M_PI);
  });
  const auto ratio = [&](const ShortHitGather& shortHits) {
    const Image indirect = finalGatherIndirectImage(s, caster, solver, cam, render, 8, 2, true, 4, nullptr, shortHits);
    double r = 0;
    for (size_t i : region) r += direct.pixels[i].g + indirect.pixels[i].g;
    return r / t;
  };
  const double plain = ratio({}), one = ratio({1.0, 4, 1}), two = ratio({1.0, 4, 2});
  std::printf("  reference / truth: vertex values at every hit %.4f; gathered at short hits, 1 level %.4f, 2 levels %.4f\n",
              plain, one, two);
  EXPECT_LT(plain, 0.97);
  EXPECT_GT(one, plain + 0.5 * (1 - plain));
  EXPECT_NEAR(two, 1.0, 0.02);
}

// The pixel pass's rays shared out between a pixel's samples (PixelStrata, gatherSubCell): in every cell
// of the ray grid the n² samples of a pixel take the n² sub-cells exactly once (so the pixel's rays are
// one stratification, n × the ray grid per axis), and each sample alone takes every sub-cell equally
// often over many pixels (so each sample's estimate stays unbiased). 2 000 pixels × 16 cells: each of a
// sample's n² sub-cells is expected 32 000 / n² times; the tolerance, 5 binomial standard deviations
// (√(N p (1 − p)) ≤ 179 at n = 2), fails by chance with probability below 1e-5 per count (seeds fixed).
TEST(FinalGather, PixelSamplesShareOutTheRayCells) {
  for (const int n : {2, 3, 4}) {
    const int n2 = n * n, cells = 16, pixels = 2000;
    std::vector<long> firstSample(static_cast<size_t>(n2), 0);
    for (int p = 0; p < pixels; ++p) {
      const uint64_t pixelSeed = mixSeed(7, 0x7374726174ULL, static_cast<uint64_t>(p));
      std::vector<Rng> streams(static_cast<size_t>(n2), Rng(pixelSeed));
      for (int c = 0; c < cells; ++c) {
        std::vector<int> taken(static_cast<size_t>(n2), 0);
        for (int k = 0; k < n2; ++k) {
          const Vec2 sub = gatherSubCell(streams[static_cast<size_t>(k)], k, n);
          ASSERT_GE(sub[0], 0);
          ASSERT_LT(sub[0], n);
          ASSERT_GE(sub[1], 0);
          ASSERT_LT(sub[1], n);
          const int index = static_cast<int>(sub[1]) * n + static_cast<int>(sub[0]);
          ++taken[static_cast<size_t>(index)];
          if (k == 0) ++firstSample[static_cast<size_t>(index)];
        }
        for (int t : taken) ASSERT_EQ(t, 1) << "n " << n << " pixel " << p << " cell " << c;
      }
    }
    const double expected = static_cast<double>(pixels) * cells / n2;
    const double sd = std::sqrt(expected * (1 - 1.0 / n2));
    for (long count : firstSample) EXPECT_NEAR(static_cast<double>(count), expected, 5 * sd) << "n " << n;
  }
}

// The same sharing in the image: in the closed box lit by its ceiling tile, the gather at 4 × 4 pixel
// samples of 2 × 2 rays each (a pixel's 64 rays one 8 × 8 stratification, above) agrees in the mean with
// the solution's links like AgreesWithTheLinksInAClosedBox (2 %: the links' quadrature and interpolation
// at the corners, measured below 1 % there), and its pixels are less noisy than the mean of 16 gathers
// with other seeds at one sample of 2 × 2 rays per pixel (the same 64 rays per pixel in 16 independent
// 2 × 2 stratifications: the pass before the sharing). Noise: the RMS difference of horizontally
// neighbouring pixels over the mean, which in the box's smooth light is mostly the gather's noise:
// measured 0.037 against 0.059 (a 2.5-fold cut of the variance); asserted below 0.8 of it, which the
// unshared pass (the same estimator in distribution, ratio 1 ± a few per cent over 1 700 pixel pairs)
// cannot reach.
TEST(FinalGather, SharedPixelStrataKeepTheMeanAndCutTheNoise) {
  const Scene s = penumbra::testing::closedBox(0.5, 9.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  Solver solver(mesh, caster, boxOptions());
  solver.run();
  RenderOptions shared;
  shared.samplesPerAxis = 4;
  const Image gather = finalGatherIndirectImage(s, caster, solver, boxCamera(), shared, 2, 1, true);
  Image independent = gather;
  for (Rgb& p : independent.pixels) p = Rgb();
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    RenderOptions one;
    one.samplesPerAxis = 1;
    one.seed = seed;
    const Image img = finalGatherIndirectImage(s, caster, solver, boxCamera(), one, 2, 1, true);
    for (size_t i = 0; i < img.pixels.size(); ++i) independent.pixels[i] += img.pixels[i] / 16.0;
  }
  shared.samplesPerAxis = 2;
  const Image links = solutionIndirectImage(s, caster, solver, boxCamera(), shared);
  const auto noise = [](const Image& img) {
    double d2 = 0, sum = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x + 1 < img.width; ++x) {
        const double d = img.at(x + 1, y).g - img.at(x, y).g;
        d2 += d * d;
        sum += img.at(x, y).g;
      }
    const double n = static_cast<double>(img.height) * (img.width - 1);
    return std::sqrt(d2 / n) / (sum / n);
  };
  double g = 0, l = 0;
  for (size_t i = 0; i < gather.pixels.size(); ++i) g += gather.pixels[i].g, l += links.pixels[i].g;
  const double ns = noise(gather), ni = noise(independent);
  std::printf("  shared strata: gather / links %.5f; neighbour differences %.4f shared, %.4f in 16 independent "
              "stratifications\n", g / l, ns, ni);
  EXPECT_NEAR(g / l, 1.0, 0.02);
  EXPECT_LT(ns, 0.8 * ni);
}

// regions.csv's truth_sigma (channelSumSigmaOfMean) against the scatter of a second seed: the Cornell
// box's truth twice (seeds 1 and 5, 16 batches × 2 spp, 64 × 64), cut into 2 × 2 tiles (~1 000 lit
// ones); per tile z = (m_1 − m_2) / √(σ_1² + σ_2²) of the tile's mean channel sum. With the right σ the
// mean z² is about 1.07 (each σ estimated from 15 degrees of freedom, Reference.TwoSeeds…) or less (the
// bound is exact only where the channels' errors are fully correlated: the grey walls, not the red and
// green ones); [0.75, 1.3] holds that and the mean's scatter over ~1 000 tiles (±0.05) with room for
// the paths' tails. The channels' σ in quadrature (what regions.csv took before) must come out well
// above it: a path's channels share their noise, so that σ is up to √3 too small (mean z² up to 3).
// Measured: 0.929 with the channel sum's σ, 1.870 in quadrature; the latter asserted above 1.5.
TEST(Truth, RegionSigmaOfTheChannelSumPredictsASecondSeed) {
  Scene s = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell_box/cornell_box.json");
  s.cameras[0].width = 64;
  s.cameras[0].height = 64;
  const RayCaster caster(s);
  const PathTracer tracer(s, caster);
  ReferenceOptions ro;
  ro.samplesPerBatch = 2;
  ro.batches = 16;
  ro.exposure = s.exposure;
  ro.seed = 1;
  const ReferenceImage a = renderReference(tracer, s.cameras[0], ro);
  ro.seed = 5;
  const ReferenceImage b = renderReference(tracer, s.cameras[0], ro);
  auto quadrature = [](const Image& sigma, std::span<const size_t> px) {
    double v = 0;
    for (size_t i : px)
      for (int c = 0; c < 3; ++c) v += sigma.pixels[i][c] * sigma.pixels[i][c];
    return std::sqrt(v) / static_cast<double>(px.size());
  };
  double z2 = 0, z2Quadrature = 0;
  int tiles = 0;
  for (int y = 0; y < 64; y += 2)
    for (int x = 0; x < 64; x += 2) {
      std::vector<size_t> px;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) px.push_back(static_cast<size_t>((y + dy) * 64 + x + dx));
      double ma = 0, mb = 0;
      for (size_t i : px) ma += a.mean.pixels[i].sum(), mb += b.mean.pixels[i].sum();
      ma /= static_cast<double>(px.size()), mb /= static_cast<double>(px.size());
      const double sa = channelSumSigmaOfMean(a.sigma, px), sb = channelSumSigmaOfMean(b.sigma, px);
      if (!(sa > 0 && sb > 0)) continue;  // black background: no noise to predict
      const double d2 = (ma - mb) * (ma - mb);
      z2 += d2 / (sa * sa + sb * sb);
      const double qa = quadrature(a.sigma, px), qb = quadrature(b.sigma, px);
      z2Quadrature += d2 / (qa * qa + qb * qb);
      ++tiles;
    }
  z2 /= tiles, z2Quadrature /= tiles;
  std::printf("  %d tiles: mean z² %.4f with the channel sum's σ, %.4f with the channels' σ in quadrature\n", tiles,
              z2, z2Quadrature);
  EXPECT_GT(tiles, 800);
  EXPECT_GT(z2, 0.75);
  EXPECT_LT(z2, 1.3);
  EXPECT_GT(z2Quadrature, 1.5);
}
