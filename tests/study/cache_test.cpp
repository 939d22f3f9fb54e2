// The study's cache: each entry's key says what its images depend on, so that an experiment on the final
// gather keeps the exact direct image (expensive on books) and the path-traced truth.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "render/compare.h"
#include "scene/scene.h"
#include "study/study.h"

using namespace penumbra;

namespace {

Scene cornellBox() { return loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell_box/cornell_box.json"); }

/// Which keys a change of the options or the scene moves.
struct Moved {
  bool solution, gather, direct, referenceDirect, truth;
};

Moved moved(const StudyCacheKeys& a, const StudyCacheKeys& b) {
  return {a.solution != b.solution, a.gather != b.gather, a.direct != b.direct,
          a.referenceDirect != b.referenceDirect, a.truth != b.truth};
}

void expectMoved(const char* what, const Moved& m, const Moved& expected) {
  EXPECT_EQ(m.solution, expected.solution) << what << ": the fine solution's key";
  EXPECT_EQ(m.gather, expected.gather) << what << ": the final gather's key";
  EXPECT_EQ(m.direct, expected.direct) << what << ": the exact direct image's key";
  EXPECT_EQ(m.referenceDirect, expected.referenceDirect) << what << ": the reference row's direct image's key";
  EXPECT_EQ(m.truth, expected.truth) << what << ": the truth's key";
}

}  // namespace

TEST(StudyCache, KeysSayWhatTheirImagesDependOn) {
  const Scene scene = cornellBox();
  // The reference row at the study's samples (the default, 0, is twice them: below)
  StudyOptions base;
  base.referenceSamples = base.pixelSamples;
  const StudyCacheKeys k0 = studyCacheKeys(scene, base);
  // The same inputs, the same keys; the row at the study's samples shares its direct image
  const StudyCacheKeys again = studyCacheKeys(scene, base);
  expectMoved("nothing", moved(k0, again), {false, false, false, false, false});
  EXPECT_EQ(k0.direct, k0.referenceDirect);
  EXPECT_FALSE(k0.gather.empty());
  {
    // The default: the row at twice the study's samples per axis
    StudyOptions d;
    StudyOptions twice = base;
    twice.referenceSamples = 2 * base.pixelSamples;
    EXPECT_EQ(studyCacheKeys(scene, d).referenceDirect, studyCacheKeys(scene, twice).referenceDirect);
    EXPECT_EQ(studyCacheKeys(scene, d).gather, studyCacheKeys(scene, twice).gather);
  }

  // Every option of the final gather moves the gather's key alone
  const std::vector<std::pair<const char*, std::function<void(StudyOptions&)>>> gatherOptions = {
      {"referenceGather", [](StudyOptions& o) { o.referenceGather = 8; }},
      {"referenceGatherBounces", [](StudyOptions& o) { o.referenceGatherBounces = 1; }},
      {"referenceGatherVertexRays", [](StudyOptions& o) { o.referenceGatherVertexRays = 2; }},
      {"referenceGatherHitDirect", [](StudyOptions& o) { o.referenceGatherHitDirect = false; }},
      {"referenceGatherShortHits", [](StudyOptions& o) { o.referenceGatherShortHits = 1; }},
  };
  for (const auto& [what, change] : gatherOptions) {
    StudyOptions o = base;
    change(o);
    expectMoved(what, moved(k0, studyCacheKeys(scene, o)), {false, true, false, false, false});
  }
  {
    // The levels of the gather at short hits, once it is on
    StudyOptions a = base, b = base;
    a.referenceGatherShortHits = b.referenceGatherShortHits = 1;
    b.referenceGatherShortLevels = 3;
    expectMoved("referenceGatherShortLevels", moved(studyCacheKeys(scene, a), studyCacheKeys(scene, b)),
                {false, true, false, false, false});
  }
  {
    // The reference row's own samples: its gather and its direct image, not the study's direct image
    StudyOptions o = base;
    o.referenceSamples = 4;
    const StudyCacheKeys k = studyCacheKeys(scene, o);
    expectMoved("referenceSamples", moved(k0, k), {false, true, false, true, false});
    EXPECT_NE(k.direct, k.referenceDirect);
    // which is the direct image of a study at those samples
    StudyOptions s = base;
    s.pixelSamples = 4;
    EXPECT_EQ(k.referenceDirect, studyCacheKeys(scene, s).direct);
    // and without a final gather the row is the fine solution's own, at the study's samples
    o.referenceGather = 0;
    o.referenceSamples = 0;
    EXPECT_EQ(studyCacheKeys(scene, o).referenceDirect, k0.direct);
    EXPECT_TRUE(studyCacheKeys(scene, o).gather.empty());
  }
  // The solver's parameters move the solution and its gather, not the direct image or the truth
  {
    StudyOptions o = base;
    o.referenceLevel = 2;
    expectMoved("referenceLevel", moved(k0, studyCacheKeys(scene, o)), {true, true, false, false, false});
    o = base;
    o.referenceRays = 16;
    expectMoved("referenceRays", moved(k0, studyCacheKeys(scene, o)), {true, true, false, false, false});
  }
  // The images' pixel samples and seed move every image's key; the seed the truth's too
  {
    StudyOptions o = base;
    o.pixelSamples = 3;
    // (the row's own samples are given: its direct image stays)
    expectMoved("pixelSamples", moved(k0, studyCacheKeys(scene, o)), {true, true, true, false, false});
    o = base;
    o.seed = 2;
    expectMoved("seed", moved(k0, studyCacheKeys(scene, o)), {true, true, true, true, true});
    o = base;
    o.truthMaxSpp = 128;
    expectMoved("truthMaxSpp", moved(k0, studyCacheKeys(scene, o)), {false, false, false, false, true});
  }
  // What the direct image sees of the scene as loaded: the camera, a vertex, a reflectance, a split
  const std::vector<std::pair<const char*, std::function<void(Scene&)>>> sceneChanges = {
      {"camera position", [](Scene& s) { s.cameras.front().position.x += 1e-3; }},
      {"camera size", [](Scene& s) { s.cameras.front().width /= 2; }},
      {"a vertex", [](Scene& s) { s.polygons.back().vertices.front().y += 1e-6; }},
      {"a reflectance", [](Scene& s) { s.materials[s.polygons.front().material].reflectance[1] *= 0.99; }},
      {"a polygon more", [](Scene& s) { s.polygons.push_back(s.polygons.front()); }},
  };
  for (const auto& [what, change] : sceneChanges) {
    Scene s = scene;
    change(s);
    const StudyCacheKeys k = studyCacheKeys(s, base);
    EXPECT_NE(k.direct, k0.direct) << what;
    EXPECT_EQ(k.truth, k0.truth) << what << " (the truth is keyed by the scene's files)";
  }
}

TEST(StudyCache, AGatherExperimentReusesTheDirectImageAndTheTruth) {
  // A small study of the Cornell box (a 64×48 view, a coarse reference, a few truth samples), run three
  // times on one cache: a second gather recomputes the gather alone, a third run reads everything
  Scene scene = cornellBox();
  scene.cameras.front().width = 64;
  scene.cameras.front().height = 48;
  scene.solver.minArea = 4e-3;  // a coarse reference: its exact visibility (the oracle) is the test's cost
  StudyOptions o;
  o.configs = {*parseConfiguration("QT/RT")};
  o.maxTuningRuns = 2;
  o.referenceLevel = 0;
  o.pixelSamples = 1;
  o.referenceGather = 2;
  o.referenceSamples = 1;  // the study's: one direct image
  o.referenceGatherVertexRays = 2;
  o.truthBatchSpp = 4;
  o.truthMinBatches = 2;
  o.truthMaxSpp = 8;
  o.progress = std::getenv("PENUMBRA_TEST_PROGRESS") != nullptr;
  o.cacheDir = (std::filesystem::path(testing::TempDir()) / "penumbra_study_cache_test").string();
  std::filesystem::remove_all(o.cacheDir);
  const StudyResult first = runStudy(scene, o);
  EXPECT_FALSE(first.reference.fromCache);
  EXPECT_FALSE(first.reference.gatherFromCache);
  EXPECT_FALSE(first.reference.directFromCache);
  EXPECT_FALSE(first.truth.fromCache);

  o.referenceGather = 3;
  o.referenceSamples = 2;
  const StudyResult second = runStudy(scene, o);
  EXPECT_TRUE(second.reference.fromCache);
  EXPECT_FALSE(second.reference.gatherFromCache);
  EXPECT_TRUE(second.reference.directFromCache);
  EXPECT_FALSE(second.reference.referenceDirectFromCache);  // the row's 2×2 samples: computed once
  EXPECT_TRUE(second.truth.fromCache);
  // The cached direct image is the computed one (EXR stores floats: equal to float precision)
  ASSERT_EQ(second.truth.direct.pixels.size(), first.truth.direct.pixels.size());
  for (size_t i = 0; i < first.truth.direct.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(second.truth.direct.pixels[i][c], first.truth.direct.pixels[i][c],
                  1e-6 * std::max(1.0, std::abs(first.truth.direct.pixels[i][c])));
  // The row at 2×2 samples against the study's 1×1: the two direct images differ at edges
  EXPECT_GT(second.reference.pixelSamplingError, 0);
  {
    // which is E between the two direct images, each plus the same gather (the whole image's radiance)
    Image a = second.truth.direct, b = second.reference.direct;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      a.pixels[i] += second.reference.gatherIndirect.pixels[i];
      b.pixels[i] += second.reference.gatherIndirect.pixels[i];
    }
    EXPECT_NEAR(second.reference.pixelSamplingError, compareImages(a, b, scene.exposure).l2Srgb8, 1e-12);
    EXPECT_NEAR(second.reference.pixelSamplingErrorDirect,
                compareImages(second.truth.direct, second.reference.direct, scene.exposure).l2Srgb8, 1e-12);
  }
  EXPECT_EQ(second.reference.samples, 2);
  EXPECT_EQ(second.reference.direct.pixels.size(), first.truth.direct.pixels.size());

  const StudyResult third = runStudy(scene, o);
  EXPECT_TRUE(third.reference.fromCache);
  EXPECT_TRUE(third.reference.gatherFromCache);
  EXPECT_TRUE(third.reference.directFromCache);
  EXPECT_TRUE(third.reference.referenceDirectFromCache);
  EXPECT_TRUE(third.truth.fromCache);
  EXPECT_NEAR(third.reference.truth.eTrue, second.reference.truth.eTrue, 1e-3);
  EXPECT_NEAR(third.reference.pixelSamplingError, second.reference.pixelSamplingError, 1e-9);
  std::filesystem::remove_all(o.cacheDir);
}
