// Properties of the discontinuity mesh and its backprojections: face areas sum to the receiver's area,
// backprojection form factors equal the oracle's, concurrent evaluation, seeded random scenes.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "core/rng.h"
#include "support/built_dm.h"
#include "dm/backprojection.h"
#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "raycast/ray_caster.h"
#include "support/build_scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {

// Face areas are exact (CGAL) areas converted to double and divided by |n_axis|: rounding only.
constexpr double kAreaTolerance = 1e-12;

TEST(DmProperties, FaceAreasSumToReceiverArea) {
  for (const char* name : {"occluder", "degenerate_contact", "degenerate_parallel", "cornell_box"}) {
    const auto built = shipped(name);
    Built& b = *built;
    for (const DmLight& l : b.dm->lights())
      for (const DmReceiver& r : l.receivers) {
        double sum = 0;
        for (const DmFace& f : r.faces) sum += f.area;
        const double area = polygonArea(b.scene.polygons[r.polygon].vertices);
        EXPECT_NEAR(sum, area, kAreaTolerance * area) << name << " receiver " << r.polygon;
      }
  }
}

/// Random points on every receiver: the backprojection's answer equals the oracle's, without fallback.
void expectBackprojectionMatchesOracle(Built& b, int pointsPerReceiver, uint64_t seed) {
  Rng rng(seed);
  double worst = 0;
  int points = 0;
  for (const DmLight& l : b.dm->lights())
    for (const DmReceiver& r : l.receivers) {
      const Polygon& P = b.scene.polygons[r.polygon];
      const auto tris = triangulatePolygon(P.vertices);
      ASSERT_TRUE(tris.has_value());
      for (int k = 0; k < pointsPerReceiver; ++k) {
        const auto& t = (*tris)[rng.nextU32() % tris->size()];
        double u = rng.uniform(), v = rng.uniform();
        if (u + v > 1) u = 1 - u, v = 1 - v;
        const Vec3 x = P.vertices[t[0]] + (P.vertices[t[1]] - P.vertices[t[0]]) * u + (P.vertices[t[2]] - P.vertices[t[0]]) * v;
        const SourceSample bp = b.dm->evaluate(x, P.normal, r.polygon, l.light, 0);
        const SourceSample ex = b.oracle->evaluate(x, P.normal, r.polygon, l.light, 0);
        // Relative to F where F ≥ 1e-6 F_unoccluded; below that, Lambert's terms (of size F_unoccluded)
        // cancel and the difference is their rounding: relative to F_unoccluded
        const double denom = std::max(std::fabs(ex.formFactor), 1e-6 * ex.unoccludedFormFactor);
        if (denom > 0) worst = std::max(worst, std::fabs(bp.formFactor - ex.formFactor) / denom);
        EXPECT_NEAR(bp.unoccludedFormFactor, ex.unoccludedFormFactor, 1e-12 + 1e-12 * ex.unoccludedFormFactor);
        EXPECT_NEAR(bp.visibleFraction, ex.visibleFraction, 1e-9);
        ++points;
      }
    }
  EXPECT_LT(worst, 1e-9) << "over " << points << " points";
  EXPECT_EQ(b.dm->fallbacks(), 0u);
}

TEST(DmProperties, BackprojectionFormFactorEqualsOracle) {
  for (const char* name : {"occluder", "degenerate_contact", "degenerate_coplanar", "degenerate_parallel", "cornell_box"}) {
    SCOPED_TRACE(name);
    const auto built = shipped(name);
    Built& b = *built;
    expectBackprojectionMatchesOracle(b, 40, 11);
  }
}

TEST(DmProperties, OccluderOracleValues) {
  // ARCHITECTURE §7: source [−1,1]² at z=2, occluder [−0.25,0.25]² at z=1
  const auto built = shipped("occluder");
    Built& b = *built;
  const int floor = 2, light = b.scene.lights[0];
  EXPECT_NEAR(b.dm->evaluate({0, 0, 0}, {0, 0, 1}, floor, light, 0).formFactor, 0.165979, 1e-6);
  EXPECT_NEAR(b.dm->evaluate({0.6, 0.3, 0}, {0, 0, 1}, floor, light, 0).formFactor, 0.175585, 1e-6);
}

TEST(DmProperties, ConcurrentEvaluationIsDeterministic) {
  const auto built = shipped("cornell_box");
    Built& b = *built;
  const Polygon& floor = b.scene.polygons[0];
  std::vector<Vec3> xs;
  Rng rng(5);
  for (int k = 0; k < 2000; ++k) xs.push_back({0.55 * rng.uniform(), 0, 0.55 * rng.uniform()});
  std::vector<double> serial(xs.size()), parallel(xs.size());
  for (size_t k = 0; k < xs.size(); ++k) serial[k] = b.dm->evaluate(xs[k], floor.normal, 0, b.scene.lights[0], 0).formFactor;
  tbb::parallel_for(size_t(0), xs.size(), [&](size_t k) {
    parallel[k] = b.dm->evaluate(xs[k], floor.normal, 0, b.scene.lights[0], 0).formFactor;
  });
  EXPECT_EQ(serial, parallel);
}

TEST(DmProperties, OffMeshQueriesFallBackToTheOracle) {
  const auto built = shipped("occluder");
    Built& b = *built;
  const int light = b.scene.lights[0];
  const SourceSample s = b.dm->evaluate({0, 0, 0.5}, {0, 0, 1}, -1, light, 0);
  EXPECT_EQ(b.dm->fallbacks(), 1u);
  EXPECT_EQ(s.formFactor, b.oracle->evaluate({0, 0, 0.5}, {0, 0, 1}, -1, light, 0).formFactor);
}

// The oracle names a vertex of the visible region it cannot label `T(-1)` (a kTrace label of polygon
// −1); a backprojection compiled from such a structure segfaulted in linePlane (issue 11's crash,
// reached again by stress seed 275 with an experimental trace extension). It must compile to nothing,
// say so, and answer 0 without touching the scene.
TEST(DmProperties, UnlabelledStructureGivesNoBackprojection) {
  const auto built = shipped("occluder");
  Built& b = *built;
  const int light = b.scene.lights[0];
  VisibleSource vs = b.oracle->visibleSource({0.3, 0.2, 0}, {0, 0, 1}, 0, light, VisibleSourceDetail::kLabels);
  ASSERT_FALSE(vs.polygons.empty());
  const Backprojection good(b.scene, light, vs);
  EXPECT_TRUE(good.valid());
  EXPECT_GT(good.formFactor({0.3, 0.2, 0}, {0, 0, 1}), 0.0);
  VertexLabel unknown;
  unknown.kind = VertexLabel::Kind::kTrace;
  unknown.a = unknown.b = {Feature::Type::kOccluderTrace, -1, -1};
  vs.polygons[0].outer.labels[0] = unknown;
  const Backprojection bad(b.scene, light, vs);
  EXPECT_FALSE(bad.valid());
  EXPECT_TRUE(bad.empty());
  EXPECT_EQ(bad.formFactor({0.3, 0.2, 0}, {0, 0, 1}), 0.0);
}

/// A quad light at z = 2 facing down, a floor, and `count` random occluders: axis-aligned boxes resting
/// on the floor or floating, and horizontal quads, on a coarse grid of coordinates (shared planes,
/// contacts and parallel edges are frequent) and turned by multiples of 90°.
Scene randomScene(uint64_t seed, int count) {
  using testing::addMaterial;
  using testing::addBox;
  using testing::addRectZ;
  Scene s;
  Rng rng(seed);
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  addRectZ(s, -0.5, 0.5, -0.5, 0.5, 2, false, lamp);
  addRectZ(s, -2, 2, -2, 2, 0, true, grey);
  auto grid = [&](int n, double step) { return step * static_cast<int>(rng.nextU32() % n); };
  for (int k = 0; k < count; ++k) {
    const double x0 = -1 + grid(10, 0.2), y0 = -1 + grid(10, 0.2);
    const double w = 0.1 + grid(4, 0.1), d = 0.1 + grid(4, 0.1);
    if (rng.uniform() < 0.5) {
      // A box, on the floor or floating
      const double z0 = rng.uniform() < 0.5 ? 0 : 0.2 + grid(6, 0.2), h = 0.1 + grid(4, 0.1);
      const double x1 = x0 + w, y1 = y0 + d, z1 = z0 + h;
      addBox(s, {x0, y0, z0}, {x1, y1, z1}, grey, /*bottom=*/z0 > 0);
    } else {
      addRectZ(s, x0, x0 + w, y0, y0 + d, 0.3 + grid(7, 0.2), true, grey);
    }
  }
  return s;
}

// Output size (issue 11, item 5). One square occluder over a floor: every face of the complete mesh
// has a structure of its own (no split where nothing changes), so the regions are the faces. On the
// Cornell box, an independent lower bound: every distinct structure of a receiver needs a region.
TEST(DmProperties, StructuralRegionsBoundTheFaceCount) {
  {
    const auto built = shipped("occluder");
    const DmCheckResult r = checkDiscontinuityMesh(*built->dm, {1, 1, 0});
    EXPECT_EQ(r.structuralRegions, r.faces);
    EXPECT_DOUBLE_EQ(r.overSplitting(), 1.0);
  }
  const auto built = shipped("cornell_box");
  const DmCheckResult r = checkDiscontinuityMesh(*built->dm, {1, 1, 0});
  uint64_t distinct = 0;
  for (const DmLight& l : built->dm->lights())
    for (const DmReceiver& rc : l.receivers) {
      std::set<std::string> structures;
      for (const DmFace& f : rc.faces) structures.insert(structureString(f.backprojection.structure()));
      distinct += structures.size();
    }
  EXPECT_GE(r.structuralRegions, distinct);
  EXPECT_LE(r.structuralRegions, r.faces);
  EXPECT_GT(r.faces, 100u);
}

// Faces of equal structure merged (issue 11, item 5; DmOptions::mergeEqualStructures). Against the
// arrangement's own faces on a shipped scene with EEE surfaces: every region of equal structure is one
// face (the check finds no edge between faces of the same structure, and regions = faces), nothing of the
// receivers is lost (areas sum to the same to rounding), fewer faces, and the backprojections give the
// same form factor at every sample point as the unmerged mesh's (the merged face's structure is the one
// its parts had), which is the oracle's (the check passes on both).
TEST(DmProperties, FacesOfEqualStructureAreMerged) {
  Built merged, split;
  merged.scene = shippedScene("eee_test");
  split.scene = merged.scene;
  merged.build();
  DmOptions keep;
  keep.mergeEqualStructures = false;
  split.build(keep);
  const DmCheckResult rm = checkDiscontinuityMesh(*merged.dm, {4, 1, 0});
  const DmCheckResult rs = checkDiscontinuityMesh(*split.dm, {4, 1, 0});
  EXPECT_EQ(rm.mismatchedPoints, 0u);
  EXPECT_EQ(rs.mismatchedPoints, 0u);
  // The parts are checked as the faces they were: the same number of points and slivers
  EXPECT_EQ(rm.points, rs.points);
  EXPECT_EQ(rm.sliverFaces, rs.sliverFaces);
  EXPECT_LT(rm.faces, rs.faces);
  EXPECT_GT(rs.faces, rs.structuralRegions);  // the unmerged mesh over-splits: the test has something to do
  EXPECT_EQ(rm.structuralRegions, rm.faces);
  for (uint64_t n : rm.superfluousEdges) EXPECT_EQ(n, 0u);
  // Areas: per receiver, the merged faces cover what the arrangement's did (relative rounding of sums)
  ASSERT_EQ(merged.dm->lights().size(), split.dm->lights().size());
  const DmLight& lm = merged.dm->lights()[0];
  const DmLight& ls = split.dm->lights()[0];
  ASSERT_EQ(lm.receivers.size(), ls.receivers.size());
  size_t mergedTotal = 0;
  for (size_t i = 0; i < lm.receivers.size(); ++i) {
    double am = 0, as = 0;
    for (const DmFace& f : lm.receivers[i].faces) am += f.area;
    for (const DmFace& f : ls.receivers[i].faces) as += f.area;
    EXPECT_NEAR(am, as, 1e-12 * as);
    EXPECT_LE(lm.receivers[i].edges.size(), ls.receivers[i].edges.size());
    mergedTotal += static_cast<size_t>(lm.receivers[i].mergedFaces);
    EXPECT_EQ(lm.receivers[i].faces.size() + lm.receivers[i].mergedFaces, ls.receivers[i].faces.size());
  }
  EXPECT_GT(mergedTotal, 0u);
  // Same form factor at seeded points of every receiver (both are exact: agreement to rounding)
  Rng rng(7);
  int compared = 0;
  for (size_t i = 0; i < lm.receivers.size(); ++i) {
    const DmReceiver& rc = ls.receivers[i];
    for (const DmFace& f : rc.faces) {
      if (f.sliver || !f.backprojection.valid()) continue;
      const auto& t = f.triangles[rng.nextU32() % f.triangles.size()];
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Vec3 x = rc.to3D({t[0][0] + u * (t[1][0] - t[0][0]) + v * (t[2][0] - t[0][0]),
                              t[0][1] + u * (t[1][1] - t[0][1]) + v * (t[2][1] - t[0][1])});
      const SourceSample a = merged.dm->evaluate(x, rc.normal, rc.polygon, lm.light, 1);
      const SourceSample b = split.dm->evaluate(x, rc.normal, rc.polygon, ls.light, 1);
      EXPECT_NEAR(a.formFactor, b.formFactor, 1e-9 * std::max(b.unoccludedFormFactor, 1e-12));
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(DmRandomScenes, CompleteOnSeededScenes) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    Built b;
    b.scene = randomScene(seed, 4);
    b.build();
    const DmCheckResult r = checkDiscontinuityMesh(*b.dm, {6, seed, 5});
    std::printf("random %llu: faces %llu points %llu mismatched %llu (faces %llu, area fraction %.3g) slivers %llu "
                "horizon-equivalent %llu max dF %.3g\n",
                (unsigned long long)seed, (unsigned long long)r.faces, (unsigned long long)r.points,
                (unsigned long long)r.mismatchedPoints, (unsigned long long)r.mismatchedFaces, r.mismatchedAreaFraction(),
                (unsigned long long)r.sliverFaces, (unsigned long long)r.horizonEquivalentPoints, r.maxRelativeFormFactorDiff);
    for (const DmCheckMismatch& m : r.mismatches)
      std::printf("  receiver %d face %d area %.3g\n    face:   %s\n    oracle: %s\n", m.receiver, m.face, m.area,
                  m.expected.c_str(), m.found.c_str());
    EXPECT_EQ(r.mismatchedPoints, 0u);
    EXPECT_LT(r.maxRelativeFormFactorDiff, 1e-9);
  }
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

TEST(DmOutputs, StatsAndEdges) {
  const auto built = shipped("occluder");
    Built& b = *built;
  // The occluder's shadow has VE and EV events; the faces counted per receiver sum to faceCount()
  const DmEventCounts& counts = b.dm->lights()[0].events.counts;
  EXPECT_GT(counts.surfaces[static_cast<int>(DmEventType::kVE)], 0u);
  EXPECT_GT(counts.surfaces[static_cast<int>(DmEventType::kEV)], 0u);
  size_t faces = 0;
  for (const DmLight& l : b.dm->lights())
    for (const DmReceiver& r : l.receivers) faces += r.faces.size();
  EXPECT_EQ(faces, b.dm->faceCount());
  EXPECT_GT(b.dm->timings().arrangements, 0.0);
  // 3D edges lie on their receivers' planes
  const auto edges = b.dm->edges3D();
  EXPECT_FALSE(edges.empty());
  for (const DmEdge3& e : edges) {
    const Polygon& P = b.scene.polygons[e.receiver];
    EXPECT_NEAR(dot(P.normal, e.a - P.vertices[0]), 0, 1e-12);
    EXPECT_NEAR(dot(P.normal, e.b - P.vertices[0]), 0, 1e-12);
    EXPECT_NE(e.type, DmEventType::kBoundary);
  }
}

}  // namespace
}  // namespace penumbra
