// The study's measurements against a noisy truth: E_true recovers the error against the noise-free image,
// and the split of a solution image into direct and indirect parts.
#include "study/truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "render/compare.h"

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
