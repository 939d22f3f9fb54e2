// Seeded random scenes: the exact oracle against Monte Carlo with RayCaster shadow rays (not the code
// under test), plus the invariants of every answer.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "geometry/polygon.h"
#include "monte_carlo.h"
#include "support/build_scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;

// 10^6 samples: the standard error is ~3e-4 of F; 4 standard errors fail a correct oracle with
// probability 6e-5 per point (fixed seeds: the outcome is reproducible).
constexpr long kSamples = 1000000;
constexpr double kSigmas = 4;
// Identities between double evaluations of Lambert's formula on the same region: rounding only.
constexpr double kRounding = 1e-12;
// A labelled vertex re-placed by the §4.2 formulas lands on the computed one up to rounding of the
// conversions (coordinates of order 1; near-parallel crossings amplify, hence 1e-7 not 1e-15).
constexpr double kPlacement = 1e-7;

/// A planar convex polygon: `count` points at increasing angles around `centre` in the plane with unit
/// normal `normal`, radii in [0.5, 1] × size; counter-clockwise about `normal`.
std::vector<Vec3> randomConvex(Rng& rng, const Vec3& centre, const Vec3& normal, int count, double size) {
  const Vec3 e1 = anyOrthogonal(normal), e2 = cross(normal, e1);
  std::vector<double> angles;
  for (int k = 0; k < count; ++k) angles.push_back((k + 0.2 + 0.6 * rng.uniform()) * 2 * std::numbers::pi / count);
  std::vector<Vec3> v;
  for (double a : angles) {
    const double r = size * (0.5 + 0.5 * rng.uniform());
    v.push_back(centre + e1 * (r * std::cos(a)) + e2 * (r * std::sin(a)));
  }
  return v;
}

Vec3 randomUnit(Rng& rng) {
  for (;;) {
    const Vec3 v{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
    const double l = length(v);
    if (l > 0.1 && l <= 1) return v / l;
  }
}

struct RandomScene {
  Scene scene;
  int light = -1;
  std::vector<Vec3> points, normals;
};

/// A quad source near z = 2 facing roughly down, 5–40 random triangles and quads between z ≈ 0.3 and
/// 1.7, and receiver points below with random normals (some tilted enough that the light straddles
/// their tangent plane).
RandomScene randomScene(uint64_t seed, int points) {
  RandomScene r;
  Rng rng(seed);
  const int grey = addMaterial(r.scene, Rgb(0.5));
  const int lamp = addMaterial(r.scene, Rgb(0), Rgb(1));
  const Vec3 lightNormal = normalize(Vec3{0.4 * rng.uniform() - 0.2, 0.4 * rng.uniform() - 0.2, -1});
  r.light = addPolygon(r.scene, randomConvex(rng, {0.2 * rng.uniform(), 0.2 * rng.uniform(), 2}, lightNormal, 4, 1.2),
                       lamp);
  const int occluders = 5 + static_cast<int>(rng.uniform() * 36);
  for (int k = 0; k < occluders; ++k) {
    const Vec3 c{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 0.5 + 1.1 * rng.uniform()};
    addPolygon(r.scene, randomConvex(rng, c, randomUnit(rng), rng.uniform() < 0.5 ? 3 : 4, 0.15 + 0.45 * rng.uniform()),
               grey);
  }
  for (int k = 0; k < points; ++k) {
    r.points.push_back({2 * rng.uniform() - 1, 2 * rng.uniform() - 1, -0.3 + 0.4 * rng.uniform()});
    // Two in three normals face the light's side; the rest are tilted up to just below the horizon
    const double minZ = k % 3 == 2 ? -0.2 : 0.5;
    Vec3 nrm;
    do nrm = randomUnit(rng);
    while (nrm.z < minZ);
    r.normals.push_back(nrm);
  }
  return r;
}

/// Invariants of one labelled answer: numbers in range, orientations, and every vertex where its label
/// says it is.
void checkAnswer(const RandomScene& r, const ExactVisibility& vis, const Vec3& x, const Vec3& n,
                 const VisibleSource& v) {
  EXPECT_GE(v.visibleFraction, 0);
  EXPECT_LE(v.visibleFraction, 1);
  EXPECT_GE(v.formFactor, 0);
  EXPECT_LE(v.formFactor, v.unoccludedFormFactor + kRounding);
  // evaluate() (no loops, F(S') − F(U)) agrees with the labelled answer
  const SourceSample s = vis.evaluate(x, n, -1, r.light, 0);
  EXPECT_NEAR(s.formFactor, v.formFactor, kRounding);
  EXPECT_NEAR(s.visibleFraction, v.visibleFraction, 1e-9);
  EXPECT_EQ(s.unoccludedFormFactor, v.unoccludedFormFactor);
  const Vec3 ln = r.scene.polygons[r.light].normal;
  for (const VisiblePolygon& p : v.polygons) {
    EXPECT_GT(0.5 * dot(newellNormal(p.outer.points), ln), 0) << "outer loop not counter-clockwise";
    for (const VisibleLoop& h : p.holes) EXPECT_LT(0.5 * dot(newellNormal(h.points), ln), 0) << "hole not clockwise";
    std::vector<const VisibleLoop*> loops = {&p.outer};
    for (const VisibleLoop& h : p.holes) loops.push_back(&h);
    for (const VisibleLoop* l : loops) {
      ASSERT_EQ(l->labels.size(), l->points.size());
      for (size_t i = 0; i < l->points.size(); ++i) {
        if (l->labels[i].kind == VertexLabel::Kind::kTrace) continue;
        const Vec3 q = testing::instantiate(l->labels[i], r.scene, r.light, x, n);
        EXPECT_LT(distance(q, l->points[i]), kPlacement) << toString(l->labels[i]);
      }
    }
  }
}

TEST(ExactVisibilityRandom, AgreesWithMonteCarloRayCaster) {
  int exactPaths = 0, checked = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const RandomScene r = randomScene(seed, 3);
    const RayCaster caster(r.scene);
    const ExactVisibility vis(r.scene, caster);
    for (size_t k = 0; k < r.points.size(); ++k) {
      const Vec3 &x = r.points[k], &n = r.normals[k];
      const VisibleSource v = vis.visibleSource(x, n, -1, r.light);
      checkAnswer(r, vis, x, n, v);
      const testing::Estimate mc = testing::monteCarloFormFactor(r.scene, &caster, x, n, -1, r.light, kSamples,
                                                                  seed * 100 + k, testing::McVisibility::kRayCaster);
      EXPECT_NEAR(v.formFactor, mc.mean, kSigmas * mc.standardError + 1e-12)
          << "seed " << seed << " point " << k << " polygons " << r.scene.polygons.size();
      exactPaths += v.path == VisibilityPath::kExact;
      ++checked;
    }
  }
  // The scenes are dense enough that most points take the exact path
  EXPECT_GT(exactPaths, checked / 2);
}

TEST(ExactVisibilityRandom, InvariantsOnManyPoints) {
  // No Monte Carlo: many more points, the invariants and label placements only
  for (uint64_t seed = 11; seed <= 40; ++seed) {
    const RandomScene r = randomScene(seed, 20);
    const RayCaster caster(r.scene);
    const ExactVisibility vis(r.scene, caster);
    for (size_t k = 0; k < r.points.size(); ++k) {
      const VisibleSource v = vis.visibleSource(r.points[k], r.normals[k], -1, r.light);
      checkAnswer(r, vis, r.points[k], r.normals[k], v);
    }
  }
}

TEST(ExactVisibilityRandom, ThreadSafeAndDeterministic) {
  const RandomScene r = randomScene(99, 200);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  std::vector<double> serial(r.points.size()), parallel(r.points.size());
  std::vector<VisibleSource> serialLabels(r.points.size()), parallelLabels(r.points.size());
  for (size_t k = 0; k < r.points.size(); ++k) {
    serial[k] = vis.evaluate(r.points[k], r.normals[k], -1, r.light, 0).formFactor;
    serialLabels[k] = vis.visibleSource(r.points[k], r.normals[k], -1, r.light);
  }
  tbb::parallel_for(size_t(0), r.points.size(), [&](size_t k) {
    parallel[k] = vis.evaluate(r.points[k], r.normals[k], -1, r.light, 0).formFactor;
    parallelLabels[k] = vis.visibleSource(r.points[k], r.normals[k], -1, r.light);
  });
  for (size_t k = 0; k < r.points.size(); ++k) {
    EXPECT_EQ(serial[k], parallel[k]);
    EXPECT_TRUE(sameStructure(serialLabels[k], parallelLabels[k]));
    EXPECT_EQ(serialLabels[k].formFactor, parallelLabels[k].formFactor);
  }
  const ExactVisibilityStats st = vis.stats();
  EXPECT_EQ(st.calls, 4 * r.points.size());
  EXPECT_EQ(st.calls, st.none + st.unoccluded + st.umbra + st.exact);
}

}  // namespace
}  // namespace penumbra
