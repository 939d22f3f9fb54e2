// The complete discontinuity mesh of the paper's two test scenes: the completeness check finds no
// mismatching point (K points per face; only the documented horizon-equivalent points, sliver faces and
// points within the EEE chord tolerance are counted apart), and the backprojection's form factor equals
// the exact oracle's at random points of every receiver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/rng.h"
#include "core/timer.h"
#include "support/built_dm.h"
#include "dm/check.h"
#include "geometry/polygon.h"

namespace penumbra {
namespace {

void expectComplete(const std::string& name, int k, int pointsPerReceiver) {
  Built b;
  b.scene = shippedScene(name);
  b.build();
  const DmCheckResult r = checkDiscontinuityMesh(*b.dm, {k, 3, 10});
  std::printf("%s: DM %.2f s (events %.2f, arrangements %.2f, backprojections %.2f); check K=%d: faces %llu points %llu "
              "mismatched %llu (faces %llu), excused near EEE %llu, horizon-equivalent %llu, slivers %llu, max rel dF %.3g, "
              "max dF/F_unoccluded %.3g (%.1f s)\n",
              name.c_str(), b.dm->timings().total, b.dm->timings().events, b.dm->timings().arrangements,
              b.dm->timings().backprojections, k, (unsigned long long)r.faces, (unsigned long long)r.points,
              (unsigned long long)r.mismatchedPoints, (unsigned long long)r.mismatchedFaces,
              (unsigned long long)r.excusedPoints, (unsigned long long)r.horizonEquivalentPoints,
              (unsigned long long)r.sliverFaces, r.maxRelativeFormFactorDiff, r.maxFormFactorDiffOfUnoccluded, r.seconds);
  for (const DmCheckMismatch& m : r.mismatches)
    std::printf("  mismatch receiver %d face %d area %.3g at (%.9f %.9f %.9f)\n    face:   %s\n    oracle: %s\n", m.receiver,
                m.face, m.area, m.point.x, m.point.y, m.point.z, m.expected.c_str(), m.found.c_str());
  EXPECT_EQ(r.mismatchedPoints, 0u);
  // Rounding of Lambert's terms relative to F: 1e-9 and below except where the light is nearly edge-on
  // to the receiver (books, receiver 201 beside the lamp: F_unoccluded 8.7e-9, a 5e-4-wide sliver of light
  // with F 4.4e-12, whose terms cancel to 1.2e-8 of F). A wrong structure is off by 1e-3 and more.
  EXPECT_LT(r.maxRelativeFormFactorDiff, 1e-7) << "receiver " << r.maxDiffReceiver << " face " << r.maxDiffFace << " at ("
                                                << r.maxDiffPoint.x << ", " << r.maxDiffPoint.y << ", " << r.maxDiffPoint.z << ")";

  // Backprojection against the oracle at random points of every receiver: relative to F where
  // F ≥ 1e-6 F_unoccluded; below that (the dark contact regions, F = 0 exactly or ~1e-17), Lambert's terms
  // of size F_unoccluded cancel and the difference is their rounding: relative to F_unoccluded (as the
  // completeness check reports them). Set DM_COMPLETE_VERBOSE to list the points off by more than 1e-10 F.
  Rng rng(29);
  double worst = 0, worstOfUnoccluded = 0;
  int points = 0, relativePoints = 0;
  Timer t;
  for (const DmLight& l : b.dm->lights())
    for (const DmReceiver& rec : l.receivers) {
      const Polygon& P = b.scene.polygons[rec.polygon];
      const auto tris = triangulatePolygon(P.vertices);
      ASSERT_TRUE(tris.has_value());
      for (int q = 0; q < pointsPerReceiver; ++q) {
        const auto& tri = (*tris)[rng.nextU32() % tris->size()];
        double u = rng.uniform(), v = rng.uniform();
        if (u + v > 1) u = 1 - u, v = 1 - v;
        const Vec3 x = P.vertices[tri[0]] + (P.vertices[tri[1]] - P.vertices[tri[0]]) * u +
                       (P.vertices[tri[2]] - P.vertices[tri[0]]) * v;
        const SourceSample bp = b.dm->evaluate(x, P.normal, rec.polygon, l.light, 0);
        const SourceSample ex = b.oracle->evaluate(x, P.normal, rec.polygon, l.light, 0);
        const double diff = std::fabs(bp.formFactor - ex.formFactor);
        if (ex.unoccludedFormFactor > 0) worstOfUnoccluded = std::max(worstOfUnoccluded, diff / ex.unoccludedFormFactor);
        if (std::fabs(ex.formFactor) >= 1e-6 * ex.unoccludedFormFactor && ex.formFactor != 0) {
          worst = std::max(worst, diff / std::fabs(ex.formFactor));
          ++relativePoints;
        }
        if (std::getenv("DM_COMPLETE_VERBOSE") && diff > 1e-10 * std::fabs(ex.formFactor)) {
          const DmFace* f = b.dm->locate(x, rec.polygon, l.light);
          std::printf("  receiver %d at (%.17g %.17g %.17g): bp %.17g oracle %.17g unoccluded %.6g\n    face:   %s\n    oracle: %s\n",
                      rec.polygon, x.x, x.y, x.z, bp.formFactor, ex.formFactor, ex.unoccludedFormFactor,
                      f ? structureString(f->backprojection.structure()).c_str() : "-",
                      structureString(b.oracle->visibleSource(x, P.normal, rec.polygon, l.light)).c_str());
        }
        ++points;
      }
    }
  std::printf("%s: backprojection vs oracle at %d points: max |dF|/F %.3g (%d points with F >= 1e-6 F_unoccluded), "
              "max |dF|/F_unoccluded %.3g (%.1f s)\n",
              name.c_str(), points, worst, relativePoints, worstOfUnoccluded, t.seconds());
  EXPECT_LT(worst, 1e-9) << "over " << relativePoints << " points";
  // (books: 4.5e-11 at a point whose F_unoccluded is itself 9e-9, the light barely above the receiver's
  // plane: the Lambert terms are much larger than F_unoccluded there)
  EXPECT_LT(worstOfUnoccluded, 1e-9) << "over " << points << " points";
  EXPECT_EQ(b.dm->fallbacks(), 0u);
}

TEST(DmComplete, DeskChair) { expectComplete("desk_chair", 4, 20); }
TEST(DmComplete, Books) { expectComplete("books", 4, 10); }

}  // namespace
}  // namespace penumbra
