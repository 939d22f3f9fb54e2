// The solver's link-estimation seam (radiosity/link_estimator.h): the solver asks its estimator for
// every link and for what it can do, and holds no estimate of its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "radiosity/link_estimator.h"
#include "radiosity/solver.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

SolverOptions options() {
  SolverOptions o;
  o.bfEps = 1e-4;
  o.minArea = 1e-3;
  o.tolerance = 1e-6;
  o.maxIterations = 10;
  o.progress = false;
  return o;
}

/// Two parallel unit squares at distance `height`, the upper one a light.
Scene parallelSquares(double height = 1) {
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 1, 0, 1, height, false, emit);
  addRectZ(s, 0, 1, 0, 1, 0, true, recv);
  return s;
}

/// Howell C-11: parallel, directly opposed unit squares at distance c.
double parallelSquaresFormFactor(double c) {
  const double x = 1 / c, x1 = std::sqrt(1 + x * x);
  return 2 / (std::numbers::pi * x * x) *
         (std::log((1 + x * x) / std::sqrt(1 + 2 * x * x)) + 2 * x * x1 * std::atan(x / x1) - 2 * x * std::atan(x));
}

/// Wraps RayLinks, counts the estimates asked for, and may claim to keep sources whole.
class CountingLinks : public LinkEstimator {
 public:
  CountingLinks(const Mesh& mesh, const RayCaster& caster, const SolverOptions& o, bool whole)
      : m_rays(mesh, caster, o), m_whole(whole) {}
  Link estimate(int receiver, int source, LinkCost& cost) const override {
    ++calls;
    return m_rays.estimate(receiver, source, cost);
  }
  bool keepsSourcesWhole() const override { return m_whole; }
  const SourceVisibility* pointVisibility() const override { return nullptr; }
  mutable std::atomic<long> calls{0};

 private:
  RayLinks m_rays;
  bool m_whole;
};

TEST(LinkEstimator, TheSolverEstimatesEveryLinkThroughItsEstimator) {
  // The same estimates through the seam give the same solution, bit for bit, as the solver's own
  // ray links; and every link the solver holds was asked of the estimator.
  const Scene s = parallelSquares();
  RayCaster caster(s);
  Mesh plainMesh = Mesh::fromScene(s, 1e-3);
  Solver plain(plainMesh, caster, options());
  plain.run();
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  CountingLinks links(mesh, caster, options(), false);
  Solver solver(mesh, links, options());
  solver.run();
  ASSERT_EQ(mesh.elementCount(), plainMesh.elementCount());
  for (int e = 0; e < mesh.elementCount(); ++e) EXPECT_EQ(solver.radiosity(e).g, plain.radiosity(e).g) << e;
  EXPECT_GE(links.calls.load(), static_cast<long>(solver.links().size()));
  EXPECT_EQ(solver.stats().rays, plain.stats().rays);
  EXPECT_GT(mesh.element(mesh.root(0)).childCount, 0);  // ray links let the light be split
}

TEST(LinkEstimator, AnEstimatorThatKeepsSourcesWholeKeepsTheLightUnsplit) {
  const Scene s = parallelSquares();
  RayCaster caster(s);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  CountingLinks links(mesh, caster, options(), true);
  Solver solver(mesh, links, options());
  solver.run();
  EXPECT_EQ(mesh.element(mesh.root(0)).childCount, 0);
  EXPECT_GT(mesh.element(mesh.root(1)).childCount, 0);  // refined on the receiver side instead
  // Without point visibility no exact direct irradiance is evaluated
  EXPECT_EQ(solver.stats().sourceEvaluations, 0);
}

TEST(LinkEstimator, EstimateOrSplitStopsEarlyOnlyWhenTheTestSaysSo) {
  // The light's link to the floor takes the near grid; a test that never passes gives the full estimate
  // bit for bit, one that always passes the N-point estimate, marked provisional, with the same rays.
  // (Without the midpoint rule, which the two squares, wholly in front of each other, would take.)
  const Scene s = parallelSquares();
  RayCaster caster(s);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  SolverOptions o = options();
  o.midpointRule = false;
  const RayLinks links(mesh, caster, o);
  const int receiver = mesh.root(1), light = mesh.root(0);
  LinkCost fullCost, keptCost, earlyCost;
  const Link full = links.estimate(receiver, light, fullCost);
  const Link kept = links.estimateOrSplit(receiver, light, [](const Link&) { return false; }, keptCost);
  const Link early = links.estimateOrSplit(receiver, light, [](const Link&) { return true; }, earlyCost);
  EXPECT_FALSE(full.provisional);
  EXPECT_FALSE(kept.provisional);
  EXPECT_EQ(kept.formFactor, full.formFactor);
  EXPECT_EQ(kept.unoccluded, full.unoccluded);
  EXPECT_TRUE(early.provisional);
  EXPECT_EQ(early.cls, full.cls);
  EXPECT_EQ(earlyCost.rays, fullCost.rays);
  // Howell C-11 at distance 1: 0.199825; the N points err by a few per cent here, the grid by less
  EXPECT_NEAR(full.formFactor, 0.199825, 0.01);
  EXPECT_NEAR(early.formFactor, 0.199825, 0.05);
}

TEST(LinkEstimator, MidpointRuleMatchesHowellAtEveryRange) {
  // Parallel unit squares at distance c, wholly in front of each other: the midpoint rule's F against
  // Howell C-11 at the near grid's 6 × 6 (c = 1), 3 × 3 (c = 2.5: r² / (A_p + A_q) = 3.1) and 2 × 2
  // (c = 6: 18). The rule errs high (the kernel is convex over each square) by 4.2e-3, 2.8e-3 and 5.6e-4
  // relative, measured; the bounds are 1.5× those. (On this symmetric pair, where F's gradient over each
  // square is small and its curvature large, the jittered estimate does better: RMS over 32 seeds
  // 2.6e-3, 6.9e-4 and 1.4e-4; over the office's links, where the gradient dominates, the rule was 2–10×
  // better in median: docs/results.md, "Session 13".) No jitter: the seed moves only the rays.
  for (const auto& [c, bound] : {std::pair{1.0, 6.3e-3}, std::pair{2.5, 4.2e-3}, std::pair{6.0, 8.4e-4}}) {
    const Scene s = parallelSquares(c);
    RayCaster caster(s);
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    SolverOptions o = options();
    const RayLinks links(mesh, caster, o);
    LinkCost cost;
    const Link l = links.estimate(mesh.root(1), mesh.root(0), cost);
    const double exact = parallelSquaresFormFactor(c);
    EXPECT_EQ(l.cls, LinkClass::Unoccluded) << c;
    EXPECT_EQ(l.formFactor, l.unoccluded) << c;
    EXPECT_NEAR(l.formFactor, exact, bound * exact) << c;
    EXPECT_GT(l.formFactor, exact) << c;
    EXPECT_EQ(cost.rays, o.rays) << c;  // the rays are still cast (the class needs them)
    o.seed = 12345;
    EXPECT_EQ(RayLinks(mesh, caster, o).estimate(mesh.root(1), mesh.root(0), cost).formFactor, l.formFactor) << c;
  }
}

TEST(LinkEstimator, MidpointRuleIsReciprocal) {
  // A_p F_pq = A_q F_qp to rounding between unequal elements wholly in front of each other: the rule's G
  // is the same symmetric combination of both sides as the jittered one's.
  const Scene s = parallelSquares(2);
  RayCaster caster(s);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  mesh.subdivide(mesh.root(1));
  const RayLinks links(mesh, caster, options());
  LinkCost cost;
  const int light = mesh.root(0), tile = mesh.element(mesh.root(1)).firstChild + 2;
  const Link down = links.estimate(tile, light, cost), up = links.estimate(light, tile, cost);
  const double a = mesh.element(tile).area * down.formFactor, b = mesh.element(light).area * up.formFactor;
  EXPECT_GT(a, 0);
  EXPECT_NEAR(a, b, 1e-12 * a);
}

}  // namespace
