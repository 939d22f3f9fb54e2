// Filtered exact predicates against an independent exact oracle: GMP rationals (every double is a
// rational, so mpq arithmetic on them is exact).
#include <gmp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

}  // namespace
}  // namespace penumbra
