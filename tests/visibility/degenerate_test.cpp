// Degenerate configurations of the exact oracle: contact with the receiver, parallel and collinear edges,
// shared edges, occluders coplanar with the source, points exactly on shadow boundaries. Each answer
// must exist (no crash, no CGAL precondition), satisfy the invariants, and agree with Monte Carlo using
// the independent double-precision segment test.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "monte_carlo.h"
#include "support/build_scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;
using testing::addBox;
using testing::addRectZ;

constexpr long kSamples = 1000000;
constexpr double kSigmas = 4;
constexpr double kRounding = 1e-12;
constexpr double kPlacement = 1e-7;

struct Rig {
  Scene scene;
  int light = -1;
  int floor = -1;
  int grey = -1;
};

/// Source [−1,1]² at z = 2 facing down, floor [−3,3]² at z = 0 facing up.
Rig baseRig() {
  Rig r;
  r.grey = addMaterial(r.scene, Rgb(0.5));
  const int lamp = addMaterial(r.scene, Rgb(0), Rgb(1));
  r.light = addRectZ(r.scene, -1, 1, -1, 1, 2, false, lamp);
  r.floor = addRectZ(r.scene, -3, 3, -3, 3, 0, true, r.grey);
  return r;
}

/// The oracle at (x, n) on `receiver` against Monte Carlo (double segment test); invariants; labels.
VisibleSource checkPoint(const Scene& scene, const ExactVisibility& vis, int receiver, int light, const Vec3& x,
                         const Vec3& n, uint64_t seed) {
  const VisibleSource v = vis.visibleSource(x, n, receiver, light);
  EXPECT_GE(v.visibleFraction, 0);
  EXPECT_LE(v.visibleFraction, 1);
  EXPECT_LE(v.formFactor, v.unoccludedFormFactor + kRounding);
  EXPECT_NEAR(vis.evaluate(x, n, receiver, light, 0).formFactor, v.formFactor, kRounding);
  const testing::Estimate mc = testing::monteCarloFormFactor(scene, nullptr, x, n, receiver, light, kSamples, seed,
                                                              testing::McVisibility::kDoubleSegmentTest);
  EXPECT_NEAR(v.formFactor, mc.mean, kSigmas * mc.standardError + 1e-12)
      << "x = (" << x.x << ", " << x.y << ", " << x.z << ")";
  for (const VisiblePolygon& p : v.polygons) {
    std::vector<const VisibleLoop*> loops = {&p.outer};
    for (const VisibleLoop& h : p.holes) loops.push_back(&h);
    for (const VisibleLoop* l : loops) {
      for (size_t i = 0; i < l->points.size(); ++i) {
        if (l->labels[i].kind == VertexLabel::Kind::kTrace) continue;
        EXPECT_LT(distance(testing::instantiate(l->labels[i], scene, light, x, n), l->points[i]), kPlacement)
            << toString(l->labels[i]);
      }
    }
  }
  return v;
}

TEST(ExactVisibilityDegenerate, OccluderStandingOnReceiver) {
  // A closed box and an open one (no bottom) resting on the floor; points at their feet and corners
  for (bool bottom : {true, false}) {
    Rig r = baseRig();
    addBox(r.scene, {-0.25, -0.25, 0}, {0.25, 0.25, 0.5}, r.grey, bottom);
    const RayCaster caster(r.scene);
    const ExactVisibility vis(r.scene, caster);
    uint64_t seed = 1;
    for (const Vec3& x : {Vec3{0.25, 0, 0}, Vec3{0.25, 0.25, 0}, Vec3{-0.25, 0.1, 0}, Vec3{0.25, -0.25, 0},
                          Vec3{0.6, 0.25, 0}, Vec3{0.25, 0.7, 0}})
      checkPoint(r.scene, vis, r.floor, r.light, x, {0, 0, 1}, seed++);
    // Under the box: in the dark whether or not it has a bottom face
    const VisibleSource under = vis.visibleSource({0.1, 0.05, 0}, {0, 0, 1}, r.floor, r.light);
    EXPECT_EQ(under.formFactor, 0);
    EXPECT_TRUE(under.polygons.empty());
    // A point on the box's own side face, at its foot, facing outward
    checkPoint(r.scene, vis, -1, r.light, {0.25, 0.1, 0}, {1, 0, 0}, seed++);
  }
}

TEST(ExactVisibilityDegenerate, ContactSceneFile) {
  const Scene scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/degenerate_contact/degenerate_contact.json");
  const RayCaster caster(scene);
  const ExactVisibility vis(scene, caster);
  int floor = -1;
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p)
    if (scene.polygons[p].object == "floor") floor = p;
  ASSERT_GE(floor, 0);
  uint64_t seed = 10;
  // Feet and corners of box_closed [−0.6,−0.2]×[−0.2,0.2] and box_open [0.2,0.6]×[−0.2,0.2]
  for (const Vec3& x : {Vec3{-0.2, 0, 0}, Vec3{-0.2, 0.2, 0}, Vec3{0.2, 0, 0}, Vec3{0.6, -0.2, 0}, Vec3{0, 0, 0},
                        Vec3{0.4, 0.5, 0}})
    checkPoint(scene, vis, floor, scene.lights[0], x, {0, 0, 1}, seed++);
}

TEST(ExactVisibilityDegenerate, ParallelAndCollinearEdges) {
  const Scene scene =
      loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/degenerate_parallel/degenerate_parallel.json");
  const RayCaster caster(scene);
  const ExactVisibility vis(scene, caster);
  int floor = -1;
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p)
    if (scene.polygons[p].object == "floor") floor = p;
  ASSERT_GE(floor, 0);
  uint64_t seed = 20;
  // x.x = −0.5: the edges x = −0.5 of occluder_a (z = 1), occluder_c (z = 0.5) and the source (z = 2)
  // project onto one line; x.y = ±0.3: the edges y = ±0.3 of all three occluders project onto one line
  for (const Vec3& x : {Vec3{-0.5, 0, 0}, Vec3{-0.5, 0.3, 0}, Vec3{-0.5, -0.3, 0}, Vec3{0.2, 0.3, 0},
                        Vec3{0.2, 0.1, 0}, Vec3{0, 0, 0}, Vec3{0.5, 0, 0}})
    checkPoint(scene, vis, floor, scene.lights[0], x, {0, 0, 1}, seed++);
}

TEST(ExactVisibilityDegenerate, SharedEdgesBoxOfFiveQuads) {
  Rig r = baseRig();
  const int first = addBox(r.scene, {-0.3, -0.3, 0.8}, {0.3, 0.3, 1.2}, r.grey, /*bottom=*/false);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  uint64_t seed = 30;
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.5, 0.2, 0}, Vec3{-0.9, 0.4, 0}, Vec3{0.3, 0.3, 0}})
    checkPoint(r.scene, vis, r.floor, r.light, x, {0, 0, 1}, seed++);
  // From below the centre, through the open bottom: the hole is the bottom rim, four corners each shared
  // by two side faces and named by the lower-numbered one
  const VisibleSource v = vis.visibleSource({0, 0, 0}, {0, 0, 1}, r.floor, r.light);
  ASSERT_EQ(v.polygons.size(), 1u);
  ASSERT_EQ(v.polygons[0].holes.size(), 1u);
  const VisibleLoop& hole = v.polygons[0].holes[0];
  ASSERT_EQ(hole.labels.size(), 4u);
  for (const VertexLabel& l : hole.labels) {
    ASSERT_EQ(l.kind, VertexLabel::Kind::kOccluderVertex) << toString(l);
    const Vec3 corner = r.scene.polygons[l.a.polygon].vertices[l.a.index];
    EXPECT_EQ(corner.z, 0.8);
    for (int q = first; q < l.a.polygon; ++q)
      for (const Vec3& w : r.scene.polygons[q].vertices) EXPECT_NE(w, corner) << "label not canonical";
  }
  // The same structure anywhere in this face of the mesh
  EXPECT_TRUE(sameStructure(v, vis.visibleSource({0.05, -0.03, 0}, {0, 0, 1}, r.floor, r.light)));
}

TEST(ExactVisibilityDegenerate, ClosedBoxBackFacesGiveTheSameAnswer) {
  // A closed box (6 quads, back-face culled) and the same box with its faces split so that it is not
  // recognised as closed (T-junctions): equal form factors and equal structure
  Rig closed = baseRig();
  addBox(closed.scene, {-0.3, -0.2, 0.7}, {0.2, 0.3, 1.1}, closed.grey, true);
  Rig open = baseRig();
  addBox(open.scene, {-0.3, -0.2, 0.7}, {0.2, 0.3, 1.1}, open.grey, true);
  // Split open's top face into two halves: the box is no longer closed by exact edge matching
  open.scene.polygons[3].vertices = {{-0.3, -0.2, 1.1}, {-0.05, -0.2, 1.1}, {-0.05, 0.3, 1.1}, {-0.3, 0.3, 1.1}};
  testing::addPolygon(open.scene, {{-0.05, -0.2, 1.1}, {0.2, -0.2, 1.1}, {0.2, 0.3, 1.1}, {-0.05, 0.3, 1.1}},
                      open.grey);
  const RayCaster c1(closed.scene), c2(open.scene);
  const ExactVisibility v1(closed.scene, c1), v2(open.scene, c2);
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.7, 0.3, 0}, Vec3{-1.1, -0.6, 0}}) {
    const VisibleSource a = v1.visibleSource(x, {0, 0, 1}, closed.floor, closed.light);
    const VisibleSource b = v2.visibleSource(x, {0, 0, 1}, open.floor, open.light);
    EXPECT_NEAR(a.formFactor, b.formFactor, kRounding);
    EXPECT_LT(a.exactOccluders, b.exactOccluders) << "back faces of the closed box not culled";
    checkPoint(closed.scene, v1, closed.floor, closed.light, x, {0, 0, 1}, 40);
  }
}

TEST(ExactVisibilityDegenerate, CoplanarAndSharedEdgeOccluders) {
  // Two coplanar quads sharing an edge: one hole, the shared edge's midpoints removed (collinear)
  Rig r = baseRig();
  addRectZ(r.scene, -0.3, 0, -0.3, 0.3, 1, true, r.grey);
  addRectZ(r.scene, 0, 0.3, -0.3, 0.3, 1, true, r.grey);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  const VisibleSource v = checkPoint(r.scene, vis, r.floor, r.light, {0.1, 0.1, 0}, {0, 0, 1}, 50);
  ASSERT_EQ(v.polygons.size(), 1u);
  ASSERT_EQ(v.polygons[0].holes.size(), 1u);
  EXPECT_EQ(v.polygons[0].holes[0].labels.size(), 4u);
  for (const VertexLabel& l : v.polygons[0].holes[0].labels) EXPECT_EQ(l.kind, VertexLabel::Kind::kOccluderVertex);
}

TEST(ExactVisibilityDegenerate, OccludersCoplanarWithTheSource) {
  // A ceiling tile adjacent to the source, one overlapping it (facing down, as a ceiling would), and one
  // facing up behind it: none of them blocks anything
  Rig r = baseRig();
  addRectZ(r.scene, 1, 2, -1, 1, 2, false, r.grey);
  addRectZ(r.scene, -0.5, 0.5, -0.5, 0.5, 2, false, r.grey);
  addRectZ(r.scene, -2, 0, -2, 0, 2, true, r.grey);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  uint64_t seed = 60;
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{1.5, 0.5, 0}, Vec3{-2, 1, 0}}) {
    const VisibleSource v = checkPoint(r.scene, vis, r.floor, r.light, x, {0, 0, 1}, seed++);
    EXPECT_NEAR(v.formFactor, v.unoccludedFormFactor, kRounding);
    EXPECT_EQ(v.path, VisibilityPath::kUnoccluded);
  }
  // A wall adjacent to the source's edge x = 1, below it (z ∈ [0.5, 2]): it touches the source plane
  Rig w = baseRig();
  addPolygon(w.scene, {{1, -1, 0.5}, {1, 1, 0.5}, {1, 1, 2}, {1, -1, 2}}, w.grey);  // facing −x
  const RayCaster cw(w.scene);
  const ExactVisibility vw(w.scene, cw);
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{1.5, 0, 0}, Vec3{0.999, 0.2, 0}, Vec3{1, 0.3, 0}})
    checkPoint(w.scene, vw, w.floor, w.light, x, {0, 0, 1}, seed++);
}

TEST(ExactVisibilityDegenerate, PointsOnShadowBoundaries) {
  // The §7 occluder configuration: from x = (x0, y0, 0) the occluder [−¼,¼]² at z = 1 projects to
  // [−½ − x0, ½ − x0] × [−½ − y0, ½ − y0] on the source plane z = 2 (the map x_s = 2 x_o − x0)
  Rig r = baseRig();
  addRectZ(r.scene, -0.25, 0.25, -0.25, 0.25, 1, true, r.grey);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  const std::vector<Vec3> source = r.scene.polygons[r.light].vertices;
  auto analytic = [&](const Vec3& x) {
    // F(source) − F(projection ∩ source), by Lambert on the clipped rectangle
    const double x0 = std::max(-1.0, -0.5 - x.x), x1 = std::min(1.0, 0.5 - x.x);
    const double y0 = std::max(-1.0, -0.5 - x.y), y1 = std::min(1.0, 0.5 - x.y);
    double f = pointPolygonFormFactor(x, {0, 0, 1}, source);
    if (x0 < x1 && y0 < y1)
      f -= pointPolygonFormFactor(x, {0, 0, 1}, std::vector<Vec3>{{x0, y0, 2}, {x0, y1, 2}, {x1, y1, 2}, {x1, y0, 2}});
    return f;
  };
  uint64_t seed = 70;
  // Projected edge on a source edge (−0.5, 0), projected corner on a source corner (−0.5, −0.5), the
  // projection touching the source from outside (1.5, 0) and at a corner only (1.5, 1.5), and the
  // projection's edge on the source's edge from inside (0.5, 0): x_s ∈ [−1, 0]
  for (const Vec3& x : {Vec3{-0.5, 0, 0}, Vec3{-0.5, -0.5, 0}, Vec3{1.5, 0, 0}, Vec3{1.5, 1.5, 0}, Vec3{0.5, 0, 0},
                        Vec3{0.5, 0.5, 0}}) {
    const VisibleSource v = checkPoint(r.scene, vis, r.floor, r.light, x, {0, 0, 1}, seed++);
    EXPECT_NEAR(v.formFactor, analytic(x), kRounding) << x.x << ", " << x.y;
  }
  // (−0.5, 0): a notch [0,1] × [−½,½] in the source's edge x = 1: eight vertices, the four corners of the
  // notch projected occluder vertices (two of them on the source edge)
  const VisibleSource notch = vis.visibleSource({-0.5, 0, 0}, {0, 0, 1}, r.floor, r.light);
  ASSERT_EQ(notch.polygons.size(), 1u);
  EXPECT_TRUE(notch.polygons[0].holes.empty());
  std::multiset<VertexLabel::Kind> kinds;
  for (const VertexLabel& l : notch.polygons[0].outer.labels) kinds.insert(l.kind);
  EXPECT_EQ(notch.polygons[0].outer.labels.size(), 8u);
  EXPECT_EQ(kinds.count(VertexLabel::Kind::kSourceVertex), 4u);
  EXPECT_EQ(kinds.count(VertexLabel::Kind::kOccluderVertex), 4u);
}

TEST(ExactVisibilityDegenerate, LightStraddlingTheTangentPlane) {
  // A tilted receiver normal: the horizon cuts the source; a wall-mounted receiver facing the light
  Rig r = baseRig();
  addRectZ(r.scene, -0.25, 0.25, -0.25, 0.25, 1, true, r.grey);
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  uint64_t seed = 80;
  // Horizons on z = 2: x = −0.4; y = x − 0.4; y = 0
  for (const Vec3& n : {normalize(Vec3{1, 0, 0.2}), normalize(Vec3{-1, 1, 0.2}), Vec3{0, 1, 0}}) {
    const VisibleSource v = checkPoint(r.scene, vis, -1, r.light, {0, 0, 0}, n, seed++);
    bool horizon = false;
    for (const VisiblePolygon& p : v.polygons)
      for (const VertexLabel& l : p.outer.labels) horizon |= l.kind == VertexLabel::Kind::kHorizon;
    EXPECT_TRUE(horizon);
  }
  // Horizon exactly through two source vertices (x + y = 0), along the source edge x = −1, and along the
  // projected occluder edge x = −½
  checkPoint(r.scene, vis, -1, r.light, {0, 0, 0}, normalize(Vec3{1, 1, 0}), seed++);
  checkPoint(r.scene, vis, -1, r.light, {0, 0, 0}, normalize(Vec3{1, 0, 0.5}), seed++);
  checkPoint(r.scene, vis, -1, r.light, {0, 0, 0}, normalize(Vec3{1, 0, 0.25}), seed++);
  // Light wholly behind the tangent plane, and x behind the light
  EXPECT_EQ(vis.visibleSource({0, 0, 0}, {0, 0, -1}, -1, r.light).path, VisibilityPath::kNone);
  EXPECT_EQ(vis.visibleSource({0, 0, 3}, {0, 0, 1}, -1, r.light).path, VisibilityPath::kNone);
  EXPECT_EQ(vis.visibleSource({0, 0, 2}, {0, 0, 1}, -1, r.light).formFactor, 0);
}

TEST(ExactVisibilityDegenerate, OccluderThroughTheSourcePlaneAndThroughX) {
  // A quad piercing the source plane (trace labels), and a quad whose plane contains x
  Rig r = baseRig();
  addPolygon(r.scene, {{-0.2, 0.3, 1.5}, {0.4, 0.3, 1.5}, {0.4, 0.3, 2.5}, {-0.2, 0.3, 2.5}}, r.grey);  // y = 0.3
  addPolygon(r.scene, {{-0.6, -0.5, 1.6}, {0.3, -0.5, 1.6}, {0.3, -0.2, 2.4}, {-0.6, -0.2, 2.4}}, r.grey);  // tilted
  addPolygon(r.scene, {{0.5, -0.1, 0.5}, {0.5, 0.1, 0.5}, {1.0, 0.1, 1.0}, {1.0, -0.1, 1.0}}, r.grey);  // plane ∋ x
  const RayCaster caster(r.scene);
  const ExactVisibility vis(r.scene, caster);
  uint64_t seed = 90;
  for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.3, 0.8, 0}, Vec3{-0.4, -0.9, 0}}) {
    const VisibleSource v = checkPoint(r.scene, vis, r.floor, r.light, x, {0, 0, 1}, seed++);
    int traces = 0;
    for (const VisiblePolygon& p : v.polygons)
      for (const VisibleLoop& h : p.holes)
        for (const VertexLabel& l : h.labels) traces += l.kind == VertexLabel::Kind::kTrace;
    EXPECT_EQ(traces, 4) << "two piercing quads, two trace crossings each";
  }
}

}  // namespace
}  // namespace penumbra
