// The investigation harness: ε_BF tuning, configuration names.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene.h"
#include "study/study.h"

using namespace penumbra;

namespace {

TEST(Study, ConfigurationNamesRoundTrip) {
  for (const char* name : {"QT/RT", "QT/exact", "QT/BP", "DM/RT", "DM/BP"}) {
    const auto c = parseConfiguration(name);
    ASSERT_TRUE(c.has_value()) << name;
    EXPECT_EQ(c->name(), name);
  }
  EXPECT_EQ(parseConfiguration("qt/rt")->name(), "QT/RT");
  EXPECT_FALSE(parseConfiguration("QT/XX").has_value());
  EXPECT_FALSE(parseConfiguration("QTRT").has_value());
  EXPECT_EQ(configSlug(*parseConfiguration("QT/exact")), "qt_exact");
  // The paper's table, in its order; every name round-trips through the choices' own names.
  std::vector<std::string> names;
  for (const Configuration& c : tableConfigurations()) names.push_back(c.name());
  EXPECT_EQ(names, (std::vector<std::string>{"QT/RT", "QT/exact", "QT/BP", "DM/RT", "DM/BP"}));
  for (const std::string& m : meshNames()) EXPECT_EQ(meshName(*parseMeshChoice(m)), m);
  for (const std::string& v : visibilityNames()) EXPECT_EQ(visibilityName(*parseVisibilityChoice(v)), v);
  EXPECT_EQ(parseMeshChoice("DM"), MeshChoice::kDm);
  EXPECT_FALSE(parseMeshChoice("qt").has_value());
  EXPECT_FALSE(parseVisibilityChoice("rt").has_value());
}

TEST(Study, TuningBracketsAndBisects) {
  // A decreasing step function like a leaf count: leaves(ε) = floor(1000 / ε^0.7).
  auto leaves = [](double eps) { return static_cast<long>(std::floor(1000 / std::pow(eps, 0.7))); };
  for (long target : {50L, 900L, 20000L, 1000000L}) {
    const TuneResult t = tuneBfEps(leaves, target, 1.0, 0.05, 30);
    EXPECT_TRUE(t.matched) << target;
    EXPECT_LE(std::fabs(static_cast<double>(t.leaves - target)), 0.05 * target) << target;
    EXPECT_EQ(t.leaves, leaves(t.bfEps));
  }
  // With too few runs allowed it says so instead of pretending.
  const TuneResult t = tuneBfEps(leaves, 1000000, 1.0, 0.001, 2);
  EXPECT_FALSE(t.matched);
  EXPECT_EQ(t.runs, 2);
}

TEST(Study, TuningReachesTheTargetOnARealScene) {
  // The Cornell box with QT/RT: tune to 600 leaves ±5% from the scene's own ε_BF.
  const Scene scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell_box/cornell_box.json");
  const RayCaster caster(scene);
  SolverOptions base = sceneSolverOptions(scene);
  base.progress = false;
  base.minArea = 1e-4;
  // Every link by ε_BF, the one parameter tuned here: with the scene's ε_src (issue 14) the light's own
  // links alone make 1085 leaves, whatever ε_BF is
  base.srcEps = 0;
  const Configuration qtrt = *parseConfiguration("QT/RT");
  auto leavesFor = [&](double eps) {
    SolverOptions o = base;
    o.bfEps = eps;
    ConfiguredRun run(scene, caster, qtrt, o);
    run.run();
    return static_cast<long>(run.mesh().leafCount());
  };
  const TuneResult t = tuneBfEps(leavesFor, 600, base.bfEps, 0.05, 14);
  EXPECT_TRUE(t.matched) << t.leaves << " leaves at ε " << t.bfEps << " after " << t.runs << " runs";
  EXPECT_NEAR(static_cast<double>(leavesFor(t.bfEps)), 600, 30);  // deterministic: the same count again
}

}  // namespace
