// The completeness check on the shipped scenes: the oracle's labelled structure at random points of every
// face equals the face's backprojection.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "support/built_dm.h"
#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "raycast/ray_caster.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {


DmCheckResult runCheck(const std::string& name, int k) {
  auto b = shipped(name);
  const DmCheckResult r = checkDiscontinuityMesh(*b->dm, {k, 7, 10});
  std::printf("%s: faces %llu points %llu mismatched points %llu faces %llu (area fraction %.3g) excused %llu max dF %.3g; "
              "DM %.3f s (events %.3f, arrangements %.3f, backprojections %.3f), check %.2f s\n",
              name.c_str(), (unsigned long long)r.faces, (unsigned long long)r.points,
              (unsigned long long)r.mismatchedPoints, (unsigned long long)r.mismatchedFaces, r.mismatchedAreaFraction(),
              (unsigned long long)r.excusedPoints, r.maxRelativeFormFactorDiff, b->dm->timings().total,
              b->dm->timings().events, b->dm->timings().arrangements, b->dm->timings().backprojections, r.seconds);
  std::printf("  horizon-equivalent points %llu\n", (unsigned long long)r.horizonEquivalentPoints);
  std::printf("  slivers %llu (area %.3g); max dF at receiver %d face %d (%.6f %.6f %.6f)\n", (unsigned long long)r.sliverFaces,
              r.sliverArea, r.maxDiffReceiver, r.maxDiffFace, r.maxDiffPoint.x, r.maxDiffPoint.y, r.maxDiffPoint.z);
  if (r.maxDiffReceiver >= 0) {
    const Vec3 n = b->scene.polygons[r.maxDiffReceiver].normal;
    const DmFace* f = b->dm->locate(r.maxDiffPoint, r.maxDiffReceiver, b->scene.lights[0]);
    const VisibleSource vs = b->oracle->visibleSource(r.maxDiffPoint, n, r.maxDiffReceiver, b->scene.lights[0]);
    std::printf("  at max dF: bp %.17g oracle %.17g unoccluded %.6g structure %s\n", f ? f->backprojection.formFactor(r.maxDiffPoint, n) : -1.0,
                vs.formFactor, vs.unoccludedFormFactor, structureString(vs).c_str());
  }
  for (const DmCheckMismatch& m : r.mismatches)
    std::printf("  mismatch receiver %d face %d area %.3g at (%.6f %.6f %.6f)\n    face:   %s\n    oracle: %s\n", m.receiver,
                m.face, m.area, m.point.x, m.point.y, m.point.z, m.expected.c_str(), m.found.c_str());
  return r;
}

void expectComplete(const std::string& name, int k) {
  const DmCheckResult r = runCheck(name, k);
  EXPECT_EQ(r.mismatchedPoints, 0u);
  EXPECT_LT(r.maxRelativeFormFactorDiff, 1e-9);
  EXPECT_LT(r.maxFormFactorDiffOfUnoccluded, 1e-12);
}

TEST(DmScenes, Occluder) { expectComplete("occluder", 16); }
TEST(DmScenes, DegenerateContact) { expectComplete("degenerate_contact", 16); }
TEST(DmScenes, DegenerateCoplanar) { expectComplete("degenerate_coplanar", 16); }
TEST(DmScenes, DegenerateParallel) { expectComplete("degenerate_parallel", 16); }
TEST(DmScenes, CornellBox) { expectComplete("cornell_box", 8); }

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {
// Complete (three-occluder-edge EEE surfaces and light edge + two edges), and EEE events are traced.
TEST(DmScenes, EeeTest) {
  expectComplete("eee_test", 8);
  auto b = shipped("eee_test");
  const DmEventCounts& counts = b->dm->lights()[0].events.counts;
  EXPECT_GT(counts.surfaces[static_cast<int>(DmEventType::kEEE)], 0u);
  EXPECT_GT(counts.traces[static_cast<int>(DmEventType::kEEE)], 0u);
}
}  // namespace
}  // namespace penumbra
