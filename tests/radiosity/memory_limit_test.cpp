// SolverOptions::memoryLimitBytes: a run over its memory limit stops refining, keeps a consistent
// solution (the iteration's solve completes) and says so in its statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "radiosity/solver.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

/// A lit floor under a square light, with a blocker between them: refinement has shadows to resolve.
Scene litFloor() {
  Scene s;
  const int white = addMaterial(s, Rgb(0.6));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(10.0));
  addRectZ(s, 0, 1, 0, 1, 0, true, white);
  addRectZ(s, 0.3, 0.6, 0.3, 0.6, 0.4, false, white);
  addRectZ(s, 0.3, 0.6, 0.3, 0.6, 0.4001, true, white);
  addRectZ(s, 0.4, 0.6, 0.4, 0.6, 1, false, lamp);
  return s;
}

SolverOptions options() {
  SolverOptions o;
  o.bfEps = 1e-4;
  o.minArea = 1e-4;
  o.rays = 8;
  o.progress = false;
  return o;
}

struct Result {
  size_t links = 0;
  int leaves = 0;
  SolverStats stats;
  bool ok = false;
  double minB = 0;
  bool finite = true;
  Rgb power;
};

Result solve(uint64_t limit, bool clustering) {
  Scene s = litFloor();
  Mesh mesh = Mesh::fromScene(s, 1e-4);
  RayCaster caster(s);
  SolverOptions o = options();
  o.memoryLimitBytes = limit;
  o.clustering = clustering;
  Solver solver(mesh, caster, o);
  solver.run();
  Result r;
  r.links = solver.links().size() + solver.clusterLinks().size();
  r.leaves = solver.mesh().leafCount();
  r.stats = solver.stats();
  r.ok = solver.invariants().ok();
  r.power = solver.totalPower();
  r.minB = 1e300;
  for (const Rgb& b : solver.vertexRadiosity()) {
    for (double c : {b.r, b.g, b.b}) {
      r.finite = r.finite && std::isfinite(c);
      r.minB = std::min(r.minB, c);
    }
  }
  return r;
}

}  // namespace

TEST(MemoryLimit, TinyLimitStopsRefinementWithAConsistentSolution) {
  for (bool clustering : {false, true}) {
    SCOPED_TRACE(clustering ? "clustering" : "no clustering");
    const Result unlimited = solve(0, clustering);
    const Result limited = solve(1, clustering);  // one byte: passed at the first check
    EXPECT_FALSE(unlimited.stats.memoryLimited);
    EXPECT_EQ(unlimited.stats.memoryLimitBytes, 0u);
    EXPECT_TRUE(limited.stats.memoryLimited);
    EXPECT_EQ(limited.stats.memoryLimitBytes, 1u);
    EXPECT_EQ(limited.stats.memoryLimitedIteration, 1);
    EXPECT_EQ(limited.stats.iterations.size(), 1u);  // stopped after the first iteration's solve
    EXPECT_FALSE(limited.stats.converged);
    EXPECT_GT(limited.stats.residentAtLimitMiB, 0);
    EXPECT_GT(unlimited.stats.iterations.size(), 1u);
    EXPECT_LT(limited.links, unlimited.links);
    EXPECT_LT(limited.leaves, unlimited.leaves);
    // The solve ran to convergence on the links there are: a consistent, physical solution.
    EXPECT_TRUE(limited.ok);
    EXPECT_TRUE(limited.finite);
    EXPECT_GE(limited.minB, 0);
    EXPECT_GT(limited.power.g, 0);
    // The power differs from the refined solution's only by the coarser transfer estimates.
    EXPECT_NEAR(limited.power.g, unlimited.power.g, 0.1 * unlimited.power.g);
  }
}

TEST(MemoryLimit, AGenerousLimitChangesNothing) {
  const Result unlimited = solve(0, false);
  const Result generous = solve(uint64_t(1) << 50, false);
  EXPECT_FALSE(generous.stats.memoryLimited);
  EXPECT_EQ(generous.links, unlimited.links);
  EXPECT_EQ(generous.leaves, unlimited.leaves);
  EXPECT_EQ(generous.power.g, unlimited.power.g);
}

TEST(MemoryLimit, ProcessWideLimitAppliesWhenTheOptionsHaveNone) {
  setMemoryLimitBytes(1);
  const Result limited = solve(0, false);
  setMemoryLimitBytes(0);
  EXPECT_TRUE(limited.stats.memoryLimited);
  EXPECT_EQ(limited.stats.memoryLimitBytes, 1u);
}
