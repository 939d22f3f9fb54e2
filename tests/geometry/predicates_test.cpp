// Filtered exact predicates against an independent exact oracle: GMP rationals (every double is a
// rational, so mpq arithmetic on them is exact).
#include <gmp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/predicates.h"

namespace penumbra {
namespace {

/// n·(v − x) in exact rationals, rounded toward zero to double (mpq_get_d), and its sign.
struct Exact {
  double value;
  int sign;
};
Exact exactValue(const Vec3& n, const Vec3& x, const Vec3& v) {
  mpq_t sum, a, b;
  mpq_inits(sum, a, b, nullptr);
  for (int i = 0; i < 3; ++i) {
    mpq_set_d(a, v[i]);
    mpq_set_d(b, x[i]);
    mpq_sub(a, a, b);
    mpq_set_d(b, n[i]);
    mpq_mul(a, a, b);
    mpq_add(sum, sum, a);
  }
  const Exact e{mpq_get_d(sum), mpq_sgn(sum)};
  mpq_clears(sum, a, b, nullptr);
  return e;
}

/// Points on or within a few ulps of a plane (the configurations the predicate exists for: a vertex
/// lying in another polygon's plane up to the rounding of its coordinates), at scales 1e-3 … 1e3.
TEST(Predicates, PlaneValueHasTheExactSignAndIsFaithful) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> ulps(-4, 4);
  int zeros = 0, disagreeingDouble = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double scale = std::pow(10.0, 3 * unit(rng));
    Vec3 n = normalize(Vec3{unit(rng), unit(rng), unit(rng)});
    if (trial % 4 == 0) n = {0, 0, 1};  // axis planes: exact zeros
    const Vec3 x{unit(rng) * scale, unit(rng) * scale, unit(rng) * scale};
    // v = x + s·t1 + r·t2 with t1, t2 ⟂ n, rounded, then nudged by a few ulps
    const Vec3 t1 = normalize(cross(n, Vec3{0.3, -0.7, 0.2})), t2 = cross(n, t1);
    Vec3 v = x + t1 * (unit(rng) * scale) + t2 * (unit(rng) * scale);
    for (int i = 0; i < 3; ++i)
      for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1) v[i] = std::nextafter(v[i], k > 0 ? INFINITY : -INFINITY);
    const Exact e = exactValue(n, x, v);
    const double got = planeValue(n, x, v);
    const int side = planeSide(n, x, v);
    ASSERT_EQ(side, e.sign) << trial;
    ASSERT_EQ((got > 0) - (got < 0), e.sign) << trial;
    // Relative error below 2^−26 as documented; within 4 ulps where the exact path answers (mpq_get_d
    // truncates: 1 ulp; the expansion's rounded sum: 2)
    const double ulp = std::nextafter(std::fabs(e.value), INFINITY) - std::fabs(e.value);
    ASSERT_LE(std::fabs(got - e.value), std::max(4 * ulp, 0x1.0p-26 * std::fabs(e.value))) << trial;
    const double d = v.x - x.x, dy = v.y - x.y, dz = v.z - x.z;
    if (std::fabs(got) <= 0x1.0p-20 * (std::fabs(n.x * d) + std::fabs(n.y * dy) + std::fabs(n.z * dz))) {
      ASSERT_LE(std::fabs(got - e.value), 4 * ulp + 1e-300) << trial;
    }
    zeros += e.sign == 0;
    const double naive = dot(n, v - x);
    disagreeingDouble += ((naive > 0) - (naive < 0)) != e.sign;
  }
  // The corpus must exercise the exact path: exact zeros, and signs the plain double evaluation gets wrong
  EXPECT_GT(zeros, 100);
  EXPECT_GT(disagreeingDouble, 500);  // 827 of 20 000 measured
}

TEST(Predicates, PlaneValueFarFromThePlaneIsTheDoubleValue) {
  const Vec3 n{0, 0.6, 0.8}, x{1, 2, 3}, v{4, 5, 7};
  EXPECT_DOUBLE_EQ(planeValue(n, x, v), dot(n, v - x));
  EXPECT_EQ(planeSide(n, x, v), 1);
  EXPECT_EQ(planeSide(n, v, x), -1);
  EXPECT_EQ(planeSide(n, x, x), 0);
}

/// (p1 − p0) × (q1 − q0) in exact rationals.
Exact exactCross(const double p[8]) {
  mpq_t ux, uy, vx, vy, t;
  mpq_inits(ux, uy, vx, vy, t, nullptr);
  const auto diff = [&](mpq_t out, double hi, double lo) {
    mpq_set_d(out, hi);
    mpq_set_d(t, lo);
    mpq_sub(out, out, t);
  };
  diff(ux, p[2], p[0]);
  diff(uy, p[3], p[1]);
  diff(vx, p[6], p[4]);
  diff(vy, p[7], p[5]);
  mpq_mul(ux, ux, vy);
  mpq_mul(uy, uy, vx);
  mpq_sub(ux, ux, uy);
  const Exact e{mpq_get_d(ux), mpq_sgn(ux)};
  mpq_clears(ux, uy, vx, vy, t, nullptr);
  return e;
}

/// Two segments parallel up to the rounding of a rotation (a box's top edge along a light's edge in a
/// rotated scene, stress seed 984: sine 2.5e-16), exactly parallel ones (a scaled copy) and generic ones:
/// the sign is exact and the value within a few ulps of the exact one, where the double evaluation of
/// the same expression has the wrong sign in a good share of the near-parallel cases.
TEST(Predicates, CrossOfDifferencesIsExactOnNearlyParallelSegments) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1, 1);
  int zeros = 0, wrongDoubleSign = 0, nearParallel = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double scale = std::pow(10.0, 3 * unit(rng));
    const double angle = 3.2 * unit(rng), c = std::cos(angle), s = std::sin(angle);
    const double x0 = unit(rng) * scale, y0 = unit(rng) * scale, len = (1 + unit(rng)) * scale;
    double p[8] = {x0, y0, x0 + c * len, y0 + s * len, 0, 0, 0, 0};
    const int kind = trial % 3;
    const double t0 = unit(rng), t1 = t0 + 0.5 + unit(rng), off = kind == 1 ? 0 : unit(rng) * 1e-15 * scale;
    // q on the line of p (kind 0: rotated and rounded, kind 1: a scaled copy along the same double
    // direction, exactly parallel when the rounding allows), or a generic direction (kind 2)
    const double qc = kind == 2 ? std::cos(angle + 1) : c, qs = kind == 2 ? std::sin(angle + 1) : s;
    p[4] = x0 + c * len * t0 - s * off, p[5] = y0 + s * len * t0 + c * off;
    p[6] = p[4] + qc * len * (t1 - t0), p[7] = p[5] + qs * len * (t1 - t0);
    if (kind == 1) p[4] = x0, p[5] = y0, p[6] = x0 + 2 * (p[2] - x0), p[7] = y0 + 2 * (p[3] - y0);
    const Exact e = exactCross(p);
    const double got = crossOfDifferences(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]);
    ASSERT_EQ((got > 0) - (got < 0), e.sign) << trial;
    const double ulp = std::nextafter(std::fabs(e.value), INFINITY) - std::fabs(e.value);
    if (e.sign != 0) {
      ASSERT_LE(std::fabs(got - e.value), 4 * ulp) << trial;
    }
    zeros += e.sign == 0;
    if (kind != 2) {
      ++nearParallel;
      const double naive = (p[2] - p[0]) * (p[7] - p[5]) - (p[3] - p[1]) * (p[6] - p[4]);
      wrongDoubleSign += ((naive > 0) - (naive < 0)) != e.sign;
    }
  }
  std::printf("exact zeros %d, near-parallel %d, wrong sign in doubles %d\n", zeros, nearParallel, wrongDoubleSign);
  EXPECT_GT(zeros, 100);  // the exactly parallel copies (2 × a double difference is exact) are found
  EXPECT_GT(wrongDoubleSign, nearParallel / 10);  // the configurations it exists for: doubles fail there
}

}  // namespace
}  // namespace penumbra
