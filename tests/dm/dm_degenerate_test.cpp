// Regression tests of the discontinuity mesh on degenerate configurations found by the stress corpus
// (scripts/stress, `make stress`) and by issue 11: each is a literal scene, named after the bug.
#include <gtest/gtest.h>

#include <cstdio>

#include "dm/check.h"
#include "support/build_scene.h"
#include "support/built_dm.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;

/// Runs the check with K points per face and expects no mismatch; prints the first ones otherwise.
void expectComplete(Built& b, int k) {
  b.build();
  const DmCheckResult r = checkDiscontinuityMesh(*b.dm, {k, 11, 5});
  for (const DmCheckMismatch& m : r.mismatches)
    std::printf("  mismatch (%s) receiver %d face %d at (%.17g %.17g %.17g): F face %.6g oracle %.6g\n    face:   %s\n"
                "    oracle: %s\n",
                m.formFactorWrong ? "form factor" : "label only", m.receiver, m.face, m.point.x, m.point.y, m.point.z,
                m.formFactorFace, m.formFactorOracle, m.expected.c_str(), m.found.c_str());
  EXPECT_EQ(r.mismatchedPoints, 0u) << r.formFactorWrongPoints << " with a wrong form factor";
  EXPECT_GT(r.points, 0u);
}

// Issue 11, reproduction 1: a small horizontal quad with an edge lying in a wall's plane, beside a
// light that the wall's plane cuts. A face counted the quad as blocking where the oracle sees it hidden
// behind the wall (form factor 9 % low).
TEST(DmDegenerate, QuadEdgeInWallPlaneHiddenBehindWall) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-1, 0.5, 1.5}, {0, 0.5, 1.5}, {0, 0, 1.5}, {-1, 0, 1.5}}, lamp);
  addPolygon(s, {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}}, grey);
  addPolygon(s, {{-0.5, -3, 2}, {-0.5, 3, 2}, {-0.5, 3, 0}, {-0.5, -3, 0}}, grey);
  addPolygon(s, {{-0.5, 0, 0.5}, {-0.375, 0, 0.5}, {-0.375, 0.125, 0.5}, {-0.5, 0.125, 0.5}}, grey);
  expectComplete(b, 8);
}

}  // namespace
}  // namespace penumbra
