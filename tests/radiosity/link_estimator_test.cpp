// The solver's link-estimation seam (radiosity/link_estimator.h): the solver asks its estimator for
// every link and for what it can do, and holds no estimate of its own.
#include <gtest/gtest.h>

#include <atomic>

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

/// Two parallel unit squares at distance 1, the upper one a light.
Scene parallelSquares() {
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 1, 0, 1, 1, false, emit);
  addRectZ(s, 0, 1, 0, 1, 0, true, recv);
  return s;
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
  const Scene s = parallelSquares();
  RayCaster caster(s);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  const RayLinks links(mesh, caster, options());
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

}  // namespace
