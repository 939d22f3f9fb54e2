#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene.h"
#include "support/build_scene.h"
#include "visibility/exact_visibility.h"
#include "visibility/ray_visibility.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addRectZ;

// ARCHITECTURE §7 values, rounded to 6 decimals: matched to half a unit of the last decimal.
constexpr double kOracleRounding = 5e-7;

/// The §7 occluder configuration built by hand: source [−1,1]² at z = 2 facing down (polygon 0),
/// occluder [−¼,¼]² at z = 1 facing up (1), floor [−3,3]² at z = 0 facing up (2).
Scene occluderScene() {
  Scene s;
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0), Rgb(1));
  addRectZ(s, -1, 1, -1, 1, 2, false, lamp);
  addRectZ(s, -0.25, 0.25, -0.25, 0.25, 1, true, grey);
  addRectZ(s, -3, 3, -3, 3, 0, true, grey);
  return s;
}

TEST(ExactVisibility, OccluderConfigurationValues) {
  const Scene scene = occluderScene();
  const RayCaster caster(scene);
  const ExactVisibility vis(scene, caster);
  const VisibleSource a = vis.visibleSource({0, 0, 0}, {0, 0, 1}, 2, 0);
  EXPECT_NEAR(a.formFactor, 0.165979, kOracleRounding);
  // Unoccluded: the 2×2 source at distance 2 = four unit squares at distance 2 with the normal through a corner
  EXPECT_GT(a.unoccludedFormFactor, a.formFactor);
  EXPECT_EQ(a.path, VisibilityPath::kExact);
  const VisibleSource b = vis.visibleSource({0.6, 0.3, 0}, {0, 0, 1}, 2, 0);
  EXPECT_NEAR(b.formFactor, 0.175585, kOracleRounding);
  // evaluate() takes the cheaper route (no difference, no labels): same numbers
  const SourceSample sa = vis.evaluate({0, 0, 0}, {0, 0, 1}, 2, 0, 0);
  EXPECT_NEAR(sa.formFactor, a.formFactor, 1e-14);
  EXPECT_NEAR(sa.visibleFraction, 0.75, 1e-14);
  const SourceSample sb = vis.evaluate({0.6, 0.3, 0}, {0, 0, 1}, 2, 0, 0);
  EXPECT_NEAR(sb.formFactor, b.formFactor, 1e-14);
}

TEST(ExactVisibility, OccluderConfigurationStructure) {
  const Scene scene = occluderScene();
  const RayCaster caster(scene);
  const ExactVisibility vis(scene, caster);
  const VisibleSource a = vis.visibleSource({0, 0, 0}, {0, 0, 1}, 2, 0);
  ASSERT_EQ(a.polygons.size(), 1u);
  const VisiblePolygon& p = a.polygons[0];
  ASSERT_EQ(p.outer.labels.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.outer.labels[i].kind, VertexLabel::Kind::kSourceVertex) << toString(p.outer.labels[i]);
    EXPECT_EQ(p.outer.labels[i].a.index, i);
    EXPECT_EQ(p.outer.labels[i].a.polygon, 0);
  }
  ASSERT_EQ(p.holes.size(), 1u);
  ASSERT_EQ(p.holes[0].labels.size(), 4u);
  for (const VertexLabel& l : p.holes[0].labels) {
    EXPECT_EQ(l.kind, VertexLabel::Kind::kOccluderVertex) << toString(l);
    EXPECT_EQ(l.a.polygon, 1);
  }
  for (const Vec3& q : p.holes[0].points) {
    EXPECT_DOUBLE_EQ(std::fabs(q.x), 0.5);
    EXPECT_DOUBLE_EQ(std::fabs(q.y), 0.5);
    EXPECT_DOUBLE_EQ(q.z, 2);
  }
  // The same structure at a nearby point of the same discontinuity-mesh face
  EXPECT_TRUE(sameStructure(a, vis.visibleSource({0.01, -0.02, 0}, {0, 0, 1}, 2, 0)));
}

TEST(ExactVisibility, OccluderSceneFile) {
  const Scene scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/occluder/occluder.json");
  const RayCaster caster(scene);
  const ExactVisibility vis(scene, caster);
  ASSERT_EQ(scene.lights.size(), 1u);
  int floor = -1;
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p)
    if (scene.polygons[p].object == "floor") floor = p;
  ASSERT_GE(floor, 0);
  const int light = scene.lights[0];
  EXPECT_NEAR(vis.evaluate({0, 0, 0}, {0, 0, 1}, floor, light, 0).formFactor, 0.165979, kOracleRounding);
  EXPECT_NEAR(vis.evaluate({0.6, 0.3, 0}, {0, 0, 1}, floor, light, 0).formFactor, 0.175585, kOracleRounding);
}

}  // namespace
}  // namespace penumbra
