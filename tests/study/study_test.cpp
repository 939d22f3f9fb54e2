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

namespace {

CurveRun curveRun(const char* config, double factor, uint64_t seed, long leaves, double seconds, double eTrue) {
  CurveRun r;
  r.config = *parseConfiguration(config);
  r.factor = factor;
  r.seed = seed;
  r.leaves = leaves;
  r.links = 10 * leaves;
  r.seconds = seconds;
  r.truth.eTrue = eTrue;
  r.truth.eTrueSigma = 0.01;
  r.truth.eDirect = eTrue / 2;
  return r;
}

}  // namespace

TEST(Study, CurveInterpolationIsLinearInLogLog) {
  // E = 100 N^-0.5 at N = 1000 and 4000 (E 3.162 and 1.581): a power law is exact in log-log
  const std::vector<CurveRun> runs = {curveRun("QT/RT", 2, 1, 1000, 1, 100 / std::sqrt(1000.0)),
                                      curveRun("QT/RT", 0.5, 1, 4000, 4, 100 / std::sqrt(4000.0)),
                                      curveRun("DM/BP", 1, 1, 2000, 9, 1.0)};
  const Configuration qtrt = *parseConfiguration("QT/RT");
  const CurvePoint p = interpolateCurve(runs, qtrt, CurveCost::kLeaves, 2000);
  ASSERT_TRUE(p.inRange);
  EXPECT_NEAR(p.eTrue, 100 / std::sqrt(2000.0), 1e-9);
  EXPECT_NEAR(p.eDirect, 50 / std::sqrt(2000.0), 1e-9);
  EXPECT_NEAR(p.eTrueSigma, 0.01, 1e-12);
  EXPECT_EQ(p.seedSpread, 0);
  // 10 % beyond an end is extrapolated on the end segment, further is out of range
  const CurvePoint e = interpolateCurve(runs, qtrt, CurveCost::kLeaves, 4300);
  ASSERT_TRUE(e.inRange);
  EXPECT_NEAR(e.eTrue, 100 / std::sqrt(4300.0), 1e-9);
  EXPECT_FALSE(interpolateCurve(runs, qtrt, CurveCost::kLeaves, 5000).inRange);
  EXPECT_FALSE(interpolateCurve(runs, qtrt, CurveCost::kLeaves, 800).inRange);
  EXPECT_EQ(interpolateCurve(runs, qtrt, CurveCost::kLeaves, 800).xMin, 1000);
  // On T and on links the same curve (T ∝ N here)
  EXPECT_NEAR(interpolateCurve(runs, qtrt, CurveCost::kSeconds, 2).eTrue, 100 / std::sqrt(2000.0), 1e-9);
  EXPECT_NEAR(interpolateCurve(runs, qtrt, CurveCost::kLinks, 20000).eTrue, 100 / std::sqrt(2000.0), 1e-9);
  // Another configuration's runs never enter: DM/BP has one point only
  const CurvePoint d = interpolateCurve(runs, *parseConfiguration("DM/BP"), CurveCost::kLeaves, 2100);
  ASSERT_TRUE(d.inRange);
  EXPECT_EQ(d.eTrue, 1.0);
  EXPECT_FALSE(interpolateCurve(runs, *parseConfiguration("QT/BP"), CurveCost::kLeaves, 2000).inRange);
}

TEST(Study, CurveAveragesSeedsAndReportsTheirSpread) {
  // Two seeds per threshold: the curve runs through their means, the spread is their standard deviation
  const std::vector<CurveRun> runs = {curveRun("QT/RT", 2, 1, 1000, 1, 4.0), curveRun("QT/RT", 2, 2, 1020, 1, 5.0),
                                      curveRun("QT/RT", 1, 1, 2000, 2, 3.0), curveRun("QT/RT", 1, 2, 1980, 2, 3.0)};
  const CurvePoint p = interpolateCurve(runs, *parseConfiguration("QT/RT"), CurveCost::kLeaves, 1010);
  ASSERT_TRUE(p.inRange);
  EXPECT_NEAR(p.eTrue, 4.5, 1e-9);
  EXPECT_NEAR(p.seedSpread, std::sqrt(0.5), 1e-9);
  const CurvePoint q = interpolateCurve(runs, *parseConfiguration("QT/RT"), CurveCost::kLeaves, 1990);
  EXPECT_NEAR(q.eTrue, 3.0, 1e-9);
  EXPECT_NEAR(q.seedSpread, 0, 1e-9);
}

TEST(Study, ParetoFrontKeepsTheRunsNoneBeats) {
  const std::vector<CurveRun> runs = {curveRun("QT/RT", 1, 1, 1000, 1, 5.0), curveRun("QT/BP", 1, 1, 1500, 9, 3.0),
                                      curveRun("DM/RT", 1, 1, 2000, 2, 4.0), curveRun("DM/BP", 1, 1, 900, 3, 6.0),
                                      curveRun("QT/RT", 0.5, 1, 3000, 3, 4.5)};
  std::vector<std::string> n, t;
  for (const CurveRun& r : paretoFront(runs, CurveCost::kLeaves)) n.push_back(r.config.name());
  for (const CurveRun& r : paretoFront(runs, CurveCost::kSeconds)) t.push_back(r.config.name());
  // In N: DM/BP 900 (6.0), QT/RT 1000 (5.0), QT/BP 1500 (3.0); DM/RT 2000 (4.0) and QT/RT 3000 are beaten
  EXPECT_EQ(n, (std::vector<std::string>{"DM/BP", "QT/RT", "QT/BP"}));
  // In T: QT/RT 1 s (5.0), DM/RT 2 s (4.0), QT/BP 9 s (3.0)
  EXPECT_EQ(t, (std::vector<std::string>{"QT/RT", "DM/RT", "QT/BP"}));
}

// The extension of a curve towards the matched T: a curve ending below T* gets the next finer threshold
// (factor ÷ step) until its runs bracket T*, one starting above it the next coarser; none when bracketed,
// at the budget, or where the curve cannot get nearer (no more leaves, or T no longer falling).
TEST(Study, CurveExtensionRunsTowardsTheMatchedT) {
  const Configuration qtrt = *parseConfiguration("QT/RT"), qtbp = *parseConfiguration("QT/BP");
  // QT/RT at factors 4 and 1 (two seeds each): T 1 and 2 s, below T* = 7.4 s
  std::vector<CurveRun> runs = {curveRun("QT/RT", 4, 1, 1000, 1.0, 5.0), curveRun("QT/RT", 4, 2, 1010, 1.2, 5.1),
                                curveRun("QT/RT", 1, 1, 3000, 2.0, 4.0), curveRun("QT/RT", 1, 2, 3050, 2.2, 4.1)};
  std::optional<double> f = nextCurveExtension(runs, qtrt, 7.4, 4, 0, 3);
  ASSERT_TRUE(f.has_value());
  EXPECT_DOUBLE_EQ(*f, 0.25);  // a step finer than the finest
  EXPECT_FALSE(nextCurveExtension(runs, qtrt, 7.4, 4, 3, 3).has_value());  // the budget spent
  // A finer run that reaches T* ends it: the curve brackets T* and is interpolated there
  runs.push_back(curveRun("QT/RT", 0.25, 1, 9000, 8.0, 3.5));
  runs.push_back(curveRun("QT/RT", 0.25, 2, 9100, 7.0, 3.6));
  EXPECT_FALSE(nextCurveExtension(runs, qtrt, 7.4, 4, 1, 3).has_value());
  EXPECT_TRUE(interpolateCurve(runs, qtrt, CurveCost::kSeconds, 7.4).inRange);
  // Below T* still (a larger T*), but the finest threshold added no leaves (A_ε reached): stop
  std::vector<CurveRun> flat = {curveRun("QT/RT", 1, 1, 3000, 2.0, 4.0), curveRun("QT/RT", 0.25, 1, 3040, 2.5, 3.9)};
  EXPECT_FALSE(nextCurveExtension(flat, qtrt, 7.4, 4, 1, 3).has_value());
  // QT/BP starting above T*: a step coarser than the coarsest while its T falls ...
  std::vector<CurveRun> slow = {curveRun("QT/BP", 1, 1, 3000, 20.0, 3.0), curveRun("QT/BP", 0.25, 1, 9000, 40.0, 2.5)};
  f = nextCurveExtension(slow, qtbp, 7.4, 4, 0, 3);
  ASSERT_TRUE(f.has_value());
  EXPECT_DOUBLE_EQ(*f, 4);
  // ... and none once a coarser threshold no longer makes it faster (a floor: its DM's time)
  slow.push_back(curveRun("QT/BP", 4, 1, 1000, 19.0, 4.0));
  EXPECT_FALSE(nextCurveExtension(slow, qtbp, 7.4, 4, 1, 3).has_value());
  // Out of range, the matched-T value names the end that bounds it
  const CurvePoint end = interpolateCurve(slow, qtbp, CurveCost::kSeconds, 7.4);
  EXPECT_FALSE(end.inRange);
  EXPECT_DOUBLE_EQ(end.endX, 19.0);
  EXPECT_DOUBLE_EQ(end.endETrue, 4.0);
  // Another configuration's runs do not count, and a configuration without runs gets nothing
  EXPECT_FALSE(nextCurveExtension(runs, *parseConfiguration("DM/BP"), 7.4, 4, 0, 3).has_value());
}
